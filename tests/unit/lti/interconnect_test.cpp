// MATLAB's model arithmetic (C * G, G1 + G2, -G, k * G), feedback through a scalar gain and the
// tf coefficient lists, checked against closed loops and sums worked out by hand.
#include "motobalance/lti/interconnect.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"

namespace motobalance::lti {
namespace {

Polynomial coeffs(std::initializer_list<double> c) {
  Polynomial p(static_cast<Eigen::Index>(c.size()));
  Eigen::Index i = 0;
  for (const double v : c) p(i++) = v;
  return p;
}

void expect_tf(const TransferFunction& g, const Polynomial& num, const Polynomial& den, double tol = 1e-12) {
  ASSERT_EQ(g.num().size(), num.size());
  ASSERT_EQ(g.den().size(), den.size());
  for (Eigen::Index i = 0; i < num.size(); ++i) EXPECT_NEAR(g.num()(i), num(i), tol) << "num " << i;
  for (Eigen::Index i = 0; i < den.size(); ++i) EXPECT_NEAR(g.den()(i), den(i), tol) << "den " << i;
}

// C (sI - A)^{-1} B + D at s, written out here rather than taken from analysis::freqresp.
CMatrix response(const StateSpace& g, Complex s) {
  const Eigen::Index n = g.nx();
  const CMatrix M = s * CMatrix::Identity(n, n) - g.A().cast<Complex>();
  return g.C().cast<Complex>() * M.partialPivLu().solve(g.B().cast<Complex>()) + g.D().cast<Complex>();
}

const Complex kPoints[] = {{0.0, 0.3}, {0.0, 1.0}, {0.5, 2.0}, {0.0, 7.0}};

TEST(TfLists, EqualTheVectorFactory) {
  expect_tf(tf({1, 2}, {1, 3, 2}), coeffs({1, 2}), coeffs({1, 3, 2}));
  // Normalized to a monic denominator and trimmed like the Polynomial overload.
  const TransferFunction a = tf({0, 2, 4}, {2, 6, 4});
  const TransferFunction b = tf(coeffs({0, 2, 4}), coeffs({2, 6, 4}));
  expect_tf(a, b.num(), b.den(), 0.0);
  expect_tf(a, coeffs({1, 2}), coeffs({1, 3, 2}));
  const TransferFunction d = tf({1}, {1, -0.5}, 0.1);
  EXPECT_TRUE(d.is_discrete());
  EXPECT_DOUBLE_EQ(d.ts(), 0.1);
  expect_tf(d, coeffs({1}), coeffs({1, -0.5}));
  expect_tf(tf({}, {1, 1}), coeffs({0}), coeffs({1, 1}));
  EXPECT_THROW(tf({1}, {}), InvalidArgument);
  EXPECT_THROW(tf({1}, {0, 0}), InvalidArgument);
  EXPECT_THROW(tf({1}, {1, 1}, -0.1), InvalidArgument);
}

// MATLAB's feedback(C*G, 1) for C = (s + 2) / (s + 5), G = 1 / (s (s + 1)):
// C G = (s + 2) / (s^3 + 6 s^2 + 5 s), so T = (s + 2) / (s^3 + 6 s^2 + 6 s + 2).
TEST(ModelArithmetic, UnityFeedbackOfTheSeriesLoop) {
  const TransferFunction C = tf({1, 2}, {1, 5});
  const TransferFunction G = tf({1}, {1, 1, 0});
  expect_tf(C * G, coeffs({1, 2}), coeffs({1, 6, 5, 0}));
  expect_tf(feedback(C * G, 1), coeffs({1, 2}), coeffs({1, 6, 6, 2}));
  // Positive unity feedback L / (1 - L) and feedback through a gain 3: L / (1 + 3 L).
  expect_tf(feedback(C * G, 1, +1), coeffs({1, 2}), coeffs({1, 6, 4, -2}));
  expect_tf(feedback(C * G, 3), coeffs({1, 2}), coeffs({1, 6, 8, 6}));
  // The gain -1 is positive feedback (MATLAB's reading), not a sign.
  expect_tf(feedback(C * G, -1), coeffs({1, 2}), coeffs({1, 6, 4, -2}));

  // The same loop in state space, at a few points of the plane.
  const StateSpace Cs = ss(C), Gs = ss(G);
  const StateSpace T = feedback(Cs * Gs, 1);
  EXPECT_EQ(T.nx(), 3);
  for (const Complex s : kPoints) {
    const Complex expected = (s + 2.0) / (s * s * s + 6.0 * s * s + 6.0 * s + 2.0);
    EXPECT_NEAR(std::abs(response(T, s)(0, 0) - expected), 0.0, 1e-12 * std::abs(expected)) << s;
  }
}

// Series in MATLAB's order: with G 2x1 and C 1x2, C * G is 1x1 (G first) and G * C is 2x2.
TEST(ModelArithmetic, ProductIsSeriesWithTheRightOperandFirst) {
  Matrix Ag(2, 2), Bg(2, 1), Cg(2, 2), Dg(2, 1);
  Ag << -1, 0.5, 0, -2;
  Bg << 1, 1;
  Cg << 1, 0, 0.5, 1;
  Dg << 0, 0.25;
  Matrix Ac(1, 1), Bc(1, 2), Cc(1, 1), Dc(1, 2);
  Ac << -3;
  Bc << 1, -1;
  Cc << 2;
  Dc << 0.5, 1;
  const StateSpace G = ss(Ag, Bg, Cg, Dg), C = ss(Ac, Bc, Cc, Dc);

  const StateSpace CG = C * G;
  const StateSpace S = series(G, C);
  ASSERT_EQ(CG.ny(), 1);
  ASSERT_EQ(CG.nu(), 1);
  EXPECT_EQ(CG.A(), S.A());
  EXPECT_EQ(CG.B(), S.B());
  EXPECT_EQ(CG.C(), S.C());
  EXPECT_EQ(CG.D(), S.D());
  const StateSpace GC = G * C;
  ASSERT_EQ(GC.ny(), 2);
  ASSERT_EQ(GC.nu(), 2);
  for (const Complex s : kPoints) {
    const CMatrix g = response(G, s), c = response(C, s);
    EXPECT_NEAR((response(CG, s) - c * g).norm(), 0.0, 1e-12 * (c * g).norm()) << s;
    EXPECT_NEAR((response(GC, s) - g * c).norm(), 0.0, 1e-12 * (g * c).norm()) << s;
  }
  EXPECT_THROW(C * C, DimensionError);  // 1 output into 2 inputs
}

// 1 / (s + 1) + 2 / (s + 3) = (3 s + 5) / (s^2 + 4 s + 3); the difference is (1 - s) / (...).
TEST(ModelArithmetic, SumDifferenceNegationAndGain) {
  const TransferFunction a = tf({1}, {1, 1}), b = tf({2}, {1, 3});
  expect_tf(a + b, coeffs({3, 5}), coeffs({1, 4, 3}));
  expect_tf(a - b, coeffs({-1, 1}), coeffs({1, 4, 3}));
  expect_tf(-a, coeffs({-1}), coeffs({1, 1}));
  expect_tf(2.5 * a, coeffs({2.5}), coeffs({1, 1}));
  expect_tf(a * 2.5, coeffs({2.5}), coeffs({1, 1}));

  const StateSpace as = ss(a), bs = ss(b);
  for (const Complex s : kPoints) {
    const Complex ra = 1.0 / (s + 1.0), rb = 2.0 / (s + 3.0);
    EXPECT_NEAR(std::abs(response(as + bs, s)(0, 0) - (ra + rb)), 0.0, 1e-12) << s;
    EXPECT_NEAR(std::abs(response(as - bs, s)(0, 0) - (ra - rb)), 0.0, 1e-12) << s;
    EXPECT_NEAR(std::abs(response(-as, s)(0, 0) + ra), 0.0, 1e-12) << s;
    EXPECT_NEAR(std::abs(response(-2.0 * bs, s)(0, 0) + 2.0 * rb), 0.0, 1e-12) << s;
    EXPECT_NEAR(std::abs(response(bs * -2.0, s)(0, 0) + 2.0 * rb), 0.0, 1e-12) << s;
  }
  EXPECT_EQ((as + bs).nx(), 2);
  EXPECT_EQ((3.0 * as).nx(), 1);
}

TEST(ModelArithmetic, RefusesMixedTimebasesAndBadGains) {
  const TransferFunction c = tf({1}, {1, 1}), d = tf({1}, {1, -0.5}, 0.1);
  EXPECT_THROW(c * d, TimebaseError);
  EXPECT_THROW(c + d, TimebaseError);
  EXPECT_THROW(c - d, TimebaseError);
  EXPECT_THROW(ss(c) * ss(d), TimebaseError);
  EXPECT_THROW(ss(c) + ss(d), TimebaseError);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(nan * c, InvalidArgument);
  EXPECT_THROW(ss(c) * nan, InvalidArgument);
  EXPECT_THROW(feedback(c, nan), InvalidArgument);
  EXPECT_THROW(feedback(ss(c), nan), InvalidArgument);
  EXPECT_THROW(feedback(c, 1, 0), InvalidArgument);
  EXPECT_THROW(feedback(ss(c), 1, 2), InvalidArgument);
  // feedback(L, 1, +1) with L = 1 has no solution (1 - L = 0); a 2x1 model has no k I loop.
  EXPECT_THROW(feedback(tf({1}, {1}), 1, +1), NoSolution);
  EXPECT_THROW(feedback(ss(Matrix::Ones(2, 1)), 1), DimensionError);
}

// A MIMO unity loop: feedback(G, 1) = (I + G)^{-1} G for a square static gain G.
TEST(ModelArithmetic, ScalarGainFeedbackOfASquareModel) {
  Matrix D(2, 2);
  D << 1, 2, 0, 3;
  const StateSpace T = feedback(ss(D), 1);
  const Matrix expected = (Matrix::Identity(2, 2) + D).inverse() * D;
  EXPECT_NEAR((T.D() - expected).norm(), 0.0, 1e-14);
  const StateSpace H = feedback(ss(D), 0.5, +1);
  const Matrix expected_h = (Matrix::Identity(2, 2) - 0.5 * D).inverse() * D;
  EXPECT_NEAR((H.D() - expected_h).norm(), 0.0, 1e-14);
}

}  // namespace
}  // namespace motobalance::lti
