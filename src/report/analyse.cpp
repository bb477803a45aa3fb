#include "stsp/report/analyse.hpp"

namespace stsp::report {

Record set_analysis_record(const std::string& set, const StspParameters* p,
                           const std::optional<Preset>& preset, const SetAnalysis& a) {
  Record r;
  r.set("set", set)
      .set_var("{parameter}", "umax", p ? Cell(p->umax) : Cell())
      .set_var("{parameter}", "w0", p ? Cell(p->w0) : Cell())
      .set_var("{parameter}", "z0", p ? Cell(p->z0) : Cell())
      .set("paper_mode", preset ? Cell(preset->ground_mode) : Cell())
      .num("sim_period_s", a.run.period)
      .num("period_jitter", a.run.period_jitter)
      .set("x1_range", a.run.x_range)
      .set("peak_order", a.run.peak_order)
      .set("static_x1_range", a.has_static ? Cell(a.static_x_range) : Cell())
      .set_k("lambda{k}", 1, a.has_lyapunov ? Cell(a.lambda1) : Cell())
      .set_k("lambda{k}_se", 1, a.has_lyapunov ? Cell(a.lambda1_se) : Cell())
      .set("verdict", a.has_lyapunov ? Cell(a.verdict)
                      : a.lyapunov_status.empty() ? Cell()
                                                  : Cell(a.lyapunov_status));
  const AttractorResult& at = a.attractor;
  const bool cyc = at.kind == AttractorKind::Cycle, eq = at.kind == AttractorKind::Equilibrium;
  const auto& fl = at.floquet;
  r.set("kind", attractor_kind_name(at.kind))
      .set("status", at.message)
      .set("period_s", cyc ? Cell(at.orbit.period) : Cell())
      .set("mu_trivial_err", cyc ? Cell(fl.trivial_distance) : Cell())
      .set("mu_lead_abs", cyc && fl.leading >= 0 ? Cell(fl.modulus[fl.leading]) : Cell())
      .set("stability", cyc  ? Cell(stability_name(fl.stability))
                        : eq ? Cell(stability_name(at.equilibrium.spectrum.stability))
                             : Cell())
      .set("symmetry", cyc ? Cell(at.character.symmetry) : eq ? Cell(at.equilibrium.symmetry.fixed_by) : Cell());
  // The robot beside it.
  const auto& e = a.robot;
  const auto& m = e.ground.mode;
  const bool ran = e.done && e.ground.failure.empty();
  const double iso_period = cyc ? at.orbit.period : a.run.period;
  r.set("mode", ran ? Cell(robot::mode_name(m.mode)) : Cell())
      .set("weight_symmetry", ran ? Cell(robot::symmetry_name(m.symmetry)) : Cell())
      .num("mode_period_s", ran ? m.period : NAN)
      .num("mode_period_ratio", ran ? m.period / iso_period : NAN)
      .num("air_waveform_correlation", e.air_correlation)
      .num("air_period_ratio", e.air_period_ratio)
      .set("embodied_modes", e.modes.empty() ? Cell() : Cell(e.modes_text()))
      .set("robot_status", e.done ? Cell(e.status) : Cell());
  return r;
}

}  // namespace stsp::report
