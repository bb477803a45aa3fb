#include "stsp/integrate/cvode_integrator.hpp"

#include <cvodes/cvodes_ls.h>

#include <cmath>
#include <exception>
#include <fmt/format.h>

#include "stsp/core/error.hpp"
#include "sundials.hpp"

namespace stsp {

using ConstMap = Eigen::Map<const Vec>;
using MutMap = Eigen::Map<Vec>;

struct CvodeIntegrator::Impl {
  const Model& model;
  IntegratorOptions opts;
  int n;
  sundials::Context ctx;
  sundials::NVector y, scratch;
  LinearSolver linear_solver;
  sundials::Matrix A;  // dense solver only
  sundials::LinearSolver ls;
  sundials::CvodeMemory mem;
  // Krylov solver: the structured Jacobian at the current Newton iterate
  // (for J v) and at the last preconditioner set-up (for the solve).
  std::unique_ptr<StructuredJacobian> jv_jacobian, precond_jacobian;
  Mat jv_S, jv_dS;  // rhs_tangent's one-column product for models without one
  Vec jv_f;
  EventSpec events, pending_events;
  bool initialised = false;

  int ns = 0, pending_ns = 0;
  std::vector<std::string> sens_params, pending_sens_params;
  bool sens_errcon = true, pending_sens_errcon = true;
  double sens_factor = 1.0, pending_sens_factor = 1.0;
  std::unique_ptr<sundials::NVectorArray> yS;
  Mat S, dS;   // scratch for the sensitivity right-hand side
  Vec fx, dfdp;

  std::exception_ptr callback_error;
  std::string last_message;

  Impl(const Model& m, const IntegratorOptions& o)
      : model(m), opts(o), n(m.dim()), y(sundials::make_vector(n, ctx)),
        scratch(sundials::make_vector(n, ctx)),
        linear_solver(choose_linear_solver(m, o.linear_solver)), fx(n), dfdp(n) {
    if (linear_solver == LinearSolver::Krylov) {
      jv_jacobian = m.structured_jacobian();
      if (jv_jacobian) precond_jacobian = m.structured_jacobian();
      jv_S.resize(n, 1);
      jv_dS.resize(n, 1);
      jv_f.resize(n);
    } else if (n > kMaxDenseDim) {
      throw InputError(fmt::format(
          "a dense Jacobian of dimension {} exceeds the limit of {} (use the Krylov solver)", n,
          kMaxDenseDim));
    }
  }

  static Impl& self(void* ud) { return *static_cast<Impl*>(ud); }

  // Exceptions must not unwind through C frames: they are parked here and
  // rethrown once CVODE has returned.
  template <class F>
  int guarded(F&& f) {
    try {
      return f();
    } catch (...) {
      callback_error = std::current_exception();
      return -1;
    }
  }

  static int rhs(realtype t, N_Vector yv, N_Vector ydot, void* ud) {
    Impl& s = self(ud);
    return s.guarded([&] {
      MutMap f(N_VGetArrayPointer(ydot), s.n);
      s.model.rhs(t, ConstMap(N_VGetArrayPointer(yv), s.n), f);
      return f.allFinite() ? 0 : 1;  // recoverable: CVODE retries a smaller step
    });
  }

  static int jac(realtype t, N_Vector yv, N_Vector, SUNMatrix Jm, void* ud, N_Vector, N_Vector,
                 N_Vector) {
    Impl& s = self(ud);
    return s.guarded([&] {
      Eigen::Map<Mat> Jmap(SM_DATA_D(Jm), s.n, s.n);
      s.model.jacobian(t, ConstMap(N_VGetArrayPointer(yv), s.n), Jmap);
      return Jmap.allFinite() ? 0 : 1;
    });
  }

  static int jac_times_setup(realtype t, N_Vector yv, N_Vector, void* ud) {
    Impl& s = self(ud);
    return s.guarded([&] {
      s.jv_jacobian->linearise(t, ConstMap(N_VGetArrayPointer(yv), s.n));
      return 0;
    });
  }

  static int jac_times(N_Vector v, N_Vector Jv, realtype t, N_Vector yv, N_Vector, void* ud,
                       N_Vector) {
    Impl& s = self(ud);
    return s.guarded([&] {
      ConstMap vin(N_VGetArrayPointer(v), s.n);
      MutMap out(N_VGetArrayPointer(Jv), s.n);
      if (s.jv_jacobian) {
        s.jv_jacobian->apply(vin, out);
      } else {
        s.jv_S.col(0) = vin;
        s.model.rhs_tangent(t, ConstMap(N_VGetArrayPointer(yv), s.n), s.jv_S, s.jv_f, s.jv_dS);
        out = s.jv_dS.col(0);
      }
      return out.allFinite() ? 0 : 1;
    });
  }

  // The preconditioner is the exact inverse of I - gamma J at the set-up
  // point: GMRES then converges in one or two iterations.
  static int precond_setup(realtype t, N_Vector yv, N_Vector, booleantype jok,
                           booleantype* jcur, realtype, void* ud) {
    Impl& s = self(ud);
    return s.guarded([&] {
      if (!jok) s.precond_jacobian->linearise(t, ConstMap(N_VGetArrayPointer(yv), s.n));
      *jcur = jok ? SUNFALSE : SUNTRUE;
      return 0;
    });
  }

  static int precond_solve(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z, realtype gamma,
                           realtype, int, void* ud) {
    Impl& s = self(ud);
    return s.guarded([&] {
      MutMap out(N_VGetArrayPointer(z), s.n);
      // Singular at this gamma: recoverable, CVODE retries a smaller step.
      return s.precond_jacobian->solve_shifted(gamma, ConstMap(N_VGetArrayPointer(r), s.n), out)
                 ? 0
                 : 1;
    });
  }

  static int sens_rhs(int Ns, realtype t, N_Vector yv, N_Vector, N_Vector* yS, N_Vector* ySdot,
                      void* ud, N_Vector, N_Vector) {
    Impl& s = self(ud);
    return s.guarded([&] {
      ConstMap x(N_VGetArrayPointer(yv), s.n);
      // CVODES keeps each sensitivity in its own vector; gathering them lets
      // the model's rhs_tangent exploit the Jacobian's structure.
      s.S.resize(s.n, Ns);
      s.dS.resize(s.n, Ns);
      for (int k = 0; k < Ns; ++k) s.S.col(k) = ConstMap(N_VGetArrayPointer(yS[k]), s.n);
      s.model.rhs_tangent(t, x, s.S, s.fx, s.dS);
      const int first_param = Ns - static_cast<int>(s.sens_params.size());
      for (int k = 0; k < Ns; ++k) {
        MutMap out(N_VGetArrayPointer(ySdot[k]), s.n);
        out = s.dS.col(k);
        if (k >= first_param) {
          s.model.parameter_derivative(s.sens_params[k - first_param], t, x, s.dfdp);
          out += s.dfdp;
        }
      }
      return 0;
    });
  }

  static int root(realtype t, N_Vector yv, realtype* gout, void* ud) {
    Impl& s = self(ud);
    return s.guarded([&] {
      MutMap g(gout, s.events.count);
      s.events.g(t, ConstMap(N_VGetArrayPointer(yv), s.n), g);
      return 0;
    });
  }

  static void on_error(int, const char* module, const char* function, char* msg, void* ud) {
    self(ud).last_message = fmt::format("{}/{}: {}", module, function, msg);
  }

  void check_setup(int flag, const char* what) const {
    if (flag < 0)
      throw NumericalError(fmt::format("CVODE set-up failed in {}: {} ({})", what,
                                       sundials::flag_name(flag), last_message));
  }

  void create() {
    mem.reset(CVodeCreate(opts.method == Method::Adams ? CV_ADAMS : CV_BDF, ctx.get()));
    if (!mem) throw NumericalError("CVODE: CVodeCreate failed");
    void* m = mem.get();
    check_setup(CVodeSetErrHandlerFn(m, &Impl::on_error, this), "CVodeSetErrHandlerFn");
    check_setup(CVodeInit(m, &Impl::rhs, 0.0, y.get()), "CVodeInit");
    check_setup(CVodeSetUserData(m, this), "CVodeSetUserData");
    check_setup(CVodeSStolerances(m, opts.rtol, opts.atol), "CVodeSStolerances");
    if (linear_solver == LinearSolver::Krylov) {
      ls.reset(SUNLinSol_SPGMR(y.get(), precond_jacobian ? SUN_PREC_LEFT : SUN_PREC_NONE, 0,
                               ctx.get()));
      if (!ls) throw NumericalError("CVODE: cannot create the SPGMR linear solver");
      check_setup(CVodeSetLinearSolver(m, ls.get(), nullptr), "CVodeSetLinearSolver");
      check_setup(CVodeSetJacTimes(m, jv_jacobian ? &Impl::jac_times_setup : nullptr,
                                   &Impl::jac_times),
                  "CVodeSetJacTimes");
      if (precond_jacobian)
        check_setup(CVodeSetPreconditioner(m, &Impl::precond_setup, &Impl::precond_solve),
                    "CVodeSetPreconditioner");
    } else {
      A.reset(SUNDenseMatrix(n, n, ctx.get()));
      ls.reset(SUNLinSol_Dense(y.get(), A.get(), ctx.get()));
      if (!A || !ls) throw NumericalError("CVODE: cannot create the dense linear solver");
      check_setup(CVodeSetLinearSolver(m, ls.get(), A.get()), "CVodeSetLinearSolver");
      check_setup(CVodeSetJacFn(m, &Impl::jac), "CVodeSetJacFn");
    }
    check_setup(CVodeSetMaxNumSteps(m, opts.max_steps), "CVodeSetMaxNumSteps");
    if (opts.max_step > 0) check_setup(CVodeSetMaxStep(m, opts.max_step), "CVodeSetMaxStep");
  }

  void init(double t0, ConstVecRef x0, const Mat* S0) {
    model.check_state(x0, "initial state");
    MutMap(N_VGetArrayPointer(y.get()), n) = x0;
    const bool events_changed = pending_events.count != events.count || !initialised;
    events = pending_events;
    const bool sens_changed = pending_ns != ns || pending_sens_params != sens_params ||
                              pending_sens_errcon != sens_errcon ||
                              pending_sens_factor != sens_factor;
    if (!initialised || sens_changed) {
      // A fresh CVODE memory is the simplest correct way to change the
      // number of sensitivity vectors.
      create();
      ns = pending_ns;
      sens_params = pending_sens_params;
      sens_errcon = pending_sens_errcon;
      sens_factor = pending_sens_factor;
      if (ns > 0) {
        yS = std::make_unique<sundials::NVectorArray>(ns, n, ctx);
        load_sens(S0);
        check_setup(CVodeSensInit(mem.get(), ns, CV_STAGGERED, &Impl::sens_rhs, yS->get()),
                    "CVodeSensInit");
        if (sens_factor == 1.0) {
          check_setup(CVodeSensEEtolerances(mem.get()), "CVodeSensEEtolerances");
        } else {
          std::vector<realtype> abstol(static_cast<std::size_t>(ns), sens_factor * opts.atol);
          check_setup(CVodeSensSStolerances(mem.get(), sens_factor * opts.rtol, abstol.data()),
                      "CVodeSensSStolerances");
        }
        check_setup(CVodeSetSensErrCon(mem.get(), sens_errcon ? SUNTRUE : SUNFALSE),
                    "CVodeSetSensErrCon");
      }
    }
    check_setup(CVodeReInit(mem.get(), t0, y.get()), "CVodeReInit");
    if (ns > 0) {
      load_sens(S0);
      check_setup(CVodeSensReInit(mem.get(), CV_STAGGERED, yS->get()), "CVodeSensReInit");
    }
    if (events_changed || events.count > 0) {
      check_setup(CVodeRootInit(mem.get(), events.count, events.count ? &Impl::root : nullptr),
                  "CVodeRootInit");
      if (events.count > 0) {
        std::vector<int> dir = events.direction;
        dir.resize(events.count, 0);
        check_setup(CVodeSetRootDirection(mem.get(), dir.data()), "CVodeSetRootDirection");
        check_setup(CVodeSetNoInactiveRootWarn(mem.get()), "CVodeSetNoInactiveRootWarn");
      }
    }
    initialised = true;
  }

  void load_sens(const Mat* S0) {
    if (!S0 || S0->rows() != n || S0->cols() != ns)
      throw InputError(fmt::format("initial sensitivities must be {} x {}", n, ns));
    if (!S0->allFinite()) throw InputError("initial sensitivities are not finite");
    for (int k = 0; k < ns; ++k) MutMap(N_VGetArrayPointer((*yS)[k]), n) = S0->col(k);
  }
};

CvodeIntegrator::CvodeIntegrator(const Model& m, const IntegratorOptions& opts)
    : Integrator(m, opts), impl_(std::make_unique<Impl>(m, opts_)) {
  if (!is_cvode(opts_.method))
    throw InputError(fmt::format("method '{}' is not a CVODE method", method_name(opts_.method)));
  x_ = Vec::Zero(m.dim());
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::set_events(EventSpec events) {
  if (events.count < 0 || (events.count > 0 && !events.g))
    throw InputError("event specification needs a function for each of its components");
  impl_->pending_events = std::move(events);
}

void CvodeIntegrator::enable_sensitivities(int columns, std::vector<std::string> parameters,
                                           bool error_control, double tolerance_factor) {
  if (columns < 0 || static_cast<int>(parameters.size()) > columns)
    throw InputError(fmt::format("sensitivity columns = {} cannot hold {} parameters", columns,
                                 parameters.size()));
  for (const auto& p : parameters) (void)model_.parameter(p);  // rejects unknown names
  if (!(tolerance_factor > 0 && std::isfinite(tolerance_factor)))
    throw InputError(fmt::format("sensitivity tolerance factor {} must be > 0", tolerance_factor));
  impl_->pending_ns = columns;
  impl_->pending_sens_params = std::move(parameters);
  impl_->pending_sens_errcon = error_control;
  impl_->pending_sens_factor = tolerance_factor;
}

int CvodeIntegrator::sensitivity_columns() const { return impl_->ns; }

void CvodeIntegrator::reset(double t0, ConstVecRef x0) {
  if (impl_->pending_ns > 0)
    throw InputError("sensitivities are enabled: reset needs initial sensitivities");
  impl_->init(t0, x0, nullptr);
  t_ = t0;
  x_ = x0;
  S_.resize(0, 0);
}

void CvodeIntegrator::reset(double t0, ConstVecRef x0, const Mat& S0) {
  impl_->init(t0, x0, &S0);
  t_ = t0;
  x_ = x0;
  S_ = S0;
}

AdvanceResult CvodeIntegrator::finish(int flag, double tret) {
  Impl& s = *impl_;
  if (s.callback_error) {
    auto e = s.callback_error;
    s.callback_error = nullptr;
    std::rethrow_exception(e);
  }
  if (flag < 0) {
    double tcur = tret;
    CVodeGetCurrentTime(s.mem.get(), &tcur);
    throw NumericalError(fmt::format("CVODE failed with {} at t = {:.10g} ({})",
                                     sundials::flag_name(flag), tcur, s.last_message));
  }
  t_ = tret;
  x_ = ConstMap(N_VGetArrayPointer(s.y.get()), s.n);
  if (s.ns > 0) {
    double ts = tret;
    const int sflag = CVodeGetSens(s.mem.get(), &ts, s.yS->get());
    if (sflag < 0)
      throw NumericalError(fmt::format("CVODE failed with {} reading sensitivities at t = {:.10g}",
                                       sundials::flag_name(sflag), tret));
    S_.resize(s.n, s.ns);
    for (int k = 0; k < s.ns; ++k) S_.col(k) = ConstMap(N_VGetArrayPointer((*s.yS)[k]), s.n);
  }
  AdvanceResult r;
  r.t = tret;
  if (flag == CV_ROOT_RETURN) {
    r.event = true;
    r.fired.assign(s.events.count, 0);
    CVodeGetRootInfo(s.mem.get(), r.fired.data());
  }
  return r;
}

AdvanceResult CvodeIntegrator::advance(double tout) {
  if (!impl_->initialised) throw InputError("integrator used before reset()");
  if (!std::isfinite(tout)) throw InputError(fmt::format("output time {} is not finite", tout));
  if (tout == t_) return AdvanceResult{t_, false, {}};
  double tret = t_;
  const int flag = CVode(impl_->mem.get(), tout, impl_->y.get(), &tret, CV_NORMAL);
  return finish(flag, tret);
}

AdvanceResult CvodeIntegrator::step() {
  if (!impl_->initialised) throw InputError("integrator used before reset()");
  double tret = t_;
  const int flag = CVode(impl_->mem.get(), t_ + 1.0, impl_->y.get(), &tret, CV_ONE_STEP);
  return finish(flag, tret);
}

void CvodeIntegrator::dense(double t, VecRef out) const {
  const int flag = CVodeGetDky(impl_->mem.get(), t, 0, impl_->scratch.get());
  if (flag < 0)
    throw NumericalError(fmt::format("CVODE dense output at t = {:.10g} failed with {}", t,
                                     sundials::flag_name(flag)));
  out = ConstMap(N_VGetArrayPointer(impl_->scratch.get()), impl_->n);
}

IntegratorStats CvodeIntegrator::stats() const {
  IntegratorStats st;
  void* m = impl_->mem.get();
  if (!m) return st;
  long v = 0;
  CVodeGetNumSteps(m, &v);
  st.steps = v;
  CVodeGetNumRhsEvals(m, &v);
  st.rhs_evals = v;
  CVodeGetNumJacEvals(m, &v);
  st.jac_evals = v;
  CVodeGetNumErrTestFails(m, &v);
  st.error_test_failures = v;
  if (impl_->linear_solver == LinearSolver::Krylov) {
    CVodeGetNumLinIters(m, &v);
    st.linear_iterations = v;
  }
  return st;
}

}  // namespace stsp
