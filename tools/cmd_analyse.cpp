// `stsp analyse`: the main job, one row per parameter set with what every
// stage of the pipeline says about it.
#include "cli_common.hpp"
#include "stsp/report/analyse.hpp"

namespace stsp::cli {

namespace {

struct AnalyseOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;
  OutputOptions output;
  ProgressOptions progress;
  SetAnalysisOptions set;
};

void run_analyse(AnalyseOptions& o, const Invocation& inv) {
  auto cases = o.model.resolve(true);
  o.set.integrator = o.integrator.resolve();
  o.set.validate();
  (void)o.output.resolve_format();
  check_output_path(o.output.output);
  std::vector<report::Record> rows;
  ProgressLine progress(o.progress.enabled(), "analyse");
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    const StspParameters* p = c.model->name() == "stsp" ? &c.params : nullptr;
    rows.push_back(report::set_analysis_record(c.label, p, c.preset, analyse_set(*c.model, p, o.set)));
    progress.update(static_cast<double>(ci + 1) / static_cast<double>(cases.size()));
  }
  progress.done();
  write_records(o.output, o.output.output, rows, metadata(inv, cases));
}

}  // namespace

void register_analyse(CLI::App& root, const Invocation& inv) {
  auto opts = std::make_shared<AnalyseOptions>();
  auto* sub = root.add_subcommand(
      "analyse", "analysis table of parameter sets (the main job): --preset all");
  opts->model.add_to(*sub, true);
  opts->integrator.add_to(*sub);
  opts->output.add_to(*sub);
  opts->progress.add_to(*sub);
  sub->add_option("--transient", opts->set.transient, "transient discarded [s]")
      ->capture_default_str();
  sub->add_option("--window", opts->set.window, "simulated window analysed [s]")
      ->capture_default_str();
  sub->add_option("--lyapunov-duration", opts->set.lyapunov_duration,
                  "averaging time of the Lyapunov columns [s] (0: skip them)")
      ->capture_default_str();
  sub->add_option("--robot-t-end", opts->set.robot.t_end,
                  "simulated time of each robot run, on the ground and in air [s] (0: no robot "
                  "columns)")
      ->capture_default_str();
  sub->add_option("--robot-transient", opts->set.robot.transient,
                  "part of each robot run discarded [s]")
      ->capture_default_str();
  sub->add_option("--robot-starts", opts->set.robot.starts,
                  "K random starts on the ground besides the default one: every embodied mode "
                  "they reach (column embodied_modes)")
      ->capture_default_str();
  add_seed_option(*sub, opts->set.robot.seed, "the robot's random starts");
  sub->add_option("--threads", opts->set.robot.threads,
                  "threads for the robot's random starts (results do not depend on it)")
      ->capture_default_str();
  sub->callback([opts, &inv] { run_analyse(*opts, inv); });
}

}  // namespace stsp::cli
