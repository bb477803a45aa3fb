#pragma once
// Systems with known answers, behind the Model interface, on which every
// analysis tool is validated before it is trusted on the STSP network.
#include "stsp/model/model.hpp"

namespace stsp {

// Stuart-Landau: z' = (λ + iω) z - |z|^2 z, z = x + i y.
// Cycle r = sqrt(λ), T = 2π/ω, nontrivial Floquet multiplier exp(-2λT).
class StuartLandau final : public Model {
 public:
  StuartLandau(double lambda = 1.0, double omega = 1.0);
  std::string name() const override { return "stuart-landau"; }
  int dim() const override { return 2; }
  std::vector<std::string> state_names() const override { return {"x", "y"}; }
  Vec default_initial_state() const override;
  void rhs(double t, ConstVecRef x, VecRef f) const override;
  void jacobian(double t, ConstVecRef x, MatRef J) const override;
  std::vector<std::string> parameter_names() const override { return {"lambda", "omega"}; }
  double parameter(const std::string& name) const override;
  void set_parameter(const std::string& name, double value) override;
  void parameter_derivative(const std::string& name, double t, ConstVecRef x,
                            VecRef dfdp) const override;
  std::unique_ptr<Model> clone() const override { return std::make_unique<StuartLandau>(*this); }

 private:
  double lambda_, omega_;
};

// Van der Pol: x'' - μ (1 - x^2) x' + x = 0 as x' = v, v' = μ (1 - x^2) v - x.
class VanDerPol final : public Model {
 public:
  explicit VanDerPol(double mu = 1.0);
  std::string name() const override { return "van-der-pol"; }
  int dim() const override { return 2; }
  std::vector<std::string> state_names() const override { return {"x", "v"}; }
  Vec default_initial_state() const override;
  void rhs(double t, ConstVecRef x, VecRef f) const override;
  void jacobian(double t, ConstVecRef x, MatRef J) const override;
  std::vector<std::string> parameter_names() const override { return {"mu"}; }
  double parameter(const std::string& name) const override;
  void set_parameter(const std::string& name, double value) override;
  void parameter_derivative(const std::string& name, double t, ConstVecRef x,
                            VecRef dfdp) const override;
  std::unique_ptr<Model> clone() const override { return std::make_unique<VanDerPol>(*this); }

 private:
  double mu_;
};

// Lorenz 1963; at σ = 10, ρ = 28, β = 8/3 the spectrum is ≈ (0.9056, 0, -14.5723).
class Lorenz final : public Model {
 public:
  Lorenz(double sigma = 10.0, double rho = 28.0, double beta = 8.0 / 3.0);
  std::string name() const override { return "lorenz"; }
  int dim() const override { return 3; }
  std::vector<std::string> state_names() const override { return {"x", "y", "z"}; }
  Vec default_initial_state() const override;
  void rhs(double t, ConstVecRef x, VecRef f) const override;
  void jacobian(double t, ConstVecRef x, MatRef J) const override;
  std::vector<std::string> parameter_names() const override { return {"sigma", "rho", "beta"}; }
  double parameter(const std::string& name) const override;
  void set_parameter(const std::string& name, double value) override;
  void parameter_derivative(const std::string& name, double t, ConstVecRef x,
                            VecRef dfdp) const override;
  double divergence(double, ConstVecRef) const override { return -(sigma_ + 1.0 + beta_); }
  // J S column by column, without the Jacobian's two zeros: the Lyapunov
  // spectrum's inner loop.
  double rhs_tangent(double t, ConstVecRef x, const Eigen::Ref<const Mat>& S, VecRef f,
                     MatRef dS) const override;
  std::unique_ptr<Model> clone() const override { return std::make_unique<Lorenz>(*this); }

 private:
  double sigma_, rho_, beta_;
};

// Bautin (generalised Hopf) normal form with a subcritical first Lyapunov
// coefficient, z' = (λ + iω) z + |z|^2 z - |z|^4 z (Kuznetsov, Elements of
// Applied Bifurcation Theory, 3rd ed., sect. 8.3): cycles at
// r^2 = (1 ± sqrt(1 + 4λ)) / 2 with T = 2π/ω, which meet in a fold of cycles
// at λ = -1/4 (r^2 = 1/2); the origin has its (subcritical) Hopf point at λ = 0.
// Nontrivial Floquet multiplier exp(2 r^2 (1 - 2 r^2) T).
class Bautin final : public Model {
 public:
  Bautin(double lambda = -0.1, double omega = 1.0);
  std::string name() const override { return "bautin"; }
  int dim() const override { return 2; }
  std::vector<std::string> state_names() const override { return {"x", "y"}; }
  Vec default_initial_state() const override;
  void rhs(double t, ConstVecRef x, VecRef f) const override;
  void jacobian(double t, ConstVecRef x, MatRef J) const override;
  std::vector<std::string> parameter_names() const override { return {"lambda", "omega"}; }
  double parameter(const std::string& name) const override;
  void set_parameter(const std::string& name, double value) override;
  void parameter_derivative(const std::string& name, double t, ConstVecRef x,
                            VecRef dfdp) const override;
  std::unique_ptr<Model> clone() const override { return std::make_unique<Bautin>(*this); }

 private:
  double lambda_, omega_;
};

// The Bogdanov-Takens normal form x' = y, y' = β1 + β2 y + x^2 + x y
// (Guckenheimer & Holmes, sect. 7.3): folds on β1 = 0 (x = 0), Hopf points
// on β1 = -β2^2 for β2 > 0 (x = -β2, ω^2 = 2 β2), neutral saddles on the same
// parabola for β2 < 0, and the Bogdanov-Takens point at β1 = β2 = 0. The
// default (-2, 1) has a stable focus at x = -sqrt 2 whose branch in β1 meets
// the Hopf point at β1 = -1 and the fold at 0.
class BogdanovTakens final : public Model {
 public:
  BogdanovTakens(double beta1 = -2.0, double beta2 = 1.0);
  std::string name() const override { return "bogdanov-takens"; }
  int dim() const override { return 2; }
  std::vector<std::string> state_names() const override { return {"x", "y"}; }
  Vec default_initial_state() const override;
  void rhs(double t, ConstVecRef x, VecRef f) const override;
  void jacobian(double t, ConstVecRef x, MatRef J) const override;
  std::vector<std::string> parameter_names() const override { return {"beta1", "beta2"}; }
  double parameter(const std::string& name) const override;
  void set_parameter(const std::string& name, double value) override;
  void parameter_derivative(const std::string& name, double t, ConstVecRef x,
                            VecRef dfdp) const override;
  std::unique_ptr<Model> clone() const override { return std::make_unique<BogdanovTakens>(*this); }

 private:
  double beta1_, beta2_;
};

}  // namespace stsp
