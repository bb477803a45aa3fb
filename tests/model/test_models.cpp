#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "stsp/core/limits.hpp"
#include "stsp/core/error.hpp"
#include "stsp/core/random.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"
#include "stsp/model/reference_models.hpp"
#include "stsp/model/stsp_network.hpp"

using namespace stsp;

namespace {

// Random states inside the physical domain: x of the size the dynamics
// visits, u in [1, U_max], φ in [0, 1].
Vec random_state(const Model& m, Random& rng) {
  auto x = [](Random& r) { return r.uniform(-20, 20); };
  auto unit = [](Random& r) { return r.uniform(); };
  Vec s = m.default_initial_state();
  if (m.name() != "stsp") {
    for (auto& v : s) v = x(rng) / 4;
    return s;
  }
  const int n = m.units();
  const double umax = m.parameter("umax");
  for (int i = 0; i < n; ++i) {
    s[i] = x(rng);
    s[n + i] = 1 + (umax - 1) * unit(rng);
    s[2 * n + i] = unit(rng);
  }
  return s;
}

std::vector<std::unique_ptr<Model>> all_models() {
  std::vector<std::unique_ptr<Model>> out;
  for (const auto& name : model_names()) out.push_back(make_model(name));
  StspParameters p;
  p.umax = 4;
  p.w0 = 180;
  p.z0 = 80;
  out.push_back(make_model("stsp", p));
  p.n = 5;
  out.push_back(make_model("stsp", p));
  p.n = 2;
  p.static_synapses = true;
  out.push_back(make_model("stsp", p));
  return out;
}

}  // namespace

TEST(Models, AnalyticJacobianMatchesFiniteDifferences) {
  Random rng(42);
  for (const auto& m : all_models()) {
    Mat J(m->dim(), m->dim());
    for (int trial = 0; trial < 20; ++trial) {
      const Vec x = random_state(*m, rng);
      m->jacobian(0.0, x, J);
      const Mat Jfd = finite_difference_jacobian(*m, 0.0, x);
      const double scale = std::max(1.0, Jfd.cwiseAbs().maxCoeff());
      EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff() / scale, 1e-7) << m->name() << " dim " << m->dim();
      EXPECT_NEAR(m->divergence(0.0, x), J.trace(), 1e-9 * scale) << m->name();
    }
  }
}

// The variational right-hand side against rhs() and the analytic Jacobian
// (itself checked against finite differences above); n = 40 takes the
// network's heap path, past its stack buffer of 32 neurons.
TEST(Models, TangentProductEqualsJacobianTimesColumns) {
  Random rng(11);
  auto models = all_models();
  StspParameters big;
  big.n = 40;
  models.push_back(make_model("stsp", big));
  for (const auto& m : models) {
    const int n = m->dim();
    Mat J(n, n);
    Vec f(n), f_ref(n);
    for (int k : {1, 3, n + 1}) {
      const Vec x = random_state(*m, rng);
      Mat S(n, k), dS(n, k);
      for (auto& v : S.reshaped()) v = rng.normal();
      const double div = m->rhs_tangent(0.0, x, S, f, dS);
      m->rhs(0.0, x, f_ref);
      m->jacobian(0.0, x, J);
      EXPECT_NEAR(div, J.trace(), 1e-12 * std::max(1.0, J.cwiseAbs().maxCoeff()));
      EXPECT_NEAR(div, m->divergence(0.0, x), 1e-12 * std::max(1.0, J.cwiseAbs().maxCoeff()));
      const Mat ref = J * S;
      EXPECT_EQ(f, f_ref) << m->name() << " dim " << n;
      const double scale = std::max(1.0, ref.cwiseAbs().maxCoeff());
      EXPECT_LT((dS - ref).cwiseAbs().maxCoeff() / scale, 1e-13) << m->name() << " dim " << n;
    }
  }
}

// The structured Jacobian of the network against the dense analytic one
// (checked against finite differences above): J v, and (I - gamma J) z = r
// by Sherman-Morrison against a dense LU, for several gammas at one
// linearisation (the solver re-factors when gamma changes) and for static
// synapses.
TEST(Models, StructuredJacobianSolvesTheShiftedSystemExactly) {
  Random rng(5);
  auto models = all_models();
  StspParameters big;
  big.n = 40;
  models.push_back(make_model("stsp", big));
  int checked = 0, networks = 0;
  for (const auto& m : models) {
    auto sj = m->structured_jacobian();
    if (m->name() != "stsp") {
      EXPECT_FALSE(sj) << m->name();
      continue;
    }
    ASSERT_TRUE(sj);
    ++networks;
    const int n = m->dim();
    Mat J(n, n);
    for (int trial = 0; trial < 5; ++trial) {
      const Vec x = random_state(*m, rng);
      m->jacobian(0.0, x, J);
      sj->linearise(0.0, x);
      Vec v(n), Jv(n);
      for (auto& e : v) e = rng.normal();
      sj->apply(v, Jv);
      const Vec ref = J * v;
      EXPECT_LT((Jv - ref).cwiseAbs().maxCoeff() / std::max(1.0, ref.cwiseAbs().maxCoeff()), 1e-13);
      for (double gamma : {1e-4, 3e-3, 0.05, 1e-4}) {
        const Mat A = Mat::Identity(n, n) - gamma * J;
        Vec r(n), z(n);
        for (auto& e : r) e = rng.normal();
        ASSERT_TRUE(sj->solve_shifted(gamma, r, z));
        // The residual of the dense system, relative to its scale: a solve
        // to working precision leaves ~cond * 1e-16.
        const double res = (A * z - r).cwiseAbs().maxCoeff();
        EXPECT_LT(res / (A.cwiseAbs().maxCoeff() * z.cwiseAbs().maxCoeff() + r.cwiseAbs().maxCoeff()),
                  1e-12) << "n = " << n << " gamma = " << gamma;
        const Vec z_lu = A.partialPivLu().solve(r);
        EXPECT_LT((z - z_lu).cwiseAbs().maxCoeff() / z_lu.cwiseAbs().maxCoeff(), 1e-8);
        Vec same = r;  // r and z may be one vector
        ASSERT_TRUE(sj->solve_shifted(gamma, same, same));
        EXPECT_EQ(same, z);
        ++checked;
      }
    }
  }
  EXPECT_GE(networks, 4);
  EXPECT_EQ(checked, networks * 5 * 4);
}

// A singular shifted system is reported, not solved: gamma = 1/lambda for an
// eigenvalue lambda of J makes I - gamma J singular.
TEST(Models, StructuredJacobianRefusesASingularSystem) {
  StspParameters p;
  p.n = 4;
  p.w0 = 400;  // self-excitation beats the leak near x = 0: real unstable eigenvalues
  IsolatedNetwork m(p);
  Vec x = m.default_initial_state();
  x.head(4) << 0.1, -0.2, 0.3, 0.0;
  Mat J(m.dim(), m.dim());
  m.jacobian(0.0, x, J);
  const Eigen::VectorXcd ev = J.eigenvalues();
  auto sj = m.structured_jacobian();
  sj->linearise(0.0, x);
  Vec r = Vec::Ones(m.dim()), z(m.dim());
  int real_positive = 0;
  for (const auto& lambda : ev) {
    if (std::abs(lambda.imag()) > 0 || lambda.real() <= 0) continue;
    ++real_positive;
    const bool ok = sj->solve_shifted(1.0 / lambda.real(), r, z);
    // Either refused, or so ill-conditioned that the solution explodes.
    EXPECT_TRUE(!ok || z.cwiseAbs().maxCoeff() > 1e8) << "lambda = " << lambda.real();
  }
  EXPECT_GT(real_positive, 0) << "the test state needs an unstable real eigenvalue";
}

TEST(Models, ParameterDerivativesMatchFiniteDifferences) {
  Random rng(7);
  for (const auto& m : all_models()) {
    Vec d(m->dim());
    for (const auto& p : m->parameter_names()) {
      for (int trial = 0; trial < 5; ++trial) {
        const Vec x = random_state(*m, rng);
        m->parameter_derivative(p, 0.0, x, d);
        const Vec dfd = finite_difference_parameter_derivative(*m, p, 0.0, x);
        const double scale = std::max(1.0, dfd.cwiseAbs().maxCoeff());
        EXPECT_LT((d - dfd).cwiseAbs().maxCoeff() / scale, 1e-6) << m->name() << " d/d" << p;
      }
    }
  }
}

TEST(Models, IsolatedNetworkEqualsOpenNetworkFedItsTargets) {
  StspParameters p;
  p.umax = 4;
  IsolatedNetwork iso(p);
  OpenNetwork open(p);
  Random rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec s = random_state(iso, rng);
    Vec xt(p.n), f1(iso.dim()), f2(iso.dim());
    open.targets(s, xt);
    iso.rhs(0, s, f1);
    open.rhs(s, xt, f2);
    EXPECT_LT((f1 - f2).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, f1.cwiseAbs().maxCoeff()));
  }
}

// The robot's controller step takes the fast paths (rates from the k1
// stage, rk4_step on arrays for N = 3): they must give the bits of the plain
// composition, rhs() calls and Eigen vector sums, for the robot's N = 3 and
// the general path (N = 5), with and without STSP.
TEST(Models, OpenNetworkRk4StepIsTheComposedStepBitForBit) {
  for (const int n : {3, 5}) {
    for (const bool stat : {false, true}) {
      StspParameters p;
      p.n = n;
      p.umax = 3;
      p.static_synapses = stat;
      IsolatedNetwork iso(p);
      OpenNetwork open(p);
      Random rng(11);
      for (int trial = 0; trial < 20; ++trial) {
        const Vec s = random_state(iso, rng);
        Vec xa(n);
        for (auto& v : xa) v = rng.uniform(-0.2, 0.2);
        const double h = trial % 2 ? 1e-3 : 0.037;
        Vec k1(3 * n), k1r(3 * n), rates(n), k2(3 * n), k3(3 * n), k4(3 * n);
        open.rhs(s, xa, k1);
        open.rhs(s, xa, k1r, rates);
        ASSERT_EQ(k1, k1r) << "n " << n << " trial " << trial;
        for (int i = 0; i < n; ++i) ASSERT_EQ(rates[i], firing_rate(p.a, s[i]));
        Vec tmp = s + 0.5 * h * k1;
        open.rhs(tmp, xa, k2);
        tmp = s + 0.5 * h * k2;
        open.rhs(tmp, xa, k3);
        tmp = s + h * k3;
        open.rhs(tmp, xa, k4);
        Vec composed = s;
        composed += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        Vec stepped = s;
        open.rk4_step(stepped, xa, k1, h);
        ASSERT_EQ(stepped, composed) << "n " << n << " static " << stat << " trial " << trial;
        ASSERT_NE(stepped, s);  // the step moved the state: the comparison is not vacuous
      }
    }
  }
}

TEST(Models, StaticSynapsesIgnoreDepression) {
  StspParameters p;
  p.static_synapses = true;
  IsolatedNetwork m(p);
  Vec s = m.default_initial_state(), f1(m.dim()), f2(m.dim());
  m.rhs(0, s, f1);
  s.segment(3, 6).setConstant(0.3);  // u, φ no longer enter dx/dt
  m.rhs(0, s, f2);
  EXPECT_EQ(f1.head(3), f2.head(3));
}

TEST(Models, ParameterValidationNamesTheValue) {
  StspParameters p;
  p.umax = 0.5;
  try {
    p.validate();
    FAIL() << "umax < 1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("umax = 0.5"), std::string::npos) << e.what();
  }
  IsolatedNetwork m;
  EXPECT_THROW(m.set_parameter("tu", 0.0), InputError);
  EXPECT_THROW(m.set_parameter("tphi", -1.0), InputError);
  EXPECT_THROW(m.set_parameter("w0", std::nan("")), InputError);
  EXPECT_THROW(m.set_parameter("nonsense", 1.0), InputError);
  p = {};
  p.n = 1;
  EXPECT_THROW(p.validate(), InputError);
  p.n = limits::kMaxNeurons + 1;
  try {
    p.validate();
    FAIL() << "more than limits::kMaxNeurons accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(limits::kMaxNeurons + 1)), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("limit of " + std::to_string(limits::kMaxNeurons)),
              std::string::npos)
        << e.what();
  }
  p.n = limits::kMaxNeurons;
  EXPECT_NO_THROW(p.validate());
  EXPECT_THROW(make_model("no-such-model"), InputError);
}

TEST(Presets, TableHoldsThePapersSets) {
  const auto all = load_presets();
  ASSERT_EQ(all.size(), 9u);
  const auto c1 = select_presets(all, "C1").at(0);
  EXPECT_EQ(c1.w0, 190);
  EXPECT_EQ(c1.z0, 600);
  EXPECT_EQ(c1.umax, 1);
  const auto u4 = select_presets(all, "chaos-U4").at(0);
  EXPECT_EQ(u4.umax, 4);
  EXPECT_EQ(u4.w0, 180);
  EXPECT_EQ(u4.z0, 80);
  EXPECT_EQ(select_presets(all, "T1,S2").size(), 2u);
  EXPECT_THROW(select_presets(all, "C9"), InputError);
}

TEST(Presets, AMalformedTableNamesFileLineAndColumn) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("stsp_presets_" + std::to_string(::getpid()) + ".csv");
  auto message = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      (void)load_presets(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string head = "# sets\nname,umax,w0,z0,ground_mode,description\n";
  EXPECT_EQ(message(head + "C1,1,x,600,circle,d\n"),
            path.string() + ":3: column 3 (w0): 'x' is not a number");
  EXPECT_EQ(message(head + "C1,1,190,600,circle,\"a, b\"\nC1,1,190,600,circle,d\n"),
            path.string() + ":4: preset C1 is defined twice");
  EXPECT_NE(message(head + "C1,0.5,190,600,circle,d\n").find(":3: preset C1: "),
            std::string::npos);
  EXPECT_EQ(message("name,umax,w0\nC1,1,190\n").rfind(path.string() + ": no column 'z0'", 0), 0u);
  // Descriptions with commas are quoted fields; the rest of the table is read by name.
  std::ofstream(path) << "z0,w0,umax,name,description\n600,190,1,C1,\"round, and round\"\n";
  const auto p = load_presets(path);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].description, "round, and round");
  EXPECT_EQ(p[0].z0, 600);
  std::filesystem::remove(path);
}
