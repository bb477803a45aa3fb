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

namespace stsp::cli {

namespace {

struct LyapunovCliOptions {
  ModelOptions model;
  IntegratorCliOptions integrator;
  OutputOptions output;
  LyapunovOptions lyap;
  std::string x0, running, error_control = error_control_name(LyapunovOptions{}.error_control);
  bool progress = false, floquet = false;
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

Cell num(double v) { return std::isfinite(v) ? Cell(v) : Cell(); }

void run_lyapunov(LyapunovCliOptions& o) {
  auto cases = o.model.resolve(true);
  o.lyap.integrator = o.integrator.resolve();
  o.lyap.error_control = parse_error_control(o.error_control);
  o.lyap.validate();
  const Format f = o.output.resolve_format();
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
  if (!o.running.empty() && o.lyap.running_every == 0) o.lyap.running_every = o.lyap.duration / 100;
  // Opened before the work: an unwritable path fails before minutes of it.
  OutputFile out(o.output.output);
  std::unique_ptr<OutputFile> running_out;
  if (!o.running.empty()) running_out = std::make_unique<OutputFile>(o.running);

  std::vector<std::string> cols{"set", "status"};
  for (int i = 1; i <= k; ++i) cols.push_back(fmt::format("lambda{}", i));
  for (int i = 1; i <= k; ++i) cols.push_back(fmt::format("se{}", i));
  for (const char* c : {"sum", "mean_divergence", "sum_minus_divergence", "nearest_zero",
                        "kaplan_yorke", "verdict", "zero_tolerance", "intervals",
                        "mean_interval", "steps"})
    cols.emplace_back(c);
  if (o.floquet) {
    cols.emplace_back("orbit");
    cols.emplace_back("orbit_period");
    for (int i = 1; i <= k; ++i) cols.push_back(fmt::format("floquet{}", i));
    // Lyapunov exponents sorted descending minus the Floquet exponents.
    for (int i = 1; i <= k; ++i) cols.push_back(fmt::format("diff{}", i));
    cols.emplace_back("max_abs_diff");
  }
  TableWriter w(out.stream(), f, cols, o.output.precision);
  std::unique_ptr<TableWriter> rw;
  if (running_out) {
    std::vector<std::string> rc{"set", "t"};
    for (int i = 1; i <= k; ++i) rc.push_back(fmt::format("lambda{}", i));
    rw = std::make_unique<TableWriter>(running_out->stream(), Format::Csv, rc, o.output.precision);
  }

  const bool show_progress = o.progress || ::isatty(STDERR_FILENO);
  int failed = 0;
  std::string rule;
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    LyapunovOptions lo = o.lyap;
    if (show_progress)
      lo.progress = [&, ci](double frac) {
        std::cerr << fmt::format("\rlyapunov {} ({}/{}): {:3.0f}%", c.label, ci + 1, cases.size(),
                                 100 * frac)
                  << std::flush;
      };
    std::vector<Cell> row{c.label};
    try {
      const auto r = lyapunov_spectrum(*c.model, starts[ci], lo);
      rule = r.verdict_rule;
      row.emplace_back(std::string("ok"));
      for (double v : r.exponents) row.emplace_back(v);
      for (double v : r.standard_errors) row.emplace_back(v);
      row.emplace_back(r.sum);
      row.emplace_back(r.mean_divergence);
      row.push_back(r.full_spectrum ? Cell(r.sum - r.mean_divergence) : Cell());
      row.emplace_back(r.exponents[static_cast<std::size_t>(r.nearest_zero)]);
      row.push_back(num(r.kaplan_yorke));
      row.emplace_back(r.verdict);
      row.emplace_back(lo.zero_tolerance);
      row.emplace_back(static_cast<std::int64_t>(r.intervals));
      row.emplace_back(r.mean_interval);
      row.emplace_back(static_cast<std::int64_t>(r.stats.steps));
      if (o.floquet) {
        const auto fc = floquet_check(*c.model, starts[ci]);
        row.emplace_back(fc.status);
        row.push_back(num(fc.period));
        if (fc.exponents.empty()) {
          row.resize(cols.size());
        } else {
          std::vector<double> lam = r.exponents;
          std::sort(lam.rbegin(), lam.rend());
          double worst = 0;
          for (int i = 0; i < k; ++i) row.emplace_back(fc.exponents[static_cast<std::size_t>(i)]);
          for (int i = 0; i < k; ++i) {
            const double d = lam[static_cast<std::size_t>(i)] - fc.exponents[static_cast<std::size_t>(i)];
            worst = std::max(worst, std::abs(d));
            row.emplace_back(d);
          }
          row.emplace_back(worst);
        }
      }
      if (rw)
        for (const auto& p : r.running) {
          std::vector<Cell> rr{c.label, p.t};
          for (double v : p.exponents) rr.emplace_back(v);
          rw->row(rr);
        }
    } catch (const NumericalError& e) {
      // The other sets still get their rows; this one says why it has none.
      ++failed;
      row.emplace_back(fmt::format("failed: {}", e.what()));
      row.resize(cols.size());
    }
    if (show_progress) std::cerr << "\r\033[K" << std::flush;
    w.row(row);
  }
  w.finish();
  if (rw) rw->finish();
  out.commit();
  if (running_out) running_out->commit();
  if (!rule.empty()) std::cerr << "verdict rule: " << rule << '\n';
  if (failed)
    throw NumericalError(fmt::format("{} of {} sets failed; see the status column", failed,
                                     cases.size()));
}

}  // namespace

void register_lyapunov(CLI::App& root) {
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
  sub->add_option("--seed", l.seed, "seed of the random initial tangent vectors")
      ->capture_default_str();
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
  sub->add_option("--x0", o->x0, "initial state, comma-separated (default: the model's)");
  sub->add_option("--running", o->running,
                  "also write the running estimate (CSV: set, t, lambda...) to this file");
  sub->add_option("--running-every", l.running_every,
                  "spacing of the running estimate [s] (default: duration / 100)");
  sub->add_flag("--floquet", o->floquet,
                "cross-check: find the cycle by shooting from the same start and add its "
                "Floquet exponents ln|mu|/T and their differences from the spectrum");
  sub->add_flag("--progress", o->progress,
                "progress on stderr even when it is not a terminal");
  sub->callback([o] { run_lyapunov(*o); });
}

}  // namespace stsp::cli
