// initial_summary against the stored response (sim::initial + response_metrics) it replaces, and
// against closed forms on windows of millions of samples.
#include "motobalance/sim/response_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "motobalance/core/error.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/sim/response.hpp"

namespace motobalance::sim {
namespace {

Matrix scalar(double a) { return Matrix::Constant(1, 1, a); }

// The same response stored whole, then measured: what initial_summary must equal.
void expect_as_stored(const Matrix& F, const Matrix& Cy, const Vector& x0, double t_final, double dt,
                      Eigen::Index max_points) {
  const lti::StateSpace sys(F, Matrix::Zero(F.rows(), 1), Cy, Matrix::Zero(Cy.rows(), 1), lti::Timebase(dt));
  const Response full = initial(sys, x0, t_final);
  const std::vector<ResponseSummary> s = initial_summary(F, Cy, x0, t_final, dt, max_points);
  ASSERT_EQ(static_cast<Eigen::Index>(s.size()), Cy.rows());
  const Eigen::Index N = full.t.size();
  for (Eigen::Index q = 0; q < Cy.rows(); ++q) {
    const Vector y = full.output(q);
    const ResponseMetrics m = response_metrics(full.t, y);
    const ResponseSummary& r = s[static_cast<size_t>(q)];
    EXPECT_EQ(r.samples, N);
    const double scale = y.cwiseAbs().maxCoeff();
    EXPECT_NEAR(r.metrics.min, m.min, 1e-13 * scale) << q;
    EXPECT_NEAR(r.metrics.max, m.max, 1e-13 * scale) << q;
    EXPECT_EQ(r.metrics.peak_time, m.peak_time) << q;
    ASSERT_EQ(r.metrics.settling_time.has_value(), m.settling_time.has_value()) << q;
    if (m.settling_time) {
      EXPECT_NEAR(*r.metrics.settling_time, *m.settling_time, 1e-12 * t_final) << q;
    }
    // The thinned trace: every stride-th sample, at most max_points of them.
    EXPECT_LE(r.t.size(), max_points);
    EXPECT_EQ(r.t.size(), (N - 1) / r.stride + 1);
    for (Eigen::Index j = 0; j < r.t.size(); ++j) {
      EXPECT_EQ(r.t(j), full.t(j * r.stride));
      EXPECT_NEAR(r.y(j), y(j * r.stride), 1e-13 * scale);
    }
  }
}

TEST(InitialSummary, EqualsTheStoredResponseAcrossBlocks) {
  // A lightly damped oscillation and a slow real mode (e^{A h} of a 3-state system, h = 1 ms),
  // 3001 samples = 5 blocks and a part; the outputs: a state and a mix of all three.
  const double h = 1e-3, w = 7.0, z = 0.05, a = -0.8;
  Matrix F(3, 3);
  const double sig = -z * w, wd = w * std::sqrt(1 - z * z), e = std::exp(sig * h);
  F << e * std::cos(wd * h), -e * std::sin(wd * h), 0, e * std::sin(wd * h), e * std::cos(wd * h), 0, 0, 0,
      std::exp(a * h);
  Matrix Cy(2, 3);
  Cy << 1, 0, 0, 0.3, -2, 0.5;
  const Vector x0 = Vector::Ones(3);
  expect_as_stored(F, Cy, x0, 3.0, h, 2001);  // stride 2
  expect_as_stored(F, Cy, x0, 3.0, h, 4000);  // every sample
  expect_as_stored(F, Cy, x0, 0.3, h, 7);     // one block, stride 50
}

TEST(InitialSummary, LastSampleOutsideTheBandEndsABlock) {
  // y_k = a^k with a^511 > 0.02 >= a^512: the crossing interpolates to the next block's first
  // sample.
  const double a = std::pow(0.02, 1.0 / 511.5);
  ASSERT_GT(std::pow(a, 511), 0.02);
  ASSERT_LE(std::pow(a, 512), 0.02);
  expect_as_stored(scalar(a), scalar(1.0), Vector::Ones(1), 1.0, 1e-3, 100);
  const ResponseSummary s = initial_summary(scalar(a), scalar(1.0), Vector::Ones(1), 1.0, 1e-3, 100)[0];
  const double y511 = std::pow(a, 511), y512 = std::pow(a, 512);
  EXPECT_NEAR(*s.metrics.settling_time, 0.511 + 1e-3 * (y511 - 0.02) / (y511 - y512), 1e-12);
}

TEST(InitialSummary, MillionsOfSamplesMatchTheClosedForm) {
  // y(t) = e^{-t} sampled at 1 us for 5 s (5 000 001 samples): max 1 at t = 0, min e^{-5}, and
  // the band 0.02 left at ln 50 (within the chord's O(h^2)); a trace of 1001 points.
  const double h = 1e-6;
  const ResponseSummary s =
      initial_summary(scalar(std::exp(-h)), scalar(1.0), Vector::Ones(1), 5.0, h, 1001)[0];
  EXPECT_EQ(s.samples, 5000001);
  EXPECT_EQ(s.metrics.max, 1.0);
  EXPECT_EQ(s.metrics.peak_time, 0.0);
  EXPECT_NEAR(s.metrics.min, std::exp(-5.0), 1e-9);
  ASSERT_TRUE(s.metrics.settling_time.has_value());
  EXPECT_NEAR(*s.metrics.settling_time, std::log(50.0), 1e-8);
  EXPECT_EQ(s.t.size(), 1001);
  EXPECT_EQ(s.stride, 5000);
  EXPECT_NEAR(s.t(1000), 5.0, 1e-12);
  EXPECT_NEAR(s.y(1000), std::exp(-5.0), 1e-9);
}

TEST(InitialSummary, ADivergingSignalIsCutBelowTheLimit) {
  // y_k = (-2)^k: kept while |y| < 1e150, i.e. k <= 498 (2^498 = 8.2e149, 2^499 = 1.6e150);
  // still outside the band at its end, so no settling time. The second output stays finite.
  Matrix F(2, 2);
  F << -2, 0, 0, 0.5;
  const std::vector<ResponseSummary> s =
      initial_summary(F, Matrix::Identity(2, 2), Vector::Ones(2), 1.0, 1e-3, 2001);
  EXPECT_EQ(s[0].samples, 499);
  EXPECT_EQ(s[0].metrics.max, std::ldexp(1.0, 498));
  EXPECT_EQ(s[0].metrics.min, -std::ldexp(1.0, 497));
  EXPECT_EQ(s[0].metrics.peak_time, 498 * 1e-3);
  EXPECT_FALSE(s[0].metrics.settling_time.has_value());
  EXPECT_EQ(s[0].t.size(), 499);
  EXPECT_EQ(s[1].samples, 1001);
  // 0.5^k > 0.02 up to k = 5 (0.03125); the chord to 0.015625 crosses 0.02 at 5 + 0.01125/0.015625.
  EXPECT_NEAR(*s[1].metrics.settling_time, 1e-3 * (5 + 0.01125 / 0.015625), 1e-15);
  // An output that is zero everywhere settles at t_0.
  EXPECT_EQ(initial_summary(F, Matrix::Zero(1, 2), Vector::Ones(2), 1.0, 1e-3, 10)[0].metrics.settling_time,
            0.0);
}

TEST(InitialSummary, BadInputIsRefused) {
  const Matrix F = Matrix::Identity(2, 2);
  const Vector x0 = Vector::Ones(2);
  EXPECT_THROW(initial_summary(Matrix::Identity(2, 3), Matrix::Identity(2, 2), x0, 1, 0.1, 10),
               DimensionError);
  EXPECT_THROW(initial_summary(F, Matrix::Identity(1, 3), x0, 1, 0.1, 10), DimensionError);
  EXPECT_THROW(initial_summary(F, Matrix::Identity(2, 2), Vector::Ones(3), 1, 0.1, 10), DimensionError);
  EXPECT_THROW(initial_summary(F * std::nan(""), Matrix::Identity(2, 2), x0, 1, 0.1, 10), InvalidArgument);
  EXPECT_THROW(initial_summary(F, Matrix::Identity(2, 2), x0, 1, 0.1, 1), InvalidArgument);
  EXPECT_THROW(initial_summary(F, Matrix::Identity(2, 2), x0, 1, 0.0, 10), InvalidArgument);
  EXPECT_THROW(initial_summary(F, Matrix::Identity(2, 2), x0, -1, 0.1, 10), InvalidArgument);
  EXPECT_THROW(initial_summary(F, Matrix::Identity(2, 2), x0, 1, 0.1, 10, 0.0), InvalidArgument);
  // Finite inputs whose first output overflows: no signal to measure.
  EXPECT_THROW(initial_summary(F, Matrix::Constant(1, 2, 1e300), x0 * 1e300, 1, 0.1, 10), InvalidArgument);
  // A first sample beyond the limit (but finite) is kept alone.
  EXPECT_EQ(initial_summary(F, Matrix::Identity(2, 2), x0 * 1e200, 1, 0.1, 10)[0].samples, 1);
}

}  // namespace
}  // namespace motobalance::sim
