// embedded::Pid: conditional integration against the bare law under saturation, no derivative
// kick, the reference's sign, and non-finite input. Its agreement with the library's discrete
// PID is tests/unit/robot/embedded_params_test.cpp.
#include "motobalance/embedded/pid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace motobalance::embedded {
namespace {

// Kp = -100, Ki = -500 with backward Euler at Ts = 0.01 (ci0 = Ki Ts), no derivative, 12 V.
Pid<double>::Params integrating(bool anti_windup) { return {-100.0, -5.0, 0.0, 0.0, 0.0, 12.0, anti_windup}; }

TEST(EmbeddedPid, ConditionalIntegrationLimitsWindup) {
  Pid<double> with(integrating(true)), without(integrating(false));
  with.reset(nullptr);
  without.reset(nullptr);
  // 2 s of a lean the motor cannot correct: u = 10 + 0.5 k V unsaturated, at the limit after 4 samples.
  const double lean = 0.1, back = -0.02;
  for (int k = 0; k < 200; ++k) {
    EXPECT_LE(std::abs(with.step(&lean)), 12.0);
    EXPECT_LE(std::abs(without.step(&lean)), 12.0);
  }
  // The bare integral grew to Ki Ts 0.1 200 = -100 V; the clamped one stopped within one increment
  // of the value that reaches the limit, |Kp 0.1 + I| <= 12 + 0.5.
  EXPECT_NEAR(without.integral(), -100.0, 1e-9);
  EXPECT_LE(std::abs(-100.0 * lean + with.integral()), 12.5);
  EXPECT_GE(std::abs(-100.0 * lean + with.integral()), 12.0);
  // The lean reverses: the clamped PID leaves the limit at once, the bare one stays there for
  // (98 - 12) / 0.1 = 860 samples while its integral unwinds.
  int saturated_with = 0, saturated_without = 0;
  for (int k = 0; k < 300; ++k) {
    saturated_with += std::abs(with.step(&back)) >= 12.0;
    saturated_without += std::abs(without.step(&back)) >= 12.0;
  }
  EXPECT_EQ(saturated_with, 0);
  EXPECT_EQ(saturated_without, 300);
}

TEST(EmbeddedPid, DerivativeOnMeasurementAndReference) {
  // kp 2, backward-Euler integral ci0 0.1, derivative ad 0.5, bd 10.
  const Pid<double>::Params p{2.0, 0.1, 0.0, 0.5, 10.0, 100.0, true};
  Pid<double> a(p), b(p);
  const double y0 = 0.3;
  a.reset(nullptr);  // y[-1] = 0: the library's law from rest, the first sample's derivative 10 y0
  b.reset(&y0);      // y[-1] = y0: no kick
  EXPECT_DOUBLE_EQ(a.step(&y0), -(2.0 * y0 + 0.1 * y0 + 10.0 * y0));
  EXPECT_DOUBLE_EQ(b.step(&y0), -(2.0 * y0 + 0.1 * y0));
  // A reference step r moves the proportional and integral terms by (kp + ci0) r, the derivative
  // not at all (u = Kp (r - y) + ...: a positive r raises u).
  Pid<double> c(p), d(p);
  c.reset(&y0);
  d.reset(&y0);
  c.step(&y0);
  d.step(&y0);
  d.set_reference(0.05);
  EXPECT_NEAR(d.step(&y0) - c.step(&y0), (2.0 + 0.1) * 0.05, 1e-15);
}

TEST(EmbeddedPid, NonFiniteInputGivesZeroAndAFault) {
  Pid<float> pid(Pid<float>::Params{2.0f, 0.1f, 0.0f, 0.5f, 10.0f, 12.0f, true});
  pid.reset(nullptr);
  const float y = 0.2f, nan = std::numeric_limits<float>::quiet_NaN(),
              inf = std::numeric_limits<float>::infinity();
  const float u1 = pid.step(&y);
  EXPECT_FALSE(pid.faulted());
  EXPECT_EQ(pid.step(&nan), 0.0f);
  EXPECT_TRUE(pid.faulted());
  EXPECT_EQ(pid.step(&inf), 0.0f);
  // The lost samples left the state alone: the next sample is the one after the first.
  Pid<float> ref(pid.params());
  ref.reset(nullptr);
  EXPECT_EQ(ref.step(&y), u1);
  EXPECT_EQ(pid.step(&y), ref.step(&y));
  EXPECT_TRUE(pid.faulted());  // until reset
  pid.reset(nullptr);
  EXPECT_FALSE(pid.faulted());
  // A state that overflows to infinity also gives 0 and a fault, never a non-finite command.
  Pid<float> big(Pid<float>::Params{0.0f, 3e38f, 0.0f, 0.0f, 0.0f, 12.0f, false});
  big.reset(nullptr);
  const float one = 1.0f;
  big.step(&one);
  const float u = big.step(&one);  // I = 6e38 overflows
  EXPECT_EQ(u, 0.0f);
  EXPECT_TRUE(big.faulted());
}

}  // namespace
}  // namespace motobalance::embedded
