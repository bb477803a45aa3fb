// Matrix-free shooting (Newton-GMRES) and the leading Floquet multipliers
// (Arnoldi) against the dense path (Ceres on the full monodromy, periodic QR
// of all multipliers) on the same orbits.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "stsp/core/error.hpp"
#include "stsp/integrate/variational_flow.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/orbit/periodic_qr.hpp"
#include "stsp/model/stsp_network.hpp"
#include "stsp/orbit/attractor.hpp"
#include "stsp/orbit/krylov_shooting.hpp"

using namespace stsp;

namespace {

// A network whose neuron 1 has just fired (the others at rest below
// threshold): the start of the rotating waves of more than three neurons.
struct Network {
  int n;
  double umax, w0, z0;
};

IsolatedNetwork network(const Network& c) {
  StspParameters p;
  p.n = c.n;
  p.umax = c.umax;
  p.w0 = c.w0;
  p.z0 = c.z0;
  return IsolatedNetwork(p);
}

Vec one_active(const IsolatedNetwork& m) {
  Vec x = m.default_initial_state();
  for (int i = 0; i < m.n(); ++i) x[i] = i == 0 ? 10.0 : -5.0;
  return x;
}

OrbitOptions path_options(ShootingPath path) {
  OrbitOptions o;
  o.path = path;
  o.krylov.leading = 6;
  return o;
}

// Both paths from the same transient and anchor: the same orbit point,
// period and leading multipliers to the tolerances.
void expect_same_orbit(const Model& m, const Vec& start) {
  const AttractorResult dense = find_attractor(m, start, path_options(ShootingPath::Dense));
  const AttractorResult mf = find_attractor(m, start, path_options(ShootingPath::MatrixFree));
  ASSERT_EQ(dense.kind, AttractorKind::Cycle) << dense.message;
  ASSERT_EQ(mf.kind, AttractorKind::Cycle) << mf.message;
  EXPECT_EQ(mf.orbit.path, "matrix-free");
  EXPECT_EQ(dense.orbit.path, "dense");
  const double T = dense.orbit.period;
  EXPECT_NEAR(mf.orbit.period, T, 1e-8 * T);
  const Vec x = dense.orbit.x0();
  EXPECT_LE((mf.orbit.x0() - x).lpNorm<Eigen::Infinity>(),
            1e-6 * (1.0 + x.lpNorm<Eigen::Infinity>()));
  EXPECT_LE(mf.orbit.residual_norm, mf.orbit.tolerance_used);
  EXPECT_GT(mf.orbit.products, 0);

  const FloquetResult& fd = dense.floquet;
  const FloquetResult& fm = mf.floquet;
  ASSERT_EQ(fm.multipliers.size(), 6);
  EXPECT_EQ(fm.method, "Arnoldi");
  EXPECT_LE(fm.ritz_residual, 1e-8);
  for (int k = 0; k < 6; ++k)
    EXPECT_LE(std::abs(fm.multipliers[k] - fd.multipliers[k]), 1e-6)
        << "multiplier " << k + 1 << ": " << fm.multipliers[k] << " vs " << fd.multipliers[k];
  // The trivial multiplier is among the leading ones, and 1 to the accuracy
  // of the monodromy.
  EXPECT_EQ(fm.trivial, fd.trivial);
  EXPECT_LE(fm.trivial_distance, 1e-6);
  EXPECT_GE(fm.trivial_alignment, 1 - 1e-6);
  EXPECT_LE(fm.flow_invariance, 1e-6);
  EXPECT_EQ(fm.stability, fd.stability);
  EXPECT_NEAR(fm.modulus[fm.leading], fd.modulus[fd.leading], 1e-6);
}

}  // namespace

TEST(KrylovShooting, SameOrbitAndMultipliersAsDenseForFourNeurons) {
  const auto m = network({4, 1.0, 185.7, 150.0});
  expect_same_orbit(m, one_active(m));
}

TEST(KrylovShooting, SameOrbitAndMultipliersAsDenseForTenNeurons) {
  const auto m = network({10, 3.0, 400.0, 74.4});
  expect_same_orbit(m, one_active(m));
}

// Near a symmetric state of 30 neurons the multipliers of the 1 s flow map
// come in tight clusters of about N each, and the 90-dimensional space is
// much larger than the Krylov space of 24: several restarts are needed.
// Every leading pair against the eigenvalues of the formed monodromy (the
// same linear map: the products follow the state's own steps); the
// Krylov-Schur restart keeps the wanted invariant subspace whole, where the
// explicit restart from one vector it replaced needed 196 products here.
TEST(KrylovShooting, RestartedArnoldiResolvesClusteredMultipliersOfThirtyNeurons) {
  StspParameters par;
  par.n = 30;
  const IsolatedNetwork m(par);
  auto integ = make_integrator(m, IntegratorOptions{});
  integ->reset(0.0, m.default_initial_state());
  integ->advance(1.0);
  const Vec x = integ->state();
  const IntegratorOptions io = ShootingOptions::default_integrator();
  KrylovOptions k;
  k.leading = 6;
  const FloquetResult fm = leading_floquet(m, x, 1.0, io, k);
  VariationalFlow flow(m, VariationalFlowOptions(io, ErrorControl::State));
  flow.reset(0.0, x, Mat::Identity(m.dim(), m.dim()));
  flow.advance(1.0);
  Eigen::EigenSolver<Mat> es(flow.tangents(), false);
  ASSERT_EQ(es.info(), Eigen::Success);
  std::vector<std::complex<double>> dense(es.eigenvalues().begin(), es.eigenvalues().end());
  std::sort(dense.begin(), dense.end(), [](auto a, auto b) {
    return eigenvalue_before(std::abs(a), a.imag(), std::abs(b), b.imag());
  });
  ASSERT_EQ(fm.multipliers.size(), 6);
  EXPECT_LE(fm.ritz_residual, k.eigen_tolerance);
  for (int i = 0; i < 6; ++i)
    EXPECT_LE(std::abs(fm.multipliers[i] - dense[static_cast<std::size_t>(i)]), 1e-7)
        << "multiplier " << i << ": " << fm.multipliers[i] << " against "
        << dense[static_cast<std::size_t>(i)];
  EXPECT_GT(fm.products, 24);  // it did restart
  EXPECT_LT(fm.products, 120);
}

TEST(KrylovShooting, AllMultipliersOfTheVanDerPolCycle) {
  // Two multipliers, both wanted: the Krylov space is the whole space.
  StspParameters unused;
  auto m = make_model("van-der-pol", unused);
  OrbitOptions o = path_options(ShootingPath::MatrixFree);
  o.krylov.leading = 2;
  const AttractorResult mf = find_attractor(*m, m->default_initial_state(), o);
  o.path = ShootingPath::Dense;
  const AttractorResult dense = find_attractor(*m, m->default_initial_state(), o);
  ASSERT_EQ(mf.kind, AttractorKind::Cycle) << mf.message;
  ASSERT_EQ(dense.kind, AttractorKind::Cycle) << dense.message;
  EXPECT_NEAR(mf.orbit.period, dense.orbit.period, 1e-8 * dense.orbit.period);
  for (int k = 0; k < 2; ++k)
    EXPECT_LE(std::abs(mf.floquet.multipliers[k] - dense.floquet.multipliers[k]), 1e-7);
  EXPECT_LE(mf.floquet.trivial_distance, 1e-7);
}

TEST(KrylovShooting, AutoPathFollowsTheStateDimension) {
  EXPECT_EQ(resolve_shooting_path(ShootingPath::Auto, 9), ShootingPath::Dense);
  EXPECT_EQ(resolve_shooting_path(ShootingPath::Auto, kMatrixFreeFromDim),
            ShootingPath::MatrixFree);
  EXPECT_EQ(resolve_shooting_path(ShootingPath::Dense, 3000), ShootingPath::Dense);
  EXPECT_EQ(parse_shooting_path("matrix-free"), ShootingPath::MatrixFree);
  EXPECT_THROW(parse_shooting_path("krylov"), InputError);
}

TEST(KrylovShooting, RefusesWhatItCannotDo) {
  const auto m = network({4, 1.0, 185.7, 150.0});
  ShootingOptions so;
  KrylovOptions k;
  so.segments = 2;
  EXPECT_THROW(shoot_matrix_free(m, one_active(m), 1.0, so, k), InputError);
  so.segments = 1;
  k.leading = 13;  // more than the 12 state components
  EXPECT_THROW(shoot_matrix_free(m, one_active(m), 1.0, so, k), InputError);
  k.leading = 6;
  so.parameter = "z0";
  EXPECT_THROW(shoot_matrix_free(m, one_active(m), 1.0, so, k), InputError);
}

TEST(KrylovShooting, ReportsNoConvergenceWithinTheIterationBudget) {
  // One Newton step from a point off the orbit, with a period 10 % off,
  // cannot reach 1e-9: the result says so instead of claiming an orbit.
  const auto m = network({4, 1.0, 185.7, 150.0});
  const AttractorResult dense = find_attractor(m, one_active(m), path_options(ShootingPath::Dense));
  ASSERT_EQ(dense.kind, AttractorKind::Cycle) << dense.message;
  ShootingOptions so;
  so.max_iterations = 1;
  Vec off = dense.orbit.x0();
  off.head(m.n()).array() += 0.5;
  const ShootingResult r = shoot_matrix_free(m, off, 1.1 * dense.orbit.period, so, KrylovOptions{});
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.residual_norm, r.tolerance_used);
}
