#include "stsp/report/continuation.hpp"

#include <fmt/format.h>

#include <cmath>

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
  for (std::size_t k = 0; k < br.points.size(); ++k) {
    const auto& pt = br.points[k];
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
    Record r;
    r.set("index", static_cast<std::int64_t>(k))
        .set("type", pt.type)
        .set_var("{parameter}", br.parameter, pt.p)
        .set("period_s", pt.period)
        .set("amplitude", pt.amplitude)
        .set("stability", stability_name(fl.stability))
        .set("unstable", std::int64_t{pt.outside})
        .set("mu_lead_abs", mult[0])
        .set("mu_lead_arg", mult[1])
        .set("mu_second_abs", mult[2])
        .set("mu_second_arg", mult[3])
        .set("mu_trivial_err", fl.trivial_distance)
        .set("residual", pt.residual);
    for (Eigen::Index i = 0; i < pt.x0.size(); ++i)
      r.set_var("{state}", names[static_cast<std::size_t>(i)], pt.x0[i]);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string equilibrium_branch_summary(const EquilibriumBranch& br) {
  std::string s =
      fmt::format("{} points, {} special; {}\n", br.points.size(), br.special.size(), br.status);
  for (const auto& p : br.special)
    s += fmt::format("  {} at {} = {:.10g} (critical Re = {:.2e}{})\n", p.type, br.parameter,
                     p.point.p, p.critical_re,
                     p.type == "H" ? fmt::format(", omega = {:.8g}, x{}", p.omega, p.multiplicity)
                                   : "");
  return s;
}

std::string cycle_branch_summary(const CycleBranch& br) {
  std::string s =
      fmt::format("{} points, {} special; {}\n", br.points.size(), br.special.size(), br.status);
  for (const auto& p : br.special)
    s += fmt::format("  {} at {} = {:.10g} (critical multiplier |mu| = {:.8f}, arg = {:.6f})\n",
                     p.type, br.parameter, p.point.p, std::abs(p.critical), std::arg(p.critical));
  return s;
}

}  // namespace stsp::report
