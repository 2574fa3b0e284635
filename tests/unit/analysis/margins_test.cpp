// Gain and phase margins: analytic loops (continuous and discrete, several crossovers), the
// thesis's loops against GNU Octave, and loops whose margins contradict their stability.
#include "motobalance/analysis/margins.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../design/thesis_plant.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "support/polynomial.hpp"

namespace motobalance::analysis {
namespace {

using lti::Polynomial;
constexpr double kDeg = 180.0 / std::numbers::pi;

using motobalance::testing::poly;

TEST(Margin, ThirdOrderWithIntegrator) {
  // L = K / (s (s + 1)(s + 2)): phase -180 at w = sqrt(2), where |L| = K / 6.
  for (double K : {0.5, 2.0, 9.0}) {
    const auto L = lti::tf(poly({K}), poly({1.0, 3.0, 2.0, 0.0}));
    const Margins m = margin(L);
    ASSERT_EQ(m.gain_margins.size(), 1u) << K;
    EXPECT_NEAR(m.gain_margins[0].frequency, std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(m.gain_margins[0].gain, 6.0 / K, 1e-12);
    EXPECT_NEAR(m.gain_margin->gain_db, 20.0 * std::log10(6.0 / K), 1e-10);
    // Gain crossover: w^2 (w^2 + 1)(w^2 + 4) = K^2; PM = 90 - atan(w) - atan(w / 2).
    ASSERT_EQ(m.phase_margins.size(), 1u);
    const double wc = m.phase_margins[0].frequency;
    EXPECT_NEAR(wc * wc * (wc * wc + 1.0) * (wc * wc + 4.0), K * K, 1e-11 * K * K);
    EXPECT_NEAR(m.phase_margins[0].phase_deg, 90.0 - (std::atan(wc) + std::atan(wc / 2.0)) * kDeg, 1e-10);
    // Stable exactly for K < 6, and the margins say the same for this open-loop stable loop.
    EXPECT_EQ(m.closed_loop_stability, K < 6.0 ? Stability::kStable : Stability::kUnstable);
    EXPECT_EQ(m.open_loop_unstable, 0);
  }
}

TEST(Margin, EveryPhaseCrossoverIsReported) {
  // L = K / (s + 1)^8: -8 atan(w) = -180 and -540 deg at w = tan(22.5 deg), tan(67.5 deg).
  const double K = 3.0;
  Polynomial den = poly({1.0});
  for (int i = 0; i < 8; ++i) den = lti::poly_mul(den, poly({1.0, 1.0}));
  const Margins m = margin(lti::tf(poly({K}), den));
  ASSERT_EQ(m.gain_margins.size(), 2u);
  const double w1 = std::tan(std::numbers::pi / 8.0), w2 = std::tan(3.0 * std::numbers::pi / 8.0);
  EXPECT_NEAR(m.gain_margins[0].frequency, w1, 1e-12);
  EXPECT_NEAR(m.gain_margins[1].frequency, w2, 1e-12);
  EXPECT_NEAR(m.gain_margins[0].gain, std::pow(1.0 + w1 * w1, 4.0) / K, 1e-10);
  EXPECT_NEAR(m.gain_margins[1].gain, std::pow(1.0 + w2 * w2, 4.0) / K, 1e-9);
  EXPECT_NEAR(m.gain_margin->frequency, w1, 1e-12);  // the critical one: closest to 0 dB
}

TEST(Margin, DiscreteLoop) {
  // L(z) = K / (z (z - 1)), Ts = 0.1: on the circle arg L = -3 theta / 2 - 90 deg, so -180 at
  // theta = pi/3 where |L| = K / (2 sin(theta/2)) = K; |L| = 1 at theta = 2 asin(K / 2).
  const double K = 0.5, Ts = 0.1;
  const Margins m = margin(lti::tf(poly({K}), poly({1.0, -1.0, 0.0}), Ts));
  ASSERT_EQ(m.gain_margins.size(), 1u);
  EXPECT_NEAR(m.gain_margins[0].frequency, std::numbers::pi / (3.0 * Ts), 1e-11);
  EXPECT_NEAR(m.gain_margins[0].gain, 1.0 / K, 1e-12);
  ASSERT_EQ(m.phase_margins.size(), 1u);
  const double theta = 2.0 * std::asin(K / 2.0);
  EXPECT_NEAR(m.phase_margins[0].frequency, theta / Ts, 1e-11);
  EXPECT_NEAR(m.phase_margins[0].phase_deg, 90.0 - 1.5 * theta * kDeg, 1e-10);
  // GNU Octave 7.3 / control 3.4.0, margin(tf(0.5, [1 -1 0], 0.1)): gm 2 at 10.471975511966,
  // pm 46.5674634422102 at 5.05360510284157.
  EXPECT_NEAR(m.phase_margins[0].phase_deg, 46.5674634422102, 1e-9);
  EXPECT_EQ(m.closed_loop_stability, Stability::kStable);  // z^2 - z + 0.5: |z| = 0.707
}

TEST(Margin, DiscretePhaseCrossoverAtNyquistFrequency) {
  // L(z) = K / (z + 0.5): real and negative only at z = -1, where L = -2 K.
  const double K = 0.2, Ts = 0.01;
  const Margins m = margin(lti::tf(poly({K}), poly({1.0, 0.5}), Ts));
  ASSERT_EQ(m.gain_margins.size(), 1u);
  EXPECT_DOUBLE_EQ(m.gain_margins[0].frequency, std::numbers::pi / Ts);
  EXPECT_NEAR(m.gain_margins[0].gain, 1.0 / (2.0 * K), 1e-14);
  EXPECT_TRUE(m.phase_margins.empty());  // |L| <= 0.4 everywhere
  EXPECT_FALSE(m.phase_margin.has_value());
}

TEST(Margin, StaticNegativeGainCrossesAtDc) {
  const Margins m = margin(lti::tf(poly({-2.0}), poly({1.0})));
  ASSERT_EQ(m.gain_margins.size(), 1u);
  EXPECT_EQ(m.gain_margins[0].frequency, 0.0);
  EXPECT_DOUBLE_EQ(m.gain_margins[0].gain, 0.5);
}

TEST(Margin, ThesisPidtuneLoopAgainstOctave) {
  // GNU Octave 7.3 / control 3.4.0 on the appendix .2 plant with the thesis's pidtune gains
  // Kp = -256, Ki = -733, Kd = -22.4: margin(G * tf([-22.4 -256 -733], [1 0])) gives
  // gm = 0.465298597061374 at 5.03659987385202 rad/s, pm = 59.9127486820842 at 19.9520323566569.
  const auto C = lti::tf(poly({-22.4, -256.0, -733.0}), poly({1.0, 0.0}));
  const Margins m = margin(lti::series(C, testing::thesis_plant()));
  ASSERT_EQ(m.gain_margins.size(), 1u);
  ASSERT_EQ(m.phase_margins.size(), 1u);
  EXPECT_NEAR(m.gain_margins[0].gain, 0.465298597061374, 1e-9);
  EXPECT_NEAR(m.gain_margins[0].frequency, 5.03659987385202, 1e-9);
  EXPECT_NEAR(m.phase_margins[0].phase_deg, 59.9127486820842, 1e-8);
  EXPECT_NEAR(m.phase_margins[0].frequency, 19.9520323566569, 1e-8);
  // The thesis says "crossover 20 rad/s, PM 60 deg": true within its rounding.
  EXPECT_NEAR(m.phase_margins[0].frequency, 20.0, 0.05);
  EXPECT_NEAR(m.phase_margins[0].phase_deg, 60.0, 0.1);
  // Open-loop unstable (P = 1), closed loop stable (Z = 0): one counter-clockwise encirclement.
  EXPECT_EQ(m.open_loop_unstable, 1);
  EXPECT_EQ(m.closed_loop_unstable, 0);
  EXPECT_EQ(m.nyquist_encirclements, -1);
  EXPECT_EQ(m.closed_loop_stability, Stability::kStable);
  EXPECT_LT(m.gain_margin->gain, 1.0);  // a lower gain margin: less gain destabilizes
}

TEST(Margin, PositiveMarginsDoNotProveStability) {
  // The thesis's Ziegler-Nichols PD, C = -55.1 s - 6209: every margin is positive (Octave:
  // pm = 36.3623194328408 at 0.00590364964902447 rad/s), yet a closed-loop pole sits at
  // s = +0.0020 (printed as "0" in §3.1.2.2).
  const auto C = lti::tf(poly({-55.1, -6209.0}), poly({1.0}));
  const Margins m = margin(lti::series(C, testing::thesis_plant()));
  ASSERT_TRUE(m.phase_margin.has_value());
  EXPECT_NEAR(m.phase_margin->phase_deg, 36.3623194328408, 1e-7);
  EXPECT_NEAR(m.phase_margin->frequency, 0.00590364964902447, 1e-12);
  for (const auto& p : m.phase_margins) EXPECT_GT(p.phase_deg, 0.0);
  for (const auto& g : m.gain_margins) EXPECT_GT(g.gain_db, 0.0);
  EXPECT_EQ(m.closed_loop_stability, Stability::kUnstable);
  EXPECT_EQ(m.closed_loop_unstable, 1);
  EXPECT_EQ(m.nyquist_encirclements, 0);  // Z - P = 1 - 1: the required encirclement is missing
  EXPECT_NEAR(m.closed_loop_poles(0).real(), 0.001998318912768701, 1e-12);
}

TEST(Margin, StateSpaceLoopAndErrors) {
  const Margins a = margin(testing::thesis_plant_ss());
  const Margins b = margin(testing::thesis_plant());
  ASSERT_EQ(a.gain_margins.size(), b.gain_margins.size());
  EXPECT_EQ(a.open_loop_unstable, 1);
  EXPECT_THROW(margin(lti::tf(poly({0.0}), poly({1.0, 1.0}))), InvalidArgument);
  const lti::StateSpace mimo =
      lti::ss(-Matrix::Identity(2, 2), Matrix::Identity(2, 2), Matrix::Identity(2, 2), Matrix::Zero(2, 2));
  EXPECT_THROW(margin(mimo), DimensionError);
}

}  // namespace
}  // namespace motobalance::analysis
