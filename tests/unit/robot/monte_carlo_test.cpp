// Monte Carlo robustness and the batched plant: the draws (within the spread, K_e = K_t, a
// function of seed and index), determinism across seeds and thread counts, identical robots when
// nothing varies, the Wilson interval against hand-computed and published values, the batched
// loop against the robot-by-robot one, and the errors bad options raise.
#include "motobalance/robot/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/design/lqr.hpp"

namespace motobalance::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// An LQR of the kit's linearized model (Q = diag(100, 1, 1e-4), R = 1), continuous gain run at
// 100 Hz, as the embedded controller the robot runs.
template <class T>
embedded::StateFeedback<T, 3> kit_lqr() {
  const plant::LinearMatrices lm = plant::Motorcycle(plant::kit_rev2()).linearize();
  Matrix Q = Matrix::Zero(3, 3);
  Q.diagonal() << 100.0, 1.0, 1e-4;
  const Matrix K = design::lqr(lm.A, lm.B, Q, Matrix::Identity(1, 1)).K;
  typename embedded::StateFeedback<T, 3>::Params p{};
  for (int i = 0; i < 3; ++i) p.K[i] = static_cast<T>(K(0, i));
  p.v_max = T(12);
  return embedded::StateFeedback<T, 3>(p);
}

// The same law as a type the batch does not recognize (forces the robot-by-robot loop).
struct GenericLqr {
  embedded::StateFeedback<float, 3> law = kit_lqr<float>();
  int resets = 0;
  void reset(const float* x0) {
    ++resets;
    law.reset(x0);
  }
  float step(const float* y) { return law.step(y); }
};

RobotProfile ideal() { return ideal_profile(12.0, 0.01); }
RobotProfile kit() { return kit_profile(plant::kit_hardware(), 12.0, 0.01); }

MonteCarloOptions small(long robots, double horizon) {
  MonteCarloOptions o;
  o.robots = robots;
  o.horizon = horizon;
  o.threads = 1;
  return o;
}

void expect_same_runs(const MonteCarloResult& a, const MonteCarloResult& b) {
  ASSERT_EQ(a.runs.size(), b.runs.size());
  EXPECT_EQ(a.balanced, b.balanced);
  EXPECT_EQ(a.fell, b.fell);
  for (size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].theta0, b.runs[i].theta0) << i;
    EXPECT_EQ(a.runs[i].outcome, b.runs[i].outcome) << i;
    EXPECT_EQ(a.runs[i].max_abs_theta, b.runs[i].max_abs_theta) << i;
    EXPECT_EQ(a.runs[i].fell_at, b.runs[i].fell_at) << i;
  }
}

TEST(MonteCarloDraw, StaysWithinTheSpreadWithOneMotorConstant) {
  const plant::RobotParameters nominal = plant::kit_rev2();
  MonteCarloOptions o;
  o.spread = 0.2;
  o.theta0_max = 3.0 * kDeg;
  double lo = 2, hi = 0, lean_lo = 1, lean_hi = -1;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const MonteCarloDraw d = monte_carlo_draw(nominal, o, i);
    const plant::RobotParameters& p = d.parameters;
    for (double plant::RobotParameters::*m :
         {&plant::RobotParameters::m_r, &plant::RobotParameters::m_w, &plant::RobotParameters::l_AB,
          &plant::RobotParameters::l_AC, &plant::RobotParameters::I_r_B, &plant::RobotParameters::I_w_C,
          &plant::RobotParameters::K_e, &plant::RobotParameters::K_t, &plant::RobotParameters::R_m}) {
      const double f = p.*m / nominal.*m;
      EXPECT_GT(f, 0.8 - 1e-15);
      EXPECT_LE(f, 1.2 + 1e-15);
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
    EXPECT_DOUBLE_EQ(p.K_e / nominal.K_e, p.K_t / nominal.K_t);
    EXPECT_EQ(p.g, nominal.g);
    EXPECT_EQ(p.V_max, nominal.V_max);
    EXPECT_LE(std::abs(d.theta0), o.theta0_max);
    lean_lo = std::min(lean_lo, d.theta0);
    lean_hi = std::max(lean_hi, d.theta0);
  }
  // Uniform over the whole range: 2000 draws come within 1 % of both ends.
  EXPECT_LT(lo, 0.802);
  EXPECT_GT(hi, 1.198);
  EXPECT_LT(lean_lo, -0.99 * o.theta0_max);
  EXPECT_GT(lean_hi, 0.99 * o.theta0_max);
  // The parameters vary independently: m_r and R_m of one robot are not the same draw.
  const MonteCarloDraw d = monte_carlo_draw(nominal, o, 7);
  EXPECT_NE(d.parameters.m_r / nominal.m_r, d.parameters.R_m / nominal.R_m);
}

TEST(MonteCarloDraw, IsAFunctionOfSeedAndIndex) {
  const plant::RobotParameters nominal = plant::kit_rev2();
  MonteCarloOptions o;
  const MonteCarloDraw a = monte_carlo_draw(nominal, o, 5), b = monte_carlo_draw(nominal, o, 5);
  EXPECT_EQ(a.parameters.m_r, b.parameters.m_r);
  EXPECT_EQ(a.theta0, b.theta0);
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  EXPECT_NE(monte_carlo_draw(nominal, o, 6).parameters.m_r, a.parameters.m_r);
  o.seed = 2;
  EXPECT_NE(monte_carlo_draw(nominal, o, 5).parameters.m_r, a.parameters.m_r);
}

TEST(WilsonInterval, MatchesHandComputedAndPublishedValues) {
  // 8 of 10: p = 0.8, z² = 3.841459; centre (0.8 + 0.192073) / 1.384146 = 0.716733, half width
  // 1.959964 sqrt(0.016 + 0.009604) / 1.384146 = 0.226585.
  const ProportionInterval a = wilson_interval(8, 10);
  EXPECT_NEAR(a.low, 0.490162, 1e-6);
  EXPECT_NEAR(a.high, 0.943318, 1e-6);
  // 0 of 10: [0, 0.2775], R. G. Newcombe, "Two-sided confidence intervals for the single proportion:
  // comparison of seven methods", Statist. Med. 17 (1998) 857-872, Table II (score method).
  const ProportionInterval b = wilson_interval(0, 10);
  EXPECT_EQ(b.low, 0.0);
  EXPECT_NEAR(b.high, 0.2775, 5e-5);
  const ProportionInterval c = wilson_interval(10, 10);
  EXPECT_NEAR(c.low, 1.0 - 0.2775, 5e-5);
  EXPECT_LE(c.high, 1.0);
  EXPECT_THROW(wilson_interval(11, 10), InvalidArgument);
  EXPECT_THROW(wilson_interval(0, 0), InvalidArgument);
}

TEST(BatchSin, IsWithinTwoUlpOfStdSin) {
  double worst = 0, worst_small = 0;
  for (int i = -200000; i <= 200000; ++i) {
    for (double scale : {1e-6, 1e-3, 0.5, 2.0, 50.0}) {
      const double x = scale * i / 100000.0 + 1e-7 * scale;
      const double ref = std::sin(x);
      const double ulp = std::nextafter(std::abs(ref), 2.0) - std::abs(ref);
      const double err = std::abs(batch_sin(x) - ref) / ulp;
      worst = std::max(worst, err);
      if (std::abs(x) < 0.5) worst_small = std::max(worst_small, err);
    }
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_LE(worst_small, 1.0);
  EXPECT_EQ(batch_sin(0.0), 0.0);
}

// The kernels skip the reduction below kBatchSinUnreduced: there it must change no bit. Every
// x in a dense grid up to the bound and the doubles nearest it (both signs, ±0); beyond π/2 the two
// differ (the property the bound relies on: the check is not vacuous).
TEST(BatchSin, IsItsPolynomialBitForBitBelowTheUnreducedBound) {
  const auto same = [](double x) {
    const double a = batch_sin(x), b = batch_sin_reduced(x);
    return std::memcmp(&a, &b, sizeof a) == 0;
  };
  int differ = 0;
  for (int i = 0; i <= 300000; ++i) {
    const double x = kBatchSinUnreduced * i / 300000.0;
    differ += !same(x) + !same(-x);
  }
  double x = kBatchSinUnreduced;
  for (int i = 0; i < 1000; ++i) {
    x = std::nextafter(x, 0.0);
    differ += !same(x) + !same(-x);
  }
  EXPECT_EQ(differ, 0);
  EXPECT_TRUE(same(-0.0));
  EXPECT_LT(kBatchSinUnreduced, std::numbers::pi / 2);
  EXPECT_FALSE(same(1.6));  // x/π rounds to 1: reduced to 1.6 - π, the sign flipped
  EXPECT_NEAR(batch_sin(1.6), std::sin(1.6), 1e-15);
}

TEST(RobotBatch, AgreesWithTheRobotByRobotLoop) {
  // 64 robots of ±30 % from leans up to 9°: some balance, some fall.
  MonteCarloOptions o;
  o.spread = 0.3;
  o.theta0_max = 9.0 * kDeg;
  const embedded::StateFeedback<float, 3> law = kit_lqr<float>();
  RobotBatch batch(ideal(), 3.0);
  std::vector<MonteCarloDraw> draws;
  for (std::uint64_t i = 0; i < RobotBatch::kWidth; ++i) {
    draws.push_back(monte_carlo_draw(plant::kit_rev2(), o, i));
    batch.add(plant::Motorcycle(draws.back().parameters), Eigen::Vector3d(draws.back().theta0, 0, 0));
  }
  const std::vector<RobotSummary> s = batch.run(law);
  ASSERT_EQ(s.size(), draws.size());
  int fell = 0, balanced = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    embedded::StateFeedback<float, 3> c = law;
    const RobotSummary r = simulate_robot(plant::Motorcycle(draws[i].parameters), ideal(), c,
                                          Eigen::Vector3d(draws[i].theta0, 0, 0), 3.0, 1)
                               .summary;
    ASSERT_EQ(s[i].outcome, r.outcome) << i;
    fell += r.outcome == RobotOutcome::kFell;
    balanced += r.outcome == RobotOutcome::kBalanced;
    EXPECT_NEAR(s[i].max_abs_theta, r.max_abs_theta, 1e-12 * r.max_abs_theta) << i;
    EXPECT_NEAR(s[i].peak_wheel_speed, r.peak_wheel_speed, 1e-9 * (1 + r.peak_wheel_speed)) << i;
    EXPECT_NEAR(s[i].rms_voltage, r.rms_voltage, 1e-9 * (1 + r.rms_voltage)) << i;
    EXPECT_NEAR(s[i].saturated_fraction, r.saturated_fraction, 1e-9) << i;
    EXPECT_EQ(s[i].peak_voltage, r.peak_voltage) << i;
    EXPECT_EQ(s[i].duration, r.duration) << i;
    EXPECT_EQ(s[i].fell_at.has_value(), r.fell_at.has_value()) << i;
    if (r.fell_at) {
      EXPECT_NEAR(*s[i].fell_at, *r.fell_at, 1e-9) << i;
    }
    EXPECT_NEAR(s[i].final_state.theta, r.final_state.theta, 1e-9) << i;
    EXPECT_NEAR(s[i].final_state.phi, r.final_state.phi, 1e-6 * (1 + std::abs(r.final_state.phi))) << i;
  }
  // The case covers both outcomes.
  EXPECT_GT(fell, 3);
  EXPECT_GT(balanced, 3);
}

// The settle window's outcomes, robot by robot and batched: thresholds tight enough that the
// 64 robots of AgreesWithTheRobotByRobotLoop show all four outcomes, the same in both, with the
// same window amplitude.
TEST(RobotBatch, AgreesOnTheSettleWindowOutcomes) {
  MonteCarloOptions o;
  o.spread = 0.3;
  o.theta0_max = 9.0 * kDeg;
  RobotRunOptions ro;
  ro.settle_window = 1.5;
  ro.settled_angle = 0.02 * kDeg;
  ro.settled_rate = 0.2 * kDeg;
  ro.upright_angle = 0.3 * kDeg;
  const embedded::StateFeedback<float, 3> law = kit_lqr<float>();
  RobotBatch batch(ideal(), 3.0, ro);
  std::vector<MonteCarloDraw> draws;
  for (std::uint64_t i = 0; i < RobotBatch::kWidth; ++i) {
    draws.push_back(monte_carlo_draw(plant::kit_rev2(), o, i));
    batch.add(plant::Motorcycle(draws.back().parameters), Eigen::Vector3d(draws.back().theta0, 0, 0));
  }
  const std::vector<RobotSummary> s = batch.run(law);
  int count[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < s.size(); ++i) {
    embedded::StateFeedback<float, 3> c = law;
    const RobotSummary r = simulate_robot(plant::Motorcycle(draws[i].parameters), ideal(), c,
                                          Eigen::Vector3d(draws[i].theta0, 0, 0), 3.0, 1, ro)
                               .summary;
    ASSERT_EQ(s[i].outcome, r.outcome) << i;
    ++count[static_cast<int>(r.outcome)];
    EXPECT_NEAR(s[i].window_max_theta, r.window_max_theta, 1e-12 * (1 + r.window_max_theta)) << i;
    EXPECT_NEAR(s[i].window_max_theta_dot, r.window_max_theta_dot, 1e-9 * (1 + r.window_max_theta_dot)) << i;
    if (r.outcome != RobotOutcome::kFell) {
      EXPECT_LE(r.window_max_theta, r.max_abs_theta) << i;
    }
  }
  EXPECT_GT(count[static_cast<int>(RobotOutcome::kBalanced)], 0);
  EXPECT_GT(count[static_cast<int>(RobotOutcome::kFell)], 0);
  EXPECT_GT(count[static_cast<int>(RobotOutcome::kLimitCycle)], 0);
  EXPECT_GT(count[static_cast<int>(RobotOutcome::kDrifting)], 0);
}

// Every kernel the processor runs against the baseline, bit for bit: the robots of
// AgreesWithTheRobotByRobotLoop (some fall, some balance), every summary field, and one plant step.
// A kernel that rounded differently (a fused multiply-add, another order) would differ in the last
// bits of the states after 300 samples of 20 steps.
TEST(RobotBatch, EveryKernelGivesTheSameBits) {
  using Kernel = RobotBatch::Kernel;
  EXPECT_TRUE(RobotBatch::has_kernel(Kernel::kBaseline));
  EXPECT_TRUE(RobotBatch::has_kernel(RobotBatch::best_kernel()));
  // The default is the widest kernel the processor runs.
  EXPECT_EQ(RobotBatch::best_kernel(), RobotBatch::has_kernel(Kernel::kAvx512) ? Kernel::kAvx512
                                       : RobotBatch::has_kernel(Kernel::kAvx2) ? Kernel::kAvx2
                                                                               : Kernel::kBaseline);
  MonteCarloOptions o;
  o.spread = 0.3;
  o.theta0_max = 9.0 * kDeg;
  RobotBatch batch(ideal(), 3.0);
  EXPECT_EQ(batch.kernel(), RobotBatch::best_kernel());
  for (std::uint64_t i = 0; i < RobotBatch::kWidth; ++i) {
    const MonteCarloDraw d = monte_carlo_draw(plant::kit_rev2(), o, i);
    batch.add(plant::Motorcycle(d.parameters), Eigen::Vector3d(d.theta0, 0, 0));
  }
  RobotBatch::Lanes x0{};
  double V[RobotBatch::kWidth];
  for (int j = 0; j < RobotBatch::kWidth; ++j) {
    x0.theta[j] = 0.06 * (j - 32);  // up to 110°: the sine's reduction by π too (|θ| > 90°)
    x0.theta_dot[j] = 0.7 * (j - 20);
    x0.omega[j] = 3.0 * (j - 10);
    V[j] = 0.3 * (j - 20);
  }
  const embedded::StateFeedback<float, 3> law = kit_lqr<float>();
  batch.use_kernel(Kernel::kBaseline);
  const std::vector<RobotSummary> ref = batch.run(law);
  RobotBatch::Lanes ref_step = x0;
  batch.rk4_step(ref_step, V, 5e-3);
  int fell = 0;
  for (const RobotSummary& r : ref) fell += r.outcome == RobotOutcome::kFell;
  EXPECT_GT(fell, 3);
  EXPECT_LT(fell, RobotBatch::kWidth - 3);
  int compared = 0;
  for (Kernel k : {Kernel::kAvx2, Kernel::kAvx512}) {
    if (!RobotBatch::has_kernel(k)) {
      EXPECT_THROW(batch.use_kernel(k), InvalidArgument) << RobotBatch::kernel_name(k);
      continue;
    }
    ++compared;
    batch.use_kernel(k);
    EXPECT_EQ(batch.kernel(), k);
    const std::vector<RobotSummary> s = batch.run(law);
    ASSERT_EQ(s.size(), ref.size());
    for (size_t i = 0; i < s.size(); ++i) {
      SCOPED_TRACE(::testing::Message() << RobotBatch::kernel_name(k) << " robot " << i);
      EXPECT_EQ(s[i].outcome, ref[i].outcome);
      EXPECT_EQ(s[i].fell_at, ref[i].fell_at);
      EXPECT_EQ(s[i].duration, ref[i].duration);
      EXPECT_EQ(s[i].final_state.theta, ref[i].final_state.theta);
      EXPECT_EQ(s[i].final_state.theta_dot, ref[i].final_state.theta_dot);
      EXPECT_EQ(s[i].final_state.omega, ref[i].final_state.omega);
      EXPECT_EQ(s[i].final_state.phi, ref[i].final_state.phi);
      EXPECT_EQ(s[i].max_abs_theta, ref[i].max_abs_theta);
      EXPECT_EQ(s[i].peak_wheel_speed, ref[i].peak_wheel_speed);
      EXPECT_EQ(s[i].peak_voltage, ref[i].peak_voltage);
      EXPECT_EQ(s[i].rms_voltage, ref[i].rms_voltage);
      EXPECT_EQ(s[i].saturated_fraction, ref[i].saturated_fraction);
    }
    RobotBatch::Lanes step = x0;
    batch.rk4_step(step, V, 5e-3);
    for (int j = 0; j < RobotBatch::kWidth; ++j) {
      EXPECT_EQ(step.theta[j], ref_step.theta[j]) << j;
      EXPECT_EQ(step.theta_dot[j], ref_step.theta_dot[j]) << j;
      EXPECT_EQ(step.omega[j], ref_step.omega[j]) << j;
      EXPECT_EQ(step.phi[j], ref_step.phi[j]) << j;
    }
  }
  if (compared == 0) GTEST_SKIP() << "only the baseline kernel runs here";
}

TEST(RobotBatch, PlantStepMatchesRobotPlant) {
  const plant::Motorcycle m(plant::kit_rev2());
  RobotBatch batch(ideal(), 1.0);
  batch.add(m, Eigen::Vector3d(0.1, 0, 0));
  RobotBatch::Lanes x{};
  double V[RobotBatch::kWidth];
  for (int j = 0; j < RobotBatch::kWidth; ++j) {
    x.theta[j] = 0.02 * (j - 32);
    x.theta_dot[j] = 0.1 * j;
    x.omega[j] = 3.0 * (j - 10);
    x.phi[j] = 0;
    V[j] = 0.3 * (j - 20);
  }
  const RobotPlant plant(m);
  for (int j = 0; j < RobotBatch::kWidth; ++j) {
    RobotState r{x.theta[j], x.theta_dot[j], x.omega[j], x.phi[j]};
    RobotBatch::Lanes one = x;
    batch.rk4_step(one, V, 5e-4);
    plant.rk4_step(r, V[j], 5e-4);
    EXPECT_NEAR(one.theta[j], r.theta, 1e-15 * (1 + std::abs(r.theta)));
    EXPECT_NEAR(one.theta_dot[j], r.theta_dot, 1e-14 * (1 + std::abs(r.theta_dot)));
    EXPECT_NEAR(one.omega[j], r.omega, 1e-14 * (1 + std::abs(r.omega)));
  }
}

TEST(RobotBatch, RejectsWhatItCannotRun) {
  EXPECT_THROW(RobotBatch(kit(), 1.0), InvalidArgument);
  EXPECT_FALSE(RobotBatch::supports(kit()));
  // The ideal profile with a power chain: robot by robot too.
  RobotProfile chained = ideal();
  EXPECT_TRUE(RobotBatch::supports(chained));
  chained.power_chain = true;
  EXPECT_FALSE(RobotBatch::supports(chained));
  EXPECT_THROW(RobotBatch(chained, 1.0), InvalidArgument);
  EXPECT_TRUE(RobotBatch::supports(ideal()));
  RobotBatch batch(ideal(), 1.0);
  const plant::Motorcycle m(plant::kit_rev2());
  EXPECT_THROW(batch.add(m, Eigen::Vector3d(13 * kDeg, 0, 0)), InvalidArgument);
  for (int j = 0; j < RobotBatch::kWidth; ++j) batch.add(m, Eigen::Vector3d(0.01, 0, 0));
  EXPECT_THROW(batch.add(m, Eigen::Vector3d(0.01, 0, 0)), InvalidArgument);
}

TEST(MonteCarlo, IsDeterministicUnderASeed) {
  MonteCarloOptions o = small(40, 2.0);
  o.theta0_max = 6.0 * kDeg;
  const MonteCarloResult a = monte_carlo(plant::kit_rev2(), kit(), GenericLqr{}, o);
  const MonteCarloResult b = monte_carlo(plant::kit_rev2(), kit(), GenericLqr{}, o);
  EXPECT_FALSE(a.batched);
  expect_same_runs(a, b);
  o.seed = 2;
  const MonteCarloResult c = monte_carlo(plant::kit_rev2(), kit(), GenericLqr{}, o);
  EXPECT_NE(c.runs[0].theta0, a.runs[0].theta0);
}

TEST(MonteCarlo, GivesTheSameNumbersOnAnyNumberOfThreads) {
  for (bool batchable : {false, true}) {
    MonteCarloOptions o = small(batchable ? 150 : 30, 2.0);
    o.theta0_max = 7.0 * kDeg;
    const RobotProfile p = batchable ? ideal() : kit();
    const MonteCarloResult one = monte_carlo(plant::kit_rev2(), p, kit_lqr<float>(), o);
    EXPECT_EQ(one.batched, batchable);
    EXPECT_GT(one.fell, 0);
    for (int threads : {2, 3}) {
      o.threads = threads;
      expect_same_runs(one, monte_carlo(plant::kit_rev2(), p, kit_lqr<float>(), o));
    }
  }
}

TEST(MonteCarlo, BatchedAndRobotByRobotAgree) {
  MonteCarloOptions o = small(100, 3.0);
  o.theta0_max = 8.0 * kDeg;
  o.threads = 2;
  const MonteCarloResult a = monte_carlo(plant::kit_rev2(), ideal(), kit_lqr<float>(), o);
  o.batched = false;
  const MonteCarloResult b = monte_carlo(plant::kit_rev2(), ideal(), kit_lqr<float>(), o);
  EXPECT_TRUE(a.batched);
  EXPECT_FALSE(b.batched);
  EXPECT_EQ(a.balanced, b.balanced);
  for (size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].outcome, b.runs[i].outcome) << i;
    EXPECT_NEAR(a.runs[i].max_abs_theta, b.runs[i].max_abs_theta, 1e-12 * b.runs[i].max_abs_theta) << i;
  }
}

TEST(MonteCarlo, IdenticalRobotsWhenNothingVaries) {
  MonteCarloOptions o = small(20, 10.0);
  o.spread = 0;
  o.theta0_max = 2.0 * kDeg;
  o.fixed_lean = true;
  for (const RobotProfile& p : {ideal(), kit()}) {
    GenericLqr c;
    const MonteCarloResult r = monte_carlo(plant::kit_rev2(), p, c, o);
    EXPECT_EQ(r.balanced, 20) << p.name;
    EXPECT_EQ(r.balanced_fraction, 1.0);
    for (const MonteCarloRun& run : r.runs) {
      EXPECT_EQ(run.theta0, 2.0 * kDeg);
      // The ideal profile has no noise: every robot's run is the same.
      if (p.name == "ideal") {
        EXPECT_EQ(run.max_abs_theta, r.runs[0].max_abs_theta);
      }
    }
    // The one robot, run alone.
    embedded::StateFeedback<float, 3> law = kit_lqr<float>();
    const RobotRun alone =
        simulate_robot(plant::Motorcycle(plant::kit_rev2()), p, law, Eigen::Vector3d(2.0 * kDeg, 0, 0), 10.0,
                       monte_carlo_draw(plant::kit_rev2(), o, 0).noise_seed);
    EXPECT_EQ(alone.summary.max_abs_theta, r.runs[0].max_abs_theta);
    EXPECT_EQ(c.resets, 0);  // the caller's controller is copied, not used
  }
}

TEST(MonteCarlo, CountsAndIntervalAgree) {
  MonteCarloOptions o = small(120, 2.0);
  o.theta0_max = 8.0 * kDeg;
  long last_done = -1, calls = 0;
  o.progress = [&](long done, long total) {
    EXPECT_EQ(total, 120);
    EXPECT_GE(done, last_done);
    last_done = done;
    ++calls;
  };
  const MonteCarloResult r = monte_carlo(plant::kit_rev2(), ideal(), kit_lqr<float>(), o);
  EXPECT_EQ(last_done, 120);
  EXPECT_GE(calls, 1);
  EXPECT_EQ(r.robots, 120);
  EXPECT_EQ(r.balanced + r.fell + r.drifting + r.limit_cycle, 120);
  EXPECT_GT(r.fell, 0);
  EXPECT_GT(r.balanced, 0);
  EXPECT_DOUBLE_EQ(r.balanced_fraction, r.balanced / 120.0);
  EXPECT_LT(r.interval.low, r.balanced_fraction);
  EXPECT_GT(r.interval.high, r.balanced_fraction);
  const ProportionInterval w = wilson_interval(r.balanced, 120);
  EXPECT_EQ(r.interval.low, w.low);
  EXPECT_EQ(r.interval.high, w.high);
  // Larger leans fall more often: the robots that fell started further out on average.
  double fell_lean = 0, balanced_lean = 0;  // the second: balanced or drifting
  for (const MonteCarloRun& run : r.runs) {
    (run.outcome == RobotOutcome::kFell ? fell_lean : balanced_lean) += std::abs(run.theta0);
  }
  EXPECT_GT(fell_lean / static_cast<double>(r.fell), balanced_lean / static_cast<double>(r.robots - r.fell));
}

TEST(MonteCarlo, RejectsBadOptionsNamingThem) {
  const auto expect_error = [](const MonteCarloOptions& o, const std::string& name) {
    try {
      monte_carlo(plant::kit_rev2(), ideal(), kit_lqr<float>(), o);
      ADD_FAILURE() << "no error for " << name;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  MonteCarloOptions o = small(10, 1.0);
  o.robots = 0;
  expect_error(o, "robots");
  o = small(10, 1.0);
  o.spread = 1.0;
  expect_error(o, "spread");
  o.spread = -0.1;
  expect_error(o, "spread");
  o.spread = std::numeric_limits<double>::quiet_NaN();
  expect_error(o, "spread");
  o = small(10, 1.0);
  o.theta0_max = -1e-3;
  expect_error(o, "theta0_max");
  o.theta0_max = 12.0 * kDeg;
  expect_error(o, "theta0_max");
  o = small(10, 1.0);
  o.threads = 0;
  expect_error(o, "threads");
  o = small(10, 1.0);
  o.horizon = 0;
  expect_error(o, "horizon");
}

}  // namespace
}  // namespace motobalance::robot
