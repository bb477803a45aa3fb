#include "stsp/report/curve.hpp"

#include <fmt/format.h>

#include <cmath>

namespace stsp::report {

std::vector<Record> curve_records(const Model& m, const BifurcationCurve& cv, bool special_only) {
  const auto names = m.state_names();
  const bool hopf = cv.type == "H";
  std::vector<Record> rows;
  // Codimension-two points sit in `points` in the order of `special`.
  std::size_t sp = 0;
  for (std::size_t k = 0; k < cv.points.size(); ++k) {
    const auto& pt = cv.points[k];
    const Codim2Point* s = nullptr;
    if (!pt.type.empty() && pt.type != "EP" && sp < cv.special.size()) s = &cv.special[sp++];
    if (special_only && pt.type.empty()) continue;
    Record r;
    r.set("index", static_cast<std::int64_t>(k))
        .set("type", pt.type)
        .set_var("{parameter}", cv.parameter, pt.p)
        .set_var("{parameter}", cv.vary, pt.q)
        .set("stability", stability_name(pt.spectrum.stability))
        .set("unstable", std::int64_t{pt.spectrum.unstable})
        .set("residual", pt.residual)
        .set("critical_re", pt.critical_re);
    if (hopf)
      r.set("h_kind", pt.type == "BT"         ? "bogdanov_takens"
                      : pt.neutral_saddle ? "neutral_saddle"
                                          : "hopf")
          .set("kappa", pt.kappa)
          .set("hopf_omega", pt.neutral_saddle ? Cell() : Cell(pt.omega))
          .num("l1", pt.coefficient);
    else r.num("fold_a", pt.coefficient);
    r.set("check", s && s->type != "UZ" ? Cell(s->check_name) : Cell())
        .set("distance", s && s->type != "UZ" ? Cell(std::abs(s->check)) : Cell())
        .set("tolerance", s && s->type != "UZ" ? Cell(s->tolerance) : Cell());
    for (Eigen::Index i = 0; i < pt.x.size(); ++i)
      r.set_var("{state}", names[static_cast<std::size_t>(i)], pt.x[i]);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string curve_summary(const BifurcationCurve& cv) {
  std::string s = fmt::format("{} curve in ({}, {}): {} points, {} special; {}\n", cv.type,
                              cv.parameter, cv.vary, cv.points.size(), cv.special.size(), cv.status);
  for (const auto& p : cv.special) {
    if (p.type == "UZ") {
      s += fmt::format("  UZ at ({}, {}) = ({:.12g}, {:.12g})\n", cv.parameter, cv.vary, p.point.p,
                       p.point.q);
      continue;
    }
    s += fmt::format("  {} at ({}, {}) = ({:.12g}, {:.12g}) (|{}| = {:.2e} <= {:.1e}{})\n", p.type,
                     cv.parameter, cv.vary, p.point.p, p.point.q, p.check_name, std::abs(p.check),
                     p.tolerance,
                     cv.type == "H" && !p.point.neutral_saddle && p.type != "BT"
                         ? fmt::format(", omega = {:.10g}", p.point.omega)
                         : "");
  }
  std::size_t saddles = 0;
  for (const auto& pt : cv.points) saddles += pt.neutral_saddle ? 1 : 0;
  if (saddles > 0)
    s += fmt::format("  {} of the points are neutral saddles (kappa <= 0: real eigenvalues "
                     "+-sqrt(-kappa)), not Hopf points\n",
                     saddles);
  for (const auto& n : cv.notes) s += "  note: " + n + "\n";
  return s;
}

std::vector<Record> cycle_curve_records(const Model& m, const CycleCurve& cv, bool special_only) {
  const auto names = m.state_names();
  std::vector<Record> rows;
  for (std::size_t k = 0; k < cv.points.size(); ++k) {
    const auto& pt = cv.points[k];
    if (special_only && pt.type.empty()) continue;
    Record r;
    r.set("index", static_cast<std::int64_t>(k))
        .set("type", pt.type)
        .set_var("{parameter}", cv.parameter, pt.p)
        .set_var("{parameter}", cv.vary, pt.q)
        .set("period_s", pt.period)
        .set("residual", pt.residual)
        .set("test_g", pt.g);
    if (cv.type == "NS")
      r.set("ns_kind", !pt.check_name.empty() ? pt.type
                       : std::abs(pt.kappa) > 1 ? "neutral_saddle"
                                                : "ns")
          .set("ns_kappa", pt.kappa);
    r.set("mu_trivial_err", pt.trivial_distance)
        .set("distance", pt.critical_distance)
        .set("tolerance", pt.tolerance);
    const bool codim2 = !pt.check_name.empty();
    r.set("check", codim2 ? Cell(pt.check_name) : Cell())
        .set("check_distance", codim2 ? Cell(std::abs(pt.check)) : Cell())
        .set("check_tolerance", codim2 ? Cell(pt.check_tolerance) : Cell());
    for (Eigen::Index i = 0; i < pt.x0.size(); ++i)
      r.set_var("{state}", names[static_cast<std::size_t>(i)], pt.x0[i]);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string cycle_curve_summary(const CycleCurve& cv) {
  std::string s = fmt::format("{} curve of cycles in ({}, {}): {} points; {}\n", cv.type,
                              cv.parameter, cv.vary, cv.points.size(), cv.status);
  double worst = 0;  // the largest share of its bound a point's distance uses
  const CycleCurvePoint* at = nullptr;
  for (const auto& p : cv.points) {
    if (p.type == "UZ")
      s += fmt::format("  UZ at ({}, {}) = ({:.12g}, {:.12g}), period {:.10g}\n", cv.parameter,
                       cv.vary, p.p, p.q, p.period);
    else if (!p.check_name.empty())
      s += fmt::format("  {} at ({}, {}) = ({:.12g}, {:.12g}), period {:.10g} (|{}| = {:.2e} <= "
                       "{:.1e})\n",
                       p.type, cv.parameter, cv.vary, p.p, p.q, p.period, p.check_name,
                       std::abs(p.check), p.check_tolerance);
    if (p.tolerance > 0 && p.critical_distance / p.tolerance >= worst) {
      worst = p.critical_distance / p.tolerance;
      at = &p;
    }
  }
  if (at)
    s += fmt::format("  largest distance from the {} condition: {:.2e} (bound {:.1e}) at {} = {:.10g}{}\n",
                     cv.type, at->critical_distance, at->tolerance, cv.vary, at->q,
                     worst > 1 ? " -- beyond its bound" : "");
  std::size_t saddles = 0;
  for (const auto& p : cv.points) saddles += std::abs(p.kappa) > 1 && p.check_name.empty() ? 1 : 0;
  if (saddles > 0)
    s += fmt::format("  {} of the points are neutral saddles of the Poincare map (|ns_kappa| > 1: "
                     "real multipliers mu, 1/mu), not NS points\n",
                     saddles);
  for (const auto& n : cv.notes) s += "  note: " + n + "\n";
  return s;
}

}  // namespace stsp::report
