// embedded::StateFeedback and DelayAwareStateFeedback: the limit, the held command being the
// applied one, and non-finite input. Agreement with the library: tests/unit/robot/embedded_params_test.cpp.
#include "motobalance/embedded/state_feedback.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace motobalance::embedded {
namespace {

TEST(EmbeddedStateFeedback, NeverBeyondTheLimit) {
  StateFeedback<float, 3> sf(StateFeedback<float, 3>::Params{{-400.0f, -40.0f, -0.5f}, 12.0f});
  sf.reset(nullptr);
  std::mt19937 rng(1);
  std::normal_distribution<float> g(0.0f, 0.2f);
  bool high = false, low = false;
  for (int k = 0; k < 1000; ++k) {
    const float x[3] = {g(rng), g(rng), 100.0f * g(rng)};
    const float u = sf.step(x);
    ASSERT_LE(std::abs(u), 12.0f);
    const float v = -400.0f * x[0] - 40.0f * x[1] - 0.5f * x[2];
    if (std::abs(v) < 12.0f) {
      EXPECT_FLOAT_EQ(u, -v);  // u = -K x inside the limit
    }
    high = high || u == 12.0f;
    low = low || u == -12.0f;
  }
  EXPECT_TRUE(high && low);
}

TEST(EmbeddedStateFeedback, NonFiniteStateGivesZeroAndAFault) {
  StateFeedback<double, 2> sf(StateFeedback<double, 2>::Params{{1.0, 2.0}, 5.0});
  sf.reset(nullptr);
  const double bad[2] = {0.1, std::numeric_limits<double>::quiet_NaN()};
  const double good[2] = {0.1, 0.2};
  EXPECT_EQ(sf.step(bad), 0.0);
  EXPECT_TRUE(sf.faulted());
  EXPECT_DOUBLE_EQ(sf.step(good), -0.5);
  EXPECT_TRUE(sf.faulted());
  sf.reset(nullptr);
  EXPECT_FALSE(sf.faulted());
  // A non-finite gain (a broken Params) too.
  StateFeedback<double, 2> broken(
      StateFeedback<double, 2>::Params{{1.0, std::numeric_limits<double>::infinity()}, 5.0});
  broken.reset(nullptr);
  EXPECT_EQ(broken.step(good), 0.0);
  EXPECT_TRUE(broken.faulted());
}

TEST(EmbeddedDelayAwareStateFeedback, HeldCommandIsTheAppliedOne) {
  // v = x0 - 0.5 c with c = -u_prev; limit 1.
  DelayAwareStateFeedback<double, 3> sf(
      DelayAwareStateFeedback<double, 3>::Params{{1.0, 0.0, 0.0}, 0.5, 1.0});
  sf.reset(nullptr);
  const double big[3] = {10.0, 0.0, 0.0}, zero[3] = {0.0, 0.0, 0.0};
  EXPECT_DOUBLE_EQ(sf.step(big), -1.0);  // v = 10, saturated
  // The held command is the applied -1, not the unsaturated -10: v = 0.5 (-1) = -0.5.
  EXPECT_DOUBLE_EQ(sf.step(zero), 0.5);
  // A command applied otherwise (a rounded duty) replaces it: v = 0.5 0.2.
  sf.applied(0.2);
  EXPECT_DOUBLE_EQ(sf.step(zero), -0.1);
  // A lost sample holds 0 (the command it returns).
  const double nan[3] = {std::nan(""), 0.0, 0.0};
  EXPECT_EQ(sf.step(nan), 0.0);
  EXPECT_TRUE(sf.faulted());
  EXPECT_EQ(sf.held_command(), 0.0);
  EXPECT_DOUBLE_EQ(sf.step(big), -1.0);
}

}  // namespace
}  // namespace motobalance::embedded
