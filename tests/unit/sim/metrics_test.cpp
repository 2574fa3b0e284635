// Response metrics on signals whose metrics are known in closed form or by hand.
#include "motobalance/sim/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"

namespace motobalance::sim {
namespace {

Vector vec(std::initializer_list<double> c) {
  Vector v(static_cast<Eigen::Index>(c.size()));
  Eigen::Index i = 0;
  for (double x : c) v(i++) = x;
  return v;
}

TEST(SettlingTime, ExponentialTendsToLn50) {
  // y = e^{-t}: band 0.02 * max|y| = 0.02, crossed at ln 50 in the continuous limit. On the grid
  // the chord of the convex exponential crosses slightly later, by O(h^2).
  for (double h : {0.01, 1e-4}) {
    const Vector t = time_grid(6.0, h);
    const Vector y = (-t.array()).exp().matrix();
    const std::optional<double> ts = settling_time(t, y);
    ASSERT_TRUE(ts.has_value());
    EXPECT_GT(*ts, std::log(50.0));
    EXPECT_LT(*ts - std::log(50.0), h * h / 4);
    // The chord crossing itself, computed here from its definition.
    const auto k = static_cast<Eigen::Index>(std::floor(std::log(50.0) / h));
    ASSERT_GT(y(k), 0.02);
    ASSERT_LE(y(k + 1), 0.02);
    EXPECT_NEAR(*ts, t(k) + h * (y(k) - 0.02) / (y(k) - y(k + 1)), 1e-14);
  }
  // A 5 % band: ln 20.
  const Vector t = time_grid(6.0, 1e-4);
  EXPECT_NEAR(*settling_time(t, (-t.array()).exp().matrix(), 0.0, 0.05), std::log(20.0), 1e-8);
}

TEST(SettlingTime, InterpolatesTheLastExitByHand) {
  const Vector t = vec({0, 1, 2, 3});
  // Monotone: the last sample outside 0.02 is t = 1 (0.5); the line to (2, 0.01) crosses 0.02.
  EXPECT_DOUBLE_EQ(*settling_time(t, vec({1, 0.5, 0.01, 0})), 1 + 0.48 / 0.49);
  // Sign change inside the last interval: from +0.3 at t = 2 to -0.01 at t = 3 the line crosses
  // the upper edge +0.02 at 2 + 0.28/0.31 (interpolating |y| instead would give 2 + 0.28/0.29).
  const Vector t5 = vec({0, 1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(*settling_time(t5, vec({1, -0.5, 0.3, -0.01, 0.005})), 2 + 0.28 / 0.31);
  // Below the final value: about y_f = 1, from 0.5 at t = 1 to 0.99 at t = 2 crosses 0.98.
  EXPECT_DOUBLE_EQ(*settling_time(t, vec({0, 0.5, 0.99, 1.0}), 1.0), 1 + 0.48 / 0.49);
  // A sample exactly on the band edge is inside.
  EXPECT_DOUBLE_EQ(*settling_time(t, vec({1, 0.5, 0.02, 0.02})), 2.0);
}

TEST(SettlingTime, EdgeCases) {
  const Vector t = vec({0, 0.5, 1.0});
  // Never outside the band: identically zero (or identically the final value) settles at t_0.
  EXPECT_EQ(settling_time(t, Vector::Zero(3)), 0.0);
  EXPECT_EQ(settling_time(vec({2, 3, 4}), Vector::Constant(3, 0.7), 0.7), 2.0);
  // Still outside at the end of the window.
  EXPECT_FALSE(settling_time(t, vec({1, 0.5, 0.3})).has_value());
  const Vector tg = time_grid(3.0, 0.01);
  EXPECT_FALSE(settling_time(tg, tg.array().exp().matrix()).has_value());
  // A single sample is outside by itself (unless it is the final value).
  EXPECT_FALSE(settling_time(vec({0}), vec({1})).has_value());
  // A response that leaves the band late: zero, then a bump, then zero again.
  EXPECT_DOUBLE_EQ(*settling_time(vec({0, 1, 2, 3}), vec({0, 0, 1, 0})), 2 + 0.98);
}

TEST(ResponseMetrics, ExtremesAndPeakTime) {
  const Vector t = vec({0, 0.1, 0.2, 0.3, 0.4});
  const ResponseMetrics m = response_metrics(t, vec({0, -3, 2, 3, 0}));
  EXPECT_EQ(m.min, -3.0);
  EXPECT_EQ(m.max, 3.0);
  EXPECT_EQ(m.peak_time, 0.1);  // |-3| = |3|: the first
  ASSERT_TRUE(m.settling_time.has_value());
  EXPECT_DOUBLE_EQ(*m.settling_time, 0.3 + 0.1 * (3 - 0.06) / 3);
  const ResponseMetrics z = response_metrics(t, Vector::Zero(5));
  EXPECT_EQ(z.min, 0.0);
  EXPECT_EQ(z.max, 0.0);
  EXPECT_EQ(z.peak_time, 0.0);
  EXPECT_EQ(z.settling_time, 0.0);
}

TEST(ResponseMetrics, OfAResponse) {
  // Impulse of 1/(s + 1): e^{-t}, peak at 0, settling near ln 50.
  const lti::StateSpace s =
      lti::ss(Matrix::Constant(1, 1, -1.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1));
  const ResponseMetrics m = response_metrics(impulse(s, 5.0), 0);
  EXPECT_EQ(m.peak_time, 0.0);
  EXPECT_DOUBLE_EQ(m.max, 1.0);
  EXPECT_NEAR(*m.settling_time, std::log(50.0), 2e-5);
}

TEST(StepMetrics, FirstOrder) {
  // 1 - e^{-t/tau}: rise time tau ln 9, no overshoot, settling tau ln 50.
  const double tau = 0.5;
  const Vector t = time_grid(5.0, 1e-4);
  const Vector y = (1.0 - (-t.array() / tau).exp()).matrix();
  const StepMetrics m = step_metrics(t, y, 1.0);
  ASSERT_TRUE(m.rise_time.has_value());
  EXPECT_NEAR(*m.rise_time, tau * std::log(9.0), 1e-8);
  EXPECT_EQ(m.overshoot_percent, 0.0);
  EXPECT_EQ(m.steady_state_error, 0.0);
  EXPECT_NEAR(*m.response.settling_time, tau * std::log(50.0), 1e-8);
}

TEST(StepMetrics, SecondOrderOvershoot) {
  // w^2 / (s^2 + 2 zeta w s + w^2) scaled by 0.8: overshoot 100 e^{-pi zeta / sqrt(1 - zeta^2)} %,
  // peak at pi / wd, steady-state error 0.2.
  const double w = 4.0, zeta = 0.4, wd = w * std::sqrt(1 - zeta * zeta);
  const lti::TransferFunction g = lti::tf(vec({0.8 * w * w}), vec({1, 2 * zeta * w, w * w}));
  const Response r = step(g, 6.0, 1e-4);
  const StepMetrics m = step_metrics(r.t, r.output(0), 0.8);
  EXPECT_NEAR(m.overshoot_percent, 100 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta)),
              1e-5);
  EXPECT_NEAR(m.response.peak_time, std::numbers::pi / wd, 1e-4);
  EXPECT_NEAR(m.steady_state_error, 0.2, 1e-15);
  ASSERT_TRUE(m.rise_time.has_value());
  EXPECT_GT(*m.rise_time, 0.0);
  // The envelope bounds the settling time: e^{-zeta w t} / sqrt(1 - zeta^2) <= 2 % of the
  // largest deviation (the initial 0.8) relative to 0.8, i.e. t <= ln(50 / sqrt(1 - zeta^2)) / (zeta w).
  ASSERT_TRUE(m.response.settling_time.has_value());
  EXPECT_LT(*m.response.settling_time, std::log(50.0 / std::sqrt(1 - zeta * zeta)) / (zeta * w));
}

TEST(StepMetrics, DegenerateAndNotRisen) {
  const Vector t = vec({0, 1, 2});
  const StepMetrics flat = step_metrics(t, Vector::Zero(3), 0.0);
  EXPECT_FALSE(flat.rise_time.has_value());
  EXPECT_EQ(flat.overshoot_percent, 0.0);
  EXPECT_EQ(flat.steady_state_error, 1.0);
  // Reaches 50 % only: no rise time, and still outside the band.
  const StepMetrics slow = step_metrics(t, vec({0, 0.25, 0.5}), 1.0);
  EXPECT_FALSE(slow.rise_time.has_value());
  EXPECT_FALSE(slow.response.settling_time.has_value());
  // Negative final value: the figures are relative to the direction of the step.
  const StepMetrics neg = step_metrics(vec({0, 1, 2, 3}), vec({0, -0.5, -1.2, -1.0}), -1.0);
  EXPECT_NEAR(neg.overshoot_percent, 20.0, 1e-12);
  EXPECT_NEAR(*neg.rise_time, (1 + 0.4 / 0.7) - 0.2, 1e-12);  // t90 on [1, 2], t10 on [0, 1]
  EXPECT_EQ(neg.steady_state_error, 2.0);
}

TEST(ResponseMetrics, Errors) {
  const Vector t = vec({0, 1, 2});
  EXPECT_THROW(response_metrics(t, vec({1, 2})), DimensionError);
  EXPECT_THROW(response_metrics(Vector(0), Vector(0)), DimensionError);
  EXPECT_THROW(response_metrics(vec({0, 1, 1}), vec({1, 2, 3})), InvalidArgument);
  EXPECT_THROW(response_metrics(t, vec({1, std::nan(""), 3})), InvalidArgument);
  EXPECT_THROW(settling_time(t, vec({1, 2, 3}), INFINITY), InvalidArgument);
  EXPECT_THROW(settling_time(t, vec({1, 2, 3}), 0.0, 0.0), InvalidArgument);
  EXPECT_THROW(settling_time(t, vec({1, 2, 3}), 0.0, 1.0), InvalidArgument);
  EXPECT_THROW(step_metrics(t, vec({1, 2, 3}), std::nan("")), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::sim
