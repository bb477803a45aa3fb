#pragma once
// The continuation of periodic orbits by collocation behind
// stsp/continuation/cycle_branch.hpp.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "collocation.hpp"
#include "stsp/continuation/cycle_branch.hpp"

namespace stsp::detail {

// y' = (T / k) f(y; p), globals z = (T, p), on a private model copy: one
// k-th of the period of an orbit with the spatio-temporal symmetry
// x(t + T/k) = S x(t), S a permutation of the units (k = 1, S = I: the
// whole orbit), so y(1) = S y(0).
class CycleField final : public BvpField {
 public:
  CycleField(const Model& m, std::string parameter);
  int dim() const override { return n_; }
  int globals() const override { return 2; }
  bool prepare(ConstVecRef z) override;
  void value(ConstVecRef y, VecRef G) override;
  void linear(ConstVecRef y, VecRef G, MatRef Gy, MatRef Gz) override;
  void wrap(ConstVecRef /*z*/, MatRef W) const override { W = S_; }
  void set_symmetry(int k, const Mat& S) {
    k_ = k;
    S_ = S;
  }
  int fraction() const { return k_; }
  const Mat& shift() const { return S_; }
  Model& model() { return *m_; }
  const Model& model() const { return *m_; }
  const std::string& parameter() const { return param_; }

 private:
  std::unique_ptr<Model> m_;
  std::string param_;
  int n_;
  int k_ = 1;
  Mat S_;
  double T_ = 1;
  Mat J_;
  Vec f_, fp_;
};

// The permutation matrix of the unit permutation perm (unit i -> perm[i]).
Mat unit_permutation(const Model& m, const std::vector<int>& perm);

// Globals of the one-parameter problem.
constexpr int kT = 0, kP = 1;

class CycleEngine {
 public:
  CycleEngine(const Model& m, const CycleContinuationOptions& o, double p_start);

  void run_from_orbit(ConstVecRef x0, double period, CycleBranch& br);
  void run_from_hopf(const SpecialPoint& hopf, CycleBranch& br);
  void run_from_period_doubling(const CycleSpecialPoint& sp, int direction, CycleBranch& br);
  void run_from_branch_point(const CycleSpecialPoint& sp, int direction, CycleBranch& br);

  // Building blocks, public for the two-parameter curves.
  const GaussTableau& tableau() const { return g_; }
  Mat stages(const Discrete& U) const;  // d x N s stage values
  double dot(const Discrete& a, const Discrete& b) const;
  double norm(const Discrete& a) const { return std::sqrt(std::max(0.0, dot(a, a))); }

 private:
  struct Probe {
    Discrete U, t;
    CyclePoint pt;
  };
  // A linear side condition Σ W∘(X(V) - X0) + g·(V.z - z0) = c on the stage
  // values X(V) and globals of V (built once, evaluated every iteration).
  struct Lin {
    Mat W, X0;
    Vec g, z0;
    double c = 0;
  };
  using Rows = std::vector<Lin>;
  std::vector<SideRow> evaluate(const Rows& rows, const Discrete& V) const;

  // Phase: ∫ <y - y_ref, y_ref'> = 0 (scaled by |y_ref'|) on ref's mesh.
  Lin phase_lin(const Discrete& mesh, const Mat& Xref, const Mat& Kref) const;
  // Pseudo-arclength: <V - base, tan> = s.
  Lin arc_lin(const Discrete& base, const Discrete& tan, double s) const;
  // One global fixed: z[index] = value.
  Lin fix_lin(int nz, int index, double value) const;

  // Newton from U (in place). Chord steps on `chord` (factored near U) when
  // given, refactoring into `scratch` when they converge slowly.
  bool correct(Discrete& U, const Rows& rows, const CollocationJacobian* chord,
               CollocationJacobian& scratch, int& iterations, double& residual);
  // Unit tangent at U (J factored at U), phase against Kref, oriented along prev.
  std::optional<Discrete> tangent(const Discrete& U, const Mat& Kref, const Discrete& prev,
                                  const CollocationJacobian& J);
  bool floquet(const Discrete& U, const CollocationJacobian& J, CyclePoint& pt);
  CyclePoint describe(const Discrete& U, const Discrete& t, int iterations, double residual) const;
  // The whole orbit (k copies of a reduced one).
  CollocationProfile profile(const Discrete& U) const;
  Discrete expand(const Discrete& U) const;
  // Looks for x(T/k) = S x(0) over the unit permutations S (largest k).
  void find_symmetry(ConstVecRef x0, double period);
  int reduced_intervals() const;
  Discrete from_profile(const CollocationProfile& p) const;
  Discrete sample_orbit(ConstVecRef x0, double period, const Vec& tau);

  // The main loop from a converged U with tangent t (J factored at U).
  void run(Discrete U, Discrete t, CollocationJacobian J, CycleBranch& br, const std::string& first_type,
           bool push_first);
  // Special points and requested values between a (= U_a + 0 t_a) and b.
  std::optional<Probe> probe(const Discrete& Ua, const Discrete& ta, const CollocationJacobian& Ja,
                             double s, bool with_floquet);
  // The parameter of the corrected point at arclength s (no Jacobian formed).
  std::optional<double> corrected_parameter(const Discrete& Ua, const Discrete& ta,
                                            const CollocationJacobian& Ja, double s);
  std::optional<Probe> probe_fixed(const Discrete& Ua, const Discrete& ta,
                                   const CollocationJacobian& Ja, double s_guess, int index,
                                   double value);
  void detect(const Discrete& Ua, const Discrete& ta, const CollocationJacobian& Ja,
              const CyclePoint& a, const CyclePoint& b, double s_b, CycleBranch& br,
              std::vector<std::pair<double, CycleSpecialPoint>>& found);
  bool hopf_end(const std::vector<CyclePoint>& pts, CycleBranch& br);
  // On a doubled branch: the L2 deviation of x(t + T/2) from x(t).
  double half_shift(const Discrete& U) const;
  bool doubling_end(const std::vector<CyclePoint>& pts, CycleBranch& br);
  // The intervals pt's local error asks for (more above the mesh tolerance).
  int wanted_intervals(const CyclePoint& pt, int intervals) const;
  // U (with tangent t) on an adapted mesh of M intervals, corrected at its
  // parameter value; J, pt follow. False (nothing changed) if it fails.
  bool refine(Discrete& U, Discrete& t, CollocationJacobian& J, CyclePoint& pt, int M);
  // First step from a singular start (a Hopf or branch point) along dir.
  void start_along(const Discrete& U0, const Discrete& dir, const Mat& Xref, const Mat& Kref,
                   CycleBranch& br);

  const CycleContinuationOptions& o_;
  const GaussTableau& g_;
  CycleField field_;
  int n_ = 0;
  double p0_ = 0, sigma_ = 1, dir_ = 1, wT_ = 0, wp_ = 1;
  bool doubled_ = false;  // the branch was switched onto at a period doubling
  int factorizations_ = 0;
  CollocationJacobian scratch_;
};

}  // namespace stsp::detail
