// `stsp simulate`: the time series of one system.
#include "cli_common.hpp"
#include "stsp/report/tables.hpp"

namespace stsp::cli {

namespace {
struct SimulateOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;
  OutputOptions output;
  double t0 = 0.0, t_end = 20.0, dt = 0.01;
  std::string x0;
};

void run_simulate(const SimulateOptions& o, const Invocation& inv) {
  auto cases = o.model.resolve(false);
  const Model& m = *cases.front().model;
  const Vec x0 = o.x0.empty() ? m.default_initial_state() : parse_state(o.x0, m, "--x0");
  const auto iopts = o.integrator.resolve();
  const Format f = o.output.resolve_format();
  OutputFile out(o.output.output);  // opened first: an unwritable path fails fast
  const Trajectory tr = integrate_grid(m, x0, o.t0, o.t_end, o.dt, iopts);
  // Streamed: a long series is never held as records.
  report::ReportWriter w(out.stream(), f, report::trajectory_record(m, tr, 0).names(),
                         o.output.precision, metadata(inv, cases));
  for (std::size_t k = 0; k < tr.t.size(); ++k) w.write(report::trajectory_record(m, tr, k));
  w.finish();
  out.commit();
}
}  // namespace

void register_simulate(CLI::App& root, const Invocation& inv) {
  auto opts = std::make_shared<SimulateOptions>();
  auto* sub = root.add_subcommand("simulate", "integrate one system and write its time series");
  opts->model.add_to(*sub, false);
  opts->integrator.add_to(*sub);
  opts->output.add_to(*sub);
  sub->add_option("--t0", opts->t0, "start time [s]")->capture_default_str();
  sub->add_option("--t-end", opts->t_end, "end time [s]")->capture_default_str();
  sub->add_option("--dt", opts->dt, "sampling interval of the output [s]")->capture_default_str();
  sub->add_option("--x0", opts->x0,
                  "initial state, comma-separated in the order of the state columns "
                  "(default: the model's asymmetric default start)")
      ->check(non_empty());
  sub->callback([opts, &inv] { run_simulate(*opts, inv); });
}

}  // namespace stsp::cli
