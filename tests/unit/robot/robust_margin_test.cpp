// The guaranteed margin on the kit's robot, checked against robots drawn inside the guaranteed box
// (uniformly and at its corners) and against its counterexample.
#include "motobalance/robot/robust_margin.hpp"

#include <gtest/gtest.h>

#include <random>

#include "motobalance/design/lqr.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/plant/parameter_box.hpp"
#include "motobalance/sim/sampled_data.hpp"

namespace motobalance::robot {
namespace {

constexpr double kTs = 0.01;

// A dlqr state feedback of the nominal kit robot at 100 Hz (Bryson-like weights: 1° of lean,
// 10 rad/s of wheel speed and 6 V weigh alike).
design::DigitalController kit_dlqr() {
  const plant::LinearMatrices m = plant::Motorcycle(plant::kit_rev2()).linearize();
  const lti::StateSpace Pd = sim::zoh_model(plant::full_state_model(m), kTs);
  const Eigen::Vector3d q(1.0 / (0.0175 * 0.0175), 1.0 / (0.5 * 0.5), 1.0 / 100.0);
  const Matrix K = design::dlqr(Pd, Matrix(q.asDiagonal()), Matrix::Constant(1, 1, 1.0 / 36.0)).K;
  return design::realize_state_feedback(K, kTs, "dlqr");
}

double spectral_radius(const Vector& q, double delay, const design::DigitalController& c) {
  const plant::LinearMatrices m =
      plant::Motorcycle(plant::scaled_parameters(plant::kit_rev2(), q)).linearize();
  return sim::delayed_sampled_loop(plant::plant_model(m), c, delay).spectral_radius;
}

// Every robot of the guaranteed box is stable (2000 uniform draws and the 256 corners, at both
// ends of the delay); the counterexample is unstable and lies outside the guaranteed box.
void check_against_sampling(const sim::CommandDelay& delay, double floor) {
  const design::DigitalController c = kit_dlqr();
  const sim::RobustMargin r = spread_margin(plant::kit_rev2(), c, delay);
  ASSERT_TRUE(r.nominal_stable);
  // The margin measured (3.6 % without delay, 3.8 % with the kit's), to 20 % (docs/robust.md).
  EXPECT_GT(r.guaranteed, floor);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double x = r.guaranteed;
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    Vector q(plant::kSpreadParameters);
    for (int i = 0; i < plant::kSpreadParameters; ++i) q(i) = x * u(rng);
    worst = std::max(worst, spectral_radius(q, k % 2 ? delay.lo : delay.hi, c));
  }
  for (int mask = 0; mask < 256; ++mask) {
    Vector q(plant::kSpreadParameters);
    for (int i = 0; i < plant::kSpreadParameters; ++i) q(i) = (mask >> i) & 1 ? x : -x;
    worst = std::max({worst, spectral_radius(q, delay.lo, c), spectral_radius(q, delay.hi, c)});
  }
  EXPECT_LT(worst, 1.0);
  // The Lyapunov certificate alone (a delay that may change at every tick) holds with a jitter:
  // the switched linear loop of corner robots of its box, a delay drawn per tick, decays. The zero
  // exclusion's box, for a constant delay, is at least ten times as wide on this loop (with the
  // Lyapunov certificate alone for every delay, before the zero exclusion, 0.25 % against 3.8 %).
  if (delay.hi > delay.lo) {
    sim::RobustMarginOptions tv;
    tv.variation = sim::DelayVariation::kTimeVarying;
    const sim::RobustMargin lyapunov = spread_margin(plant::kit_rev2(), c, delay, tv);
    EXPECT_GT(lyapunov.guaranteed, 0.0);
    EXPECT_EQ(lyapunov.zero_exclusion_boxes, 0);
    EXPECT_GE(r.guaranteed, 10.0 * lyapunov.guaranteed);
    EXPECT_GT(r.zero_exclusion_boxes, 0);
    std::uniform_real_distribution<double> d(delay.lo, delay.hi);
    for (int robot = 0; robot < 4; ++robot) {
      Vector q(plant::kSpreadParameters);
      for (int i = 0; i < plant::kSpreadParameters; ++i)
        q(i) = lyapunov.guaranteed * (u(rng) < 0 ? -1.0 : 1.0);
      const lti::StateSpace model =
          plant::plant_model(plant::Motorcycle(plant::scaled_parameters(plant::kit_rev2(), q)).linearize());
      Vector xi = Vector::Ones(4);
      for (int k = 0; k < 600; ++k) xi = sim::delayed_sampled_loop(model, c, d(rng)).closed_loop.A() * xi;
      EXPECT_LT(xi.norm(), 1e-6) << q.transpose();
    }
  }
  ASSERT_TRUE(r.counterexample.has_value());
  const sim::Counterexample& ce = *r.counterexample;
  EXPECT_GT(spectral_radius(ce.q, ce.delay, c), 1.0);
  EXPECT_GE(ce.spread, r.guaranteed);
  EXPECT_NEAR(ce.spread, ce.q.cwiseAbs().maxCoeff(), 1e-15);
}

TEST(SpreadMargin, NoRobotInsideTheGuaranteedBoxIsUnstableWithoutDelay) {
  check_against_sampling({0.0, 0.0}, 0.029);
}

TEST(SpreadMargin, NoRobotInsideTheGuaranteedBoxIsUnstableWithTheKitsDelayAndJitter) {
  check_against_sampling({0.0007, 0.0011}, 0.030);
}

// A longer delay makes the loop a harder one: an unstable robot is found at a smaller spread, and
// that robot is stable without the delay. (The certified levels are lower bounds and need not be
// ordered so: with the zero exclusion the late one's is the larger, 5.0 % against 3.6 %.)
TEST(SpreadMargin, ALongerDelayGivesASmallerMargin) {
  const design::DigitalController c = kit_dlqr();
  sim::RobustMarginOptions o;  // the counterexamples come from the corners and the boxes' centres
  o.box_budget = 40;
  const sim::RobustMargin none = spread_margin(plant::kit_rev2(), c, {0.0, 0.0}, o);
  const sim::RobustMargin late = spread_margin(plant::kit_rev2(), c, {0.008, 0.01}, o);
  ASSERT_TRUE(none.counterexample.has_value());
  ASSERT_TRUE(late.counterexample.has_value());
  EXPECT_LT(late.counterexample->spread, none.counterexample->spread);
  EXPECT_GT(spectral_radius(late.counterexample->q, late.counterexample->delay, c), 1.0);
  EXPECT_LT(spectral_radius(late.counterexample->q, 0.0, c), 1.0);
}

// The delay-free margin on the robot model is the margin of sim::sampled_loop's loop: the robot's
// nominal loop at d = 0 is the loop every study analyses.
TEST(SpreadMargin, TheNominalLoopIsTheStudysSampledLoop) {
  const design::DigitalController c = kit_dlqr();
  sim::RobustMarginOptions o;
  o.box_budget = 10;
  const sim::RobustMargin r = spread_margin(plant::kit_rev2(), c, {0.0, 0.0}, o);
  const plant::LinearMatrices m = plant::Motorcycle(plant::kit_rev2()).linearize();
  EXPECT_NEAR(r.nominal_spectral_radius, sim::sampled_loop(plant::plant_model(m), c).spectral_radius, 1e-13);
}

}  // namespace
}  // namespace motobalance::robot
