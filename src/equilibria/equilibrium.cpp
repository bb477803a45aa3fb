// One equilibrium: Newton, spectrum, verdict and symmetry.
#include "stsp/equilibria/equilibrium.hpp"

#include "stsp/equilibria/equilibria.hpp"
#include "../orbit/internal.hpp"

namespace stsp {

EquilibriumResult refine_equilibrium(const Model& m, ConstVecRef guess, double tol, int max_it) {
  m.check_state(guess, "equilibrium guess");
  // The Newton iteration and the spectrum are the equilibria module's; this
  // adds the verdict in the orbit module's terms and the symmetry.
  NewtonOptions no;
  no.ftol = tol * (1.0 + guess.lpNorm<Eigen::Infinity>());
  no.max_iterations = max_it;
  const NewtonResult nr = newton_equilibrium(m, guess, no);
  EquilibriumResult r;
  r.x = nr.x;
  r.residual = nr.residual;
  r.iterations = nr.iterations;
  r.converged = nr.converged;
  if (!r.converged) {
    r.message = nr.reason.empty() ? "Newton did not converge" : nr.reason;
    return r;
  }
  r.message = "converged";
  Mat J(m.dim(), m.dim());
  m.jacobian(0.0, r.x, J);
  const Spectrum sp = analyse_spectrum(J);
  r.eigenvalues = sp.eigenvalues;
  r.stability = sp.stability == "stable"     ? Stability::Stable
                : sp.stability == "unstable" ? Stability::Unstable
                                             : Stability::Marginal;
  const auto perms = detail::unit_permutations(m);
  std::vector<SymmetryElement> kept;
  for (std::size_t k = 1; k < perms.size(); ++k) {
    const double d = ((detail::permuted(m, perms[k], r.x) - r.x).array().abs() /
                      (1.0 + r.x.array().abs())).maxCoeff();
    if (d <= 1e-8) kept.push_back({perms[k], 0, 1, d});
  }
  r.symmetry = m.units() > 0 && perms.size() > 1
                   ? detail::symmetry_summary(kept, m.units(), static_cast<int>(perms.size()) - 1,
                                              false)
                   : "n/a";
  return r;
}

}  // namespace stsp
