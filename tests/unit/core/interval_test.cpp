#include "motobalance/core/interval.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace motobalance {
namespace {

// The exact result of a double operation is within the interval the same operation gives on point
// intervals: checked against long double (64-bit mantissa on x86-64, exact for + and - of doubles of
// close magnitude and far more precise for * and /).
TEST(Interval, PointOperationsEncloseTheExactResult) {
  const double a = 0.1, b = 0.2;
  const long double sum = static_cast<long double>(a) + static_cast<long double>(b);
  const Interval s = Interval(a) + Interval(b);
  EXPECT_LE(static_cast<long double>(s.lo()), sum);
  EXPECT_GE(static_cast<long double>(s.hi()), sum);
  EXPECT_LT(s.lo(), s.hi());  // widened: a + b is not a double
  const long double q = static_cast<long double>(a) / static_cast<long double>(3.0);
  const Interval d = Interval(a) / Interval(3.0);
  EXPECT_LE(static_cast<long double>(d.lo()), q);
  EXPECT_GE(static_cast<long double>(d.hi()), q);
  const double ulp = std::nextafter(d.hi(), 1.0) - d.hi();
  EXPECT_LE(d.hi() - d.lo(), 4.0 * ulp);  // a few ulps wide
}

// Random points of the operands: their results lie in the result interval, for every operation.
TEST(Interval, ResultsOfPointsOfTheOperandsLieInTheResult) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), t(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    double a0 = u(rng), a1 = u(rng), b0 = u(rng), b1 = u(rng);
    if (a0 > a1) std::swap(a0, a1);
    if (b0 > b1) std::swap(b0, b1);
    if (trial % 2 == 0) {  // positive divisors
      b0 = std::abs(b0) + 0.5;
      b1 = b0 + std::abs(b1);
    }
    const Interval A(a0, a1), B(b0, b1);
    for (int k = 0; k < 5; ++k) {
      const double x = a0 + t(rng) * (a1 - a0), y = b0 + t(rng) * (b1 - b0);
      EXPECT_TRUE((A + B).contains(x + y));
      EXPECT_TRUE((A - B).contains(x - y));
      EXPECT_TRUE((A * B).contains(x * y));
      EXPECT_TRUE((-A).contains(-x));
      if (!B.contains(0.0)) {
        EXPECT_TRUE((A / B).contains(x / y));
      }
    }
  }
}

TEST(Interval, MidAndRadiusCoverTheInterval) {
  const Interval v(1.0, 1.0 + 1e-12);
  EXPECT_LE(v.mid() - v.radius(), v.lo());
  EXPECT_GE(v.mid() + v.radius(), v.hi());
  // The midpoint is rounded to the doubles near 1 (spacing 2.2e-16), the radius covers that.
  EXPECT_GE(v.radius(), 0.5 * (v.hi() - v.lo()));
  EXPECT_LE(v.radius(), 0.5 * (v.hi() - v.lo()) + 2.3e-16);
  EXPECT_DOUBLE_EQ(Interval(-4.0, 2.0).mag(), 4.0);
  // The sharpness that a margin depends on: [2, 3] * [-1, 1] is [-3, 3], not wider than an ulp.
  const Interval p = Interval(2.0, 3.0) * Interval(-1.0, 1.0);
  EXPECT_EQ(p.lo(), std::nextafter(-3.0, -4.0));
  EXPECT_EQ(p.hi(), std::nextafter(3.0, 4.0));
}

TEST(Interval, BadIntervalsAndDivisionByZeroAreRefused) {
  EXPECT_THROW(Interval(1.0, 0.0), InvalidArgument);
  EXPECT_THROW(Interval(std::nan(""), 1.0), InvalidArgument);
  EXPECT_THROW(Interval(0.0, INFINITY), InvalidArgument);
  EXPECT_THROW(Interval(1.0) / Interval(-1.0, 1.0), InvalidArgument);
}

}  // namespace
}  // namespace motobalance
