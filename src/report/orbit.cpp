#include "stsp/report/orbit.hpp"

#include <fmt/format.h>

namespace stsp::report {

Record attractor_record(const Model& m, const AttractorRowId& id, const AttractorResult& a,
                        bool multipliers) {
  const bool cycle = a.kind == AttractorKind::Cycle, eq = a.kind == AttractorKind::Equilibrium;
  Record r;
  r.set("set", id.set)
      .set("attractor", std::int64_t{id.attractor})
      .set("starts", fmt::format("{}/{}", id.reached, id.tried))
      .set("kind", attractor_kind_name(a.kind))
      .set("status", a.message);
  // The shooting record is kept for failed solves too, so their residual shows.
  const auto& s = a.orbit;
  const bool shot = cycle || s.iterations > 0 || s.residual_norm > 0;
  r.set("period_s", cycle ? Cell(s.period) : Cell())
      .set("residual", shot ? Cell(s.residual_norm) : Cell())
      .set("tolerance", shot ? Cell(s.tolerance_used) : Cell())
      .set("iterations", shot ? Cell(std::int64_t{s.iterations}) : Cell())
      .set("termination", shot ? Cell(s.termination) : Cell())
      .set("segments", shot ? Cell(static_cast<std::int64_t>(s.states.cols())) : Cell())
      .set("returns", a.transient.returns > 0 ? Cell(std::int64_t{a.transient.returns}) : Cell());
  const auto& fl = a.floquet;
  const bool lead = cycle && fl.leading >= 0;
  r.set("mu_trivial_err", cycle ? Cell(fl.trivial_distance) : Cell())
      .set("mu_trivial_align", cycle ? Cell(fl.trivial_alignment) : Cell())
      .set("mu_agreement", cycle && std::isfinite(fl.method_agreement) ? Cell(fl.method_agreement)
                                                                      : Cell())
      .set("qr_max_block",
           cycle && fl.periodic.factors > 0 ? Cell(std::int64_t{fl.periodic.max_block}) : Cell())
      .set("mu_lead_abs", lead ? Cell(fl.modulus[fl.leading]) : Cell())
      .set("mu_lead_arg", lead ? Cell(fl.argument[fl.leading]) : Cell())
      .set("mu_lead_kind", lead ? Cell(fl.leading_kind) : Cell())
      .set("stability", cycle ? Cell(stability_name(fl.stability))
                        : eq  ? Cell(stability_name(a.equilibrium.spectrum.stability))
                              : Cell())
      .set("eig_lead_re", eq ? Cell(a.equilibrium.spectrum.eigenvalues[0].real()) : Cell())
      .set("eig_lead_im", eq ? Cell(a.equilibrium.spectrum.eigenvalues[0].imag()) : Cell())
      .set("symmetry", cycle ? Cell(a.character.symmetry) : eq ? Cell(a.equilibrium.symmetry.fixed_by) : Cell())
      .set("rotating_wave_dev", cycle && m.units() > 0 &&
                                        std::isfinite(a.character.rotating_wave_deviation)
                                    ? Cell(a.character.rotating_wave_deviation)
                                    : Cell())
      .set("peak_order", cycle ? Cell(peak_order_text(a.character.peak_order)) : Cell());
  const int units = m.units() > 0 ? m.units() : m.dim();
  const auto names = m.state_names();
  for (int i = 0; i < units; ++i) {
    r.set_var("{state}_mean", names[static_cast<std::size_t>(i)],
              cycle ? Cell(a.character.mean[i]) : eq ? Cell(a.equilibrium.x[i]) : Cell());
    r.set_var("{state}_amp", names[static_cast<std::size_t>(i)],
              cycle ? Cell(a.character.amplitude[i]) : eq ? Cell(0.0) : Cell());
  }
  // The matrix-free path's own columns (dense rows keep their columns as
  // they were): its work and the check of its leading multipliers.
  if (a.path == ShootingPath::MatrixFree)
    r.set("shooting", shooting_path_name(a.path))
        .set("products", shot ? Cell(static_cast<std::int64_t>(s.products)) : Cell())
        .set("mu_ritz_residual",
             cycle && std::isfinite(fl.ritz_residual) ? Cell(fl.ritz_residual) : Cell());
  // Matrix-free: only the leading multipliers are known.
  const int known = a.path == ShootingPath::MatrixFree ? a.leading : m.dim();
  if (multipliers)
    for (int k = 0; k < known; ++k) {
      r.set_k("mu{k}_abs", k + 1, cycle ? Cell(fl.modulus[k]) : Cell());
      r.set_k("mu{k}_arg", k + 1, cycle ? Cell(fl.argument[k]) : Cell());
      r.set_k("floquet{k}", k + 1,
              cycle && std::isfinite(fl.exponents[k]) ? Cell(fl.exponents[k]) : Cell());
    }
  return r;
}

std::vector<Record> orbit_sample_records(const Model& m, const AttractorRowId& id,
                                         const AttractorResult& a) {
  std::vector<Record> rows;
  if (a.kind != AttractorKind::Cycle) return rows;
  const auto names = m.state_names();
  const auto& s = a.character.samples;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    Record r;
    r.set("set", id.set).set("attractor", std::int64_t{id.attractor}).set("t", s.t[k]);
    for (int i = 0; i < m.dim(); ++i)
      r.set_var("{state}", names[static_cast<std::size_t>(i)], s.x(i, static_cast<Eigen::Index>(k)));
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string attractor_failure(const AttractorRowId& id, const AttractorResult& a) {
  const bool residual_known =
      a.orbit.residual_norm > 0 && a.message.find("residual") == std::string::npos;
  return fmt::format("{}: {}: {}{}", id.set, attractor_kind_name(a.kind), a.message,
                     residual_known ? fmt::format(" (residual {:.3g})", a.orbit.residual_norm) : "");
}

}  // namespace stsp::report
