// `stsp lyapunov`: Lyapunov spectra with their checks, one row per system.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "cli_common.hpp"
#include "stsp/core/error.hpp"
#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/report/tables.hpp"

namespace stsp::cli {

namespace {

struct LyapunovCliOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;
  OutputOptions output;
  LyapunovOptions lyap;
  ProgressOptions progress;
  std::string x0, running, error_control = error_control_name(LyapunovOptions{}.error_control);
  bool floquet = false;
  std::optional<double> running_every;  // default: duration / 100
};

// The cross-check: the cycle `stsp orbit` finds from the same start
// (transient + shooting) and its Floquet exponents ln|mu|/T, from the
// periodic QR of its monodromy factors, as `stsp orbit --multipliers` gives them.
struct FloquetCheck {
  std::string status;  // "cycle", or why there is no cycle to compare with
  double period = NAN;
  std::vector<double> exponents;
};

FloquetCheck floquet_check(const Model& m, ConstVecRef start) {
  FloquetCheck c;
  const AttractorResult a = find_attractor(m, start, OrbitOptions{});
  if (a.kind != AttractorKind::Cycle) {
    c.status = fmt::format("{}: {}", attractor_kind_name(a.kind), a.message);
    return c;
  }
  c.period = a.orbit.period;
  c.exponents.assign(a.floquet.exponents.data(),
                     a.floquet.exponents.data() + a.floquet.exponents.size());
  c.status = "cycle";
  return c;
}

void run_lyapunov(LyapunovCliOptions& o, const Invocation& inv) {
  auto cases = o.model.resolve(true);
  o.lyap.integrator = o.integrator.resolve();
  o.lyap.error_control = parse_error_control(o.error_control);
  o.lyap.validate();
  (void)o.output.resolve_format();
  const int dim = cases.front().model->dim();
  for (const auto& c : cases)
    if (c.model->dim() != dim) throw InputError("all sets must have the same state dimension");
  const int k = o.lyap.exponents == 0 ? dim : o.lyap.exponents;
  if (k > dim)
    throw InputError(fmt::format("--exponents {} exceeds the state dimension {}", k, dim));
  std::vector<Vec> starts;
  for (const auto& c : cases)
    starts.push_back(o.x0.empty() ? c.model->default_initial_state()
                                  : parse_state(o.x0, *c.model, "--x0"));
  if (o.running_every && !(*o.running_every > 0))
    throw InputError(fmt::format("--running-every {} s must be > 0", *o.running_every));
  if (o.running_every && o.running.empty())
    throw InputError("--running-every applies to --running FILE");
  if (!o.running.empty()) o.lyap.running_every = o.running_every.value_or(o.lyap.duration / 100);
  o.lyap.validate();
  // Opened before the work: an unwritable path fails before minutes of it.
  OutputFile out(o.output.output);
  std::unique_ptr<OutputFile> running_out;
  if (!o.running.empty()) running_out = std::make_unique<OutputFile>(o.running);

  std::vector<report::Record> rows, running;
  const bool show = o.progress.enabled();
  int failed = 0;
  std::string rule;
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    ProgressLine progress(show, fmt::format("lyapunov {} ({}/{})", c.label, ci + 1, cases.size()));
    LyapunovOptions lo = o.lyap;
    lo.progress = progress.callback();
    try {
      const auto r = lyapunov_spectrum(*c.model, starts[ci], lo);
      rule = r.verdict_rule;
      auto rec = report::lyapunov_record(c.label, r, lo.zero_tolerance);
      if (o.floquet) {
        const auto fc = floquet_check(*c.model, starts[ci]);
        rec.append(report::lyapunov_floquet_record(fc.status, fc.period, fc.exponents, r.exponents));
      }
      rows.push_back(std::move(rec));
      for (auto& p : report::lyapunov_running_records(c.label, r)) running.push_back(std::move(p));
    } catch (const NumericalError& e) {
      // The other sets still get their rows; this one says why it has none.
      ++failed;
      rows.push_back(report::lyapunov_failure(c.label, e.what()));
    }
  }
  const auto meta = metadata(inv, cases);
  write_records(o.output, out, rows, meta);
  if (running_out) {
    OutputOptions csv = o.output;
    csv.format = "csv";
    write_records(csv, *running_out, running, meta);
  }
  if (!rule.empty()) std::cerr << "verdict rule: " << rule << '\n';
  if (failed)
    throw NumericalError(fmt::format("{} of {} sets failed; see the status column", failed,
                                     cases.size()));
}

}  // namespace

void register_lyapunov(CLI::App& root, const Invocation& inv) {
  auto o = std::make_shared<LyapunovCliOptions>();
  auto* sub = root.add_subcommand(
      "lyapunov", "Lyapunov spectrum (QR method) with error bars, divergence check, "
                  "Kaplan-Yorke dimension and verdict: --preset all");
  o->model.add_to(*sub, true);
  // Dopri5 by default: CVODE must restart its multistep method at every
  // re-orthonormalisation, which makes it several times slower here.
  o->integrator.method = "dopri5";
  o->integrator.add_to(*sub);
  o->output.add_to(*sub);
  auto& l = o->lyap;
  sub->add_option("--exponents", l.exponents, "number of leading exponents (0: all)")
      ->capture_default_str();
  sub->add_option("--transient", l.transient, "state transient discarded [s]")
      ->capture_default_str();
  sub->add_option("--align", l.align, "tangent-vector alignment time discarded [s]")
      ->capture_default_str();
  sub->add_option("--duration", l.duration, "averaging time [s]")->capture_default_str();
  sub->add_option("--interval", l.interval,
                  "re-orthonormalisation interval [s] (0: adaptive, see --max-contraction)")
      ->capture_default_str();
  sub->add_option("--max-interval", l.max_interval, "largest adaptive interval [s]")
      ->capture_default_str();
  sub->add_option("--max-contraction", l.max_contraction,
                  "adaptive interval: largest shrinking of a tangent vector relative to its "
                  "column between two QRs")
      ->capture_default_str();
  sub->add_option("--blocks", l.blocks, "blocks for the standard errors (>= 2)")
      ->capture_default_str();
  add_seed_option(*sub, l.seed, "the random initial tangent vectors");
  sub->add_option("--zero-tolerance", l.zero_tolerance,
                  "exponents with |lambda| <= max(this, 3 s.e.) count as zero [1/s]")
      ->capture_default_str();
  sub->add_option("--error-control", o->error_control,
                  "what the step-size control watches: state (the tangent vectors ride on its "
                  "steps) or state+tangents")
      ->capture_default_str();
  sub->add_option("--tangent-tolerance", l.tangent_tolerance,
                  "with state+tangents: the tangent vectors' tolerances as a multiple of "
                  "--rtol and --atol (>= 1; 0: 20 for dopri5, 1 for bdf and adams)")
      ->capture_default_str();
  sub->add_option("--x0", o->x0, "initial state, comma-separated (default: the model's)")
      ->check(non_empty());
  sub->add_option("--running", o->running,
                  "also write the running estimate (CSV: set, t, lambda...) to this file");
  sub->add_option("--running-every", o->running_every,
                  "spacing of the running estimate [s] (default: duration / 100)");
  sub->add_flag("--floquet", o->floquet,
                "cross-check: find the cycle by shooting from the same start and add its "
                "Floquet exponents ln|mu|/T and their differences from the spectrum");
  o->progress.add_to(*sub);
  sub->callback([o, &inv] { run_lyapunov(*o, inv); });
}

}  // namespace stsp::cli
