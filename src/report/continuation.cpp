#include "stsp/report/continuation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace stsp::report {

std::vector<Record> equilibrium_branch_records(const Model& m, const EquilibriumBranch& br,
                                               bool special_only) {
  // Hopf frequencies are only known for the located points.
  std::vector<double> omega(br.points.size(), NAN);
  std::size_t sp = 0;
  for (std::size_t k = 0; k < br.points.size() && sp < br.special.size(); ++k)
    if (!br.points[k].type.empty() && br.points[k].type != "EP") omega[k] = br.special[sp++].omega;
  const auto names = m.state_names();
  std::vector<Record> rows;
  for (std::size_t k = 0; k < br.points.size(); ++k) {
    const auto& pt = br.points[k];
    if (special_only && pt.type.empty()) continue;
    Record r;
    r.set("index", static_cast<std::int64_t>(k))
        .set("type", pt.type)
        .set_var("{parameter}", br.parameter, pt.p)
        .set("stability", stability_name(pt.spectrum.stability))
        .set("unstable", std::int64_t{pt.spectrum.unstable})
        .set("residual", pt.residual)
        .set("eig_lead_re", pt.spectrum.eigenvalues[0].real())
        .set("eig_lead_im", pt.spectrum.eigenvalues[0].imag())
        .set("hopf_omega", pt.type == "H" ? Cell(omega[k]) : Cell())
        .set("state_norm", pt.x.norm());
    for (Eigen::Index i = 0; i < pt.x.size(); ++i)
      r.set_var("{state}", names[static_cast<std::size_t>(i)], pt.x[i]);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<Record> cycle_branch_records(const Model& m, const CycleBranch& br, bool special_only) {
  const auto names = m.state_names();
  std::vector<Record> rows;
  // Special points sit in `points` in the order of `special`.
  std::size_t sp = 0;
  for (std::size_t k = 0; k < br.points.size(); ++k) {
    const auto& pt = br.points[k];
    const CycleSpecialPoint* s = nullptr;
    if (!pt.type.empty() && pt.type != "EP" && pt.type != "H" && sp < br.special.size())
      s = &br.special[sp++];
    if (special_only && pt.type.empty()) continue;
    const auto& fl = pt.floquet;
    // The two largest nontrivial multipliers.
    std::vector<Cell> mult;
    for (Eigen::Index i = 0; i < fl.multipliers.size() && mult.size() < 4; ++i) {
      if (i == fl.trivial) continue;
      mult.emplace_back(std::abs(fl.multipliers[i]));
      mult.emplace_back(std::arg(fl.multipliers[i]));
    }
    mult.resize(4);
    // The Hopf end is the equilibrium the cycle shrank onto.
    const bool hopf = pt.type == "H" && br.hopf_end;
    Record r;
    r.set("index", static_cast<std::int64_t>(k))
        .set("type", pt.type)
        .set_var("{parameter}", br.parameter, pt.p)
        .set("period_s", pt.period)
        .set("amplitude", pt.amplitude)
        .set("stability", hopf ? stability_name(br.hopf_end->hopf.point.spectrum.stability)
                               : stability_name(fl.stability))
        .set("unstable", std::int64_t{pt.outside})
        .set("mu_lead_abs", mult[0])
        .set("mu_lead_arg", mult[1])
        .set("mu_second_abs", mult[2])
        .set("mu_second_arg", mult[3])
        .set("mu_trivial_err", hopf ? Cell() : Cell(fl.trivial_distance))
        .set("residual", hopf ? Cell(br.hopf_end->hopf.point.residual) : Cell(pt.residual))
        .set("local_error", hopf ? Cell() : Cell(pt.local_error))
        .set("distance", s      ? Cell(s->distance)
                         : hopf ? Cell(std::abs(br.hopf_end->hopf.critical_re))
                                : Cell())
        .set("tolerance", s ? Cell(s->tolerance) : Cell());
    for (Eigen::Index i = 0; i < pt.x0.size(); ++i)
      r.set_var("{state}", names[static_cast<std::size_t>(i)], pt.x0[i]);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string equilibrium_branch_summary(const EquilibriumBranch& br) {
  std::string s =
      fmt::format("{} points, {} special; {}\n", br.points.size(), br.special.size(), br.status);
  for (const auto& p : br.special) {
    if (p.type == "UZ") {
      s += fmt::format("  UZ at {} = {:.12g}\n", br.parameter, p.point.p);
      continue;
    }
    s += fmt::format("  {} at {} = {:.12g} (critical Re = {:.2e}, |Re| <= {:.1e}{}{})\n", p.type,
                     br.parameter, p.point.p, p.critical_re, p.tolerance,
                     p.type == "H" ? fmt::format(", omega = {:.10g}", p.omega) : "",
                     p.multiplicity > 1 ? fmt::format(", multiplicity {}", p.multiplicity) : "");
  }
  for (const auto& n : br.notes) s += "  note: " + n + "\n";
  return s;
}

std::string cycle_branch_summary(const CycleBranch& br) {
  std::string s = fmt::format(
      "{} points, {} special ({} steps, {} condensed Jacobians, mesh {} intervals x {} Gauss "
      "points{}); {}\n",
      br.points.size(), br.special.size(), br.steps, br.factorizations, br.intervals, br.degree,
      br.symmetry_order > 1 ? fmt::format(" on 1/{} of the period", br.symmetry_order) : "",
      br.status);
  for (const auto& p : br.special) {
    if (p.type == "UZ") {
      s += fmt::format("  UZ at {} = {:.12g} (period {:.12g})\n", br.parameter, p.point.p,
                       p.point.period);
      continue;
    }
    s += fmt::format(
        "  {} at {} = {:.12g} (period {:.10g}; multiplier |mu| = {:.10f}, arg = {:.6f}: {} = "
        "{:.1e} <= {:.1e}{})\n",
        p.type, br.parameter, p.point.p, p.point.period, std::abs(p.critical), std::arg(p.critical),
        p.type == "LPC" ? "|mu - 1|" : "||mu| - 1|", p.distance, p.tolerance,
        p.multiplicity > 1 ? fmt::format(", multiplicity {}", p.multiplicity) : "");
  }
  if (br.hopf_end) {
    const auto& e = *br.hopf_end;
    s += fmt::format(
        "  ends at the Hopf point {} = {:.12g} of the equilibrium{} (omega = {:.10g}, x{}): the "
        "branch extrapolates to {:.12g} ({:.1e} from it), its period to {:.12g} (2 pi / omega = "
        "{:.12g})\n",
        br.parameter, e.hopf.point.p, e.pattern.empty() ? "" : " with pattern " + e.pattern,
        e.hopf.omega, e.hopf.multiplicity, e.p_extrapolated,
        std::abs(e.p_extrapolated - e.hopf.point.p), e.period_extrapolated,
        2 * std::numbers::pi / e.hopf.omega);
  }
  if (br.doubling_end) {
    const auto& e = *br.doubling_end;
    s += fmt::format(
        "  ends where its two halves are one orbit: x(t + T/2) - x(t) extrapolates to 0 at {} = "
        "{:.12g}, a period doubling of the primary branch (period {:.12g}); the last point's half "
        "shift is {:.1e} of the orbit's size, its multiplier nearest to 1 {:.1e} from it\n",
        br.parameter, e.p_extrapolated, e.period_extrapolated, e.half_shift,
        e.multiplier_distance);
  }
  for (const auto& n : br.notes) s += "  note: " + n + "\n";
  return s;
}

}  // namespace stsp::report
