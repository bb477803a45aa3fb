#include "stsp/report/tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace stsp::report {

Record trajectory_record(const Model& m, const Trajectory& tr, std::size_t k) {
  const auto names = m.state_names(), obs_names = m.observable_names();
  const auto x = tr.x.col(static_cast<Eigen::Index>(k));
  Record r;
  r.set("t", tr.t[k]);
  for (int i = 0; i < m.dim(); ++i) r.set_var("{state}", names[static_cast<std::size_t>(i)], x[i]);
  if (!obs_names.empty()) {
    Vec obs(static_cast<Eigen::Index>(obs_names.size()));
    m.observables(x, obs);
    for (Eigen::Index i = 0; i < obs.size(); ++i)
      r.set_var("{observable}", obs_names[static_cast<std::size_t>(i)], obs[i]);
  }
  return r;
}

std::vector<Record> equilibria_records(const Model& m, const std::string& set,
                                       const EquilibriaResult& res, bool up_to_symmetry) {
  std::vector<Record> rows;
  const auto names = m.state_names();
  int last_class = -1, id = 0;
  for (const auto& e : res.equilibria) {
    if (up_to_symmetry && e.symmetry_class == last_class) continue;
    last_class = e.symmetry_class;
    Record r;
    r.set("set", set)
        .set("id", std::int64_t{id++})
        .set("class", std::int64_t{e.symmetry_class})
        .set("copies", e.symmetry.copies)
        .set("pattern", e.symmetry.pattern)
        .set("stability", stability_name(e.spectrum.stability))
        .set("unstable", std::int64_t{e.spectrum.unstable})
        .set("residual", e.residual)
        .set("hits", std::int64_t{e.hits});
    for (Eigen::Index k = 0; k < e.spectrum.eigenvalues.size(); ++k) {
      r.set_k("eig{k}_re", static_cast<int>(k) + 1, e.spectrum.eigenvalues[k].real());
      r.set_k("eig{k}_im", static_cast<int>(k) + 1, e.spectrum.eigenvalues[k].imag());
    }
    for (Eigen::Index k = 0; k < e.x.size(); ++k)
      r.set_var("{state}", names[static_cast<std::size_t>(k)], e.x[k]);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string equilibria_summary(const std::string& set, const EquilibriaResult& r) {
  std::string s = fmt::format("{}: {} of {} seeds converged; {} equilibria in {} symmetry classes",
                              set, r.converged, r.seeds, r.equilibria.size(), r.classes);
  for (const auto& f : r.failures) s += "; " + f;
  return s;
}

Record lyapunov_record(const std::string& set, const LyapunovResult& r, double zero_tolerance) {
  Record rec;
  rec.set("set", set).set("status", std::string("ok"));
  for (std::size_t i = 0; i < r.exponents.size(); ++i)
    rec.set_k("lambda{k}", static_cast<int>(i) + 1, r.exponents[i]);
  for (std::size_t i = 0; i < r.standard_errors.size(); ++i)
    rec.set_k("lambda{k}_se", static_cast<int>(i) + 1, r.standard_errors[i]);
  rec.set("lambda_sum", r.sum)
      .set("mean_divergence", r.mean_divergence)
      .set("lambda_sum_minus_divergence",
           r.full_spectrum ? Cell(r.sum - r.mean_divergence) : Cell())
      .set("lambda_nearest_zero", r.exponents[static_cast<std::size_t>(r.nearest_zero)])
      .num("kaplan_yorke", r.kaplan_yorke)
      .set("verdict", r.verdict)
      .set("zero_tolerance", zero_tolerance)
      .set("intervals", static_cast<std::int64_t>(r.intervals))
      .set("mean_interval_s", r.mean_interval)
      .set("steps", static_cast<std::int64_t>(r.stats.steps));
  return rec;
}

Record lyapunov_failure(const std::string& set, const std::string& why) {
  Record rec;
  rec.set("set", set).set("status", fmt::format("failed: {}", why));
  return rec;
}

Record lyapunov_floquet_record(const std::string& floquet_status, double period,
                               const std::vector<double>& floquet,
                               const std::vector<double>& lyapunov) {
  Record rec;
  rec.set("floquet_status", floquet_status).num("period_s", period);
  if (floquet.empty()) return rec;
  std::vector<double> lam = lyapunov;
  std::sort(lam.rbegin(), lam.rend());
  const std::size_t k = std::min(lam.size(), floquet.size());
  for (std::size_t i = 0; i < k; ++i) rec.set_k("floquet{k}", static_cast<int>(i) + 1, floquet[i]);
  double worst = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const double d = lam[i] - floquet[i];
    worst = std::max(worst, std::abs(d));
    rec.set_k("lambda{k}_minus_floquet", static_cast<int>(i) + 1, d);
  }
  rec.set("max_lambda_minus_floquet", worst);
  return rec;
}

std::vector<Record> lyapunov_running_records(const std::string& set, const LyapunovResult& r) {
  std::vector<Record> rows;
  for (const auto& p : r.running) {
    Record rec;
    rec.set("set", set).set("t", p.t);
    for (std::size_t i = 0; i < p.exponents.size(); ++i)
      rec.set_k("lambda{k}", static_cast<int>(i) + 1, p.exponents[i]);
    rows.push_back(std::move(rec));
  }
  return rows;
}

}  // namespace stsp::report
