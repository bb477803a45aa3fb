#include "stsp/scan/phase_scan.hpp"

#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"
#include "stsp/core/limits.hpp"
#include "stsp/core/random.hpp"
#include "stsp/lyapunov/spectrum.hpp"

namespace stsp {

OrbitOptions PhaseScanOptions::default_orbit_options() {
  OrbitOptions o;
  // A scan visits thousands of points: a point whose transient has not
  // settled on an equilibrium or a periodic return within 300 s is handed to
  // the Lyapunov classification instead of running for the default 2000 s.
  o.transient.t_max = 300.0;
  // Scan accuracy: each orbit still carries its check (the trivial
  // multiplier's distance from 1, in the table), and 1e-8 keeps it near 1e-7
  // on the STSP network at 2.5x less cost than the orbit tool's 1e-10.
  o.shooting.integrator.rtol = 1e-8;
  o.shooting.integrator.atol = 1e-10;
  o.shooting.tolerance = 1e-7;
  return o;
}

void PhaseScanOptions::validate() const {
  if (mode != "continuation" && mode != "independent")
    throw InputError(fmt::format("--mode '{}' must be continuation or independent", mode));
  if (starts < 1) throw InputError(fmt::format("--starts {} must be >= 1", starts));
  if (!(std::isfinite(lyapunov_duration) && lyapunov_duration >= 0))
    throw InputError(fmt::format("--lyapunov-duration {} must be >= 0 s", lyapunov_duration));
  if (mode == "continuation" && starts != 1)
    throw InputError("--starts applies to --mode independent only");
  if (character_samples < 12 || character_samples % 12)
    throw InputError(
        fmt::format("character samples {} must be a positive multiple of 12", character_samples));
  orbit.validate();
}

std::string PhaseScanOptions::describe() const {
  const auto& t = orbit.transient;
  const auto& s = orbit.shooting;
  auto integrator = [](const IntegratorOptions& i) {
    return fmt::format("{} rtol={:.17g} atol={:.17g} max_step={:.17g} max_steps={}",
                       method_name(i.method), i.rtol, i.atol, i.max_step, i.max_steps);
  };
  return fmt::format(
      "mode={} starts={} seed={} samples={} lyapunov={:.17g} transient=({} settle={:.17g} "
      "tmax={:.17g} ret={:.17g} mult={} rest={:.17g}) shooting=({} m={} tol={:.17g} iter={} "
      "dT={:.17g} speed={:.17g}) orbit=(samples={} sym={:.17g} eq={:.17g})",
      mode, starts, seed, character_samples, lyapunov_duration, integrator(t.integrator), t.settle,
      t.t_max, t.return_tolerance, t.max_multiplicity, t.rest_speed, integrator(s.integrator),
      s.segments, s.tolerance, s.max_iterations, s.max_period_change, s.min_speed, orbit.samples,
      orbit.symmetry_tolerance, orbit.equilibrium_tolerance);
}

PhaseScan::PhaseScan(StspParameters base, ScanAxis outer, ScanAxis inner, PhaseScanOptions opts)
    : base_(std::move(base)), outer_(std::move(outer)), inner_(std::move(inner)),
      o_(std::move(opts)) {
  o_.validate();
  if (outer_.name == inner_.name)
    throw InputError(fmt::format("the two scan axes are both '{}'", outer_.name));
  limits::check_limit(static_cast<double>(outer_.count) * inner_.count, limits::kMaxScanPoints,
                      fmt::format("the scan grid --{} {} x --{} {}", outer_.name, outer_.count,
                                  inner_.name, inner_.count),
                      "points", "a smaller grid, or several scans");
  // Every grid corner must be a valid parameter set; errors name the value.
  for (double a : {outer_.lo, outer_.hi})
    for (double b : {inner_.lo, inner_.hi}) {
      StspParameters q = base_;
      q.set(outer_.name, a);
      q.set(inner_.name, b);
    }
}

std::string PhaseScan::definition() const {
  const StspParameters& p = base_;
  return fmt::format(
      "isolated stsp n={} gamma={:.17g} a={:.17g} w0={:.17g} z0={:.17g} umax={:.17g} tu={:.17g} "
      "tphi={:.17g} static={}; lines {}={}; along {}={}; {}",
      p.n, p.gamma, p.a, p.w0, p.z0, p.umax, p.tu, p.tphi, p.static_synapses ? 1 : 0, outer_.name,
      outer_.spec(), inner_.name, inner_.spec(), o_.describe());
}

namespace {

// What the next point of a line starts from.
struct Carry {
  AttractorKind kind = AttractorKind::Failed;
  Vec x;
  double period = 0;
};

void fill_cycle(PhasePoint& r, const Model& m, const ShootingResult& orbit,
                const FloquetResult& fl, const OrbitCharacter& ch) {
  r.kind = "cycle";
  r.period = orbit.period;
  if (fl.leading >= 0) {
    const auto mu = fl.multipliers[fl.leading];
    r.lead_abs = std::abs(mu);
    r.lead_arg = std::arg(mu);
    r.lead_kind = fl.leading_kind;
  }
  r.stability = fl.stability;
  r.trivial_distance = fl.trivial_distance;
  r.symmetry = ch.symmetry;
  r.peak_order = peak_order_text(ch.peak_order);
  const int units = m.units() > 0 ? m.units() : m.dim();
  double amp = 0;
  for (int i = 0; i < units && i < ch.amplitude.size(); ++i) amp = std::max(amp, ch.amplitude[i]);
  r.amplitude = amp;
}

void fill_equilibrium(PhasePoint& r, const Equilibrium& e) {
  r.kind = "equilibrium";
  r.stability = e.spectrum.stability;
  r.eq_symmetry = e.symmetry.fixed_by;
  if (e.spectrum.eigenvalues.size()) r.eq_max_re = e.spectrum.eigenvalues[0].real();
}

// The random streams of a grid point (stsp/core/random.hpp): keyed by what
// they are for and by the grid index, so a row depends neither on the thread
// that computed it nor on the other points.
enum Stream : std::uint64_t { kKickStream = 1, kStartsStream = 2, kLyapunovStream = 3 };

// A small kick off an equilibrium or cycle that lost stability.
Vec kicked(ConstVecRef x, Random rng) {
  Vec y = x;
  for (Eigen::Index i = 0; i < y.size(); ++i)
    y[i] += 1e-3 * (1.0 + std::abs(y[i])) * rng.uniform(-0.5, 0.5);
  return y;
}

}  // namespace

std::vector<PhasePoint> PhaseScan::line(int l) const {
  std::vector<PhasePoint> rows;
  Carry carry;
  const bool continuation = o_.mode == "continuation";
  for (int k = 0; k < inner_.count; ++k) {
    const auto point = static_cast<std::uint64_t>(l) * static_cast<std::uint64_t>(inner_.count) +
                       static_cast<std::uint64_t>(k);
    PhasePoint r;
    r.outer = outer_.value(l);
    r.inner = inner_.value(k);
    try {
      StspParameters q = base_;
      q.set(outer_.name, outer_.value(l));
      q.set(inner_.name, inner_.value(k));
      IsolatedNetwork m(q);
      bool done = false;
      std::string lost;  // why the neighbour's state was not kept
      if (continuation && carry.kind == AttractorKind::Cycle) {
        const ShootingResult s = shoot(m, carry.x, carry.period, o_.orbit.shooting);
        if (s.converged) {
          const FloquetResult fl = floquet_analysis(m, s.x0(), s.period, s.monodromy);
          if (fl.stability == Stability::Stable) {
            const OrbitCharacter ch = characterise_orbit(
                m, s.x0(), s.period, sampling_integrator(o_.orbit.shooting.integrator),
                o_.character_samples, o_.orbit.symmetry_tolerance);
            fill_cycle(r, m, s, fl, ch);
            r.source = "continued";
            carry = {AttractorKind::Cycle, s.x0(), s.period};
            done = true;
          } else {
            lost = fmt::format("continued cycle {} (|mu| = {:.6g})", stability_name(fl.stability),
                               fl.leading >= 0 ? std::abs(fl.multipliers[fl.leading]) : NAN);
          }
        } else {
          lost = "cycle not continued: " + s.message;
        }
      } else if (continuation && carry.kind == AttractorKind::Equilibrium) {
        const Equilibrium e = refine_equilibrium(m, carry.x, o_.orbit.equilibrium_tolerance);
        if (e.converged && e.spectrum.stability == Stability::Stable) {
          fill_equilibrium(r, e);
          r.source = "continued";
          carry = {AttractorKind::Equilibrium, e.x, 0.0};
          done = true;
        } else {
          lost = e.converged ? "continued equilibrium " + stability_name(e.spectrum.stability)
                             : "equilibrium not continued: " + e.message;
        }
      }
      if (!done) {
        const bool from_carry = continuation && carry.x.size() == m.dim();
        const Vec start = from_carry ? kicked(carry.x, Random(o_.seed, {kKickStream, point}))
                                     : m.default_initial_state();
        std::vector<AttractorClass> classes;
        if (!continuation && o_.starts > 1) {
          std::vector<Vec> starts{m.default_initial_state()};
          Random rng(o_.seed, {kStartsStream, point});
          for (auto& s : random_initial_states(m, o_.starts - 1, rng)) starts.push_back(s);
          classes = attractor_census(m, starts, o_.orbit);
          std::int64_t real = 0;
          for (const auto& c : classes)
            if (c.representative.kind == AttractorKind::Cycle ||
                c.representative.kind == AttractorKind::Equilibrium)
              ++real;
          r.attractors = static_cast<int>(real);
        } else {
          classes.push_back({find_attractor(m, start, o_.orbit), {0}});
        }
        // The row describes the attractor reached from the first start.
        const AttractorResult* a = &classes.front().representative;
        for (const auto& c : classes)
          if (!c.starts.empty() && c.starts.front() == 0) a = &c.representative;
        r.source = "transient";
        std::string lyapunov_note;
        switch (a->kind) {
          case AttractorKind::Cycle:
            fill_cycle(r, m, a->orbit, a->floquet, a->character);
            carry = {AttractorKind::Cycle, a->orbit.x0(), a->orbit.period};
            break;
          case AttractorKind::Equilibrium:
            fill_equilibrium(r, a->equilibrium);
            carry = {AttractorKind::Equilibrium, a->equilibrium.x, 0.0};
            break;
          case AttractorKind::Unresolved: {
            r.kind = "unresolved";
            carry = {AttractorKind::Unresolved, a->transient.x, 0.0};
            if (o_.lyapunov_duration > 0) {
              // No periodic return: let the spectrum decide between torus and
              // chaos. Seeded by the grid index, so rows do not depend on threads.
              LyapunovOptions lo;
              lo.transient = 0.0;  // the attractor search already ran one
              lo.duration = o_.lyapunov_duration;
              // The spectrum takes a seed: the first draw of the point's stream.
              lo.seed = Random(o_.seed, {kLyapunovStream, point}).bits();
              lo.integrator = o_.orbit.transient.integrator;
              try {
                const auto ly = lyapunov_spectrum(m, a->transient.x, lo);
                const std::string spectrum = fmt::format(
                    "lyapunov {}: l1 = {:.4g} +- {:.2g}, l2 = {:.4g} +- {:.2g}", ly.verdict,
                    ly.exponents.at(0), ly.standard_errors.at(0), ly.exponents.at(1),
                    ly.standard_errors.at(1));
                if (ly.verdict == "torus" || ly.verdict == "chaos") r.kind = ly.verdict;
                lyapunov_note = spectrum;
              } catch (const Error& e) {
                lyapunov_note = std::string("lyapunov failed: ") + e.what();
              }
            }
            break;
          }
          case AttractorKind::Failed:
            r.kind = "failed";
            carry = {};
            break;
        }
        std::string reason = a->kind == AttractorKind::Cycle || a->kind == AttractorKind::Equilibrium
                                 ? std::string()
                                 : a->message;
        if (!lyapunov_note.empty()) reason = reason.empty() ? lyapunov_note : reason + "; " + lyapunov_note;
        if (!lost.empty()) reason = reason.empty() ? lost : lost + "; " + reason;
        r.note = reason;
      }
    } catch (const NumericalError& e) {
      r.kind = "failed";
      r.note = e.what();
      carry = {};
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace stsp
