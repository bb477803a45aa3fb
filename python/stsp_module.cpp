// The Python module `stsp`: the library's analyses as functions that return
// NumPy arrays and plain dicts. Every result is first a report::Record, the
// row the CLI prints, so a dict's keys are the CLI's column names (`stsp
// columns`) and cannot drift from them.
//
// Long calls run with the GIL released. Ctrl-C (SIGINT) reaches them where
// the library calls back: Lyapunov's progress, the robot's samples and the
// scan's lines; elsewhere it takes effect when the call returns.
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "stsp/continuation/curve.hpp"
#include "stsp/continuation/cycle_branch.hpp"
#include "stsp/continuation/cycle_curve.hpp"
#include "stsp/continuation/special_points.hpp"
#include "stsp/continuation/equilibrium_branch.hpp"
#include "stsp/core/data.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/version.hpp"
#include "stsp/equilibria/search.hpp"
#include "stsp/lyapunov/spectrum.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/pipeline/analyse.hpp"
#include "stsp/report/analyse.hpp"
#include "stsp/report/continuation.hpp"
#include "stsp/report/curve.hpp"
#include "stsp/report/orbit.hpp"
#include "stsp/report/robot.hpp"
#include "stsp/report/scan.hpp"
#include "stsp/report/tables.hpp"
#include "stsp/report/vocabulary.hpp"
#include "stsp/robot/measure.hpp"
#include "stsp/robot/summary.hpp"
#include "stsp/scan/engine.hpp"
#include "stsp/scan/phase_scan.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

using stsp::InputError;
using stsp::NumericalError;
using stsp::report::Record;

// ---------------------------------------------------------------------------
// Interruption.

// Thrown by a library callback once Python's SIGINT handler has raised. It
// derives from nothing, so no handler of the library (they catch
// NumericalError) can swallow it on the way out.
struct Cancelled {};

// For calls that run on the calling thread with the GIL released: a callback
// of the library calls check(), which at most every 50 ms takes the GIL and
// runs Python's signal handlers (they only run on the main thread).
class Interrupt {
 public:
  void check() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(50)) return;
    last_ = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      error_ = std::make_unique<py::error_already_set>();
      throw Cancelled{};
    }
  }
  [[noreturn]] void raise() const { throw py::error_already_set(*error_); }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::unique_ptr<py::error_already_set> error_;
};

// Runs f(interrupt) on this thread without the GIL.
template <class F>
auto without_gil(F&& f) -> decltype(f(std::declval<Interrupt&>())) {
  Interrupt interrupt;
  try {
    py::gil_scoped_release release;
    return f(interrupt);
  } catch (const Cancelled&) {
    interrupt.raise();  // the GIL is held again here
  }
}

// For calls whose callbacks run on worker threads (the scan): f(cancel) runs
// on a helper thread while this one, the main thread, runs Python's signal
// handlers every 50 ms and sets `cancel` when one raised; f's callbacks
// throw Cancelled when they see it.
template <class F>
auto on_helper_thread(F&& f) -> decltype(f(std::declval<const std::atomic<bool>&>())) {
  using Result = decltype(f(std::declval<const std::atomic<bool>&>()));
  std::atomic<bool> cancel{false};
  std::optional<Result> result;
  std::exception_ptr error;
  std::unique_ptr<py::error_already_set> interrupt;
  {
    py::gil_scoped_release release;
    std::mutex mu;
    std::condition_variable cv;
    bool done = false;
    std::thread helper([&] {
      try {
        result.emplace(f(cancel));
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lk(mu);
      done = true;
      cv.notify_one();
    });
    std::unique_lock lk(mu);
    while (!cv.wait_for(lk, std::chrono::milliseconds(50), [&] { return done; })) {
      if (interrupt) continue;
      lk.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          interrupt = std::make_unique<py::error_already_set>();
          cancel = true;
        }
      }
      lk.lock();
    }
    lk.unlock();
    helper.join();
  }
  if (interrupt) throw py::error_already_set(*interrupt);
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

// ---------------------------------------------------------------------------
// Records to Python.

py::object cell_object(const stsp::Cell& c) {
  if (const auto* d = std::get_if<double>(&c)) return py::float_(*d);
  if (const auto* i = std::get_if<std::int64_t>(&c)) return py::int_(*i);
  if (const auto* s = std::get_if<std::string>(&c)) return py::str(*s);
  return py::none();
}

py::dict record_dict(const Record& r) {
  py::dict d;
  for (const auto& [name, cell] : r.cells()) d[py::str(name)] = cell_object(cell);
  return d;
}

py::list record_list(const std::vector<Record>& rows) {
  py::list l;
  for (const auto& r : rows) l.append(record_dict(r));
  return l;
}

// Records gathered into columns, one record at a time (a long time series is
// never held as records): numbers become float arrays (empty cells NaN),
// columns of whole numbers without empty cells int64 arrays, text columns
// str arrays (empty cells "").
class TableBuilder {
 public:
  void add(const Record& r) {
    for (const auto& [name, cell] : r.cells()) column(name).put(rows_, cell);
    ++rows_;
  }

  py::dict finish() {
    py::dict d;
    const auto np_array = py::module_::import("numpy").attr("array");
    for (auto& c : columns_) {
      c.fill(rows_);
      if (c.text_seen) {
        py::list l;
        for (const auto& s : c.text) l.append(py::str(s));
        d[py::str(c.name)] = np_array(l, "dtype"_a = "str");
      } else if (c.all_whole && !c.empty_seen) {
        py::array_t<std::int64_t> a(static_cast<py::ssize_t>(rows_));
        auto v = a.mutable_unchecked<1>();
        for (std::size_t k = 0; k < rows_; ++k)
          v(static_cast<py::ssize_t>(k)) = static_cast<std::int64_t>(c.number[k]);
        d[py::str(c.name)] = a;
      } else {
        py::array_t<double> a(static_cast<py::ssize_t>(rows_));
        std::copy(c.number.begin(), c.number.end(), a.mutable_data());
        d[py::str(c.name)] = a;
      }
    }
    return d;
  }

 private:
  struct Column {
    std::string name;
    std::vector<double> number;
    std::vector<std::string> text;  // filled once a text cell is seen
    bool text_seen = false, empty_seen = false, all_whole = true;

    // Pads the column to `rows` (a column that appears late, or a record
    // without this cell).
    void fill(std::size_t rows) {
      if (number.size() < rows) empty_seen = true;
      number.resize(rows, NAN);
      if (text_seen) text.resize(rows);
    }
    void put(std::size_t row, const stsp::Cell& c) {
      fill(row);
      if (const auto* s = std::get_if<std::string>(&c)) {
        if (!text_seen) {
          text_seen = true;
          for (double v : number) text.push_back(std::isfinite(v) ? fmt::format("{}", v) : "");
        }
        text.push_back(*s);
        number.push_back(NAN);
        return;
      }
      double v = NAN;
      if (const auto* d = std::get_if<double>(&c)) {
        v = *d;
        all_whole = false;
      } else if (const auto* i = std::get_if<std::int64_t>(&c)) {
        v = static_cast<double>(*i);
      } else {
        empty_seen = true;
      }
      number.push_back(v);
      if (text_seen) text.push_back(std::isfinite(v) ? fmt::format("{}", v) : "");
    }
  };

  Column& column(const std::string& name) {
    for (auto& c : columns_)
      if (c.name == name) return c;
    columns_.push_back(Column{name, {}, {}, false, false, true});
    return columns_.back();
  }

  std::vector<Column> columns_;
  std::size_t rows_ = 0;
};

py::dict table(const std::vector<Record>& rows) {
  TableBuilder t;
  for (const auto& r : rows) t.add(r);
  return t.finish();
}

py::array_t<double> array(const stsp::Vec& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<std::complex<double>> array(const Eigen::VectorXcd& v) {
  py::array_t<std::complex<double>> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

// ---------------------------------------------------------------------------
// The system to analyse, chosen as on the command line: a preset of the STSP
// network, or a model by name, with parameters set by name.

struct ModelCase {
  std::string label;  // preset name, "custom", or the model name
  std::unique_ptr<stsp::Model> model;
  std::optional<stsp::Preset> preset;
  stsp::StspParameters params;  // meaningful for the stsp model
};

struct ModelArgs {
  std::optional<std::string> preset;
  std::string model = "stsp";
  py::object set;  // None or a mapping name -> value
  std::optional<double> w0, z0, umax;
  int neurons = 3;
  bool static_synapses = false;
  std::optional<std::string> presets_file;
};

// Shorthands first, then `set` in its order (a later value wins).
std::vector<std::pair<std::string, double>> settings(const ModelArgs& a) {
  std::vector<std::pair<std::string, double>> s;
  for (const auto& [name, v] : {std::pair{"w0", &a.w0}, std::pair{"z0", &a.z0},
                                std::pair{"umax", &a.umax}})
    if (v->has_value()) s.emplace_back(name, **v);
  if (!a.set.is_none())
    for (const auto& [k, v] : py::dict(a.set)) s.emplace_back(py::cast<std::string>(k), py::cast<double>(v));
  return s;
}

ModelCase resolve(const ModelArgs& a) {
  const auto sets = settings(a);
  auto stsp_params = [&](stsp::StspParameters q) {
    q.n = a.neurons;
    q.static_synapses = a.static_synapses;
    for (const auto& [name, v] : sets) q.set(name, v);
    q.validate();
    return q;
  };
  ModelCase c;
  if (a.preset) {
    if (a.model != "stsp")
      throw InputError(fmt::format("preset applies to the stsp model, not to '{}'", a.model));
    const auto all = a.presets_file ? stsp::load_presets(*a.presets_file) : stsp::load_presets();
    const auto chosen = stsp::select_presets(all, *a.preset);
    if (chosen.size() != 1)
      throw InputError(
          fmt::format("preset '{}' selects {} sets; give one", *a.preset, chosen.size()));
    c.label = chosen.front().name;
    c.preset = chosen.front();
    c.params = stsp_params(chosen.front().apply());
    c.model = stsp::make_model("stsp", c.params);
    return c;
  }
  if (a.model == "stsp") {
    c.label = "custom";
    c.params = stsp_params(stsp::StspParameters{});
    c.model = stsp::make_model("stsp", c.params);
    return c;
  }
  if (a.w0 || a.z0 || a.umax || a.static_synapses || a.neurons != 3)
    throw InputError(fmt::format(
        "w0, z0, umax, neurons and static_synapses apply to the stsp model, not to '{}'; use set",
        a.model));
  c.label = a.model;
  c.model = stsp::make_model(a.model);
  for (const auto& [name, v] : sets) c.model->set_parameter(name, v);
  return c;
}

stsp::Vec state(const std::vector<double>& v, const stsp::Model& m, const std::string& what) {
  if (static_cast<int>(v.size()) != m.dim())
    throw InputError(fmt::format("{} has {} values; model '{}' has {} state variables ({})", what,
                                 v.size(), m.name(), m.dim(), fmt::join(m.state_names(), ",")));
  return Eigen::Map<const stsp::Vec>(v.data(), m.dim());
}

stsp::Vec start(const std::optional<std::vector<double>>& x0, const stsp::Model& m) {
  return x0 ? state(*x0, m, "x0") : m.default_initial_state();
}

stsp::IntegratorOptions integrator(const std::string& method, double rtol, double atol,
                                   double max_step, long max_steps) {
  stsp::IntegratorOptions o;
  o.method = stsp::parse_method(method);
  o.rtol = rtol;
  o.atol = atol;
  o.max_step = max_step;
  o.max_steps = max_steps;
  o.validate();
  return o;
}

// The same model keywords for every analysis.
#define STSP_MODEL_PARAMS                                                                   \
  std::optional<std::string> preset, std::string model, py::object set,                    \
      std::optional<double> w0, std::optional<double> z0, std::optional<double> umax,      \
      int neurons, bool static_synapses, std::optional<std::string> presets_file
#define STSP_MODEL_ARGS                                                                     \
  py::arg("preset") = py::none(), py::arg("model") = "stsp", py::arg("set") = py::none(), \
      py::arg("w0") = py::none(), py::arg("z0") = py::none(), py::arg("umax") = py::none(), \
      py::arg("neurons") = 3, py::arg("static_synapses") = false,                          \
      py::arg("presets_file") = py::none()
#define STSP_MODEL_CASE                                                                   \
  resolve(ModelArgs{std::move(preset), std::move(model), std::move(set), w0, z0, umax,   \
                    neurons, static_synapses, std::move(presets_file)})

constexpr const char* kModelDoc = R"(
The system (keyword arguments, as on the command line):
  preset         a paper parameter set: T1, T2, C1, S1, S2, S3, chaos-U1a, chaos-U1b, chaos-U4
  model          stsp (default), stuart-landau, van-der-pol, lorenz, bautin,
                 bogdanov-takens
  set            {name: value} for any model parameter (w0, z0, umax, gamma, a, tu, tphi, p,
                 r for stsp; mu; lambda, omega; sigma, rho, beta; beta1, beta2)
  w0, z0, umax   shorthands of set for the stsp model
  neurons        number of STSP neurons (default 3)
  static_synapses  u phi = 1 (no STSP)
  presets_file   another preset table (default: presets.csv in data_directory())
)";

std::string doc(const char* what) { return std::string(what) + kModelDoc; }

// ---------------------------------------------------------------------------
// The analyses.

py::dict simulate(STSP_MODEL_PARAMS, double t0, double t_end, double dt,
                  std::optional<std::vector<double>> x0, std::string method, double rtol,
                  double atol, double max_step, long max_steps) {
  const ModelCase c = STSP_MODEL_CASE;
  const stsp::Vec x = start(x0, *c.model);
  const auto io = integrator(method, rtol, atol, max_step, max_steps);
  const stsp::Trajectory tr =
      without_gil([&](Interrupt&) { return stsp::integrate_grid(*c.model, x, t0, t_end, dt, io); });
  TableBuilder t;
  for (std::size_t k = 0; k < tr.t.size(); ++k) t.add(stsp::report::trajectory_record(*c.model, tr, k));
  return t.finish();
}

py::dict attractor_dict(const stsp::Model& m, const stsp::report::AttractorRowId& id,
                        const stsp::AttractorResult& a, bool multipliers) {
  py::dict d = record_dict(stsp::report::attractor_record(m, id, a, multipliers));
  const bool cycle = a.kind == stsp::AttractorKind::Cycle;
  const bool eq = a.kind == stsp::AttractorKind::Equilibrium;
  d["multipliers"] = cycle ? py::object(array(a.floquet.multipliers)) : py::none();
  d["eigenvalues"] = eq ? py::object(array(a.equilibrium.spectrum.eigenvalues)) : py::none();
  d["orbit"] = table(stsp::report::orbit_sample_records(m, id, a));
  return d;
}

py::object orbit(STSP_MODEL_PARAMS, std::optional<std::vector<double>> x0, int starts,
                 std::uint64_t seed, int segments, double tolerance, int max_iterations,
                 double max_period_change, int samples, std::string method, double rtol,
                 double atol, double transient_rtol, double t_max, bool multipliers) {
  const ModelCase c = STSP_MODEL_CASE;
  const stsp::Model& m = *c.model;
  stsp::OrbitOptions oo;
  oo.shooting.integrator = integrator(method, rtol, atol, 0.0, 10'000'000);
  oo.shooting.segments = segments;
  oo.shooting.tolerance = tolerance;
  oo.shooting.max_iterations = max_iterations;
  oo.shooting.max_period_change = max_period_change;
  oo.transient.integrator.rtol = transient_rtol;
  oo.transient.integrator.atol = transient_rtol * 1e-2;
  oo.transient.t_max = t_max;
  oo.samples = samples;
  oo.validate();
  if (starts < 0) throw InputError(fmt::format("starts {} must be >= 0", starts));
  if (x0 && starts > 0) throw InputError("x0 and starts > 0 exclude each other");
  if (starts == 0) {
    const stsp::Vec x = start(x0, m);
    const stsp::report::AttractorRowId id{c.label, 0, 1, 1};
    const auto a = without_gil([&](Interrupt&) { return stsp::find_attractor(m, x, oo); });
    if (a.kind == stsp::AttractorKind::Failed || a.kind == stsp::AttractorKind::Unresolved)
      throw NumericalError(stsp::report::attractor_failure(id, a));
    return attractor_dict(m, id, a, multipliers);
  }
  const auto classes = without_gil([&](Interrupt&) {
    return stsp::attractor_census(m, stsp::random_initial_states(m, starts, seed), oo);
  });
  py::list l;
  for (std::size_t k = 0; k < classes.size(); ++k)
    l.append(attractor_dict(m,
                            {c.label, static_cast<int>(k),
                             static_cast<int>(classes[k].starts.size()), starts},
                            classes[k].representative, multipliers));
  return l;
}

py::list equilibria(STSP_MODEL_PARAMS, int seeds, std::uint64_t seed,
                    std::vector<std::vector<double>> starts, bool up_to_symmetry) {
  const ModelCase c = STSP_MODEL_CASE;
  if (seeds < 1) throw InputError(fmt::format("seeds {} must be >= 1", seeds));
  auto all = stsp::equilibrium_seeds(*c.model, seeds, seed);
  for (const auto& s : starts) all.push_back(state(s, *c.model, "start"));
  const auto res = without_gil([&](Interrupt&) { return stsp::find_equilibria(*c.model, all); });
  return record_list(stsp::report::equilibria_records(*c.model, c.label, res, up_to_symmetry));
}

py::dict lyapunov(STSP_MODEL_PARAMS, int exponents, double transient, double align,
                  double duration, double interval, double max_interval, double max_contraction,
                  int blocks, std::uint64_t seed, double zero_tolerance,
                  std::optional<std::vector<double>> x0, std::string method, double rtol,
                  double atol, bool running, double running_every) {
  const ModelCase c = STSP_MODEL_CASE;
  stsp::LyapunovOptions lo;
  lo.exponents = exponents;
  lo.transient = transient;
  lo.align = align;
  lo.duration = duration;
  lo.interval = interval;
  lo.max_interval = max_interval;
  lo.max_contraction = max_contraction;
  lo.blocks = blocks;
  lo.seed = seed;
  lo.zero_tolerance = zero_tolerance;
  lo.integrator = integrator(method, rtol, atol, 0.0, 10'000'000);
  lo.running_every = running && running_every == 0 ? duration / 100 : running_every;
  lo.validate();
  const stsp::Vec x = start(x0, *c.model);
  const auto r = without_gil([&](Interrupt& interrupt) {
    lo.progress = [&](double) { interrupt.check(); };
    return stsp::lyapunov_spectrum(*c.model, x, lo);
  });
  py::dict d = record_dict(stsp::report::lyapunov_record(c.label, r, lo.zero_tolerance));
  d["exponents"] = array(r.exponents);
  d["standard_errors"] = array(r.standard_errors);
  d["verdict_rule"] = r.verdict_rule;
  d["running"] = table(stsp::report::lyapunov_running_records(c.label, r));
  return d;
}

// The least unstable equilibrium the seeded search finds (ties: the first
// class), as `stsp continue --branch equilibrium` starts.
stsp::Vec least_unstable_equilibrium(const stsp::Model& m) {
  const auto res = stsp::find_equilibria(m, stsp::equilibrium_seeds(m, 200, 1));
  if (res.equilibria.empty())
    throw NumericalError("no equilibrium found from 200 seeds; give a start with x0");
  const stsp::Equilibrium* best = &res.equilibria.front();
  for (const auto& e : res.equilibria)
    if (e.spectrum.unstable < best->spectrum.unstable) best = &e;
  return best->x;
}

// The rows, special rows and outcome of one branch or curve, as `continue_`
// and `curve` hand them to Python.
struct Followed {
  std::vector<Record> points, special;
  std::string status, summary;
  bool completed = false, failed = false, empty = false;
};

template <class Result>
Followed followed(const stsp::Model& m, const Result& r,
                  std::vector<Record> (*records)(const stsp::Model&, const Result&, bool),
                  std::string (*summary)(const Result&)) {
  Followed f;
  f.points = records(m, r, false);
  f.special = records(m, r, true);
  f.summary = summary(r);
  f.status = r.status;
  f.completed = r.completed;
  f.failed = r.failed;
  f.empty = r.points.empty();
  return f;
}

py::dict continuation(STSP_MODEL_PARAMS, std::string param, double to, std::string branch,
                      int intervals, double max_period, std::vector<double> at,
                      std::optional<std::vector<double>> x0, double ds, double ds_max,
                      int max_points) {
  const ModelCase c = STSP_MODEL_CASE;
  const stsp::Model& m = *c.model;
  (void)m.parameter(param);  // an unknown name fails before any work
  stsp::ContinuationOptions co;
  co.parameter = param;
  co.target = to;
  co.ds = ds;
  co.ds_max = ds_max;
  co.max_points = max_points;
  co.at = at;
  co.validate();
  Followed out;
  if (branch == "cycle") {
    const stsp::Vec x = start(x0, m);
    const auto br = without_gil([&](Interrupt&) {
      const auto a = stsp::find_attractor(m, x, stsp::OrbitOptions{});
      if (a.kind != stsp::AttractorKind::Cycle)
        throw NumericalError(fmt::format(
            "the start does not reach a periodic orbit ({}: {}); give another x0 or use "
            "branch='equilibrium'",
            stsp::attractor_kind_name(a.kind), a.message));
      stsp::CycleContinuationOptions cc;
      cc.base = co;
      cc.intervals = intervals;
      cc.max_intervals = std::max(cc.max_intervals, intervals);
      if (max_period > 0) cc.max_period = max_period;
      cc.at = at;
      return stsp::continue_cycle(m, a.orbit.x0(), a.orbit.period, cc);
    });
    out = followed(m, br, &stsp::report::cycle_branch_records,
                   &stsp::report::cycle_branch_summary);
  } else if (branch == "equilibrium") {
    const auto br = without_gil([&](Interrupt&) {
      const stsp::Vec x = x0 ? state(*x0, m, "x0") : least_unstable_equilibrium(m);
      return stsp::continue_equilibrium(m, x, co);
    });
    out = followed(m, br, &stsp::report::equilibrium_branch_records,
                   &stsp::report::equilibrium_branch_summary);
  } else {
    throw InputError(fmt::format("branch '{}' is not one of: cycle, equilibrium", branch));
  }
  if (out.empty) throw NumericalError(out.status);
  if (out.failed) throw NumericalError("branch incomplete: " + out.status);
  py::dict d;
  d["points"] = table(out.points);
  d["special"] = record_list(out.special);
  d["status"] = out.status;
  d["completed"] = out.completed;
  d["summary"] = out.summary;
  return d;
}

py::dict curve(STSP_MODEL_PARAMS, std::string type, std::string start_param, std::string vary,
               double to, double start_to, int index, std::vector<double> at,
               std::optional<std::vector<double>> x0, double ds, double ds_max, int max_points,
               bool partial, int switch_at, int direction) {
  const ModelCase c = STSP_MODEL_CASE;
  const stsp::Model& m = *c.model;
  stsp::CurveOptions co;
  co.type = type;
  co.parameter = start_param;
  co.vary = vary;
  co.target = to;
  co.ds = ds;
  co.ds_max = ds_max;
  co.max_points = max_points;
  co.at = at;
  co.validate();
  if (index < 1) throw InputError(fmt::format("index {} must be >= 1", index));
  if (switch_at < 0)
    throw InputError(fmt::format("switch {} must be >= 1 (0: no switch)", switch_at));
  if (direction != 1 && direction != -1)
    throw InputError(fmt::format("direction {} is not 1 or -1", direction));
  const bool cycle_type = type == "LPC" || type == "PD" || type == "NS";
  if (switch_at > 0 && !cycle_type)
    throw InputError("switch switches cycle branches: it needs type LPC, PD or NS");
  stsp::ContinuationOptions bo;
  bo.parameter = start_param;
  bo.target = start_to;
  bo.validate();
  bo.check_range(m);
  Followed out;
  if (cycle_type) {
    // As `stsp curve --branch cycle`: the cycle branch from the attractor
    // the start (default: the model's default start) runs onto.
    const stsp::Vec x = start(x0, m);
    const auto cv = without_gil([&](Interrupt&) {
      const auto a = stsp::find_attractor(m, x, stsp::OrbitOptions{});
      if (a.kind != stsp::AttractorKind::Cycle)
        throw NumericalError(fmt::format(
            "the start does not reach a periodic orbit ({}: {}); give another x0",
            stsp::attractor_kind_name(a.kind), a.message));
      stsp::CycleContinuationOptions cc;
      cc.base = bo;
      auto br = stsp::continue_cycle(m, a.orbit.x0(), a.orbit.period, cc);
      if (switch_at > 0)
        br = stsp::continue_cycle_from_special(
            m, stsp::nth_special(br.special, switch_at, {"PD", "BPC"}, "PD or BPC point"), cc,
            direction);
      int seen = 0;
      for (const auto& s : br.special)
        if (s.type == type && ++seen == index) return stsp::continue_cycle_curve(m, s, co);
      throw NumericalError(fmt::format("{} point {} is not on the cycle branch in {} to {} (it "
                                       "has {})",
                                       type, index, start_param, start_to, seen));
    });
    out = followed(m, cv, &stsp::report::cycle_curve_records,
                   &stsp::report::cycle_curve_summary);
  } else {
    const auto cv = without_gil([&](Interrupt&) {
      const stsp::Vec x = x0 ? state(*x0, m, "x0") : least_unstable_equilibrium(m);
      const auto br = stsp::continue_equilibrium(m, x, bo);
      int seen = 0;
      for (const auto& s : br.special)
        if (s.type == type && ++seen == index) return stsp::continue_curve(m, s, co);
      throw NumericalError(fmt::format("{} point {} is not on the {} branch to {} = {} (it has {})",
                                       type, index, start_param, start_param, start_to, seen));
    });
    out = followed(m, cv, &stsp::report::curve_records,
                   &stsp::report::curve_summary);
  }
  if (out.empty) throw NumericalError(out.status);
  if (out.failed && !partial) throw NumericalError("curve incomplete: " + out.status);
  py::dict d;
  d["points"] = table(out.points);
  d["special"] = record_list(out.special);
  d["status"] = out.status;
  d["completed"] = out.completed;
  d["failed"] = out.failed;
  d["summary"] = out.summary;
  return d;
}

// A scan's row file in the temporary folder, removed however the scan ends.
class TemporaryRowFile {
 public:
  TemporaryRowFile() {
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() /
            fmt::format("stsp-scan-{}-{}.csv", ::getpid(), stamp);
  }
  ~TemporaryRowFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  TemporaryRowFile(const TemporaryRowFile&) = delete;
  TemporaryRowFile& operator=(const TemporaryRowFile&) = delete;
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

py::dict scan(std::string w0, std::string z0, std::string along, std::optional<double> umax,
              py::object set, int neurons, bool static_synapses, std::string mode, int starts,
              std::uint64_t seed, double lyapunov_duration, double t_max, int threads,
              bool progress) {
  if (along != "z0" && along != "w0")
    throw InputError(fmt::format("along '{}' must be w0 or z0", along));
  stsp::StspParameters base;
  base.n = neurons;
  base.static_synapses = static_synapses;
  if (umax) base.set("umax", *umax);
  if (!set.is_none())
    for (const auto& [k, v] : py::dict(set)) {
      const auto name = py::cast<std::string>(k);
      if (name == "w0" || name == "z0")
        throw InputError(fmt::format("set {}: {} is a scan axis, give it as {}=", name, name, name));
      base.set(name, py::cast<double>(v));
    }
  base.validate();
  const auto w = stsp::ScanAxis::parse("w0", w0), z = stsp::ScanAxis::parse("z0", z0);
  stsp::PhaseScanOptions po;
  po.mode = mode;
  po.starts = starts;
  po.seed = seed;
  po.lyapunov_duration = lyapunov_duration;
  po.orbit.transient.t_max = t_max;
  const stsp::PhaseScan ps = along == "z0" ? stsp::PhaseScan(base, w, z, po)
                                           : stsp::PhaseScan(base, z, w, po);
  const TemporaryRowFile file;
  stsp::ScanRun run;
  run.definition = ps.definition();
  run.columns = stsp::report::phase_scan_columns(ps);
  run.text_columns = stsp::report::phase_scan_text_columns();
  run.lines = ps.lines();
  run.line_length = ps.line_length();
  run.threads = threads > 0 ? threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  run.path = file.path();
  run.progress = progress;
  // Each line's records, written by the one thread that computes the line.
  std::vector<std::vector<Record>> lines(static_cast<std::size_t>(run.lines));
  on_helper_thread([&](const std::atomic<bool>& cancel) {
    return stsp::run_scan(run, [&](int l) {
      if (cancel) throw Cancelled{};
      std::vector<std::vector<stsp::Cell>> rows;
      auto& records = lines[static_cast<std::size_t>(l)];
      for (const auto& p : ps.line(l)) {
        const Record point = stsp::report::phase_point_record(ps, p);
        rows.push_back(stsp::report::cells_in_order(point, run.columns));
        Record r;
        r.set("index", static_cast<std::int64_t>(l) * run.line_length +
                           static_cast<std::int64_t>(records.size()));
        records.push_back(std::move(r.append(point)));
      }
      return rows;
    });
  });
  TableBuilder t;
  for (const auto& l : lines)
    for (const auto& r : l) t.add(r);
  return t.finish();
}

// World set-up as `stsp robot` builds it from its options.
struct RobotArgs {
  double dt;
  std::string environment;
  std::optional<std::string> map;
  double cell, arena_width, arena_height;
  int blocks, robots;
  std::optional<double> gravity;
  std::string actuator;
  double servo_kd, servo_ki, noise;
  std::uint64_t seed;
  std::string controller_step;
  int quick_step;
  double world_limit;
};

stsp::robot::WorldConfig world_config(const RobotArgs& o, const stsp::StspParameters& p) {
  using namespace stsp::robot;
  WorldConfig c;
  c.dt = o.dt;
  c.actuator = parse_actuator(o.actuator);
  c.controller_step = parse_controller_step(o.controller_step);
  c.servo.kd = o.servo_kd;
  c.servo.ki = o.servo_ki;
  c.seed = o.seed;
  c.quick_iterations = o.quick_step;
  c.world_limit = o.world_limit;
  switch (parse_environment(o.environment)) {
    case EnvironmentKind::Open: c.layout = open_layout(true); break;
    case EnvironmentKind::Air:
      c.layout = open_layout(false);
      c.gravity = 0.0;
      break;
    case EnvironmentKind::Arena:
      c.layout = arena_layout(o.arena_width, o.arena_height, o.blocks, o.seed);
      break;
    case EnvironmentKind::Maze:
      c.layout = load_maze(o.map ? std::filesystem::path(*o.map) : default_maze_path(), o.cell);
      break;
  }
  if (o.gravity) c.gravity = *o.gravity;
  if (o.robots < 1) throw InputError(fmt::format("robots {} must be >= 1", o.robots));
  RobotConfig r;
  r.network = p;
  r.noise_sigma = o.noise;
  c.robots.assign(static_cast<std::size_t>(o.robots), r);
  c.validate();
  return c;
}

py::dict robot(STSP_MODEL_PARAMS, double t_end, double dt, double sample,
               std::optional<double> transient, std::optional<double> msd_tau_min,
               std::optional<double> msd_tau_max, std::string environment,
               std::optional<std::string> map, double cell, double arena_width,
               double arena_height, int blocks, int robots, std::optional<double> gravity,
               std::string actuator, double servo_kd, double servo_ki, double noise,
               std::uint64_t seed, std::string controller_step, int quick_step,
               double world_limit, bool series) {
  if (model != "stsp")
    throw InputError(fmt::format("the robot is driven by the stsp model, not '{}'", model));
  const ModelCase c = STSP_MODEL_CASE;
  if (!(std::isfinite(t_end) && t_end > 0))
    throw InputError(fmt::format("t_end {} must be > 0 s", t_end));
  const double skip = transient.value_or(0.1 * t_end);
  if (!(skip < t_end))
    throw InputError(fmt::format("transient {} s must be shorter than t_end {} s", skip, t_end));
  const RobotArgs ra{dt,       environment, map,      cell,     arena_width, arena_height,
                     blocks,   robots,      gravity,  actuator, servo_kd,    servo_ki,
                     noise,    seed,        controller_step, quick_step, world_limit};
  const auto config = world_config(ra, c.params);
  (void)stsp::robot::steps_in(sample, dt, "sample");
  const double window = t_end - skip;
  const double tau_min = msd_tau_min.value_or(std::min(10.0, window / 40.0));
  const double tau_max = msd_tau_max.value_or(0.25 * window);
  if (!(tau_min > 0 && tau_max > tau_min && tau_max <= 0.5 * window))
    throw InputError(fmt::format(
        "MSD lags msd_tau_min {} s and msd_tau_max {} s must satisfy 0 < min < max <= half the "
        "analysed window ({} s)",
        tau_min, tau_max, 0.5 * window));
  const stsp::report::RobotRunId id{c.label, c.params, c.preset ? c.preset->ground_mode : "",
                                    environment, actuator};
  TableBuilder samples;
  std::vector<Record> summaries;
  std::vector<stsp::signal::MsdFit> fits;
  without_gil([&](Interrupt& interrupt) {
    stsp::robot::World world(config);
    stsp::robot::MeasureOptions mo;
    mo.transient = skip;
    mo.t_end = t_end;
    mo.sample = sample;
    mo.tau_min = tau_min;
    mo.tau_max = tau_max;
    mo.every_robot = true;
    mo.series_interval = sample;
    mo.on_sample = [&](const stsp::robot::World& w) {
      interrupt.check();
      if (series)
        for (int i = 0; i < w.robot_count(); ++i) {
          // The GIL is not needed: TableBuilder::add touches no Python object.
          samples.add(stsp::report::robot_sample_record(w, i));
        }
    };
    const auto m = stsp::robot::measure_run(world, config, mo);
    for (std::size_t r = 0; r < m.summaries.size(); ++r) {
      summaries.push_back(stsp::report::robot_summary_record(id, static_cast<int>(r + 1),
                                                             m.summaries[r], m.record,
                                                             world.solver_messages(), m.modes[r]));
      fits.push_back(m.summaries[r].msd);
    }
    return 0;
  });
  py::list summary;
  for (std::size_t r = 0; r < summaries.size(); ++r) {
    py::dict s = record_dict(summaries[r]);
    std::vector<double> tau, d2;
    for (const auto& [lag, value] : fits[r].points) {
      tau.push_back(lag);
      d2.push_back(value);
    }
    py::dict msd;
    msd["tau_s"] = array(tau);
    msd["d2_m2"] = array(d2);
    msd["prefactor_m2"] = fits[r].prefactor;
    s["msd"] = msd;
    summary.append(s);
  }
  py::dict d;
  d["summary"] = summary;
  d["series"] = samples.finish();
  return d;
}

py::dict analyse(STSP_MODEL_PARAMS, double transient, double window, double lyapunov_duration,
                 std::string method, double rtol, double atol, double max_step, long max_steps) {
  const ModelCase c = STSP_MODEL_CASE;
  stsp::SetAnalysisOptions o;
  o.integrator = integrator(method, rtol, atol, max_step, max_steps);
  o.transient = transient;
  o.window = window;
  o.lyapunov_duration = lyapunov_duration;
  o.validate();
  const stsp::StspParameters* p = c.model->name() == "stsp" ? &c.params : nullptr;
  const auto a = without_gil([&](Interrupt&) { return stsp::analyse_set(*c.model, p, o); });
  return record_dict(stsp::report::set_analysis_record(c.label, p, c.preset, a));
}

// ---------------------------------------------------------------------------
// What the toolkit knows without computing.

py::list presets(std::optional<std::string> presets_file) {
  const auto all = presets_file ? stsp::load_presets(*presets_file) : stsp::load_presets();
  py::list l;
  for (const auto& p : all) {
    py::dict d;
    d["name"] = p.name;
    d["umax"] = p.umax;
    d["w0"] = p.w0;
    d["z0"] = p.z0;
    d["ground_mode"] = p.ground_mode;
    d["description"] = p.description;
    l.append(d);
  }
  return l;
}

py::dict parameters(STSP_MODEL_PARAMS) {
  const ModelCase c = STSP_MODEL_CASE;
  py::dict d;
  for (const auto& name : c.model->parameter_names()) d[py::str(name)] = c.model->parameter(name);
  return d;
}

py::dict model_info(STSP_MODEL_PARAMS) {
  const ModelCase c = STSP_MODEL_CASE;
  py::dict d;
  d["set"] = c.label;
  d["model"] = c.model->name();
  d["dim"] = c.model->dim();
  d["state_names"] = c.model->state_names();
  d["observable_names"] = c.model->observable_names();
  py::dict p;
  for (const auto& name : c.model->parameter_names()) p[py::str(name)] = c.model->parameter(name);
  d["parameters"] = p;
  d["default_state"] = array(c.model->default_initial_state());
  return d;
}

py::list columns() {
  py::list l;
  for (const auto& c : stsp::report::vocabulary()) {
    py::dict d;
    d["column"] = c.name;
    d["unit"] = c.unit;
    d["meaning"] = c.meaning;
    d["commands"] = c.commands;
    l.append(d);
  }
  return l;
}

}  // namespace

PYBIND11_MODULE(stsp, m) {
  m.doc() = R"(Dynamics of small STSP neural controllers, isolated and embodied.

The analyses of the `stsp` command line as functions: each returns plain dicts
whose keys are the CLI's column names (stsp.columns() lists them with units)
and NumPy arrays for series. Errors raise stsp.InputError (a ValueError: bad
input, the CLI's status 2) or stsp.NumericalError (a RuntimeError: a method
that did not deliver, status 3), with the CLI's one-line message.

    import stsp
    c1 = stsp.orbit(preset="C1")
    c1["period_s"], c1["mu_trivial_err"], c1["multipliers"]
    series = stsp.simulate(preset="C1", t_end=60)      # {"t": array, "x1": array, ...}
    spectrum = stsp.lyapunov(preset="C1", duration=200)
)";
  m.attr("__version__") = stsp::version();

  auto error = py::register_exception<stsp::Error>(m, "Error", PyExc_Exception);
  py::register_exception<InputError>(m, "InputError", py::make_tuple(error, py::handle(PyExc_ValueError)));
  py::register_exception<NumericalError>(m, "NumericalError",
                                         py::make_tuple(error, py::handle(PyExc_RuntimeError)));

  m.def("version", &stsp::version, "The toolkit's version.");
  m.def("library_versions", &stsp::library_versions,
        "The numerical libraries it was built with, one per line.");
  m.def("data_directory", [] { return stsp::data_directory().string(); },
        "Where the preset table and the maze map are read from: $STSP_DATA_DIR, else the "
        "installation's share/stsp (the source tree's data/ for a build tree).");
  m.def("models", &stsp::model_names, "Names of the models (the model= keyword).");
  m.def("columns", &columns,
        "The column vocabulary: [{column, unit, meaning, commands}], as `stsp columns`.");
  m.def("presets", &presets, py::kw_only(), py::arg("presets_file") = py::none(),
        "The paper's parameter sets: [{name, umax, w0, z0, ground_mode, description}].");
  m.def("parameters", &parameters, doc("{name: value} of every parameter of the system.").c_str(),
        py::kw_only(), STSP_MODEL_ARGS);
  m.def("model_info", &model_info,
        doc("The system: {set, model, dim, state_names, observable_names, parameters, "
            "default_state}.")
            .c_str(),
        py::kw_only(), STSP_MODEL_ARGS);

  m.def("simulate", &simulate,
        doc("Integrates the system from x0 (default: its default start) and returns its time "
            "series {column: array}: t, the state (x1.., u1.., phi1..), the observables (y1.., "
            "xt1..), as `stsp simulate`.")
            .c_str(),
        py::kw_only(), STSP_MODEL_ARGS, py::arg("t0") = 0.0, py::arg("t_end") = 20.0,
        py::arg("dt") = 0.01, py::arg("x0") = py::none(), py::arg("method") = "bdf",
        py::arg("rtol") = 1e-8, py::arg("atol") = 1e-10, py::arg("max_step") = 0.0,
        py::arg("max_steps") = 10'000'000L);
  m.def("orbit", &orbit,
        doc("The attractor reached from x0 (default start): a cycle by transient, shooting, "
            "Floquet multipliers (periodic QR) and character, or an equilibrium. Returns the "
            "row of `stsp orbit --multipliers` as a dict (period_s, mu_trivial_err, "
            "mu_lead_abs, stability, symmetry, mu{k}_abs, floquet{k} = ln|mu_k|/T, ...) plus "
            "'multipliers' (complex array, or None), 'eigenvalues' (an equilibrium's, or None) "
            "and 'orbit' (one period sampled, {t, x1, ...}). A failed or unresolved run raises "
            "NumericalError. starts=K > 0: the distinct attractors from K seeded random starts, "
            "a list of such dicts (failures included, kind 'failed').")
            .c_str(),
        py::kw_only(), STSP_MODEL_ARGS, py::arg("x0") = py::none(), py::arg("starts") = 0,
        py::arg("seed") = 1, py::arg("segments") = 1, py::arg("tolerance") = 1e-9,
        py::arg("max_iterations") = 40, py::arg("max_period_change") = 0.5,
        py::arg("samples") = 1200, py::arg("method") = "rkf78", py::arg("rtol") = 1e-10,
        py::arg("atol") = 1e-12, py::arg("transient_rtol") = 1e-9, py::arg("t_max") = 2000.0,
        py::arg("multipliers") = true);
  m.def("equilibria", &equilibria,
        doc("Every equilibrium Newton finds from `seeds` seeded starts (plus `starts`), with "
            "its spectrum (eig{k}_re, eig{k}_im), stability and symmetry class: a list of "
            "dicts, the rows of `stsp equilibria`.")
            .c_str(),
        py::kw_only(), STSP_MODEL_ARGS, py::arg("seeds") = 200, py::arg("seed") = 1,
        py::arg("starts") = std::vector<std::vector<double>>{},
        py::arg("up_to_symmetry") = false);
  m.def("lyapunov", &lyapunov,
        doc("The Lyapunov spectrum by the QR method with its checks: the row of `stsp "
            "lyapunov` (lambda{k}, lambda{k}_se, lambda_sum_minus_divergence, kaplan_yorke, "
            "verdict, ...) plus 'exponents' and 'standard_errors' (arrays, in Gram-Schmidt "
            "order), 'verdict_rule' and, with running=True, 'running' ({t, lambda1, ...}, "
            "every running_every s, default duration / 100). Ctrl-C interrupts it.")
            .c_str(),
        py::kw_only(), STSP_MODEL_ARGS, py::arg("exponents") = 0, py::arg("transient") = 100.0,
        py::arg("align") = 20.0, py::arg("duration") = 1000.0, py::arg("interval") = 0.0,
        py::arg("max_interval") = 1.0, py::arg("max_contraction") = 1e3, py::arg("blocks") = 20,
        py::arg("seed") = 1, py::arg("zero_tolerance") = 0.01, py::arg("x0") = py::none(),
        py::arg("method") = stsp::method_name(stsp::LyapunovOptions{}.integrator.method),
        py::arg("rtol") = 1e-8, py::arg("atol") = 1e-10, py::arg("running") = false, py::arg("running_every") = 0.0);
  m.def("continuation", &continuation,
        doc("Pseudo-arclength continuation in `param` up to `to`, of the cycle reached from x0 "
            "(branch='cycle', by orthogonal collocation on `intervals` mesh intervals, ending "
            "where the period reaches max_period > 0) or of an equilibrium "
            "(branch='equilibrium'; default start: the least unstable equilibrium found), as "
            "`stsp continue`; `at`: parameter values at which to write a point (type UZ). Returns {'points': "
            "{column: array} (the branch, with its special points in 'type'), 'special': [the "
            "end and special points as dicts], 'status', 'completed', 'summary'}. A branch "
            "that stops on a numerical failure raises NumericalError.")
            .c_str(),
        py::kw_only(), STSP_MODEL_ARGS, py::arg("param"), py::arg("to"),
        py::arg("branch") = "cycle", py::arg("intervals") = 60, py::arg("max_period") = 0.0,
        py::arg("at") = std::vector<double>{}, py::arg("x0") = py::none(),
        py::arg("ds") = 0.0, py::arg("ds_max") = 0.0, py::arg("max_points") = 5000);
  m.def("curve", &curve,
        doc("A Hopf point (type='H') or fold (type='LP') of the equilibrium branch in "
            "`start_param` (to `start_to`; default start: the least unstable equilibrium found), "
            "or a fold (type='LPC'), period doubling (type='PD') or Neimark-Sacker point "
            "(type='NS') of the cycle branch from the attractor that x0 (default: the model's "
            "default start) runs onto (switched at its `switch`-th PD or BPC first if switch > 0, "
            "on the side `direction`), "
            "the `index`-th of its type, followed in (`start_param`, `vary`) until `vary` "
            "reaches `to`, as `stsp curve`; `at`: values of `vary` at which to write a point. "
            "Returns {'points': {column: array} (the curve, special points in 'type'), "
            "'special': [end and special points as dicts], 'status', 'completed', 'failed', "
            "'summary'}. A curve that stops on a numerical failure raises NumericalError, "
            "unless partial=True: then it is returned as far as it got, with 'failed' True.")
            .c_str(),
        py::kw_only(), STSP_MODEL_ARGS, py::arg("type"), py::arg("start"), py::arg("vary"),
        py::arg("to"), py::arg("start_to") = 0.0, py::arg("index") = 1,
        py::arg("at") = std::vector<double>{}, py::arg("x0") = py::none(), py::arg("ds") = 0.0,
        py::arg("ds_max") = 0.0, py::arg("max_points") = 2000, py::arg("partial") = false,
        py::arg("switch") = 0, py::arg("direction") = 1);
  m.def("scan", &scan,
        R"(The phase diagram of the isolated network on a (w0, z0) grid, as `stsp scan`:
{column: array} with one entry per grid point in grid order (index, w0, z0, kind,
stability, period_s, mu_lead_abs, symmetry, ...).

  w0, z0         grids "lo:hi:count" (or one value)
  along          the axis continuation runs along (z0 or w0)
  umax, set      the other STSP parameters (set: {name: value}, not w0 or z0)
  neurons, static_synapses
  mode           continuation (each point from its neighbour) or independent
  starts, seed   independent mode: starts per point and their seed
  lyapunov_duration  averaging time [s] of the spectrum that classifies aperiodic points
  t_max          longest transient per point [s]
  threads        worker threads (0: all cores); the result does not depend on it
  progress       a progress bar on stderr
Ctrl-C stops it after the grid lines being computed.)",
        py::kw_only(), py::arg("w0") = "150:300:16", py::arg("z0") = "0:800:17",
        py::arg("along") = "z0", py::arg("umax") = py::none(), py::arg("set") = py::none(),
        py::arg("neurons") = 3, py::arg("static_synapses") = false,
        py::arg("mode") = "continuation", py::arg("starts") = 1, py::arg("seed") = 1,
        py::arg("lyapunov_duration") = 200.0, py::arg("t_max") = 300.0, py::arg("threads") = 0,
        py::arg("progress") = false);
  m.def("robot", &robot,
        doc("The closed loop: sphere robots on ODE driven by the network, as `stsp robot`. "
            "Returns {'summary': [one dict per robot: distance_m, mean_speed_m_s, "
            "msd_exponent, transport, weight_period_s, max_slider_error_m, ..., and 'msd': "
            "{tau_s, d2_m2: the mean squared displacement on the fit's lags, prefactor_m2: "
            "d2 = prefactor * tau^msd_exponent}], 'series': "
            "{column: array} sampled every `sample` s (t, robot, x, y, z, qw..qz, vx..vz, "
            "wx..wz, xa1..3, xt1..3, x1..3, u1..3, phi1..3; empty with series=False)}. "
            "transient defaults to t_end / 10, the MSD lags to [min(10, window/40), "
            "window/4]. environment: open, air (no ground, gravity 0), arena, maze. A run "
            "that blows up raises NumericalError. Ctrl-C interrupts it.")
            .c_str(),
        py::kw_only(), STSP_MODEL_ARGS, py::arg("t_end") = 600.0, py::arg("dt") = 0.001,
        py::arg("sample") = 0.01, py::arg("transient") = py::none(),
        py::arg("msd_tau_min") = py::none(), py::arg("msd_tau_max") = py::none(),
        py::arg("environment") = "open", py::arg("map") = py::none(), py::arg("cell") = 1.0,
        py::arg("arena_width") = 6.0, py::arg("arena_height") = 6.0, py::arg("blocks") = 0,
        py::arg("robots") = 1, py::arg("gravity") = py::none(), py::arg("actuator") = "spring",
        py::arg("servo_kd") = -1.0, py::arg("servo_ki") = 0.0, py::arg("noise") = 0.0,
        py::arg("seed") = 1, py::arg("controller_step") = "rk4", py::arg("quick_step") = 0,
        py::arg("world_limit") = 1e4, py::arg("series") = true);
  m.def("analyse", &analyse,
        doc("The main job for one parameter set: the row of `stsp analyse` (simulated run, "
            "static synapses, Lyapunov exponent, the attractor by shooting).")
            .c_str(),
        py::kw_only(), STSP_MODEL_ARGS, py::arg("transient") = 30.0, py::arg("window") = 30.0,
        py::arg("lyapunov_duration") = 200.0, py::arg("method") = "bdf", py::arg("rtol") = 1e-8,
        py::arg("atol") = 1e-10, py::arg("max_step") = 0.0, py::arg("max_steps") = 10'000'000L);
}
