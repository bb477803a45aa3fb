#include "stsp/report/robot.hpp"

#include <fmt/format.h>

#include <cmath>

namespace stsp::report {

std::string paper_transport(const std::string& mode) {
  if (mode == "torus" || mode == "circle") return "bounded";
  if (mode == "snake") return "ballistic";
  if (mode == "chaos") return "diffusive";
  return "";
}

std::string transport(const robot::RunSummary& s) {
  if (!(s.distance > 1e-3) || !std::isfinite(s.msd.exponent)) return "at rest";
  if (s.msd.exponent > 1.5) return "ballistic";
  if (s.msd.exponent > 0.5) return "diffusive";
  return "bounded";
}

namespace {

Record head(const RobotRunId& id, Cell robot) {
  Record r;
  r.set("set", id.set)
      .set("robot", std::move(robot))
      .set_var("{parameter}", "umax", id.params.umax)
      .set_var("{parameter}", "w0", id.params.w0)
      .set_var("{parameter}", "z0", id.params.z0)
      .set("paper_mode", id.paper_mode)
      .set("paper_transport", paper_transport(id.paper_mode))
      .set("environment", id.environment)
      .set("actuator", id.actuator);
  return r;
}

}  // namespace

Record robot_summary_record(const RobotRunId& id, int robot, const robot::RunSummary& s,
                            const robot::RunRecord& run, long solver_messages,
                            const robot::ModeResult& mode,
                            const robot::ClosedLoopLyapunovResult* lyapunov) {
  Record r = head(id, std::int64_t{robot});
  // The bound checks of this robot (a default record: none).
  const auto k = static_cast<std::size_t>(robot - 1);
  const robot::Track none;
  const robot::Track& tr = k < run.tracks.size() ? run.tracks[k] : none;
  r.set("status", std::string("ok"))
      .set("window_s", s.window)
      .set("distance_m", s.distance)
      .set("mean_speed_m_s", s.mean_speed)
      .set("displacement_m", s.displacement)
      .set("xmin", s.xmin)
      .set("xmax", s.xmax)
      .set("ymin", s.ymin)
      .set("ymax", s.ymax)
      .set("msd_tau_min_s", s.msd.tau_min)
      .set("msd_tau_max_s", s.msd.tau_max)
      .num("msd_exponent", s.msd.exponent)
      .num("msd_fit_rms", s.msd.fit_rms)
      .set("transport", transport(s))
      .num("weight_period_s", s.spectral_period)
      .num("weight_period_crossing_s", s.weight_period.period)
      .num("period_jitter", s.weight_period.jitter)
      .set("max_slider_error_m", tr.max_slider_error)
      .set("max_kinetic_energy_J", tr.max_kinetic_energy)
      .set("ode_messages", static_cast<std::int64_t>(solver_messages));
  r.append(robot_mode_record(mode));
  r.append(robot_lyapunov_record(lyapunov));
  return r;
}

Record robot_mode_record(const robot::ModeResult& m) {
  const auto& ret = m.returns;
  Record r;
  r.set("mode", robot::mode_name(m.mode))
      .set("weight_symmetry", robot::symmetry_name(m.symmetry))
      .num("mode_period_s", m.period)
      .set("section_neuron", std::int64_t{m.section_neuron})
      .set("section_returns", std::int64_t{ret.returns})
      .set("returns", ret.period_returns > 0 ? Cell(std::int64_t{ret.period_returns}) : Cell())
      .num("return_spread", ret.spread)
      .num("return_stretch", ret.stretch)
      .num("turn_per_period_rad", m.turn_per_period)
      .num("displacement_per_period_m", m.displacement_per_period)
      .num("total_turn_rad", m.total_turn)
      .num("path_radius_m", m.radius)
      .num("path_inner", m.inner)
      .num("path_outer", m.outer);
  for (int k = 0; k < 3; ++k) {
    const auto& w = m.weights[static_cast<std::size_t>(k)];
    r.num_k("w{k}_mean_m", k + 1, w.mean)
        .num_k("w{k}_amplitude_m", k + 1, w.amplitude)
        .num_k("w{k}_period_s", k + 1, w.period)
        .num_k("w{k}_uptime", k + 1, w.uptime);
  }
  r.num("shift_12", m.shift[0]).num("shift_23", m.shift[1]).num("shift_13", m.shift[2]);
  return r;
}

Record robot_lyapunov_record(const robot::ClosedLoopLyapunovResult* l) {
  Record r;
  r.num("lyap_max", l ? l->exponent : NAN)
      .num("lyap_max_se", l ? l->standard_error : NAN)
      .set("lyap_reduction", l ? Cell(robot::reduction_name(l->reduction)) : Cell());
  return r;
}

Record robot_mode_group_record(const RobotRunId& id, int index, int start,
                               const robot::SurveyRun& example, int count, int starts,
                               int failed) {
  Record r = head(id, Cell());
  const auto& m = example.mode;
  r.set("status", std::string("ok"))
      .set("embodied_mode", std::int64_t{index})
      .set("mode", robot::mode_name(m.mode))
      .set("weight_symmetry", robot::symmetry_name(m.symmetry))
      .num("mode_period_s", m.period)
      .set("reached", fmt::format("{}/{}", count, starts))
      .set("start", std::int64_t{start})
      .set("start_x0", robot::start_text(example.start.network))
      .set("start_heading_rad", example.start.heading)
      .num("mean_speed_m_s", example.summary.mean_speed)
      .num("msd_exponent", example.summary.msd.exponent)
      .set("transport", transport(example.summary))
      .num("turn_per_period_rad", m.turn_per_period)
      .num("displacement_per_period_m", m.displacement_per_period)
      .num("return_spread", m.returns.spread)
      .num("return_stretch", m.returns.stretch);
  r.append(robot_lyapunov_record(example.lyapunov ? &*example.lyapunov : nullptr));
  r.set("failed_starts", std::int64_t{failed});
  return r;
}

Record robot_survey_failure_record(const RobotRunId& id, int starts, int failed) {
  Record r = head(id, Cell());
  r.set("status", fmt::format("failed: all {} starts failed", starts))
      .set("failed_starts", std::int64_t{failed});
  return r;
}

std::vector<std::string> robot_mode_group_columns() {
  return robot_mode_group_record(RobotRunId{}, 1, 1, robot::SurveyRun{}, 0, 0, 0).names();
}

Record robot_failure_record(const RobotRunId& id, const std::string& why) {
  Record r = head(id, Cell());
  r.set("status", fmt::format("failed: {}", why));
  return r;
}

std::vector<std::string> robot_summary_columns() {
  return robot_summary_record(RobotRunId{}, 1, robot::RunSummary{}, robot::RunRecord{}, 0,
                              robot::ModeResult{})
      .names();
}

namespace {

// One sweep's cells, each name with `suffix`.
void sweep_cells(Record& r, const robot::SweepCell* c, const std::string& suffix,
                 bool lyapunov) {
  const auto name = [&](const char* base) { return std::string(base) + suffix; };
  const bool ok = c && c->result.failure.empty();
  r.set(name("status"), c ? Cell(ok ? std::string("ok")
                                    : fmt::format("failed: {}", c->result.failure))
                          : Cell());
  r.set(name("start_from"),
        c ? Cell(c->from < 0 ? std::string("default start") : fmt::format("index {}", c->from))
          : Cell());
  const auto& m = c ? c->result.mode : robot::ModeResult{};
  r.set(name("mode"), ok ? Cell(robot::mode_name(m.mode)) : Cell());
  r.set(name("weight_symmetry"), ok ? Cell(robot::symmetry_name(m.symmetry)) : Cell());
  r.num(name("mode_period_s"), ok ? m.period : NAN);
  r.num(name("mean_speed_m_s"), ok ? c->result.summary.mean_speed : NAN);
  r.num(name("msd_exponent"), ok ? c->result.summary.msd.exponent : NAN);
  if (lyapunov) {
    const auto* l = ok && c->result.lyapunov ? &*c->result.lyapunov : nullptr;
    r.num(name("lyap_max"), l ? l->exponent : NAN);
    r.num(name("lyap_max_se"), l ? l->standard_error : NAN);
  }
}

}  // namespace

Record robot_scan_record(const robot::RobotScanPoint& p, robot::SweepDirection d, bool lyapunov) {
  Record r;
  r.set_var("{parameter}", "w0", p.w0).set_var("{parameter}", "z0", p.z0);
  switch (d) {
    case robot::SweepDirection::Up: sweep_cells(r, p.up ? &*p.up : nullptr, "", lyapunov); break;
    case robot::SweepDirection::Down:
      sweep_cells(r, p.down ? &*p.down : nullptr, "", lyapunov);
      break;
    case robot::SweepDirection::Both: {
      const auto h = robot::hysteresis(p);
      r.set("hysteresis", h ? Cell(std::string(*h ? "yes" : "no")) : Cell());
      sweep_cells(r, p.up ? &*p.up : nullptr, "_up", lyapunov);
      sweep_cells(r, p.down ? &*p.down : nullptr, "_down", lyapunov);
      break;
    }
  }
  return r;
}

std::vector<std::string> robot_scan_columns(robot::SweepDirection d, bool lyapunov) {
  return robot_scan_record(robot::RobotScanPoint{}, d, lyapunov).names();
}

std::vector<std::string> robot_scan_text_columns(robot::SweepDirection d) {
  std::vector<std::string> base{"status", "start_from", "mode", "weight_symmetry"};
  if (d != robot::SweepDirection::Both) return base;
  std::vector<std::string> out{"hysteresis"};
  for (const char* s : {"_up", "_down"})
    for (const auto& b : base) out.push_back(b + s);
  return out;
}

Record noise_level_record(const std::string& set, int level, double sigma, std::uint64_t seed,
                          const robot::StageResult& st, const robot::ModeResult* start) {
  Record r;
  const bool ok = st.failure.empty();
  r.set("set", set)
      .set("level", std::int64_t{level})
      .set("sigma", sigma)
      .set("seed", static_cast<std::int64_t>(seed))
      .set("t", st.start_time)
      .set("status", ok ? std::string("ok") : fmt::format("failed: {}", st.failure))
      .set("mode", ok ? Cell(robot::mode_name(st.mode.mode)) : Cell())
      .set("weight_symmetry", ok ? Cell(robot::symmetry_name(st.mode.symmetry)) : Cell())
      .num("mode_period_s", ok ? st.mode.period : NAN)
      .num("mean_speed_m_s", ok ? st.summary.mean_speed : NAN)
      .num("msd_exponent", ok ? st.summary.msd.exponent : NAN)
      .num("turn_per_period_rad", ok ? st.mode.turn_per_period : NAN)
      .num("return_spread", ok ? st.mode.returns.spread : NAN)
      .num("lyap_max", ok && st.lyapunov ? st.lyapunov->exponent : NAN)
      .num("lyap_max_se", ok && st.lyapunov ? st.lyapunov->standard_error : NAN)
      .set("same_as_start", ok && start ? Cell(std::string(robot::same_mode(st.mode, *start)
                                                               ? "yes"
                                                               : "no"))
                                        : Cell());
  return r;
}

std::vector<std::string> noise_level_columns() {
  return noise_level_record("", 0, 0, 0, robot::StageResult{}, nullptr).names();
}

std::vector<Record> noise_ramp_records(const std::string& set, std::uint64_t seed,
                                       const robot::NoiseRampResult& r) {
  std::vector<Record> rows;
  const robot::ModeResult& start = r.levels.front().result.mode;
  for (std::size_t k = 0; k < r.levels.size(); ++k)
    rows.push_back(noise_level_record(set, static_cast<int>(k), r.levels[k].sigma, seed,
                                      r.levels[k].result, &start));
  return rows;
}

std::string mode_text(const robot::ModeResult& m) {
  std::string t = fmt::format("{} {}", robot::mode_name(m.mode), robot::symmetry_name(m.symmetry));
  if (std::isfinite(m.period)) t += fmt::format(" T {:.4f} s", m.period);
  return t;
}

std::string noise_ramp_summary(const std::string& set, std::uint64_t seed,
                               const robot::NoiseRampResult& r) {
  const auto& first = r.levels.front().result;
  if (!first.failure.empty())
    return fmt::format("{} seed {}: the starting run failed: {}", set, seed, first.failure);
  std::string s = fmt::format("{} seed {}: starting mode {}; ", set, seed, mode_text(first.mode));
  if (!r.lost) return s + fmt::format("kept up to sigma {}", r.kept_up_to);
  const auto& lost = r.levels[*r.lost];
  if (!lost.result.failure.empty())
    return s + fmt::format("the run failed at sigma {}: {}", lost.sigma, lost.result.failure);
  return s + fmt::format("lost at sigma {} (kept up to {}), becomes {}", lost.sigma, r.kept_up_to,
                         mode_text(lost.result.mode));
}

std::vector<std::string> comparison_columns() {
  return {"set", "system", "status", "period_s", "period_jitter", "cycles",
          "period_ratio", "xt1_amplitude_m", "waveform_correlation", "best_shift_cycles",
          "waveform_rms_m", "shooting_period_s", "trivial_multiplier_distance"};
}

std::vector<std::vector<Cell>> comparison_rows(const std::string& set,
                                               const EmbodimentComparison& c) {
  const auto num = [](double v) { return std::isfinite(v) ? Cell(v) : Cell(); };
  const std::size_t width = comparison_columns().size();
  std::vector<std::vector<Cell>> rows;
  for (const auto& s : c.systems) {
    if (!s.failure.empty()) {
      std::vector<Cell> row{set, s.system, fmt::format("failed: {}", s.failure)};
      row.resize(width);
      rows.push_back(std::move(row));
      continue;
    }
    const auto& p = s.oscillation.period;
    std::vector<Cell> row{set, s.system, std::isfinite(p.period) ? "ok" : "no oscillation",
                          num(p.period), num(p.jitter), std::int64_t{p.cycles}};
    row.push_back(num(s.period_ratio));
    row.emplace_back(s.oscillation.amplitude);
    if (s.match)
      for (double v : {s.match->correlation, s.match->shift, s.match->rms}) row.emplace_back(v);
    row.resize(width - 2);
    if (s.system == "isolated" && c.cycle.kind == AttractorKind::Cycle) {
      row.emplace_back(c.cycle.orbit.period);
      row.emplace_back(c.cycle.floquet.trivial_distance);
    }
    row.resize(width);
    rows.push_back(std::move(row));
  }
  return rows;
}

Record robot_sample_record(const robot::World& world, int i) {
  const auto s = world.robot(i);
  Record r;
  r.set("t", world.time()).set("robot", std::int64_t{i + 1});
  const char* pos[] = {"x", "y", "z"};
  const char* quat[] = {"qw", "qx", "qy", "qz"};
  const char* vel[] = {"vx", "vy", "vz"};
  const char* ang[] = {"wx", "wy", "wz"};
  for (int k = 0; k < 3; ++k) r.set(pos[k], s.position[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 4; ++k) r.set(quat[k], s.quaternion[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k) r.set(vel[k], s.velocity[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k) r.set(ang[k], s.angular_velocity[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k) r.set_k("xa{k}", k + 1, s.xa[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k)
    r.set_var("{observable}", fmt::format("xt{}", k + 1), s.xt[static_cast<std::size_t>(k)]);
  // The network's state in its own order: x_1..x_3, u_1..u_3, phi_1..phi_3.
  const int n = static_cast<int>(s.network.size()) / 3;
  for (Eigen::Index k = 0; k < s.network.size(); ++k) {
    const int var = static_cast<int>(k) / n, unit = static_cast<int>(k) % n + 1;
    static constexpr const char* names[] = {"x", "u", "phi"};
    r.set_var("{state}", fmt::format("{}{}", names[var], unit), s.network[k]);
  }
  return r;
}

std::vector<std::string> robot_sample_columns() {
  std::vector<std::string> c{"t", "robot", "x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy",
                             "vz", "wx", "wy", "wz"};
  for (const char* v : {"xa", "xt", "x", "u", "phi"})
    for (int i = 1; i <= 3; ++i) c.push_back(fmt::format("{}{}", v, i));
  return c;
}

}  // namespace stsp::report
