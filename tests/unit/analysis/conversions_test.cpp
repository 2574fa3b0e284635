// ss <-> tf <-> zpk conversions, checked against analytic results.
// Built with analysis's tests: the poles and zeros are checked with analysis::pole and zero.
#include "motobalance/lti/conversions.hpp"

#include <gtest/gtest.h>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::lti {
namespace {

// G(s) = 2 (s + 3) / ((s + 1)(s + 2)(s + 4)) = (2 s + 6) / (s^3 + 7 s^2 + 14 s + 8).
TEST(Conversions, TfToSsAndBackIsExact) {
  Polynomial num(2), den(4);
  num << 2, 6;
  den << 1, 7, 14, 8;
  const TransferFunction g = tf(num, den);
  const StateSpace s = ss(g);
  ASSERT_EQ(s.nx(), 3);
  const TransferFunction back = tf(s);
  ASSERT_EQ(back.den().size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back.den()(i), den(i), 1e-12);
  ASSERT_EQ(back.num().size(), 2);
  EXPECT_NEAR(back.num()(0), 2.0, 1e-12);
  EXPECT_NEAR(back.num()(1), 6.0, 1e-12);
  const Zpk z = zpk(s);
  ASSERT_EQ(z.zeros().size(), 1);
  EXPECT_NEAR(z.zeros()(0).real(), -3.0, 1e-12);
  EXPECT_NEAR(z.gain(), 2.0, 1e-12);
  const CVector p = analysis::pole(z);
  EXPECT_NEAR(p(0).real(), -1.0, 1e-12);
  EXPECT_NEAR(p(2).real(), -4.0, 1e-12);
}

TEST(Conversions, BiproperKeepsFeedthrough) {
  Polynomial num(2), den(2);
  num << 3, 1;  // (3 s + 1) / (s + 2) = 3 - 5 / (s + 2)
  den << 1, 2;
  const StateSpace s = ss(tf(num, den));
  EXPECT_DOUBLE_EQ(s.D()(0, 0), 3.0);
  EXPECT_NEAR((s.C() * s.B())(0, 0), -5.0, 1e-14);
  const CVector z = analysis::zero(s);
  ASSERT_EQ(z.size(), 1);
  EXPECT_NEAR(z(0).real(), -1.0 / 3.0, 1e-13);
}

TEST(Conversions, ImproperHasNoRealization) {
  Polynomial num(3), den(1);
  num << 1, 2, 3;
  den << 1;
  EXPECT_THROW(ss(tf(num, den)), InvalidArgument);
}

TEST(Conversions, ComplexZerosRoundTrip) {
  // zeros -1 +- 2i, poles -0.5 +- 3i and -10, gain 4.
  CVector z(2), p(3);
  z << Complex(-1, 2), Complex(-1, -2);
  p << Complex(-0.5, 3), Complex(-0.5, -3), Complex(-10, 0);
  const Zpk g = zpk(z, p, 4.0);
  const Zpk back = zpk(ss(g));
  const CVector zz = analysis::zero(back);
  ASSERT_EQ(zz.size(), 2);
  EXPECT_NEAR(std::abs(zz(0) - Complex(-1, 2)), 0.0, 1e-10);
  EXPECT_NEAR(std::abs(zz(1) - Complex(-1, -2)), 0.0, 1e-10);
  EXPECT_NEAR(back.gain(), 4.0, 1e-12);
  // Frequency response agrees everywhere.
  for (double w : {0.1, 1.0, 3.0, 30.0}) {
    EXPECT_NEAR(std::abs(back(Complex(0, w)) - g(Complex(0, w))), 0.0, 1e-10 * std::abs(g(Complex(0, w))));
  }
}

TEST(Conversions, UnconjugatedPolesRejected) {
  CVector p(1);
  p << Complex(-1, 1);
  EXPECT_THROW(zpk(CVector(0), p, 1.0), InvalidArgument);
}

TEST(Conversions, ChannelOutOfRange) {
  const StateSpace s =
      ss(Matrix::Identity(2, 2) * -1.0, Matrix::Identity(2, 2), Matrix::Identity(2, 2), Matrix::Zero(2, 2));
  EXPECT_THROW(ss2tf(s, 2, 0), DimensionError);
  EXPECT_THROW(tf(s), DimensionError);
  const TransferFunction g = ss2tf(s, 1, 1);  // 1 / (s + 1) with an uncontrollable pole at -1 kept
  EXPECT_EQ(g.order(), 2);
}

}  // namespace
}  // namespace motobalance::lti
