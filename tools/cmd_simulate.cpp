// `stsp simulate`: the time series of one system.
#include <fmt/format.h>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"

namespace stsp::cli {

namespace {
struct SimulateOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;
  OutputOptions output;
  double t0 = 0.0, t_end = 20.0, dt = 0.01;
  std::string x0;
};

void run_simulate(const SimulateOptions& o) {
  auto cases = o.model.resolve(false);
  const Model& m = *cases.front().model;
  const Vec x0 = o.x0.empty() ? m.default_initial_state() : parse_state(o.x0, m, "--x0");
  const auto iopts = o.integrator.resolve();
  const Format fmt_ = o.output.resolve_format();
  OutputFile out(o.output.output);  // opened first: an unwritable path fails fast
  const Trajectory tr = integrate_grid(m, x0, o.t0, o.t_end, o.dt, iopts);

  std::vector<std::string> cols{"t"};
  for (const auto& s : m.state_names()) cols.push_back(s);
  const auto obs_names = m.observable_names();
  for (const auto& s : obs_names) cols.push_back(s);
  TableWriter w(out.stream(), fmt_, cols, o.output.precision);
  Vec obs(static_cast<Eigen::Index>(obs_names.size()));
  std::vector<Cell> row(cols.size());
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const auto x = tr.x.col(static_cast<Eigen::Index>(k));
    row[0] = tr.t[k];
    for (int i = 0; i < m.dim(); ++i) row[1 + i] = x[i];
    if (obs.size()) {
      m.observables(x, obs);
      for (Eigen::Index i = 0; i < obs.size(); ++i) row[1 + m.dim() + i] = obs[i];
    }
    w.row(row);
  }
  w.finish();
  out.commit();
}
}  // namespace

void register_simulate(CLI::App& root) {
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
                  "(default: the model's asymmetric default start)");
  sub->callback([opts] { run_simulate(*opts); });
}

}  // namespace stsp::cli
