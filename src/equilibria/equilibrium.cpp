// One equilibrium: Newton, spectrum, verdict and symmetry.
#include "stsp/equilibria/equilibrium.hpp"

namespace stsp {

Equilibrium equilibrium_from(const Model& m, const NewtonResult& nr, double symmetry_tol) {
  Equilibrium e;
  e.x = nr.x;
  e.residual = nr.residual;
  e.iterations = nr.iterations;
  e.converged = nr.converged;
  if (!e.converged) {
    e.message = nr.reason.empty() ? "Newton did not converge" : nr.reason;
    return e;
  }
  e.message = "converged";
  Mat J(m.dim(), m.dim());
  m.jacobian(0.0, e.x, J);
  e.spectrum = analyse_spectrum(J);
  e.symmetry = symmetry_of(m, e.x, symmetry_tol);
  return e;
}

Equilibrium refine_equilibrium(const Model& m, ConstVecRef guess, double tol, int max_it) {
  m.check_state(guess, "equilibrium guess");
  NewtonOptions no;
  no.ftol = tol * (1.0 + guess.lpNorm<Eigen::Infinity>());
  no.max_iterations = max_it;
  return equilibrium_from(m, newton_equilibrium(m, guess, no));
}

}  // namespace stsp
