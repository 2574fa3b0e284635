// hinfsyn, mixsyn and augw: a closed form (a scalar plant, Parrott's static problem), GNU Octave's
// answers (tests/oracle/data/hinf.json: SLICOT SB10AD / SB10DD), the loop of every controller
// checked, and the errors of ill-posed problems.
#include "motobalance/design/hinfsyn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "motobalance/analysis/norms.hpp"
#include "motobalance/core/eig.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "support/oracle.hpp"

namespace motobalance::design {
namespace {

using lti::StateSpace;

bool stable(const StateSpace& sys) {
  const CVector p = eigenvalues(sys.A());
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (sys.is_discrete() ? !(std::abs(p(i)) < 1.0) : !(p(i).real() < 0.0)) return false;
  }
  return true;
}

// Every result: a stabilizing controller whose loop's norm is at most its γ, the bracket within
// the tolerance.
void expect_valid(const HinfsynResult& r, double tolerance, const std::string& what) {
  EXPECT_TRUE(stable(r.closed_loop)) << what;
  EXPECT_LE(r.closed_loop_norm, r.gamma * (1 + 1e-8)) << what;
  EXPECT_NEAR(analysis::hinfnorm(r.closed_loop).value, r.closed_loop_norm, 1e-8 * r.gamma) << what;
  EXPECT_LE(r.gamma_upper - r.gamma_lower, tolerance * r.gamma_upper) << what;
  EXPECT_LE(r.gamma_lower, r.gamma_upper) << what;
  EXPECT_GE(r.gamma, r.gamma_upper) << what;
  EXPECT_LE(r.gamma, r.gamma_upper * 1.3) << what;
}

// ẋ = a x + w1 + b2 u, z = [c1 x; u], y = c2 x + w2: normalized and orthogonal, so the two Riccati
// equations are scalar quadratics, X = (a + √(a² + c1²(b2² − γ⁻²)))/(b2² − γ⁻²) and
// Y = (a + √(a² + (c2² − c1² γ⁻²)))/(c2² − c1² γ⁻²), and the optimum is the γ where XY = γ²
// (found here by bisection of that scalar equation).
TEST(Hinfsyn, ScalarPlantReachesTheClosedFormOptimum) {
  const double a = 1, b2 = 2, c1 = 1, c2 = 1;
  Matrix A(1, 1), B(1, 3), C(3, 1), D = Matrix::Zero(3, 3);
  A << a;
  B << 1, 0, b2;
  C << c1, 0, c2;
  D(1, 2) = 1;
  D(2, 1) = 1;
  const auto excess = [&](double g) {
    const double gx = b2 * b2 - 1 / (g * g), gy = c2 * c2 - c1 * c1 / (g * g);
    const double X = (a + std::sqrt(a * a + c1 * c1 * gx)) / gx, Y = (a + std::sqrt(a * a + gy)) / gy;
    return X * Y - g * g;
  };
  double lo = 1.0 + 1e-12, hi = 100;  // γ > 1/c2 for Y to exist; XY − γ² falls through 0 once
  for (int i = 0; i < 200; ++i) (excess(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  const HinfsynResult r = hinfsyn(StateSpace(A, B, C, D), 1, 1);
  expect_valid(r, 1e-6, "scalar");
  EXPECT_NEAR(r.gamma_upper, hi, 1e-6 * hi);
  EXPECT_LE(r.gamma_lower, hi * (1 + 1e-12));
}

// No states: the best static K gives Parrott's bound max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ]),
// here max(√5, √10).
TEST(Hinfsyn, StaticPlantReachesParrottsBound) {
  Matrix D(3, 3);
  D << 1, 2, 0, 3, 4, 1, 0, 1, 0;
  const HinfsynResult r = hinfsyn(StateSpace(Matrix(0, 0), Matrix(0, 3), Matrix(3, 0), D), 1, 1);
  EXPECT_NEAR(r.gamma_upper, std::sqrt(10.0), 1e-6 * std::sqrt(10.0));
  EXPECT_LE(r.closed_loop_norm, r.gamma * (1 + 1e-12));
  EXPECT_GE(r.closed_loop_norm, std::sqrt(10.0) * (1 - 1e-12));
}

// w reaches only the measurement of a stable plant (B1 = 0, D11 = 0): K = 0 leaves z = 0, so the
// optimum is 0; the search ends with a tiny level instead of bisecting towards 0 for ever.
TEST(Hinfsyn, AnOptimumOfZeroEndsTheSearch) {
  Matrix A(1, 1), B(1, 3), C(3, 1), D = Matrix::Zero(3, 3);
  A << -1;
  B << 0, 0, 1;
  C << 1, 0, 1;
  D(1, 2) = 1;
  D(2, 1) = 1;
  const HinfsynResult r = hinfsyn(StateSpace(A, B, C, D), 1, 1);
  EXPECT_EQ(r.gamma_lower, 0.0);
  EXPECT_LT(r.gamma_upper, 1e-30);
  EXPECT_TRUE(stable(r.closed_loop));
  EXPECT_LE(r.closed_loop_norm, 1e-30);
}

// Octave's hinfsyn (optimal method, tolgam 1e-10) on plants of 1 to 20 states, continuous and
// discrete, D11 and D22 zero or not. Where Octave's loop is stable its level is a valid upper
// bound of the optimum, so it can be no lower than the level this hinfsyn shows infeasible, and
// this hinfsyn's γ is no worse than it to the tolerance (on c2 Octave stops 6 % above the optimum:
// its loop's norm is 8.8948 where this controller's is 8.39567, which Octave's own lft and norm
// confirm). Where Octave's loop is unstable (SB10AD accepts a level its controller does not
// reach: 9 of the 11 continuous plants here) its γ is no bound, and the controller here is
// checked on its own.
TEST(Hinfsyn, AgreesWithOctaveWhereOctavesLoopIsStable) {
  const nlohmann::json d = testing::load_oracle("hinf.json");
  int compared = 0;
  for (const nlohmann::json& p : d["plants"]) {
    const std::string name = p["name"];
    const double ts = p["Ts"];
    const StateSpace P(testing::matrix_of(p["A"]), testing::matrix_of(p["B"]), testing::matrix_of(p["C"]),
                       testing::matrix_of(p["D"]), lti::Timebase(ts));
    const HinfsynResult r = hinfsyn(P, 1, 1);
    expect_valid(r, 1e-6, name);
    std::printf("%-8s bracket [%.12g, %.12g], controller at %.3g above it, Octave %.12g (%s)\n", name.c_str(),
                r.gamma_lower, r.gamma_upper, r.gamma / r.gamma_upper - 1,
                p["closed_loop_norm_octave"].get<double>(),
                p["closed_loop_stable_octave"].get<bool>() ? "stable" : "unstable");
    if (!p["closed_loop_stable_octave"].get<bool>()) continue;
    ++compared;
    const double octave = p["closed_loop_norm_octave"];
    EXPECT_GE(octave, r.gamma_lower * (1 - 1e-9)) << name;
    EXPECT_LE(r.gamma_upper, octave * (1 + 1e-6)) << name;
  }
  EXPECT_GE(compared, 5);
}

TEST(Hinfsyn, IllPosedProblemsNameTheCondition) {
  Matrix A(1, 1), B(1, 3), C(3, 1), D = Matrix::Zero(3, 3);
  A << 1;
  B << 1, 0, 1;
  C << 1, 0, 1;
  D(2, 1) = 1;  // D12 = 0
  try {
    hinfsyn(StateSpace(A, B, C, D), 1, 1);
    FAIL() << "D12 = 0 accepted";
  } catch (const NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("D12"), std::string::npos) << e.what();
  }
  D(1, 2) = 1;
  D(2, 1) = 0;  // D21 = 0
  try {
    hinfsyn(StateSpace(A, B, C, D), 1, 1);
    FAIL() << "D21 = 0 accepted";
  } catch (const NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("D21"), std::string::npos) << e.what();
  }
  EXPECT_THROW(hinfsyn(StateSpace(A, B, C, D), 0, 1), DimensionError);
  EXPECT_THROW(hinfsyn(StateSpace(A, B, C, D), 1, 3), DimensionError);
}

// P12 = (s − 1 + 1)/(s + 1) = s/(s + 1) has its zero at s = 0, on the axis.
TEST(Hinfsyn, AZeroOfP12OnTheAxisIsRefused) {
  Matrix A(1, 1), B(1, 2), C(2, 1), D(2, 2);
  A << -1;
  B << 1, 1;
  C << -1, 1;
  D << 0, 1, 1, 0;
  try {
    hinfsyn(StateSpace(A, B, C, D), 1, 1);
    FAIL() << "accepted";
  } catch (const NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("P12"), std::string::npos) << e.what();
  }
}

// An unstable mode no control reaches: no level meets condition 2.
TEST(Hinfsyn, AnUnstabilizablePlantFailsConditionTwo) {
  Matrix A(2, 2), B(2, 3), C(3, 2), D = Matrix::Zero(3, 3);
  A << 1, 0, 0, -1;
  B << 1, 0, 0, 0, 1, 1;
  C << 1, 0, 0, 0, 1, 1;
  D(1, 2) = 1;
  D(2, 1) = 1;
  HinfsynOptions o;
  o.gamma_max = 1e4;
  try {
    hinfsyn(StateSpace(A, B, C, D), 1, 1, o);
    FAIL() << "accepted";
  } catch (const NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("condition 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(hinfsyn_at(StateSpace(A, B, C, D), 1, 1, 10.0), NoSolution);
}

// mixsyn's loop, rebuilt from G and K with feedback and series instead of augw: the same norm.
TEST(Mixsyn, TheWeightedSensitivitiesHaveTheReportedNorm) {
  // G = 1/(s − 1) (unstable), W1 = 10/(10 s + 1)·... a low-pass performance weight, W2 = 0.1.
  const StateSpace G(Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0),
                     Matrix::Zero(1, 1));
  const StateSpace W1(Matrix::Constant(1, 1, -0.1), Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 0.5),
                      Matrix::Constant(1, 1, 0.05));
  const StateSpace W2(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, 0.1));
  const HinfsynResult r = mixsyn(G, W1, W2, std::nullopt);
  expect_valid(r, 1e-6, "mixsyn");
  // S = (1 + G K)⁻¹ with u = K e; [W1 S; W2 K S] stacked.
  const StateSpace L = lti::series(r.K, G);
  const StateSpace S =
      lti::feedback(StateSpace(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Identity(1, 1)), L);
  const StateSpace KS = lti::series(S, r.K);
  const StateSpace z1 = lti::series(S, W1), z2 = lti::series(KS, W2);
  Matrix Dc(2, 1);
  const StateSpace stacked = [&] {
    const Eigen::Index n1 = z1.nx(), n2 = z2.nx();
    Matrix A = Matrix::Zero(n1 + n2, n1 + n2), B(n1 + n2, 1), C = Matrix::Zero(2, n1 + n2);
    A.topLeftCorner(n1, n1) = z1.A();
    A.bottomRightCorner(n2, n2) = z2.A();
    B << z1.B(), z2.B();
    C.topLeftCorner(1, n1) = z1.C();
    C.bottomRightCorner(1, n2) = z2.C();
    Dc << z1.D(), z2.D();
    return StateSpace(A, B, C, Dc);
  }();
  EXPECT_NEAR(analysis::hinfnorm(stacked).value, r.closed_loop_norm, 1e-7 * r.closed_loop_norm);
}

TEST(Makeweight, GainsAtZeroCrossoverAndInfinity) {
  const StateSpace W = makeweight(100, 3, 0.1);
  EXPECT_NEAR(analysis::sigma_max(W, 0.0), 100, 1e-10);
  EXPECT_NEAR(analysis::sigma_max(W, 3.0), 1, 1e-12);
  EXPECT_NEAR(analysis::sigma_max(W, 1e12), 0.1, 1e-9);
  const StateSpace V = makeweight(0.5, 20, 2);
  EXPECT_NEAR(analysis::sigma_max(V, 20.0), 1, 1e-12);
  EXPECT_THROW(makeweight(2, 1, 3), InvalidArgument);
  EXPECT_THROW(makeweight(2, -1, 0.5), InvalidArgument);
}

TEST(Augw, SizesAndErrors) {
  const StateSpace G(Matrix::Constant(1, 1, -1.0), Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0),
                     Matrix::Zero(1, 1));
  const StateSpace W(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, 2.0));
  const StateSpace P = augw(G, W, W, W);
  EXPECT_EQ(P.nu(), 2);
  EXPECT_EQ(P.ny(), 4);
  EXPECT_EQ(P.nx(), 1);
  EXPECT_EQ(augw(G, W, std::nullopt, std::nullopt).ny(), 2);
  const StateSpace W2(Matrix(0, 0), Matrix(0, 2), Matrix(1, 0), Matrix::Ones(1, 2));
  EXPECT_THROW(augw(G, W2, std::nullopt, std::nullopt), DimensionError);
}

}  // namespace
}  // namespace motobalance::design
