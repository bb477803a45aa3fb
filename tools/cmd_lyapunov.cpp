// `stsp lyapunov`: Lyapunov spectra with their checks, one row per system.
#include <fmt/format.h>

#include <iostream>

#include "lyapunov_options.hpp"
#include "stsp/core/error.hpp"
#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/pipeline/floquet_check.hpp"
#include "stsp/report/tables.hpp"

namespace stsp::cli {

namespace {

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
  add_lyapunov_options(*sub, *o);
  sub->callback([o, &inv] { run_lyapunov(*o, inv); });
}

}  // namespace stsp::cli
