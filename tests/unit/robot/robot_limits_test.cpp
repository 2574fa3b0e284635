// The physical limits: the static limit against its formula from the raw parameters, the from-rest
// limit bracketed by two linear models solved exactly (ZOH discretization, no RK4), the bang-bang
// recovery below the limit and no recovery above it, random admissible inputs never beating the
// full push, the hold equilibrium, the step and the datasheet-motor robot file; and the same
// limits through the kit's power chain (current limit, rail sag), with friction and the dead start.
#include "motobalance/robot/robot_limits.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/lti/c2d.hpp"
#include "robot_test_support.hpp"
#include "support/oracle.hpp"

namespace motobalance::robot {
namespace {

using robot_test::boost_only;
using robot_test::driver_only;
using robot_test::kDeg;
using robot_test::kit;

const plant::Motorcycle& datasheet() {
  static const plant::Motorcycle m(
      *plant::load_robot_file(testing::kSourceDir + "/robots/kit-rev2-datasheet-motor.toml").robot);
  return m;
}

const FromRestLimit& kit_limit() {
  static const FromRestLimit l = from_rest_limit(kit());
  return l;
}

// asin(K_t V / (R_m g (m_r l_AB + m_w l_AC))) from the raw parameters.
double static_formula(const plant::RobotParameters& p) {
  return std::asin(p.K_t * p.V_max / p.R_m / (p.g * (p.m_r * p.l_AB + p.m_w * p.l_AC)));
}

TEST(StaticLimit, IsTheStallTorqueAgainstGravity) {
  EXPECT_NEAR(static_limit(kit()), static_formula(kit().parameters()), 1e-14);
  EXPECT_NEAR(static_limit(kit()) / kDeg, 7.31, 0.005);  // the "about 7.3°"
  // Half the voltage, half the stall torque.
  const plant::RobotParameters& p = kit().parameters();
  EXPECT_NEAR(std::sin(static_limit(kit(), 6.0)), 0.5 * std::sin(static_limit(kit())), 1e-14);
  // At the static limit the robot at rest and stalled is in equilibrium (eq. (2.6)).
  const RobotPlant plant(kit());
  const RobotState d = plant.derivative({static_limit(kit()), 0.0, 0.0, 0.0}, p.V_max);
  EXPECT_NEAR(d.theta_dot, 0.0, 1e-12);
  // A motor that holds the horizontal robot: π/2.
  EXPECT_EQ(static_limit(kit(), 1000.0), std::numbers::pi / 2);
  EXPECT_THROW(static_limit(kit(), 0.0), InvalidArgument);
  EXPECT_THROW(static_limit(kit(), std::nan("")), InvalidArgument);
}

// The linear model (2.14) with gravity g·c, solved exactly at the instants j·h under u = V_max
// (c2d ZOH), from rest at θ_0: does θ reach 0 before θ̇ comes back to >= 0?
bool linear_full_push_recovers(const plant::Motorcycle& m, double c, double theta0) {
  plant::RobotParameters p = m.parameters();
  p.g *= c;
  const plant::LinearMatrices lm = plant::Motorcycle(p).linearize();
  static constexpr double h = 1e-4;
  const lti::StateSpace d = lti::c2d(lti::ss(lm.A, lm.B, lm.C, lm.D), h);
  Eigen::Vector3d x(theta0, 0, 0);
  for (int j = 0; j < 100000; ++j) {
    x = d.A() * x + d.B() * p.V_max;
    if (x(0) <= 0) return true;
    if (x(1) >= 0) return false;
  }
  return false;
}

double linear_limit(const plant::Motorcycle& m, double c) {
  double lo = 0.0, hi = static_limit(m);
  while (hi - lo > 1e-5 * kDeg) {
    const double mid = 0.5 * (lo + hi);
    (linear_full_push_recovers(m, c, mid) ? lo : hi) = mid;
  }
  return lo;
}

// On (0, θ_s] sin θ lies between θ sin θ_s / θ_s and θ, and both linear models are cooperative
// like the nonlinear one: by the comparison argument the nonlinear limit lies between theirs.
void expect_bracketed(const plant::Motorcycle& m, const FromRestLimit& l) {
  const double ts = static_limit(m);
  const double below = linear_limit(m, 1.0), above = linear_limit(m, std::sin(ts) / ts);
  EXPECT_LT(below, above);
  EXPECT_LT(above - below, 0.03 * kDeg);  // the bracket is narrow: the test has teeth
  EXPECT_GE(l.upper, below - 1e-4 * kDeg);
  EXPECT_LE(l.theta0, above + 1e-4 * kDeg);
}

TEST(FromRestLimit, LiesBetweenTwoExactLinearBounds) {
  const FromRestLimit& l = kit_limit();
  EXPECT_GT(l.theta0, 0.0);
  EXPECT_LE(l.upper - l.theta0, 0.001 * kDeg);
  EXPECT_LT(l.upper, l.static_limit);
  EXPECT_EQ(l.static_limit, static_limit(kit()));
  expect_bracketed(kit(), l);
  EXPECT_NEAR(l.theta0 / kDeg, 6.856, 0.002);  // the number the docs quote
}

TEST(FromRestLimit, BangBangRecoversBelowAndNothingAbove) {
  const FromRestLimit& l = kit_limit();
  const Recovery& r = l.recovery;
  ASSERT_TRUE(r.recovers);
  EXPECT_NEAR(r.final_state.theta, 0.0, 1e-9);
  EXPECT_NEAR(r.final_state.theta_dot, 0.0, 1e-9);
  EXPECT_GT(r.switch_time, 1.0);
  EXPECT_GT(r.time, r.switch_time);
  EXPECT_LT(r.time, 2.0);
  // The wheel turns forward, at most at the switch, well below the no-load speed V_max / K_e.
  EXPECT_GT(r.final_state.omega, 0.0);
  EXPECT_GE(r.peak_wheel_speed, r.final_state.omega);
  EXPECT_LT(kit().parameters().K_e * r.peak_wheel_speed, kit().parameters().V_max);
  EXPECT_TRUE(r.holdable);
  EXPECT_DOUBLE_EQ(r.hold_voltage, kit().parameters().K_e * r.final_state.omega);
  // Holding: (0, 0, ω_f) under V = K_e ω_f is an equilibrium of eqs. (2.6), (2.12).
  const RobotState d = RobotPlant(kit()).derivative({0.0, 0.0, r.final_state.omega, 0.0}, r.hold_voltage);
  EXPECT_EQ(d.theta_dot, 0.0);
  EXPECT_NEAR(d.omega, 0.0, 1e-12);

  EXPECT_FALSE(bang_bang_recovery(RobotPlant(kit()), l.upper + 1e-3 * kDeg).recovers);
  EXPECT_FALSE(full_push_from_rest(RobotPlant(kit()), l.upper).reaches_upright);
  EXPECT_TRUE(full_push_from_rest(RobotPlant(kit()), l.theta0).reaches_upright);
  // Beyond the static limit even the first step leans further.
  const FullPush beyond = full_push_from_rest(RobotPlant(kit()), l.static_limit + 1e-3 * kDeg);
  EXPECT_FALSE(beyond.reaches_upright);
  EXPECT_LT(beyond.time, 1e-3);
}

// How many random inputs expect_no_input_beats_full_push tries, and what it checks.
struct RandomInputs {
  std::uint64_t seed;
  int runs, steps;
  bool check_rate;  // also θ̇ >= θ̇* at every step
};

// Random admissible inputs (piecewise constant for 1 to 101 ms, each piece +V or, at the run's
// random rate, uniform in [-V, V]) from rest at theta0, each run side by side with the full push +V
// (RK4 step h): θ stays > 0 and >= θ*(t) of the full push at every step. `closest` is lowered to the
// smallest θ any run met.
void expect_no_input_beats_full_push(const RobotPlant& plant, double V, double h, double theta0,
                                     const RandomInputs& r, double& closest) {
  std::mt19937_64 rng(r.seed);
  const auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (int run = 0; run < r.runs; ++run) {
    RobotState x{theta0, 0, 0, 0}, best{theta0, 0, 0, 0};
    const double dip = uniform();  // how often the input leaves +V
    double u = V, left = 0.0;
    for (int k = 0; k < r.steps && x.theta < 1.3; ++k) {
      if (left <= 0) {
        u = uniform() < dip ? V * (2 * uniform() - 1) : V;
        left = 1e-3 + 0.1 * uniform();
      }
      left -= h;
      plant.rk4_step(x, u, h);
      plant.rk4_step(best, V, h);
      ASSERT_GT(x.theta, 0.0) << "run " << run << " step " << k;
      ASSERT_GE(x.theta, best.theta - 1e-12) << "run " << run << " step " << k;
      if (r.check_rate) {
        ASSERT_GE(x.theta_dot, best.theta_dot - 1e-9) << "run " << run << " step " << k;
      }
      closest = std::min(closest, x.theta);
    }
  }
}

// Random admissible inputs (piecewise constant, many switches, mostly near +V_max) from just above
// the limit: θ never reaches 0, and θ(t) >= θ*(t) of the full push at every step (the comparison
// theorem the optimality rests on).
TEST(FromRestLimit, NoRandomInputBeatsTheFullPush) {
  const FromRestLimit& l = kit_limit();
  const RobotPlant plant(kit());
  const double V = kit().parameters().V_max, h = 1e-4, theta0 = l.upper + 0.002 * kDeg;
  double closest = 1e9;
  expect_no_input_beats_full_push(plant, V, h, theta0, {20240611, 60, 25000, true}, closest);
  // Some runs came close to upright: the inputs were not all hopeless.
  EXPECT_LT(closest, 5.5 * kDeg);
}

TEST(FromRestLimit, ConvergedInTheStep) {
  LimitOptions coarse, fine;
  coarse.resolution = fine.resolution = 1e-5 * kDeg;
  fine.step = 5e-5;
  const FromRestLimit c = from_rest_limit(kit(), coarse), f = from_rest_limit(kit(), fine);
  EXPECT_LE(c.upper - c.theta0, 1e-5 * kDeg);
  EXPECT_LT(std::abs(f.theta0 - c.theta0), 2e-5 * kDeg);
}

TEST(FromRestLimit, LowerVoltageLowerLimitAndBadOptions) {
  LimitOptions o;
  o.v_max = 6.0;
  const FromRestLimit half = from_rest_limit(kit(), o);
  EXPECT_LT(half.theta0, kit_limit().theta0);
  EXPECT_LT(half.upper, static_limit(kit(), 6.0));
  for (auto bad : {&LimitOptions::step, &LimitOptions::resolution, &LimitOptions::horizon}) {
    LimitOptions b;
    b.*bad = 0.0;
    EXPECT_THROW(from_rest_limit(kit(), b), InvalidArgument);
  }
  LimitOptions neg;
  neg.v_max = -1.0;
  EXPECT_THROW(from_rest_limit(kit(), neg), InvalidArgument);
  PlantOptions open;
  open.motor_connected = false;
  EXPECT_THROW(from_rest_limit(RobotPlant(kit(), open)), InvalidArgument);
  EXPECT_THROW(full_push_from_rest(RobotPlant(kit()), 0.0), InvalidArgument);
  EXPECT_THROW(full_push_from_rest(RobotPlant(kit()), 2.0), InvalidArgument);
}

// A capped search answers "is the limit below search_max?": one push when the robot recovers from
// the cap (then theta0 = upper = the cap, flagged), the same bracket as the whole search's lower end
// to the resolution when it does not, the whole search when the cap lies above the static limit;
// without the recovery the bracket is the same and the recovery is empty.
TEST(FromRestLimit, SearchMaxCapsTheSearch) {
  const FromRestLimit& full = kit_limit();
  LimitOptions below;
  below.search_max = 5.0 * kDeg;
  const FromRestLimit capped = from_rest_limit(kit(), below);
  EXPECT_TRUE(capped.capped);
  EXPECT_EQ(capped.evaluations, 1);
  EXPECT_EQ(capped.theta0, 5.0 * kDeg);
  EXPECT_EQ(capped.upper, 5.0 * kDeg);
  LimitOptions above_limit;
  above_limit.search_max = full.upper + 0.05 * kDeg;
  const FromRestLimit bisected = from_rest_limit(kit(), above_limit);
  EXPECT_FALSE(bisected.capped);
  EXPECT_LE(std::abs(bisected.theta0 - full.theta0), above_limit.resolution);
  EXPECT_LE(bisected.evaluations, full.evaluations);
  LimitOptions above_static;
  above_static.search_max = 1.0;
  above_static.recovery = false;
  const FromRestLimit whole = from_rest_limit(kit(), above_static);
  EXPECT_FALSE(whole.capped);
  EXPECT_EQ(whole.theta0, full.theta0);
  EXPECT_EQ(whole.upper, full.upper);
  EXPECT_FALSE(whole.recovery.recovers);
  LimitOptions bad;
  bad.search_max = -1.0;
  EXPECT_THROW(from_rest_limit(kit(), bad), InvalidArgument);
  bad.search_max = std::nan("");
  EXPECT_THROW(from_rest_limit(kit(), bad), InvalidArgument);
}

TEST(FromRestLimit, WheelFrictionCostsLeanAndRaisesTheHoldVoltage) {
  PlantOptions rough;
  rough.viscous_friction = 2e-6;
  const FromRestLimit f = from_rest_limit(RobotPlant(kit(), rough));
  EXPECT_LT(f.theta0, kit_limit().theta0);
  ASSERT_TRUE(f.recovery.recovers);
  const plant::RobotParameters& p = kit().parameters();
  const double w = f.recovery.final_state.omega;
  EXPECT_NEAR(f.recovery.hold_voltage, p.K_e * w + 2e-6 * w * p.R_m / p.K_t, 1e-12);
}

// The wheel motor's datasheet (thesis §1.3.3): 200 g cm stall torque, 1.85 A stall current,
// 7000 rpm no-load speed at 12 V.
TEST(DatasheetMotor, FitsTheDatasheetAndHasItsOwnLimits) {
  const plant::RobotParameters& p = datasheet().parameters();
  const double stall = 0.2 * 9.80665 * 0.01;  // N m
  // The file's constants have 8 digits.
  EXPECT_NEAR(p.R_m / (12.0 / 1.85), 1.0, 1e-7);
  EXPECT_NEAR(p.K_t / (stall / 1.85), 1.0, 1e-7);
  EXPECT_NEAR(p.K_e * 7000.0 * 2.0 * std::numbers::pi / 60.0 / 12.0, 1.0, 1e-7);
  EXPECT_NE(p.K_e, p.K_t);
  EXPECT_NEAR(datasheet().motor_torque(12.0, 0.0) / stall, 1.0, 2e-7);
  // Table 2.1's masses and geometry.
  const plant::RobotParameters& k = kit().parameters();
  EXPECT_EQ(p.m_r, k.m_r);
  EXPECT_EQ(p.I_w_C, k.I_w_C);
  EXPECT_EQ(p.l_AC, k.l_AC);

  EXPECT_NEAR(std::sin(static_limit(datasheet())) / (stall / (p.g * datasheet().B1())), 1.0, 2e-7);
  const FromRestLimit l = from_rest_limit(datasheet());
  expect_bracketed(datasheet(), l);
  EXPECT_LT(l.upper, static_limit(datasheet()));
  ASSERT_TRUE(l.recovery.recovers);
  EXPECT_TRUE(l.recovery.holdable);
}

// ---- The same limits through the kit's power chain (docs/robot-simulation.md, "Power chain").

// The kit's chain with a boost converter that never limits: only the driver's current limit acts.
PlantOptions current_limited(double limit, double coulomb = 0.0) {
  PlantOptions o = driver_only(limit);
  o.coulomb_friction = coulomb;
  return o;
}

// The current limit: with the torque capped at K_t · 1 A and K_t · 0.5 A the static limit is
// asin(K_t I_lim / (g B_1)), about 3.9° and 2.0°.
TEST(PowerChainLimits, CurrentLimitCapsTheStallTorque) {
  const plant::RobotParameters& p = kit().parameters();
  const double gb = p.g * (p.m_r * p.l_AB + p.m_w * p.l_AC);
  for (const auto& [limit, deg] : {std::pair{1.0, 3.94}, std::pair{0.5, 1.97}}) {
    const RobotPlant plant(kit(), current_limited(limit));
    EXPECT_NEAR(static_limit(plant, 12.0), std::asin(p.K_t * limit / gb), 1e-14) << limit;
    EXPECT_NEAR(static_limit(plant, 12.0) / kDeg, deg, 0.005) << limit;
    // Friction at ω = 0 is 0 for the smooth model: the static limit does not move with it.
    EXPECT_EQ(static_limit(RobotPlant(kit(), current_limited(limit, 3e-3)), 12.0), static_limit(plant, 12.0));
  }
  // A limit above the stall current (1.85 A) changes nothing.
  EXPECT_NEAR(static_limit(RobotPlant(kit(), current_limited(5.0)), 12.0), static_limit(kit()), 1e-15);
  // Without a chain the plant overload is the formula of before.
  EXPECT_EQ(static_limit(RobotPlant(kit()), 12.0), static_limit(kit()));
}

// The rail sagged to the boost converter's power: at stall V_m² / R_m = P_avail.
TEST(PowerChainLimits, RailSagLowersTheStallTorqueToItsClosedForm) {
  const RobotPlant plant(kit(), boost_only());
  const plant::RobotParameters& p = kit().parameters();
  const double Vm = std::sqrt(p.R_m * 0.8 * (3.6 - 0.1) * 1.0);  // 4.26 V of the 12 V
  EXPECT_NEAR(std::sin(static_limit(plant, 12.0)), p.K_t * Vm / p.R_m / (p.g * kit().B1()), 1e-14);
  // A command below the sag point is not affected.
  EXPECT_NEAR(static_limit(plant, 3.0), static_limit(kit(), 3.0), 1e-15);
  const FromRestLimit l = from_rest_limit(plant);
  EXPECT_LT(l.theta0, l.static_limit);
  EXPECT_LT(l.static_limit, static_limit(kit()));
  ASSERT_TRUE(l.recovery.recovers);
}

const FromRestLimit& limited(double limit, double coulomb = 0.0, double dead = 0.0) {
  static std::map<std::tuple<double, double, double>, FromRestLimit> cache;
  const auto key = std::make_tuple(limit, coulomb, dead);
  auto it = cache.find(key);
  if (it == cache.end()) {
    LimitOptions o;
    o.dead_time = dead;
    it = cache.emplace(key, from_rest_limit(RobotPlant(kit(), current_limited(limit, coulomb)), o)).first;
  }
  return it->second;
}

TEST(PowerChainLimits, FromRestBelowTheStaticLimitAndRecoveredByTheBangBang) {
  for (double limit : {1.0, 0.5}) {
    const FromRestLimit& l = limited(limit);
    EXPECT_FALSE(l.upper_bound);
    EXPECT_GT(l.theta0, 0.5 * l.static_limit) << limit;
    // At the current limit the torque holds until the back-EMF lowers the current: the from-rest
    // limit comes within the bisection's resolution of the static one.
    EXPECT_LE(l.upper, l.static_limit) << limit;
    EXPECT_LT(l.theta0, l.static_limit) << limit;
    EXPECT_GT(l.theta0, l.static_limit - 0.01 * kDeg) << limit;
    EXPECT_LT(l.theta0, kit_limit().theta0) << limit;
    ASSERT_TRUE(l.recovery.recovers) << limit;
    EXPECT_NEAR(l.recovery.final_state.theta, 0.0, 1e-9);
    EXPECT_NEAR(l.recovery.final_state.theta_dot, 0.0, 1e-9);
    EXPECT_TRUE(l.recovery.holdable);
    const RobotPlant plant(kit(), current_limited(limit));
    EXPECT_FALSE(full_push_from_rest(plant, l.upper).reaches_upright);
    EXPECT_FALSE(bang_bang_recovery(plant, l.upper + 1e-3 * kDeg).recovers);
  }
  EXPECT_LT(limited(0.5).theta0, limited(1.0).theta0);
}

// Random admissible inputs through the current clamp from just above its limit: none reaches θ = 0
// and each stays above the full push (the comparison theorem with the clamped torque).
TEST(PowerChainLimits, NoRandomInputBeatsTheClampedFullPush) {
  const FromRestLimit& l = limited(1.0);
  const RobotPlant plant(kit(), current_limited(1.0));
  const double V = 12.0, h = 1e-4, theta0 = l.upper + 0.002 * kDeg;
  double closest = 1e9;
  expect_no_input_beats_full_push(plant, V, h, theta0, {7, 30, 20000, false}, closest);
}

// Friction: each 1 mN m of Coulomb friction costs about 0.2° of from-rest limit.
TEST(PowerChainLimits, CoulombFrictionLowersTheFromRestLimit) {
  const double f0 = limited(1.0).theta0, f1 = limited(1.0, 1e-3).theta0, f3 = limited(1.0, 3e-3).theta0;
  EXPECT_LT(f1, f0);
  EXPECT_LT(f3, f1);
  for (double slope : {(f0 - f1) / kDeg, (f0 - f3) / 3.0 / kDeg}) {
    EXPECT_GT(slope, 0.1);   // ° per mN m
    EXPECT_LT(slope, 0.35);  // ° per mN m
  }
  // The frictionless plant of the ideal profile too.
  PlantOptions rough;
  rough.coulomb_friction = 1e-3;
  const double slope = (kit_limit().theta0 - from_rest_limit(RobotPlant(kit(), rough)).theta0) / kDeg;
  EXPECT_GT(slope, 0.1);
  EXPECT_LT(slope, 0.35);
}

// The runs' start: 0 V for the first computation delay (2.4 ms) costs lean, the more the longer.
TEST(PowerChainLimits, DeadStartLowersTheFromRestLimit) {
  const FromRestLimit &now = limited(1.0), &late = limited(1.0, 0.0, 0.0024),
                      &later = limited(1.0, 0.0, 0.01);
  EXPECT_LT(late.theta0, now.theta0);
  EXPECT_LT(later.theta0, late.theta0);
  EXPECT_GT(late.theta0, now.theta0 - 0.3 * kDeg);
  // The recovery from the dead-start limit: 0 V until 2.4 ms, then the bang-bang, ending upright.
  ASSERT_TRUE(late.recovery.recovers);
  EXPECT_GT(late.recovery.switch_time, 0.0024);
  EXPECT_NEAR(late.recovery.final_state.theta, 0.0, 1e-9);
  EXPECT_NEAR(late.recovery.final_state.theta_dot, 0.0, 1e-9);
  // Independently: 0 V for 2.4 ms by small RK4 steps, then the full push from that state, misses
  // upright from just above the limit and reaches it from the limit.
  const RobotPlant plant(kit(), current_limited(1.0));
  const auto push = [&](double theta0) {
    RobotState x{theta0, 0, 0, 0};
    plant.advance(x, 0.0, 0.0024, 240);
    for (int k = 0; k < 30000; ++k) {
      plant.rk4_step(x, 12.0, 1e-4);
      if (x.theta <= 0) return true;
      if (x.theta_dot >= 0 && plant.derivative(x, 12.0).theta_dot >= 0) return false;
    }
    return false;
  };
  EXPECT_TRUE(push(late.theta0 - 2e-4 * kDeg));
  EXPECT_FALSE(push(late.upper + 2e-4 * kDeg));
  // Without the chain as well; and bad dead times.
  LimitOptions o;
  o.dead_time = 0.0024;
  EXPECT_LT(from_rest_limit(kit(), o).theta0, kit_limit().theta0);
  o.dead_time = -1.0;
  EXPECT_THROW(from_rest_limit(kit(), o), InvalidArgument);
}

// A shutdown driver: the full push is not known to be best; the limiting driver's value is computed
// and flagged as an upper bound.
TEST(PowerChainLimits, ShutdownDriverGivesAnUpperBound) {
  PlantOptions o = current_limited(1.0);
  o.power.driver_overcurrent = plant::DriverOvercurrent::kShutdown;
  const FromRestLimit l = from_rest_limit(RobotPlant(kit(), o));
  EXPECT_TRUE(l.upper_bound);
  EXPECT_EQ(l.theta0, limited(1.0).theta0);
  EXPECT_EQ(static_limit(RobotPlant(kit(), o), 12.0), limited(1.0).static_limit);
}

}  // namespace
}  // namespace motobalance::robot
