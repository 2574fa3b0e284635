// Ziegler-Nichols: Table 3.2, exact ultimate gains of textbook plants, and what the exact
// computation says about the thesis's Ku = -7760, Pu = 0.07 s.
#include "motobalance/design/ziegler_nichols.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "motobalance/core/error.hpp"
#include "support/polynomial.hpp"
#include "thesis_plant.hpp"

namespace motobalance::design {
namespace {

using lti::Polynomial;
constexpr double kInf = std::numeric_limits<double>::infinity();

using motobalance::testing::poly;

TEST(ZieglerNichols, Table32Rules) {
  const double Ku = -10.0, Pu = 2.0;
  const auto p = ziegler_nichols_gains(ZieglerNicholsRule::kP, Ku, Pu);
  EXPECT_DOUBLE_EQ(p.Kp, -5.0);
  EXPECT_FALSE(p.Ti.has_value());
  EXPECT_FALSE(p.Td.has_value());
  EXPECT_EQ(p.Ki, 0.0);
  EXPECT_EQ(p.Kd, 0.0);
  const auto pi = ziegler_nichols_gains(ZieglerNicholsRule::kPI, Ku, Pu);
  EXPECT_DOUBLE_EQ(pi.Kp, -4.5);
  EXPECT_DOUBLE_EQ(*pi.Ti, 2.0 / 1.2);
  EXPECT_DOUBLE_EQ(pi.Ki, -4.5 * 1.2 / 2.0);
  EXPECT_EQ(pi.Kd, 0.0);
  const auto pd = ziegler_nichols_gains(ZieglerNicholsRule::kPD, Ku, Pu);
  EXPECT_DOUBLE_EQ(pd.Kp, -8.0);
  EXPECT_DOUBLE_EQ(*pd.Td, 0.25);
  EXPECT_DOUBLE_EQ(pd.Kd, -2.0);
  EXPECT_EQ(pd.Ki, 0.0);
  const auto pid = ziegler_nichols_gains(ZieglerNicholsRule::kPID, Ku, Pu);
  EXPECT_DOUBLE_EQ(pid.Kp, -6.0);
  EXPECT_DOUBLE_EQ(*pid.Ti, 1.0);
  EXPECT_DOUBLE_EQ(*pid.Td, 0.25);
  EXPECT_DOUBLE_EQ(pid.Ki, -6.0);
  EXPECT_DOUBLE_EQ(pid.Kd, -1.5);
  EXPECT_DOUBLE_EQ(pid.pid().Ki, -6.0);
  EXPECT_THROW(ziegler_nichols_gains(ZieglerNicholsRule::kP, 0.0, 1.0), InvalidArgument);
  EXPECT_THROW(ziegler_nichols_gains(ZieglerNicholsRule::kP, 1.0, 0.0), InvalidArgument);
}

TEST(ZieglerNichols, TripleLagClassicCase) {
  // 1 / (s + 1)^3: (s + 1)^3 + K has roots +- j sqrt(3) at K = 8; K = -1 puts a root at 0.
  const auto G = lti::tf(poly({1.0}), poly({1.0, 3.0, 3.0, 1.0}));
  const ZieglerNicholsResult r = ziegler_nichols(G);
  ASSERT_TRUE(r.Ku && r.Pu);
  EXPECT_NEAR(*r.Ku, 8.0, 1e-12);
  EXPECT_NEAR(*r.Pu, 2.0 * std::numbers::pi / std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(r.premise_holds);
  ASSERT_EQ(r.crossings.size(), 2u);
  EXPECT_NEAR(r.crossings[0].gain, -1.0, 1e-12);
  EXPECT_EQ(r.crossings[0].frequency, 0.0);
  EXPECT_EQ(r.crossings[0].direction, CrossingDirection::kLeavesRhp);
  EXPECT_EQ(r.crossings[1].direction, CrossingDirection::kEntersRhp);
  ASSERT_EQ(r.stabilizing.size(), 1u);
  EXPECT_NEAR(r.stabilizing[0].lower, -1.0, 1e-12);
  EXPECT_NEAR(r.stabilizing[0].upper, 8.0, 1e-12);
  EXPECT_NEAR(*r.boundary_oscillation_period, *r.Pu, 1e-9);
}

TEST(ZieglerNichols, IntegratorPlant) {
  // 1 / (s (s + 1)(s + 2)): ultimate gain 6 at w = sqrt(2); K = 0 itself is a crossing.
  const auto G = lti::tf(poly({1.0}), poly({1.0, 3.0, 2.0, 0.0}));
  const ZieglerNicholsResult r = ziegler_nichols(G, GainSign::kPositive);
  ASSERT_TRUE(r.Ku && r.Pu);
  EXPECT_NEAR(*r.Ku, 6.0, 1e-12);
  EXPECT_NEAR(*r.Pu, 2.0 * std::numbers::pi / std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(r.premise_holds);
  ASSERT_EQ(r.stabilizing.size(), 1u);
  EXPECT_NEAR(r.stabilizing[0].lower, 0.0, 1e-14);
  EXPECT_NEAR(r.stabilizing[0].upper, 6.0, 1e-12);
}

TEST(ZieglerNichols, BiproperPlantHasARootThroughInfinity) {
  // (s - 1) / (s + 2): the root (K - 2) / (1 + K) is stable for -1 < K < 2; at K = -1 it
  // leaves through infinity, at K = 2 through s = 0.
  const auto G = lti::tf(poly({1.0, -1.0}), poly({1.0, 2.0}));
  const auto iv = stabilizing_gains(G);
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_NEAR(iv[0].lower, -1.0, 1e-14);
  EXPECT_NEAR(iv[0].upper, 2.0, 1e-14);
}

TEST(ZieglerNichols, ThesisPlantHasNoUltimateCycle) {
  const lti::StateSpace sys = testing::thesis_plant_ss();
  const ZieglerNicholsResult r = ziegler_nichols(sys);  // kAuto: negative gains
  // The only crossing: s = 0 at K = -den(0)/num(0) = -1/G(0), with G(0) = -C A^{-1} B.
  const double g0 = -(sys.C() * sys.A().fullPivLu().solve(sys.B()))(0, 0);
  ASSERT_EQ(r.crossings.size(), 1u);
  EXPECT_EQ(r.crossings[0].frequency, 0.0);
  EXPECT_NEAR(r.crossings[0].gain, -1.0 / g0, 1e-9);
  // Raising K through it moves the root into the RHP; making K more negative stabilizes.
  EXPECT_EQ(r.crossings[0].direction, CrossingDirection::kEntersRhp);
  ASSERT_TRUE(r.Ku.has_value());
  EXPECT_NEAR(*r.Ku, -7762.116159282941, 1e-6);  // GNU Octave 7.3: -a(end)/b(end)
  EXPECT_NEAR(*r.Ku, -7760.0, 5.0);              // thesis §3.1.2.1, printed to 3 digits
  EXPECT_FALSE(r.Pu.has_value());                // no oscillation at the boundary
  EXPECT_FALSE(r.premise_holds);                 // unstable for every K in (Ku, 0]
  ASSERT_EQ(r.stabilizing.size(), 1u);
  EXPECT_EQ(r.stabilizing[0].lower, -kInf);
  EXPECT_NEAR(r.stabilizing[0].upper, *r.Ku, 1e-9);
  EXPECT_NE(r.reason.find("no ultimate period"), std::string::npos);
  // At Ku: poles 0 and -0.3335 +- 88.588i (GNU Octave 7.3: roots(a + Ku [0 0 b])); the thesis's
  // Pu = 0.07 s is that damped pair's period 2 pi / 88.588.
  ASSERT_EQ(r.boundary_poles.size(), 3);
  EXPECT_NEAR(std::abs(r.boundary_poles(0)), 0.0, 1e-9);
  EXPECT_NEAR(r.boundary_poles(1).real(), -0.3335, 1e-9);
  EXPECT_NEAR(r.boundary_poles(1).imag(), 88.5883212775594, 1e-8);
  ASSERT_TRUE(r.boundary_oscillation_period.has_value());
  EXPECT_NEAR(*r.boundary_oscillation_period, 2.0 * std::numbers::pi / 88.5883212775594, 1e-11);
  EXPECT_NEAR(*r.boundary_oscillation_period, 0.07, 0.001);
  // No positive gain reaches the axis at all.
  const ZieglerNicholsResult pos = ziegler_nichols(sys, GainSign::kPositive);
  EXPECT_FALSE(pos.Ku.has_value());
  EXPECT_FALSE(pos.Pu.has_value());
  EXPECT_FALSE(pos.reason.empty());
}

TEST(ZieglerNichols, ThesisGainsFromTable32) {
  // Table 3.2 with the exact Ku and the damped period reproduces the printed gains within their
  // rounding: PID -4657, -130000, -41.3; PD -6209, -55.1 (§3.1.2.1-2).
  const ZieglerNicholsResult r = ziegler_nichols(testing::thesis_plant());
  const double P = *r.boundary_oscillation_period;
  const auto pid = ziegler_nichols_gains(ZieglerNicholsRule::kPID, *r.Ku, P);
  EXPECT_NEAR(pid.Kp, -4657.0, 0.5);
  EXPECT_NEAR(pid.Kd, -41.3, 0.05);
  EXPECT_NEAR(pid.Ki, -130000.0, 5000.0);  // -131328: printed to two digits
  EXPECT_DOUBLE_EQ(pid.Ki, 2.0 * pid.Kp / P);
  const auto pd = ziegler_nichols_gains(ZieglerNicholsRule::kPD, *r.Ku, P);
  EXPECT_NEAR(pd.Kp, -6209.0, 1.0);  // -6209.69, printed truncated
  EXPECT_NEAR(pd.Kd, -55.1, 0.05);
  // With Pu = 0.07 exactly, Kd would be -40.75, outside the printed -41.3: the thesis used the
  // measured 0.0709.. s, not the rounded 0.07.
  EXPECT_GT(std::abs(ziegler_nichols_gains(ZieglerNicholsRule::kPID, *r.Ku, 0.07).Kd - (-41.3)), 0.5);
}

TEST(ZieglerNichols, BadInput) {
  const auto Gd = lti::tf(poly({1.0}), poly({1.0, -0.5}), 0.01);
  EXPECT_THROW(ziegler_nichols(Gd), TimebaseError);
  EXPECT_THROW(axis_crossings(lti::tf(poly({0.0}), poly({1.0, 1.0}))), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::design
