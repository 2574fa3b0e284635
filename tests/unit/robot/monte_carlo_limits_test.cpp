// Each Monte Carlo robot's own from-rest limit and the bound it puts on any controller: the limit of
// an undisturbed robot is the nominal one, each robot's bracket is confirmed by full pushes of its own
// plant and lies below its closed-form static limit, the limits do not depend on the thread count,
// no robot counted beyond its limit stays up under an LQR while most of the others do, the counts
// add up, and limits of other robots are refused.
#include "motobalance/robot/monte_carlo_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "motobalance/core/error.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/robot/robot_plant.hpp"
#include "motobalance/robot/robot_sim.hpp"
#include "robot_test_support.hpp"

namespace motobalance::robot {
namespace {

using robot_test::kDeg;

RobotProfile kit_profile_100hz() { return kit_profile(plant::kit_hardware(), 12.0, 0.01); }

MonteCarloOptions robots(long n, double spread, double lean_deg) {
  MonteCarloOptions o;
  o.robots = n;
  o.spread = spread;
  o.theta0_max = lean_deg * kDeg;
  o.horizon = 5.0;
  o.threads = 2;
  return o;
}

// The kit's LQR (Q = diag(100, 1, 1e-4), R = 1), as the embedded law the robot runs.
embedded::StateFeedback<float, 3> kit_lqr() {
  const plant::LinearMatrices lm = plant::Motorcycle(plant::kit_rev2()).linearize();
  Matrix Q = Matrix::Zero(3, 3);
  Q.diagonal() << 100.0, 1.0, 1e-4;
  const Matrix K = design::lqr(lm.A, lm.B, Q, Matrix::Identity(1, 1)).K;
  embedded::StateFeedback<float, 3>::Params p{};
  for (int i = 0; i < 3; ++i) p.K[i] = static_cast<float>(K(0, i));
  p.v_max = 12.0f;
  return embedded::StateFeedback<float, 3>(p);
}

// With no spread every robot is the nominal one: its limit is that of the nominal plant under the
// profile, computed here from the profile's own numbers (1 A driver limit, the rail's duty steps,
// the 0.7 ms computation delay as the dead start) by the uncapped search, and below the static limit
// of the 1 A stall torque asin(K_t · 1 A / (g B_1)) = 3.939° (tests/unit/robot/robot_limits_test.cpp).
// The robots' search, capped at the leans drawn, bisects another interval: both brackets hold the
// limit, so they overlap and their lower ends agree to the resolution. Capped below the limit, each
// robot recovers from the cap after one push and has no lean beyond it.
TEST(MonteCarloLimits, WithoutSpreadEveryRobotHasTheNominalLimit) {
  const RobotProfile kit = kit_profile_100hz();
  LimitOptions lo;
  lo.v_max = kit.v_limit();
  lo.dead_time = plant::kit_hardware().timing.computation_delay;
  const FromRestLimit nominal = from_rest_limit(RobotPlant(robot_test::kit(), plant_options(kit)), lo);
  const MonteCarloLimits l = monte_carlo_limits(plant::kit_rev2(), kit, robots(6, 0.0, 3.93));
  ASSERT_EQ(l.beyond.size(), 6u);
  ASSERT_GT(nominal.upper, 3.9 * kDeg);  // the cap, 3.93°, lies above the limit
  ASSERT_LT(nominal.upper, 3.93 * kDeg);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_LE(std::abs(l.recovers[i] - nominal.theta0), lo.resolution) << i;
    EXPECT_LT(l.recovers[i], nominal.upper) << i;
    EXPECT_LT(nominal.theta0, l.beyond[i]) << i;
    EXPECT_EQ(l.recovers[i], l.recovers[0]) << i;
  }
  const MonteCarloLimits capped = monte_carlo_limits(plant::kit_rev2(), kit, robots(2, 0.0, 2.0));
  EXPECT_EQ(capped.recovers[1], 2.0 * kDeg);
  EXPECT_TRUE(std::isinf(capped.beyond[1]));
  EXPECT_EQ(monte_carlo_limit(plant::kit_rev2(), kit, robots(2, 0.0, 2.0), 1).evaluations, 1);
  const plant::RobotParameters& p = plant::kit_rev2();
  const double static_1a = std::asin(p.K_t * 1.0 / (p.g * robot_test::kit().B1()));
  EXPECT_LT(nominal.upper, static_1a);
  EXPECT_GT(nominal.theta0, 3.0 * kDeg);  // the dead start costs a fraction of a degree, not more
  EXPECT_FALSE(l.upper_bound);            // the kit's driver limits its current, it does not shut down
  EXPECT_EQ(l.dead_time, lo.dead_time);
  EXPECT_EQ(l.v_max, lo.v_max);
}

// Each robot's bracket, checked on its own plant by the full push (the best input from rest): it
// recovers from recovers[i] and not from beyond[i], 0.001° apart, and beyond[i] is below that
// robot's own static limit of the 1 A stall torque, computed from its drawn parameters.
TEST(MonteCarloLimits, EachRobotsBracketIsItsOwn) {
  const RobotProfile kit = kit_profile_100hz();
  const MonteCarloOptions o = robots(12, 0.4, 3.9);
  const MonteCarloLimits l = monte_carlo_limits(plant::kit_rev2(), kit, o);
  const LimitOptions lo = monte_carlo_limit_options(kit);
  double lowest = 1.0, highest = 0.0;
  int capped = 0;
  for (size_t i = 0; i < 12; ++i) {
    const MonteCarloDraw d = monte_carlo_draw(plant::kit_rev2(), o, i);
    const plant::Motorcycle m(d.parameters);
    const RobotPlant plant(m, plant_options(kit));
    EXPECT_TRUE(full_push_from_rest(plant, l.recovers[i], lo).reaches_upright) << i;
    const double static_1a = std::asin(d.parameters.K_t * 1.0 / (d.parameters.g * m.B1()));
    if (std::isinf(l.beyond[i])) {  // recovers from the largest lean drawn: nothing beyond
      ++capped;
      EXPECT_EQ(l.recovers[i], o.theta0_max) << i;
      EXPECT_GT(static_1a, o.theta0_max) << i;
      continue;
    }
    EXPECT_FALSE(full_push_from_rest(plant, l.beyond[i], lo).reaches_upright) << i;
    EXPECT_LE(l.beyond[i] - l.recovers[i], lo.resolution) << i;
    EXPECT_LT(l.beyond[i], static_1a) << i;
    lowest = std::min(lowest, l.recovers[i]);
    highest = std::max(highest, l.recovers[i]);
  }
  // ±40 % moves the limit by far more than the bracket: the robots differ, some recover from 3.9°
  // and some do not.
  EXPECT_GT(capped, 0);
  EXPECT_LT(capped, 12);
  EXPECT_GT(highest - lowest, 0.2 * kDeg);
  // monte_carlo_limit is the same function, one robot at a time.
  EXPECT_EQ(monte_carlo_limit(plant::kit_rev2(), kit, o, 7).upper, l.beyond[7]);
}

// The limits depend on the plant, the voltage limit and the dead start, not on the sensors or the
// jitter.
TEST(MonteCarloLimits, SameLimitsComparesWhatTheLimitsDependOn) {
  const RobotProfile kit = kit_profile_100hz();
  RobotProfile other = kit;
  other.computation_jitter = 0.0;
  other.sensors.encoder_cpr = 2 * kit.sensors.encoder_cpr;
  EXPECT_TRUE(same_limits(kit, other));
  other = kit;
  other.computation_delay = 0.0;
  EXPECT_FALSE(same_limits(kit, other));
  other = kit;
  other.power.driver_current_limit = 0.8;
  EXPECT_FALSE(same_limits(kit, other));
  other = kit;
  other.coulomb_friction = 3e-3;
  EXPECT_FALSE(same_limits(kit, other));
  EXPECT_FALSE(same_limits(kit, ideal_profile(12.0, 0.01)));
}

TEST(MonteCarloLimits, AreTheSameOnAnyNumberOfThreads) {
  MonteCarloOptions one = robots(9, 0.3, 2.0), two = one;
  one.threads = 1;
  two.threads = 3;
  const MonteCarloLimits a = monte_carlo_limits(plant::kit_rev2(), kit_profile_100hz(), one);
  const MonteCarloLimits b = monte_carlo_limits(plant::kit_rev2(), kit_profile_100hz(), two);
  EXPECT_EQ(a.recovers, b.recovers);
  EXPECT_EQ(a.beyond, b.beyond);
}

// The bound's consequence, checked on the runs: under the kit profile at ±40 % with leans up to
// 3.9° (about the nominal ROA) no robot counted beyond its own limit stays up, and the counts and
// fractions are those of the runs. The test needs robots on both sides of their limits.
TEST(MonteCarloLimits, NoRobotBeyondItsLimitStaysUp) {
  const RobotProfile kit = kit_profile_100hz();
  MonteCarloOptions o = robots(48, 0.4, 3.9);
  o.limits = std::make_shared<const MonteCarloLimits>(monte_carlo_limits(plant::kit_rev2(), kit, o));
  const MonteCarloResult r = monte_carlo(plant::kit_rev2(), kit, kit_lqr(), o);
  ASSERT_TRUE(r.bound);
  const MonteCarloBound& b = *r.bound;
  long beyond = 0, within_up = 0, within_balanced = 0;
  for (size_t i = 0; i < r.runs.size(); ++i) {
    const MonteCarloRun& run = r.runs[i];
    EXPECT_EQ(run.beyond_limit, std::abs(run.theta0) >= o.limits->beyond[i]) << i;
    if (run.beyond_limit) {
      ++beyond;
      EXPECT_FALSE(stays_up(run.outcome)) << "robot " << i << " from " << run.theta0 / kDeg << "°, limit "
                                          << o.limits->beyond[i] / kDeg << "°";
    } else {
      within_up += stays_up(run.outcome) ? 1 : 0;
      within_balanced += run.outcome == RobotOutcome::kBalanced ? 1 : 0;
    }
  }
  EXPECT_GT(beyond, 0);
  EXPECT_EQ(b.beyond_limit, beyond);
  EXPECT_EQ(b.within_limit, 48 - beyond);
  EXPECT_EQ(b.up, within_up);
  EXPECT_EQ(b.balanced, within_balanced);
  EXPECT_GT(within_up, (48 - beyond) / 2);  // the LQR keeps most of the others up
  EXPECT_DOUBLE_EQ(b.fraction, static_cast<double>(48 - beyond) / 48.0);
  EXPECT_EQ(b.interval.low, wilson_interval(48 - beyond, 48).low);
  ASSERT_TRUE(b.up_fraction && b.up_interval);
  EXPECT_DOUBLE_EQ(*b.up_fraction, static_cast<double>(within_up) / static_cast<double>(48 - beyond));
  // No design beats the bound: the run's own fractions lie below it.
  EXPECT_LE(r.up_fraction, b.fraction);
  EXPECT_LE(r.balanced_fraction, b.fraction);
  // Without limits there is no bound.
  o.limits.reset();
  o.robots = 4;
  EXPECT_FALSE(monte_carlo(plant::kit_rev2(), kit, kit_lqr(), o).bound);
}

// Limits of other robots are refused with the reason: another seed, spread, fewer robots, leans
// beyond those searched, or a profile with another voltage limit or dead start.
TEST(MonteCarloLimits, LimitsOfOtherRobotsAreRefused) {
  const RobotProfile kit = kit_profile_100hz();
  MonteCarloOptions o = robots(4, 0.2, 2.0);
  o.horizon = 0.5;
  const auto limits = std::make_shared<const MonteCarloLimits>(monte_carlo_limits(plant::kit_rev2(), kit, o));
  const auto refused = [&](MonteCarloOptions bad, const RobotProfile& p, const char* what) {
    bad.limits = limits;
    try {
      (void)monte_carlo(plant::kit_rev2(), p, kit_lqr(), bad);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  MonteCarloOptions seed = o, spread = o, more = o;
  seed.seed = 2;
  spread.spread = 0.3;
  more.robots = 5;
  refused(seed, kit, "seed 1, not 2");
  refused(spread, kit, "spread 0.2, not 0.3");
  refused(more, kit, "4 robots, not 5");
  MonteCarloOptions wider = o;
  wider.theta0_max = 2.5 * kDeg;
  refused(wider, kit, "leans up to");
  refused(o, ideal_profile(12.0, 0.01), "dead start");
  o.limits = limits;
  EXPECT_NO_THROW((void)monte_carlo(plant::kit_rev2(), kit, kit_lqr(), o));
}

}  // namespace
}  // namespace motobalance::robot
