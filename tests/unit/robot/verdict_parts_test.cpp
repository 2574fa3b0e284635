// The pieces of the verdict: the robot's embedded controller of a digital controller
// (robot::RobotController), the margins at the plant input of a sampled-data loop
// (sim::sampled_margins); the region-of-attraction search has its own tests
// (region_of_attraction_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/robot_controller.hpp"
#include "motobalance/sim/sampled_data.hpp"

namespace motobalance::robot {
namespace {

constexpr double kDeg = 0.017453292519943295;
constexpr double kTs = 0.01;

struct Kit {
  plant::LinearMatrices lm = plant::Motorcycle(plant::kit_rev2()).linearize();
  lti::StateSpace siso = plant::plant_model(lm);
  Matrix Q = Eigen::Vector3d(100.0, 0.25, 1e-5).asDiagonal();
  Matrix R = Matrix::Constant(1, 1, 0.0069);
  Matrix K = design::lqr(lm.A, lm.B, Q, R).K;
};
const Kit& kit() {
  static const Kit k;
  return k;
}

TEST(RobotController, StateFeedbackIsSaturatedMinusKx) {
  const RobotController c(design::realize_state_feedback(kit().K, kTs), 12.0);
  EXPECT_EQ(c.inputs(), 3);
  RobotController run = c;
  run.reset(nullptr);
  const float y[3] = {0.001f, -0.002f, 3.0f};
  const double v = kit().K(0) * 0.001 + kit().K(1) * -0.002 + kit().K(2) * 3.0;
  EXPECT_NEAR(run.step(y), -v, 1e-5 * std::abs(v));
  const float far[3] = {1.0f, 0.0f, 0.0f};
  EXPECT_EQ(std::abs(run.step(far)), 12.0f);  // saturated at ±V_max
  const float bad[3] = {NAN, 0.0f, 0.0f};
  EXPECT_EQ(run.step(bad), 0.0f);
  EXPECT_TRUE(run.faulted());
  EXPECT_FALSE(c.faulted());  // the copy is its own controller
}

// The Tustin compensator starts from the law state of x̂_0: its first command is -K x̂_0 exactly
// (the continuous compensator's output at t = 0), not the zero state's -D_d θ_0.
TEST(RobotController, EmulatedCompensatorStartsFromTheEstimate) {
  const CVector poles = analysis::pole(design::state_feedback_loop(kit().siso, kit().K)) * 5.0;
  const Matrix L = design::observer_gain(kit().lm.A, kit().lm.C, poles).L;
  const design::DigitalController dc = design::realize_emulated_compensator(kit().siso, kit().K, L, kTs);
  RobotController c(dc, 1e6);
  EXPECT_EQ(c.inputs(), 1);
  const float theta0 = 0.01f;
  const float x0[3] = {theta0, 0.0f, 0.0f};
  c.reset(x0);
  const float y[1] = {theta0};
  const double expected = -kit().K(0) * theta0;
  EXPECT_NEAR(c.step(y), expected, 1e-5 * std::abs(expected));
  c.reset(nullptr);  // the zero state: the first command is the feedthrough alone
  EXPECT_NEAR(c.step(y), -dc.law.D()(0, 0) * theta0, 1e-4 * std::abs(dc.law.D()(0, 0) * theta0));
}

// The gain margins bracket the gains k at the plant input that keep the loop stable: checked
// against the spectral radius of the loop with k B in place of B, just inside and outside each.
TEST(SampledMargins, GainMarginsBracketTheStableGains) {
  const design::DigitalController dc = design::realize_state_feedback(kit().K, kTs);
  const sim::SampledMargins m = sim::sampled_margins(kit().siso, dc);
  ASSERT_TRUE(m.gain_lower.has_value());
  EXPECT_GT(*m.gain_lower, 0.0);  // open-loop unstable: too little gain loses the robot
  EXPECT_LT(*m.gain_lower, 1.0);
  const auto rho = [&](double k) {
    const lti::StateSpace scaled(kit().siso.A(), k * kit().siso.B(), kit().siso.C(), kit().siso.D(),
                                 kit().siso.timebase());
    return sim::sampled_loop(scaled, dc).spectral_radius;
  };
  EXPECT_LT(rho(*m.gain_lower * 1.01), 1.0);
  EXPECT_GT(rho(*m.gain_lower * 0.99), 1.0);
  if (m.gain_upper) {
    EXPECT_LT(rho(*m.gain_upper * 0.99), 1.0);
    EXPECT_GT(rho(*m.gain_upper * 1.01), 1.0);
  }
  ASSERT_TRUE(m.phase_margin_deg && m.delay_margin && m.crossover);
  EXPECT_GT(*m.phase_margin_deg, 0.0);
  EXPECT_NEAR(*m.delay_margin, *m.phase_margin_deg * kDeg / *m.crossover, 1e-12);
}

}  // namespace
}  // namespace motobalance::robot
