// balred: the Hankel singular values of first-order systems (closed form), the truncation error
// between the first discarded value and the bound, unstable modes kept exactly, and the errors.
#include "motobalance/design/balred.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "motobalance/analysis/norms.hpp"
#include "motobalance/core/eig.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/interconnect.hpp"

namespace motobalance::design {
namespace {

using lti::StateSpace;

// Σ_i c_i / (s + a_i) in diagonal form.
StateSpace modal(const Vector& a, const Vector& b, const Vector& c) {
  return StateSpace(Matrix((-a).asDiagonal()), b, c.transpose(), Matrix::Zero(1, 1));
}

TEST(Balred, FirstOrderHankelValueIsBcOverTwoA) {
  // 2 / (s + 3) realized as b = 4, c = 0.5: P = b²/(2a), Q = c²/(2a), σ = |b c| / (2a) = 1/3.
  const BalredResult r =
      balred(modal(Vector::Constant(1, 3.0), Vector::Constant(1, 4.0), Vector::Constant(1, 0.5)), 1);
  ASSERT_EQ(r.hankel_sv.size(), 1);
  EXPECT_NEAR(r.hankel_sv(0), 1.0 / 3.0, 1e-14);
  EXPECT_EQ(r.error_bound, 0.0);
  // Balanced: the reduced realization's b and c are equal (σ = b²/(2a) = c²/(2a)).
  EXPECT_NEAR(std::abs(r.reduced.B()(0, 0)), std::abs(r.reduced.C()(0, 0)), 1e-12);
  EXPECT_NEAR(r.reduced.A()(0, 0), -3.0, 1e-12);
}

TEST(Balred, TruncationErrorLiesBetweenTheFirstDiscardedValueAndTheBound) {
  const Vector a = (Vector(4) << 1.0, 4.0, 30.0, 200.0).finished();
  const Vector b = (Vector(4) << 1.0, 2.0, -3.0, 5.0).finished();
  const Vector c = (Vector(4) << 1.0, 1.5, 2.0, 40.0).finished();
  const StateSpace g = modal(a, b, c);
  for (Eigen::Index order = 1; order <= 3; ++order) {
    const BalredResult r = balred(g, order);
    ASSERT_EQ(r.reduced.nx(), order);
    ASSERT_EQ(r.hankel_sv.size(), 4);
    EXPECT_TRUE(std::is_sorted(r.hankel_sv.data(), r.hankel_sv.data() + 4, std::greater<double>()));
    const double err = analysis::hinfnorm(g - r.reduced).value;
    EXPECT_GE(err, r.hankel_sv(order) * (1 - 1e-6)) << order;
    EXPECT_LE(err, r.error_bound * (1 + 1e-6)) << order;
    EXPECT_NEAR(r.error_bound, 2.0 * r.hankel_sv.tail(4 - order).sum(), 1e-15);
  }
  // Full order: the same transfer function.
  EXPECT_LT(analysis::hinfnorm(g - balred(g, 4).reduced).value, 1e-10);
}

TEST(Balred, HankelValuesAreThoseOfTheGramiansProduct) {
  // Independent of the square-root method: for a diagonal A, P_ij = b_i b_j / (a_i + a_j) and
  // Q_ij = c_i c_j / (a_i + a_j), and σ² = eig(P Q).
  const Vector a = (Vector(3) << 0.5, 2.0, 9.0).finished();
  const Vector b = (Vector(3) << 1.0, -2.0, 0.7).finished();
  const Vector c = (Vector(3) << 3.0, 1.0, 4.0).finished();
  Matrix P(3, 3), Q(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      P(i, j) = b(i) * b(j) / (a(i) + a(j));
      Q(i, j) = c(i) * c(j) / (a(i) + a(j));
    }
  const CVector l = eigenvalues(P * Q);
  std::vector<double> expected;
  for (Eigen::Index i = 0; i < 3; ++i) expected.push_back(std::sqrt(l(i).real()));
  std::sort(expected.begin(), expected.end(), std::greater<double>());
  const BalredResult r = balred(modal(a, b, c), 2);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(r.hankel_sv(i), expected[static_cast<size_t>(i)], 1e-12 * expected[0]);
}

TEST(Balred, UnstableModesAreKeptAsTheyAre) {
  // 1/(s - 2) + 1/(s + 1) + 3/(s + 50), with a coupled (non-diagonal) realization.
  const Vector a = (Vector(3) << -2.0, 1.0, 50.0).finished();
  Matrix S(3, 3);
  S << 1, 2, 0, 0, 1, 3, 1, 0, 1;
  const StateSpace d = modal(a, Vector::Ones(3), (Vector(3) << 1.0, 1.0, 3.0).finished());
  const StateSpace g(S * d.A() * S.inverse(), S * d.B(), d.C() * S.inverse(), d.D());
  const BalredResult r = balred(g, 2);
  EXPECT_EQ(r.unstable, 1);
  ASSERT_EQ(r.hankel_sv.size(), 2);
  const CVector p = eigenvalues(r.reduced.A());
  const double largest = std::max(p(0).real(), p(1).real());
  EXPECT_NEAR(largest, 2.0, 1e-12);
  // The difference is the stable parts' difference: within [σ_2, bound] on a frequency grid
  // (hinfnorm refuses the unstable realization of the difference).
  const StateSpace diff = g - r.reduced;
  double worst = 0;
  for (double w = 1e-2; w < 1e4; w *= 1.02) worst = std::max(worst, analysis::sigma_max(diff, w));
  EXPECT_LE(worst, r.error_bound * (1 + 1e-6));
  EXPECT_GE(worst, 0.9 * r.hankel_sv(1));
  EXPECT_THROW(balred(g, 0), InvalidArgument);  // would lose the unstable mode
}

TEST(Balred, Errors) {
  const StateSpace g = modal(Vector::Constant(2, 1.0), Vector::Ones(2), Vector::Ones(2));
  EXPECT_THROW(balred(g, 3), InvalidArgument);
  EXPECT_THROW(balred(g, -1), InvalidArgument);
  // Two equal modes are one controllable and observable state: order 2 keeps a zero Hankel value.
  EXPECT_THROW(balred(g, 2), NoSolution);
  EXPECT_NO_THROW(balred(g, 1));
  EXPECT_THROW(balred(StateSpace(g.A(), g.B(), g.C(), g.D(), lti::Timebase::discrete(0.1)), 1),
               TimebaseError);
}

}  // namespace
}  // namespace motobalance::design
