// minimax_gain against answers found otherwise: one scenario gives the dlqr gain (the LQR gain
// minimizes P itself, so trace(X0 P) for every X0), two scalar scenarios give the minimax of two
// quasiconvex costs found by golden-section search, and an unstable start is made stable first.
#include "motobalance/design/minimax_gain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/design/lqr.hpp"

namespace motobalance::design {
namespace {

Matrix scalar(double v) { return Matrix::Constant(1, 1, v); }

GainScenario scalar_plant(double a, double b, double q) {
  return {scalar(a), scalar(b), scalar(1.0), scalar(q)};
}

// The scalar cost in closed form: P = (q + r k²) / (1 - (a - b k)²).
double scalar_cost(double a, double b, double q, double r, double k) {
  const double f = a - b * k;
  return std::abs(f) < 1.0 ? (q + r * k * k) / (1.0 - f * f) : INFINITY;
}

TEST(MinimaxGain, TheScalarCostIsItsClosedForm) {
  const ScenarioCost c = scenario_cost(scalar_plant(1.2, 0.5, 2.0), scalar(0.3), scalar(1.0), scalar(1.1));
  EXPECT_NEAR(c.cost, scalar_cost(1.2, 0.5, 2.0, 0.3, 1.1), 1e-12);
  EXPECT_NEAR(c.spectral_radius, std::abs(1.2 - 0.55), 1e-14);
  EXPECT_TRUE(
      std::isinf(scenario_cost(scalar_plant(1.2, 0.5, 2.0), scalar(0.3), scalar(1.0), scalar(0.1)).cost));
}

TEST(MinimaxGain, OneScenarioGivesTheDlqrGain) {
  // A discretized double integrator with friction, two states, from a stable but poor start.
  Matrix A(2, 2), B(2, 1), Q(2, 2), R = scalar(0.5);
  A << 1.0, 0.1, 0.0, 0.98;
  B << 0.005, 0.1;
  Q << 4.0, 0.0, 0.0, 0.5;
  const LqrResult l = dlqr(A, B, Q, R);
  Matrix K0(1, 2);
  K0 << 1.0, 1.0;
  Matrix X0(2, 2);
  X0 << 1.0, 0.2, 0.2, 3.0;
  MinimaxGainOptions o;
  o.tolerance = 1e-14;
  const MinimaxGainResult r = minimax_gain({{A, B, Matrix::Identity(2, 2), Q}}, R, X0, K0, o);
  EXPECT_NEAR(r.K(0, 0), l.K(0, 0), 1e-5 * std::abs(l.K(0, 0)));
  EXPECT_NEAR(r.K(0, 1), l.K(0, 1), 1e-5 * std::abs(l.K(0, 1)));
  // Its cost is the Riccati solution's trace(X0 S).
  EXPECT_NEAR(r.objective, (X0 * l.S).trace(), 1e-9 * (X0 * l.S).trace());
  EXPECT_LT(r.objective, r.start_objective);
  EXPECT_EQ(r.feasibility_evaluations, 0);
  EXPECT_GE(r.searches, 2);  // a restart confirmed the point
}

TEST(MinimaxGain, TwoScalarScenariosGiveTheMinimaxOfTheirCosts) {
  // a = 1.5 and a = 0.6 under one gain: each cost is quasiconvex in k (its sublevel sets are
  // intervals), so is their maximum, and golden-section search on the stable interval finds it.
  const double a1 = 1.5, a2 = 0.6, b = 1.0, q = 1.0, r = 0.2;
  const auto worst = [&](double k) {
    return std::max(scalar_cost(a1, b, q, r, k), scalar_cost(a2, b, q, r, k));
  };
  double lo = 0.5 + 1e-9, hi = 1.6 - 1e-9;  // |a_i - k| < 1 for both
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 200; ++i) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    (worst(x1) < worst(x2) ? hi : lo) = worst(x1) < worst(x2) ? x2 : x1;
  }
  const double k_star = 0.5 * (lo + hi);
  // The answer is a kink (the two costs equal there), not either scenario's own optimum.
  ASSERT_NEAR(scalar_cost(a1, b, q, r, k_star), scalar_cost(a2, b, q, r, k_star), 1e-6);
  MinimaxGainOptions o;
  o.tolerance = 1e-14;
  const MinimaxGainResult m =
      minimax_gain({scalar_plant(a1, b, q), scalar_plant(a2, b, q)}, scalar(r), scalar(1.0), scalar(1.2), o);
  EXPECT_NEAR(m.K(0, 0), k_star, 1e-6);
  EXPECT_NEAR(m.objective, worst(k_star), 1e-9 * worst(k_star));
  EXPECT_LE(m.objective, m.start_objective);
  EXPECT_EQ(m.costs.size(), 2);
  EXPECT_NEAR(m.costs.maxCoeff(), m.objective, 0.0);
}

TEST(MinimaxGain, AnUnstableStartIsMadeStableFirst) {
  // k = 0 leaves a = 2 unstable: the spectral radius is minimized until it is below 1, then the
  // cost; the answer is the scalar dlqr gain.
  const LqrResult l = dlqr(scalar(2.0), scalar(1.0), scalar(1.0), scalar(1.0));
  MinimaxGainOptions o;
  o.tolerance = 1e-14;
  const MinimaxGainResult m =
      minimax_gain({scalar_plant(2.0, 1.0, 1.0)}, scalar(1.0), scalar(1.0), scalar(0.0), o);
  EXPECT_TRUE(std::isinf(m.start_objective));
  EXPECT_NEAR(m.start_spectral_radius, 2.0, 1e-14);
  EXPECT_GT(m.feasibility_evaluations, 0);
  EXPECT_NEAR(m.K(0, 0), l.K(0, 0), 1e-6);
  EXPECT_LT(m.spectral_radii.maxCoeff(), 1.0);
}

TEST(MinimaxGain, ADecayRateIsTheLqrOfTheScaledPlant) {
  // The cost of the loop F / α is the LQR cost of (A / α, B / α): its optimum is that plant's dlqr
  // gain, and every loop then decays faster than α^k.
  Matrix A(2, 2), B(2, 1), Q = Matrix::Identity(2, 2), R = scalar(0.1);
  A << 1.1, 0.1, 0.0, 0.95;
  B << 0.0, 0.1;
  const double alpha = 0.8;
  const LqrResult l = dlqr(A / alpha, B / alpha, Q, R);
  MinimaxGainOptions o;
  o.tolerance = 1e-14;
  o.decay = alpha;
  Matrix K0(1, 2);
  K0 << 1.0, 1.0;  // ρ(A - B K0) > α: the feasibility phase runs first
  const MinimaxGainResult r =
      minimax_gain({{A, B, Matrix::Identity(2, 2), Q}}, R, Matrix::Identity(2, 2), K0, o);
  EXPECT_GT(r.start_spectral_radius, alpha);
  EXPECT_GT(r.feasibility_evaluations, 0);
  EXPECT_NEAR(r.K(0, 0), l.K(0, 0), 1e-5 * l.K.cwiseAbs().maxCoeff());
  EXPECT_NEAR(r.K(0, 1), l.K(0, 1), 1e-5 * l.K.cwiseAbs().maxCoeff());
  EXPECT_LT(r.spectral_radii(0), alpha);
  EXPECT_THROW(scenario_cost({A, B, Matrix::Identity(2, 2), Q}, R, Q, K0, 1.5), InvalidArgument);
}

TEST(MinimaxGain, BadInputIsRefused) {
  EXPECT_THROW(minimax_gain({}, scalar(1.0), scalar(1.0), scalar(1.0)), InvalidArgument);
  Matrix B2 = Matrix::Ones(1, 2);
  EXPECT_THROW(
      minimax_gain({{scalar(1.0), B2, scalar(1.0), scalar(1.0)}}, scalar(1.0), scalar(1.0), scalar(1.0)),
      DimensionError);
  MinimaxGainOptions o;
  o.max_evaluations = 0;
  EXPECT_THROW(minimax_gain({scalar_plant(0.5, 1.0, 1.0)}, scalar(1.0), scalar(1.0), scalar(0.1), o),
               InvalidArgument);
  // No gain stabilizes a plant the input does not reach.
  EXPECT_THROW(minimax_gain({scalar_plant(1.5, 0.0, 1.0)}, scalar(1.0), scalar(1.0), scalar(1.0)),
               NoSolution);
}

}  // namespace
}  // namespace motobalance::design
