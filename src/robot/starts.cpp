#include "stsp/robot/starts.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <mutex>
#include <thread>

#include "stsp/core/error.hpp"
#include "stsp/orbit/attractor.hpp"

namespace stsp::robot {

std::vector<RobotStart> random_robot_starts(const StspParameters& p, int count,
                                            std::uint64_t seed) {
  if (count < 1) throw InputError(fmt::format("--starts {} must be >= 1", count));
  const IsolatedNetwork net(p);
  const auto states = random_initial_states(net, count, seed);
  // A second stream of the same generator: its phi_1 is uniform in [0, 1].
  const auto other = random_initial_states(net, count, seed ^ 0x5851f42d4c957f2dULL);
  std::vector<RobotStart> out;
  for (int k = 0; k < count; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    out.push_back({states[kk], 2.0 * M_PI * other[kk][2 * p.n]});
  }
  return out;
}

std::string start_text(const Vec& network) {
  std::string s;
  for (Eigen::Index i = 0; i < network.size(); ++i)
    s += fmt::format("{}{:.17g}", i ? "," : "", network[i]);
  return s;
}

namespace {

SurveyRun run_one(const WorldConfig& base, const RobotStart& start, const SurveyOptions& o) {
  SurveyRun r;
  r.start = start;
  WorldConfig c = base;
  c.robots.front().initial_network = start.network;
  c.robots.front().heading = start.heading;
  MeasureOptions mo = o;
  mo.series_interval = 0;
  mo.every_robot = false;
  try {
    World w(c);
    auto m = measure_run(w, c, mo);
    r.summary = m.summaries.front();
    r.mode = std::move(m.modes.front());
    r.lyapunov = m.lyapunov;
  } catch (const NumericalError& e) {
    r.failure = e.what();
  }
  return r;
}

}  // namespace

std::vector<SurveyRun> survey_starts(const WorldConfig& config,
                                     const std::vector<RobotStart>& starts,
                                     const SurveyOptions& o) {
  if (o.threads < 1) throw InputError(fmt::format("--threads {} must be >= 1", o.threads));
  config.validate();
  if (o.ramp) o.ramp->validate();
  std::vector<SurveyRun> out(starts.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t k; (k = next++) < starts.size();) {
      try {
        out[k] = run_one(config, starts[k], o);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = starts.size();
      }
    }
  };
  const int n = std::min<int>(o.threads, static_cast<int>(starts.size()));
  std::vector<std::thread> pool;
  for (int i = 1; i < n; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

bool same_mode(const ModeResult& a, const ModeResult& b, double tol) {
  if (a.mode != b.mode) return false;
  const bool pa = std::isfinite(a.period), pb = std::isfinite(b.period);
  if (pa != pb) return false;
  // Without a period the weights' statistics are window averages of an
  // irregular motion, and their symmetry changes with the window.
  if (!pa) return true;
  return a.symmetry == b.symmetry && std::abs(a.period - b.period) <= tol * b.period;
}

std::vector<ModeGroup> distinct_modes(const std::vector<SurveyRun>& runs, double tol) {
  std::vector<ModeGroup> groups;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (!runs[k].failure.empty()) continue;
    auto it = std::find_if(groups.begin(), groups.end(), [&](const ModeGroup& g) {
      return same_mode(runs[g.example].mode, runs[k].mode, tol);
    });
    if (it == groups.end()) groups.push_back({k, 1});
    else ++it->count;
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const ModeGroup& a, const ModeGroup& b) { return a.count > b.count; });
  return groups;
}

}  // namespace stsp::robot
