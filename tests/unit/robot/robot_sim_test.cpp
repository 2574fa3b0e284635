// The simulated robot: RK4 order, energy without motor, agreement with the linear sampled loop for
// small leans, the ideal profile as docs/contract.md ("Verdict") defines it, delay, actuator and sensor
// models, and the run's outcome and summary.
#include "motobalance/robot/robot_sim.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/lti/c2d.hpp"
#include "motobalance/robot/robot_batch.hpp"
#include "motobalance/sim/sampled_data.hpp"
#include "robot_test_support.hpp"

namespace motobalance::robot {
namespace {

using robot_test::kDeg;
using robot_test::kit;

// A test-local controller with the embedded interface: u = sat(-K y) in the scalar T.
template <class T>
struct SatFeedback {
  T K[3];
  T v_max;
  int resets = 0;
  T estimate[3] = {0, 0, 0};
  void reset(const T* x0) {
    ++resets;
    std::copy(x0, x0 + 3, estimate);
  }
  T step(const T* y) {
    const T u = -(K[0] * y[0] + K[1] * y[1] + K[2] * y[2]);
    return std::clamp(u, -v_max, v_max);
  }
};

// A controller that commands a constant voltage (open loop).
struct Constant {
  double u;
  void reset(const double*) {}
  double step(const double*) { return u; }
};

// An LQR of the kit's linearized model (continuous gain, run at 100 Hz).
Matrix kit_lqr() {
  const plant::LinearMatrices lm = kit().linearize();
  Matrix Q = Matrix::Zero(3, 3);
  Q.diagonal() << 100.0, 1.0, 1e-4;
  return design::lqr(lm.A, lm.B, Q, Matrix::Identity(1, 1)).K;
}

template <class T>
SatFeedback<T> lqr_controller() {
  const Matrix K = kit_lqr();
  return SatFeedback<T>{{static_cast<T>(K(0, 0)), static_cast<T>(K(0, 1)), static_cast<T>(K(0, 2))}, T(12)};
}

double distance(const RobotState& a, const RobotState& b) {
  return std::max({std::abs(a.theta - b.theta), std::abs(a.theta_dot - b.theta_dot),
                   std::abs(a.omega - b.omega), std::abs(a.phi - b.phi)});
}

TEST(RobotPlant, EqualsTheMotorcycleEquations) {
  const RobotPlant plant(kit());
  for (const auto& [th, thd, w, V] : std::vector<std::array<double, 4>>{
           {0.0, 0.0, 0.0, 0.0}, {0.3, -1.0, 40.0, 7.0}, {-1.2, 2.0, -300.0, -12.0}, {2.5, 0.1, 5.0, 1.0}}) {
    const Eigen::Vector3d ref = kit().dynamics(Eigen::Vector3d(th, thd, w), V);
    const RobotState d = plant.derivative(RobotState{th, thd, w, 0.0}, V);
    EXPECT_NEAR(d.theta, ref(0), 1e-12 * (1 + std::abs(ref(0))));
    EXPECT_NEAR(d.theta_dot, ref(1), 1e-12 * (1 + std::abs(ref(1))));
    EXPECT_NEAR(d.omega, ref(2), 1e-12 * (1 + std::abs(ref(2))));
    EXPECT_EQ(d.phi, w);
  }
}

TEST(RobotPlant, Rk4ErrorFallsSixteenfoldWhenTheStepHalves) {
  const RobotPlant plant(kit());
  const RobotState x0{10 * kDeg, 0.0, 0.0, 0.0};
  const auto run = [&](int steps) {
    RobotState x = x0;
    plant.advance(x, -6.0, 0.2, steps);
    return x;
  };
  const RobotState ref = run(20 * 256);
  const double e1 = distance(run(20), ref), e2 = distance(run(40), ref), e3 = distance(run(80), ref);
  EXPECT_NEAR(e1 / e2, 16.0, 1.5);
  EXPECT_NEAR(e2 / e3, 16.0, 1.5);
  EXPECT_GT(e1, 1e-9);  // not already at rounding level
}

TEST(RobotPlant, EnergyIsConservedWithTheMotorOpenCircuit) {
  // With T = 0: J θ̈ = g B_1 sin θ and ω̇ + θ̈ = 0 (J = A_1 - I_w). Multiplying the first by θ̇,
  // d/dt(J θ̇²/2 + g B_1 cos θ) = 0, and I_w (θ̇ + ω) (the wheel's absolute spin) is constant, so
  // E = J θ̇²/2 + I_w (θ̇ + ω)²/2 + g B_1 cos θ is conserved.
  const plant::RobotParameters& p = kit().parameters();
  const double J = kit().A1() - p.I_w_C, gB1 = p.g * kit().B1();
  const auto energy = [&](const RobotState& x) {
    return 0.5 * J * x.theta_dot * x.theta_dot + 0.5 * p.I_w_C * std::pow(x.theta_dot + x.omega, 2) +
           gB1 * std::cos(x.theta);
  };
  PlantOptions open;
  open.motor_connected = false;
  const RobotPlant plant(kit(), open);
  // From 20° with a spinning wheel: the body falls, swings through the bottom and comes back.
  RobotState x{20 * kDeg, 0.5, 30.0, 0.0};
  const double E0 = energy(x);
  double worst = 0, min_theta = x.theta, max_theta = x.theta;
  for (int i = 0; i < 200; ++i) {
    plant.advance(x, 5.0, 0.01, 100);  // the voltage does nothing: the motor is not connected
    worst = std::max(worst, std::abs(energy(x) - E0) / std::abs(E0));
    min_theta = std::min(min_theta, x.theta);
    max_theta = std::max(max_theta, x.theta);
  }
  EXPECT_GT(max_theta, std::numbers::pi);  // it went over the bottom: a full swing
  EXPECT_LT(worst, 1e-9);

  // Shorted (V = 0), the back-EMF brakes the wheel and the same energy is not conserved.
  const RobotPlant shorted(kit());
  RobotState y{20 * kDeg, 0.5, 30.0, 0.0};
  shorted.advance(y, 0.0, 0.5, 5000);
  EXPECT_GT(std::abs(energy(y) - E0) / std::abs(E0), 1e-3);
}

TEST(RobotPlant, RejectsBadFriction) {
  PlantOptions o;
  o.coulomb_smoothing = 0;
  EXPECT_THROW(RobotPlant(kit(), o), InvalidArgument);
  o = {};
  o.viscous_friction = -1;
  EXPECT_THROW(RobotPlant(kit(), o), InvalidArgument);
}

// The contract's ideal loop written out by hand: u_k = sat(-K x_k) in float from the exact state,
// held over [t_k, t_k + Ts), 20 RK4 steps per sample.
TEST(RobotSim, IdealProfileIsTheContractLoop) {
  const RobotProfile p = ideal_profile(12.0, 0.01);
  auto c = lqr_controller<float>();
  const RobotRun run = simulate_robot(kit(), p, c, Eigen::Vector3d(2 * kDeg, 0, 0), 2.0, 1);
  EXPECT_EQ(c.resets, 1);
  EXPECT_FLOAT_EQ(c.estimate[0], static_cast<float>(2 * kDeg));
  EXPECT_EQ(c.estimate[1], 0.0f);

  const RobotPlant plant(kit());
  RobotState x{2 * kDeg, 0, 0, 0};
  auto c2 = lqr_controller<float>();
  for (int k = 0; k < 200; ++k) {
    const float y[3] = {static_cast<float>(x.theta), static_cast<float>(x.theta_dot),
                        static_cast<float>(x.omega)};
    plant.advance(x, static_cast<double>(c2.step(y)), 0.01, 20);
  }
  EXPECT_EQ(run.summary.final_state.theta, x.theta);
  EXPECT_EQ(run.summary.final_state.omega, x.omega);
  // The 2 s settle window is the whole run here, which starts at 2°, outside the 1° band.
  EXPECT_EQ(run.summary.window_max_theta, 2 * kDeg);
  EXPECT_EQ(run.summary.outcome, RobotOutcome::kDrifting);
  EXPECT_DOUBLE_EQ(run.summary.duration, 2.0);
}

// With a delay d the previous command holds until t_k + d; the two pieces are integrated apart.
TEST(RobotSim, ComputationDelayHoldsThePreviousCommand) {
  for (const double d : {0.004, 0.01}) {
    RobotProfile p = ideal_profile(12.0, 0.01);
    p.computation_delay = d;
    auto c = lqr_controller<double>();
    const RobotRun run = simulate_robot<double>(kit(), p, c, Eigen::Vector3d(1 * kDeg, 0, 0), 0.5, 1);

    const RobotPlant plant(kit());
    RobotState x{1 * kDeg, 0, 0, 0};
    auto c2 = lqr_controller<double>();
    double u_prev = 0;
    const double h = 0.01 / 20;
    const int n1 = static_cast<int>(std::ceil(d / h - 1e-9));
    const int n2 = static_cast<int>(std::ceil((0.01 - d) / h - 1e-9));
    for (int k = 0; k < 50; ++k) {
      const double y[3] = {x.theta, x.theta_dot, x.omega};
      const double u = c2.step(y);
      plant.advance(x, u_prev, d, n1);
      if (n2 > 0) plant.advance(x, u, 0.01 - d, n2);
      u_prev = u;
    }
    EXPECT_NEAR(run.summary.final_state.theta, x.theta, 1e-15) << d;
    EXPECT_NEAR(run.summary.final_state.omega, x.omega, 1e-12) << d;
  }
}

// The jitter draws sample k's delay from a stream of its own (RobotProfile's documented key), in
// [delay, delay + jitter]: the loop equals one integrated here with those delays.
TEST(RobotSim, JitterDrawsEachSamplesDelayFromItsOwnStream) {
  const double d = 0.002, j = 0.004;
  const std::uint64_t seed = 7;
  RobotProfile p = ideal_profile(12.0, 0.01);
  p.computation_delay = d;
  p.computation_jitter = j;
  auto c = lqr_controller<double>();
  const RobotRun run = simulate_robot<double>(kit(), p, c, Eigen::Vector3d(1 * kDeg, 0, 0), 0.5, seed);

  const RobotPlant plant(kit());
  RobotState x{1 * kDeg, 0, 0, 0};
  auto c2 = lqr_controller<double>();
  RobotNoise stream(RobotNoise::mix(seed ^ 0xD1B54A32D192ED03ULL));
  double u_prev = 0, lo = 1, hi = 0;
  const double h = 0.01 / 20;
  for (int k = 0; k < 50; ++k) {
    const double dk = d + j * (stream.uniform() - 0x1.0p-53);
    lo = std::min(lo, dk);
    hi = std::max(hi, dk);
    const double y[3] = {x.theta, x.theta_dot, x.omega};
    const double u = c2.step(y);
    const int n1 = static_cast<int>(std::ceil(dk / h - 1e-9));
    const int n2 = static_cast<int>(std::ceil((0.01 - dk) / h - 1e-9));
    plant.advance(x, u_prev, dk, n1);
    if (n2 > 0) plant.advance(x, u, 0.01 - dk, n2);
    u_prev = u;
  }
  EXPECT_GE(lo, d);
  EXPECT_LT(hi, d + j);
  EXPECT_GT(hi - lo, 0.8 * j);  // 50 draws spread over the interval
  EXPECT_NEAR(run.summary.final_state.theta, x.theta, 1e-14);
  EXPECT_NEAR(run.summary.final_state.omega, x.omega, 1e-11);

  // Another seed gives other delays, so another run.
  auto c3 = lqr_controller<double>();
  const RobotRun other = simulate_robot<double>(kit(), p, c3, Eigen::Vector3d(1 * kDeg, 0, 0), 0.5, seed + 1);
  EXPECT_GT(std::abs(other.summary.final_state.omega - run.summary.final_state.omega), 1e-9);
  EXPECT_THROW(
      {
        RobotProfile bad = p;
        bad.computation_jitter = 0.0081;  // delay + jitter beyond ts
        validate(bad);
      },
      InvalidArgument);
}

// A push on the running loop changes θ̇ while the wheel keeps its speed in space: with the motor
// open-circuit nothing acts on the wheel, so θ̇ + ω (its speed in space) stays 0 through the push.
TEST(RobotSim, PushChangesTheBodysRateNotTheWheelsSpeedInSpace) {
  RobotProfile p = ideal_profile(12.0, 0.01);
  p.motor_connected = false;
  RobotRunOptions o;
  o.push_time = 0.1;
  o.push_rate = 5 * kDeg;
  o.record_trajectory = true;
  Constant zero{0.0};
  const RobotRun run = simulate_robot<double>(kit(), p, zero, Eigen::Vector3d(0, 0, 0), 0.2, 1, o);
  const RobotTrajectory& tr = *run.trajectory;
  for (size_t k = 0; k < tr.t.size(); ++k) {
    EXPECT_NEAR(tr.theta_dot[k] + tr.omega[k], 0.0, 1e-12) << tr.t[k];
    if (tr.t[k] < 0.1 - 1e-9) {
      EXPECT_EQ(tr.theta_dot[k], 0.0) << tr.t[k];  // upright equilibrium
    }
  }
  // One sample after the push θ̇ is the push plus what gravity added over 10 ms (θ stays tiny).
  const size_t k = 11;
  ASSERT_NEAR(tr.t[k], 0.11, 1e-12);
  EXPECT_NEAR(tr.theta_dot[k], 5 * kDeg, 0.05 * 5 * kDeg);
  EXPECT_GT(tr.theta_dot[k], 5 * kDeg);  // gravity speeds the fall up
  RobotRunOptions bad = o;
  bad.push_rate = std::nan("");
  EXPECT_THROW(simulate_robot<double>(kit(), p, zero, Eigen::Vector3d(0, 0, 0), 0.2, 1, bad),
               InvalidArgument);
}

// For small leans the nonlinear sampled loop is the linear one (ZOH model, u = -K x): the
// difference, relative to the response, comes from sin θ - θ ≈ -θ³/6 and scales as θ_0².
TEST(RobotSim, SmallLeansFollowTheLinearSampledLoop) {
  const Matrix K = kit_lqr();
  const plant::LinearMatrices lm = kit().linearize();
  const lti::StateSpace Pd =
      lti::c2d(lti::StateSpace(lm.A, lm.B, Matrix::Identity(3, 3), Matrix::Zero(3, 1)), 0.01);
  ASSERT_LT(sim::sampled_state_feedback(plant::full_state_model(lm), K, 0.01).spectral_radius, 1.0);
  const auto relative_difference = [&](double theta0) {
    auto c = lqr_controller<double>();
    RobotRunOptions o;
    o.record_trajectory = true;
    const RobotRun run = simulate_robot<double>(kit(), ideal_profile(12.0, 0.01, 40), c,
                                                Eigen::Vector3d(theta0, 0, 0), 2.0, 1, o);
    Eigen::Vector3d x(theta0, 0, 0);
    double diff = 0, scale = 0;
    for (size_t k = 0; k < run.trajectory->t.size(); ++k) {
      diff = std::max(diff, std::abs(run.trajectory->theta[k] - x(0)));
      scale = std::max(scale, std::abs(x(0)));
      const double u = -(K * x)(0);
      EXPECT_LT(std::abs(u), 12.0);  // linear: never saturated
      x = Pd.A() * x + Pd.B() * u;
    }
    return diff / scale;
  };
  const double small = relative_difference(0.1 * kDeg), larger = relative_difference(0.3 * kDeg);
  EXPECT_LT(small, 1e-5);
  EXPECT_NEAR(larger / small, 9.0, 0.5);
}

TEST(RobotSim, OutcomesAndSummary) {
  RobotRunOptions o;
  // Nothing holds it: it falls, and the fall is timed within the step.
  Constant zero{0.0};
  const RobotRun fell =
      simulate_robot<double>(kit(), ideal_profile(12, 0.01), zero, {2 * kDeg, 0, 0}, 5, 1, o);
  EXPECT_EQ(fell.summary.outcome, RobotOutcome::kFell);
  ASSERT_TRUE(fell.summary.fell_at.has_value());
  EXPECT_GT(*fell.summary.fell_at, 0.2);
  EXPECT_LT(*fell.summary.fell_at, 1.0);
  EXPECT_DOUBLE_EQ(fell.summary.max_abs_theta, o.fall_angle);
  EXPECT_EQ(fell.summary.peak_voltage, 0.0);

  // A constant command beyond the limit: saturated all the time.
  Constant push{-20.0};
  const RobotRun sat = simulate_robot<double>(kit(), ideal_profile(12, 0.01), push, {0.5 * kDeg, 0, 0}, 5, 1);
  EXPECT_EQ(sat.summary.outcome, RobotOutcome::kFell);
  EXPECT_EQ(sat.summary.peak_voltage, 12.0);
  EXPECT_NEAR(sat.summary.rms_voltage, 12.0, 1e-12);
  EXPECT_NEAR(sat.summary.saturated_fraction, 1.0, 1e-12);
  EXPECT_GE(sat.summary.peak_wheel_speed, std::abs(sat.summary.final_state.omega));
  // A fraction of the run, whatever the rounding of the summed step lengths against the duration
  // (the fall cuts the last step): never above 1 (verdict.json's from_2deg.saturated_fraction).
  for (int i = 1; i <= 60; ++i) {
    const RobotRun r =
        simulate_robot<double>(kit(), ideal_profile(12, 0.01), push, {0.1 * i * kDeg, 0, 0}, 5, 1);
    ASSERT_EQ(r.summary.outcome, RobotOutcome::kFell) << i;
    EXPECT_LE(r.summary.saturated_fraction, 1.0)
        << i << ": " << fmt::format("{:.17g}", r.summary.saturated_fraction);
    EXPECT_NEAR(r.summary.saturated_fraction, 1.0, 1e-12) << i;
  }

  // LQR from 2°: balanced; on a horizon too short to settle: drifting.
  auto c = lqr_controller<float>();
  const RobotRun ok = simulate_robot(kit(), ideal_profile(12, 0.01), c, {2 * kDeg, 0, 0}, 10, 1);
  EXPECT_EQ(ok.summary.outcome, RobotOutcome::kBalanced);
  EXPECT_FALSE(ok.summary.fell_at.has_value());
  EXPECT_NEAR(ok.summary.max_abs_theta, 2 * kDeg, 1e-12);  // it never leans further than it started
  EXPECT_GT(ok.summary.rms_voltage, 0.0);
  EXPECT_LE(ok.summary.rms_voltage, ok.summary.peak_voltage);
  const RobotRun shortrun = simulate_robot(kit(), ideal_profile(12, 0.01), c, {2 * kDeg, 0, 0}, 0.05, 1);
  EXPECT_EQ(shortrun.summary.outcome, RobotOutcome::kDrifting);
  EXPECT_STREQ(to_string(shortrun.summary.outcome), "drifting");
}

// The outcome is decided over the settle window, not at the last instant: LQR from 2° has
// settled at t = 2.5 s, but over [0.5 s, 2.5 s] it was still on its way (the last-instant rule
// said balanced). The window's amplitude is the max over its samples: with one RK4 step per
// sample those are the recorded samples after the window's start and the final state.
TEST(RobotSim, TheOutcomeIsDecidedOverTheSettleWindow) {
  auto c = lqr_controller<float>();
  RobotRunOptions o;
  o.record_trajectory = true;
  const RobotProfile p = ideal_profile(12, 0.01, 1);
  const RobotRun run = simulate_robot(kit(), p, c, {2 * kDeg, 0, 0}, 2.5, 1, o);
  const RobotState& end = run.summary.final_state;
  ASSERT_LT(std::abs(end.theta), o.settled_angle);  // settled at the last instant
  ASSERT_LT(std::abs(end.theta_dot), o.settled_rate);
  EXPECT_NE(run.summary.outcome, RobotOutcome::kBalanced);
  const RobotTrajectory& tr = *run.trajectory;
  ASSERT_EQ(tr.t.size(), 250u);
  double th = std::abs(end.theta), rate = std::abs(end.theta_dot);
  for (size_t k = 51; k < tr.t.size(); ++k) {  // the window's samples: t_51 = 0.51 s ... t_250 = 2.5 s
    th = std::max(th, std::abs(tr.theta[k]));
    rate = std::max(rate, std::abs(tr.theta_dot[k]));
  }
  EXPECT_EQ(run.summary.window_max_theta, th);
  EXPECT_EQ(run.summary.window_max_theta_dot, rate);
  EXPECT_GE(th, o.settled_angle);
  EXPECT_EQ(run.summary.outcome, th < o.upright_angle ? RobotOutcome::kLimitCycle : RobotOutcome::kDrifting);
  // A window of the last 0.1 s: settled there, balanced.
  RobotRunOptions last = o;
  last.settle_window = 0.1;
  auto c2 = lqr_controller<float>();
  EXPECT_EQ(simulate_robot(kit(), p, c2, {2 * kDeg, 0, 0}, 2.5, 1, last).summary.outcome,
            RobotOutcome::kBalanced);
  // A window longer than the run is the whole run, from x0: max |θ| is the initial 2°.
  RobotRunOptions whole = o;
  whole.settle_window = 100.0;
  whole.upright_angle = 3 * kDeg;
  auto c3 = lqr_controller<float>();
  const RobotRun w = simulate_robot(kit(), p, c3, {2 * kDeg, 0, 0}, 2.5, 1, whole);
  EXPECT_EQ(w.summary.window_max_theta, 2 * kDeg);
  EXPECT_EQ(w.summary.window_max_theta, w.summary.max_abs_theta);
  EXPECT_EQ(w.summary.outcome, RobotOutcome::kLimitCycle);  // within 3° all along, never settled
  EXPECT_STREQ(to_string(RobotOutcome::kLimitCycle), "limit_cycle");
}

// stop_unbalanced ends a run at the first step of the window outside the settled thresholds:
// the same run up to there, then drifting (not balanced); a balanced run is not touched.
TEST(RobotSim, StopUnbalancedEndsARunThatCanNoLongerBeBalanced) {
  RobotRunOptions full, stop;
  stop.stop_unbalanced = true;
  const RobotProfile p = ideal_profile(12, 0.01);
  // The run from 2° without and with stop_unbalanced, each with a controller of its own.
  const auto both = [&](double horizon) {
    auto c1 = lqr_controller<float>();
    auto c2 = lqr_controller<float>();
    return std::pair{simulate_robot(kit(), p, c1, {2 * kDeg, 0, 0}, horizon, 1, full),
                     simulate_robot(kit(), p, c2, {2 * kDeg, 0, 0}, horizon, 1, stop)};
  };
  // 2.5 s from 2°: still on its way at the window's start (0.5 s).
  const auto [a, b] = both(2.5);
  ASSERT_NE(a.summary.outcome, RobotOutcome::kBalanced);
  EXPECT_EQ(b.summary.outcome, RobotOutcome::kDrifting);
  EXPECT_NEAR(b.summary.duration, 0.51, 1e-12);  // the first sample of the window, [0.5 s, 0.51 s]
  EXPECT_GE(b.summary.window_max_theta, stop.settled_angle);
  // 10 s: balanced either way, the same summary.
  const auto [x, y] = both(10);
  ASSERT_EQ(x.summary.outcome, RobotOutcome::kBalanced);
  EXPECT_EQ(y.summary.outcome, RobotOutcome::kBalanced);
  EXPECT_EQ(y.summary.duration, x.summary.duration);
  EXPECT_EQ(y.summary.final_state.theta, x.summary.final_state.theta);
  EXPECT_THROW(RobotBatch(p, 1.0, stop), InvalidArgument);
}

TEST(RobotSim, OutcomeRuleAndItsOptions) {
  const RobotRunOptions o;
  const double a = o.settled_angle, r = o.settled_rate, band = o.upright_angle;
  EXPECT_EQ(outcome_of(true, true, 0.0, 0.0, o), RobotOutcome::kFell);
  EXPECT_EQ(outcome_of(false, false, 0.0, 0.0, o), RobotOutcome::kDrifting);  // stopped before the horizon
  EXPECT_EQ(outcome_of(false, true, 0.99 * a, 0.99 * r, o), RobotOutcome::kBalanced);
  EXPECT_EQ(outcome_of(false, true, 0.99 * a, r, o), RobotOutcome::kLimitCycle);  // the rate alone chatters
  EXPECT_EQ(outcome_of(false, true, 0.99 * band, 100 * r, o), RobotOutcome::kLimitCycle);
  EXPECT_EQ(outcome_of(false, true, band, 0.0, o), RobotOutcome::kDrifting);
  // The window's first sample: the last round(2 s / 0.01 s) = 200 samples of 1000; all of a short run.
  EXPECT_EQ(settle_window_first(1000, 0.01, o), 800);
  EXPECT_EQ(settle_window_first(150, 0.01, o), 0);
  RobotRunOptions tiny = o;
  tiny.settle_window = 1e-6;
  EXPECT_EQ(settle_window_first(1000, 0.01, tiny), 999);  // at least one sample
  for (auto change : {+[](RobotRunOptions& x) { x.settle_window = 0; },
                      +[](RobotRunOptions& x) { x.settle_window = std::nan(""); },
                      +[](RobotRunOptions& x) { x.upright_angle = 0.5 * x.settled_angle; },
                      +[](RobotRunOptions& x) { x.upright_angle = x.fall_angle; }}) {
    RobotRunOptions bad;
    change(bad);
    EXPECT_THROW(validate(bad), InvalidArgument);
    auto c = lqr_controller<float>();
    EXPECT_THROW(simulate_robot(kit(), ideal_profile(12, 0.01), c, {2 * kDeg, 0, 0}, 1, 1, bad),
                 InvalidArgument);
  }
}

TEST(RobotSim, DutyStepsOfTheRailVoltage) {
  plant::RobotHardware hw;
  hw.timing.computation_delay = 0.0024;  // the 100 kHz bus's delay, without jitter
  hw.timing.computation_jitter = 0.0;
  RobotProfile p = kit_profile(hw, 12.0, 0.01);
  EXPECT_DOUBLE_EQ(p.v_limit(), 12.0);  // the carrier's 12 V rail
  EXPECT_TRUE(p.power_chain);
  EXPECT_EQ(p.rail_voltage, 12.0);
  RobotRunOptions o;
  o.record_trajectory = true;
  for (const auto& [u, expected] : std::vector<std::pair<double, double>>{
           {5.0, 42 * 0.12}, {-5.0, -42 * 0.12}, {0.05, 0.0}, {0.07, 0.12}, {20.0, 12.0}}) {
    Constant c{u};
    const RobotRun run = simulate_robot<double>(kit(), p, c, {0.0, 0, 0}, 0.02, 1, o);
    EXPECT_NEAR(run.trajectory->command[0], expected, 1e-12) << u;
  }
  // V_max below the rail: the largest duty step not above V_max (50 % of 12 V); a rail of 11 V
  // set in [power]: 54 % of it.
  p = kit_profile(hw, 6.0, 0.01);
  EXPECT_NEAR(p.v_limit(), 6.0, 1e-12);
  hw.power.rail_voltage = 11.0;
  p = kit_profile(hw, 6.0, 0.01);
  EXPECT_NEAR(p.v_limit(), 54 * 0.11, 1e-12);
  Constant c{20.0};
  const RobotRun run = simulate_robot<double>(kit(), p, c, {0.0, 0, 0}, 0.02, 1, o);
  EXPECT_NEAR(run.trajectory->command[0], 54 * 0.11, 1e-12);
  // Saturated except during the first 2.4 ms (the computation delay, with the initial u = 0).
  EXPECT_NEAR(run.summary.saturated_fraction, 1.0 - 0.0024 / 0.02, 1e-12);
}

// The kit profile runs its plant through the power chain: at a 0.5 A driver limit the static limit
// is about 2.0°, and the LQR that balances from 2° with 1 A falls; without the chain it would not.
TEST(RobotSim, KitProfileAppliesTheDriversCurrentLimit) {
  plant::RobotHardware hw;
  auto c = lqr_controller<float>();
  const RobotRun amp = simulate_robot(kit(), kit_profile(hw, 12.0, 0.01), c, {2 * kDeg, 0, 0}, 5, 1);
  EXPECT_NE(amp.summary.outcome, RobotOutcome::kFell);
  hw.power.driver_current_limit = 0.5;
  RobotProfile half = kit_profile(hw, 12.0, 0.01);
  const RobotRun weak = simulate_robot(kit(), half, c, {2 * kDeg, 0, 0}, 5, 1);
  EXPECT_EQ(weak.summary.outcome, RobotOutcome::kFell);
  half.power_chain = false;
  const RobotRun unlimited = simulate_robot(kit(), half, c, {2 * kDeg, 0, 0}, 5, 1);
  EXPECT_NE(unlimited.summary.outcome, RobotOutcome::kFell);
  // The plant a profile runs: its chain and friction.
  const PlantOptions po = plant_options(kit_profile(hw, 12.0, 0.01));
  EXPECT_TRUE(po.power_chain);
  EXPECT_EQ(po.power.driver_current_limit, 0.5);
  EXPECT_FALSE(plant_options(ideal_profile(12, 0.01)).power_chain);
  // A rail that differs from its chain's is an error.
  RobotProfile bad = kit_profile(plant::RobotHardware{}, 12.0, 0.01);
  bad.rail_voltage = 11.0;
  EXPECT_THROW(validate(bad), InvalidArgument);
}

// A shutdown driver in the simulator: 12 V at a standstill asks 1.85 A, so from the first command
// (t = 2.4 ms) the bridge trips at every retry and the robot falls as with an open-circuit motor;
// a limiting driver pushes it back at 1 A instead.
TEST(RobotSim, ShutdownDriverTripsInTheRun) {
  plant::RobotHardware hw;
  hw.power.driver_overcurrent = plant::DriverOvercurrent::kShutdown;
  RobotRunOptions o;
  o.fall_angle = 1.5;
  Constant c{12.0};
  const RobotRun off =
      simulate_robot<double>(kit(), kit_profile(hw, 12.0, 0.01), c, {1 * kDeg, 0, 0}, 0.3, 1, o);
  RobotProfile open = kit_profile(hw, 12.0, 0.01);
  open.motor_connected = false;
  const RobotRun free = simulate_robot<double>(kit(), open, c, {1 * kDeg, 0, 0}, 0.3, 1, o);
  EXPECT_GT(off.summary.final_state.theta, 5 * kDeg);
  EXPECT_NEAR(off.summary.final_state.theta, free.summary.final_state.theta, 1e-6);
  hw.power.driver_overcurrent = plant::DriverOvercurrent::kLimit;
  const RobotRun pushed =
      simulate_robot<double>(kit(), kit_profile(hw, 12.0, 0.01), c, {1 * kDeg, 0, 0}, 0.3, 1, o);
  EXPECT_LT(pushed.summary.final_state.theta, 0.0);
}

// A kit profile with every sensor imperfection switched off except the one under test.
RobotProfile quiet_kit() {
  plant::RobotHardware hw;
  hw.sensors.tilt_noise_deg = hw.sensors.tilt_bias_deg = 0;
  hw.sensors.rate_noise_density_dps = hw.sensors.rate_bias_dps = 0;
  hw.sensors.tilt_resolution_deg = hw.sensors.rate_resolution_dps = 0;
  hw.sensors.imu_output_age = 0;
  hw.timing.computation_delay = 0;
  hw.timing.computation_jitter = 0;
  RobotProfile p = kit_profile(hw, 12.0, 0.01);
  p.quantize_duty = p.rail_limits = p.power_chain = false;
  return p;
}

TEST(RobotSim, ImuOutputIsTheStateOfItsLastRefresh) {
  // Open loop at 3 V from 1°: the motion does not depend on what is measured.
  RobotProfile p = quiet_kit();
  p.sensors.imu_output_age = 0.005;
  RobotRunOptions o;
  o.record_trajectory = true;
  o.fall_angle = 1.5;  // let it fall far: the test only compares samples
  Constant c{3.0};
  const RobotRun kitrun = simulate_robot<double>(kit(), p, c, {1 * kDeg, 0, 0}, 0.3, 1, o);
  // The same motion sampled at 200 Hz on the same RK4 grid (steps of 0.5 ms).
  const RobotRun fine =
      simulate_robot<double>(kit(), ideal_profile(12, 0.005, 10), c, {1 * kDeg, 0, 0}, 0.3, 1, o);
  const RobotTrajectory &a = *kitrun.trajectory, &b = *fine.trajectory;
  EXPECT_EQ(a.measured_theta[0], 1 * kDeg);  // before the release: the initial state
  for (size_t k = 1; k < a.t.size(); ++k) {
    EXPECT_NEAR(a.measured_theta[k], b.theta[2 * k - 1], 1e-14) << k;  // the state 5 ms before t_k
    EXPECT_NEAR(a.measured_theta_dot[k], b.theta_dot[2 * k - 1], 1e-12) << k;
  }
  // With a fresh output at every sample it is the state at t_k.
  p.sensors.imu_output_age = 0;
  const RobotRun fresh = simulate_robot<double>(kit(), p, c, {1 * kDeg, 0, 0}, 0.3, 1, o);
  for (size_t k = 0; k < a.t.size(); ++k)
    EXPECT_NEAR(fresh.trajectory->measured_theta[k], b.theta[2 * k], 1e-14);
}

TEST(RobotSim, ResolutionAndEncoderCounts) {
  RobotProfile p = quiet_kit();
  p.sensors.tilt_resolution_deg = 1.0 / 16;
  p.sensors.rate_resolution_dps = 1.0 / 16;
  p.sensors.encoder_cpr = 48;
  RobotRunOptions o;
  o.record_trajectory = true;
  o.fall_angle = 1.5;
  Constant c{6.0};
  const RobotRun run = simulate_robot<double>(kit(), p, c, {1 * kDeg, 0, 0}, 0.3, 1, o);
  const RobotTrajectory& tr = *run.trajectory;
  const double count = 2 * std::numbers::pi / 48, q = kDeg / 16;
  double travelled = 0;
  for (size_t k = 1; k < tr.t.size(); ++k) {
    const double lsb = tr.measured_theta[k] / q;
    EXPECT_NEAR(lsb, std::round(lsb), 1e-9);
    EXPECT_NEAR(tr.measured_theta[k], tr.theta[k], q / 2 + 1e-12);
    const double counts = tr.measured_omega[k] * 0.01 / count;
    EXPECT_NEAR(counts, std::round(counts), 1e-9);
    // The difference of counts is the mean speed over the last sample to within one count.
    EXPECT_NEAR(tr.measured_omega[k], 0.5 * (tr.omega[k] + tr.omega[k - 1]), count / 0.01 + 2.0) << k;
    travelled += counts;
  }
  EXPECT_GT(std::abs(travelled), 10);  // the wheel turned: the test saw counts
}

TEST(RobotSim, NoiseIsSeededAndHasItsStandardDeviation) {
  RobotProfile p = quiet_kit();
  p.sensors.tilt_noise_deg = 0.5;
  p.sensors.rate_bias_dps = 2.0;
  RobotRunOptions o;
  o.record_trajectory = true;
  Constant c{0.0};
  // Upright and at rest, with no voltage: the robot stays at the (unstable) equilibrium exactly.
  const RobotRun a = simulate_robot<double>(kit(), p, c, {0, 0, 0}, 20, 7, o);
  const RobotRun b = simulate_robot<double>(kit(), p, c, {0, 0, 0}, 20, 7, o);
  const RobotRun other = simulate_robot<double>(kit(), p, c, {0, 0, 0}, 20, 8, o);
  EXPECT_EQ(a.trajectory->measured_theta, b.trajectory->measured_theta);
  EXPECT_NE(a.trajectory->measured_theta, other.trajectory->measured_theta);
  const std::vector<double>& th = a.trajectory->measured_theta;
  double s = 0, s2 = 0;
  for (double v : th) s += v, s2 += v * v;
  const double n = static_cast<double>(th.size()), mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(sd, 0.5 * kDeg, 0.05 * 0.5 * kDeg);  // 2000 samples: about 1.6 % standard error
  EXPECT_NEAR(mean, 0.0, 4 * 0.5 * kDeg / std::sqrt(n));
  // The rate offset is one draw per run: every reading equals the first.
  const std::vector<double>& r = a.trajectory->measured_theta_dot;
  EXPECT_NE(r[0], 0.0);
  EXPECT_TRUE(std::all_of(r.begin(), r.end(), [&](double v) { return v == r[0]; }));
}

TEST(RobotNoise, StreamsAreFunctionsOfTheirKey) {
  RobotNoise a(RobotNoise::stream_key(1, 5)), b(RobotNoise::stream_key(1, 5)),
      c(RobotNoise::stream_key(1, 6));
  const std::uint64_t a1 = a.next();
  EXPECT_EQ(a1, b.next());
  EXPECT_NE(a1, c.next());
  RobotNoise g(3);
  double s = 0, s2 = 0;
  for (int i = 0; i < 20000; ++i) {
    const double v = g.gaussian();
    s += v, s2 += v * v;
  }
  EXPECT_NEAR(s / 20000, 0.0, 0.03);
  EXPECT_NEAR(s2 / 20000, 1.0, 0.04);
}

TEST(RobotSim, KitProfileBalancesTheLqrFromTwoDegrees) {
  const RobotProfile p = kit_profile(plant::kit_hardware(), 12.0, 0.01);
  EXPECT_DOUBLE_EQ(p.computation_delay, 0.0007);
  EXPECT_DOUBLE_EQ(p.computation_jitter, 0.0004);
  auto c = lqr_controller<float>();
  const RobotRun run = simulate_robot(kit(), p, c, {2 * kDeg, 0, 0}, 10, 1);
  EXPECT_NE(run.summary.outcome, RobotOutcome::kFell);
  EXPECT_LT(run.summary.max_abs_theta, 3 * kDeg);
}

TEST(RobotSim, BadProfilesAndRunsAreErrors) {
  EXPECT_THROW(ideal_profile(12, 0), InvalidArgument);
  EXPECT_THROW(ideal_profile(12, 0.01, 0), InvalidArgument);
  EXPECT_THROW(ideal_profile(-1, 0.01), InvalidArgument);
  // The kit's delay and jitter, 1.1 ms at most, do not fit a 1 kHz loop.
  EXPECT_THROW(kit_profile(plant::kit_hardware(), 12, 0.001), InvalidArgument);
  EXPECT_NO_THROW(kit_profile(plant::kit_hardware(), 12, 0.0011));
  RobotProfile p = ideal_profile(12, 0.01);
  p.computation_delay = 0.02;
  Constant c{0};
  EXPECT_THROW(simulate_robot<double>(kit(), p, c, {0, 0, 0}, 1, 1), InvalidArgument);
  p = ideal_profile(12, 0.01);
  EXPECT_THROW(simulate_robot<double>(kit(), p, c, {0, 0, 0}, -1, 1), InvalidArgument);
  EXPECT_THROW(simulate_robot<double>(kit(), p, c, {13 * kDeg, 0, 0}, 1, 1), InvalidArgument);
  Constant nan{std::nan("")};
  EXPECT_THROW(simulate_robot<double>(kit(), p, nan, {0, 0, 0}, 1, 1), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::robot
