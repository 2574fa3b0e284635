// Invariant zeros of square and non-square systems and the structure at infinity (markov_lead),
// against analytic results and Octave's zero(sys, "invariant") (tests/oracle/zeros_reference.m).
// Built with analysis's tests: analysis::zero and rlocus are the entry points checked.
#include "motobalance/lti/zeros.hpp"

#include <gtest/gtest.h>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/analysis/root_locus.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"
#include "support/oracle.hpp"

namespace motobalance::lti {
namespace {

using testing::complex_of;
using testing::load_oracle;
using testing::matrix_of;
using testing::multiset_rel_diff;

// Smallest singular value of the system pencil at s, relative to the pencil's norm.
double pencil_sigma_min(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, Complex s) {
  const Eigen::Index n = A.rows(), m = B.cols(), p = C.rows();
  CMatrix P(n + p, n + m);
  P << A.cast<Complex>() - s * CMatrix::Identity(n, n), B.cast<Complex>(), C.cast<Complex>(),
      D.cast<Complex>();
  const Eigen::JacobiSVD<CMatrix> svd(P);
  return svd.singularValues().minCoeff() / svd.singularValues()(0);
}

// G(s) = 1 / s^21, controllable canonical form: ||A||_F^20 = 20^10 made the old relative test of
// the Markov parameter C A^20 B = 1 (against 1e-12 ||C|| ||A||^20 ||B||) call it negligible.
TEST(Zeros, IntegratorChainKeepsItsNumerator) {
  Polynomial den = Polynomial::Zero(22);
  den(0) = 1.0;
  const StateSpace s = ss(tf(Polynomial::Ones(1), den));
  const MarkovLead lead = markov_lead(s.A(), s.B(), s.C(), s.D());
  EXPECT_EQ(lead.relative_degree, 21);
  EXPECT_NEAR(lead.gain, 1.0, 1e-15);
  const TransferFunction g = tf(s);
  ASSERT_EQ(g.num().size(), 1);
  EXPECT_NEAR(g.num()(0), 1.0, 1e-15);
  EXPECT_EQ(analysis::zero(s).size(), 0);
}

// G(s) = 1 / (s + 100)^10: companion coefficients up to 252e10, ||A||^9 ~ 1e112.
TEST(Zeros, LargeCompanionKeepsItsGainAndZeros) {
  CVector p = CVector::Constant(10, Complex(-100.0, 0.0)), z(2);
  z << Complex(-1.0, 2.0), Complex(-1.0, -2.0);
  const StateSpace s = ss(zpk(z, p, 3.0));
  const MarkovLead lead = markov_lead(s.A(), s.B(), s.C(), s.D());
  EXPECT_EQ(lead.relative_degree, 8);
  EXPECT_NEAR(lead.gain, 3.0, 1e-12);
  const Zpk back = zpk(s);
  EXPECT_NEAR(back.gain(), 3.0, 1e-12);
  EXPECT_LT(multiset_rel_diff(back.zeros(), z), 1e-8);
  // The root locus needs the relative degree and gain for its gain range: finite, and ending with
  // the finite branches at the zeros.
  const analysis::RootLocus rl = analysis::rlocus(s);
  ASSERT_TRUE(std::isfinite(rl.gains(rl.gains.size() - 1)));
  const Eigen::Index last = rl.gains.size() - 1;
  for (Complex zk : z) {
    double nearest = 1e300;
    for (Eigen::Index b = 0; b < rl.poles.rows(); ++b)
      nearest = std::min(nearest, std::abs(rl.poles(b, last) - zk));
    EXPECT_LT(nearest, 0.05 * std::abs(zk));
  }
}

TEST(Zeros, ZeroTransferFunctionHasNoRelativeDegree) {
  const Matrix A = -Matrix::Identity(3, 3), B = Matrix::Zero(3, 1), C = Matrix::Ones(1, 3),
               D = Matrix::Zero(1, 1);
  EXPECT_EQ(markov_lead(A, B, C, D).relative_degree, -1);
  EXPECT_EQ(
      markov_lead(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, 2.5)).relative_degree, 0);
  EXPECT_THROW(markov_lead(A, Matrix::Zero(3, 2), C, Matrix::Zero(1, 2)), DimensionError);
}

// [(s+1)/((s+2)(s+3)); (s+1)/((s+3)(s+4))] by partial fractions: both outputs vanish at s = -1
// only. Its transpose (1 output, 2 inputs) has the same zero.
TEST(Zeros, TallAndWideSystemsWithACommonZero) {
  Matrix A = Vector::LinSpaced(3, -2, -4).asDiagonal(), B = Matrix::Ones(3, 1), C(2, 3);
  C << -1, 2, 0, 0, -2, 3;
  const CVector z = invariant_zeros(A, B, C, Matrix::Zero(2, 1));
  ASSERT_EQ(z.size(), 1);
  EXPECT_NEAR(std::abs(z(0) + 1.0), 0.0, 1e-13);
  const CVector zt = analysis::zero(ss(A.transpose(), C.transpose(), B.transpose(), Matrix::Zero(1, 2)));
  ASSERT_EQ(zt.size(), 1);
  EXPECT_NEAR(std::abs(zt(0) + 1.0), 0.0, 1e-13);
}

// diag((s+1)/(s+2), (s+3)/(s+4)) with a third output x2 = u2 / (s + 4): the zero -3 of the second
// channel is lost (y3 != 0 there), -1 stays. D != 0 and not square.
TEST(Zeros, TallSystemWithFeedthrough) {
  Matrix A(2, 2), C(3, 2), D(3, 2);
  A << -2, 0, 0, -4;
  C << -1, 0, 0, -1, 0, 1;
  D << 1, 0, 0, 1, 0, 0;
  const CVector z = invariant_zeros(A, Matrix::Identity(2, 2), C, D);
  ASSERT_EQ(z.size(), 1);
  EXPECT_NEAR(std::abs(z(0) + 1.0), 0.0, 1e-13);
  // Square (the first two outputs): both zeros.
  CVector both(2);
  both << -1.0, -3.0;
  EXPECT_LT(multiset_rel_diff(invariant_zeros(A, Matrix::Identity(2, 2), C.topRows(2), D.topRows(2)), both),
            1e-13);
}

// Full state output: the pencil [A - sI, B; I, 0] has full column rank for every s, even with an
// uncontrollable mode.
TEST(Zeros, FullStateOutputHasNoZeros) {
  Matrix A(2, 2), B(2, 1);
  A << -1, 0, 0, -2;
  B << 1, 0;
  EXPECT_EQ(invariant_zeros(A, B, Matrix::Identity(2, 2), Matrix::Zero(2, 1)).size(), 0);
  EXPECT_THROW(invariant_zeros(A, B, Matrix::Identity(2, 3), Matrix::Zero(2, 1)), DimensionError);
}

// Octave reference (tests/oracle/zeros_reference.m, SLICOT AB08ND): each computed zero also makes
// the pencil rank deficient.
TEST(Zeros, MatchOctaveOnNonSquareAndMixedSystems) {
  const nlohmann::json j = load_oracle("zeros.json");
  int checked = 0;
  for (const char* name : {"wide_hidden", "tall_hidden", "tall_common", "square_mixed", "tall_generic"}) {
    const auto& s = j.at(name);
    const Matrix A = matrix_of(s.at("A")), B = matrix_of(s.at("B")), C = matrix_of(s.at("C")),
                 D = matrix_of(s.at("D"));
    const CVector ref = complex_of(s.at("zeros"));
    const CVector z = analysis::zero(ss(A, B, C, D));
    ASSERT_EQ(z.size(), ref.size()) << name;
    if (ref.size() > 0) {
      EXPECT_LT(multiset_rel_diff(z, ref), 1e-10) << name;
    }
    for (Complex zk : z) EXPECT_LT(pencil_sigma_min(A, B, C, D, zk), 1e-12) << name << " " << zk;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

// A SISO system of relative degree 3 by construction (C orthogonal to B, AB): n - 3 zeros, each
// a root of G, and the gain C A^2 B.
TEST(Zeros, SisoCountIsNMinusRelativeDegree) {
  const int n = 9;
  Matrix A(n, n), B(n, 1), C(1, n);
  for (int i = 0; i < n; ++i) {
    B(i, 0) = std::cos(1.3 * i);
    for (int k = 0; k < n; ++k) A(i, k) = std::sin(i + 2.0 * k + 0.5) - (i == k ? 2.0 : 0.0);
  }
  Matrix K(n, 2);
  K << B, A * B;
  const Eigen::FullPivLU<Matrix> lu(K.transpose());
  C = lu.kernel().col(0).transpose() + lu.kernel().col(1).transpose();
  const MarkovLead lead = markov_lead(A, B, C, Matrix::Zero(1, 1));
  EXPECT_EQ(lead.relative_degree, 3);
  EXPECT_NEAR(lead.gain, (C * A * A * B)(0, 0), 1e-12 * (C.norm() * A.norm() * A.norm() * B.norm()));
  const CVector z = invariant_zeros(A, B, C, Matrix::Zero(1, 1));
  ASSERT_EQ(z.size(), n - 3);
  for (Complex zk : z) EXPECT_LT(pencil_sigma_min(A, B, C, Matrix::Zero(1, 1), zk), 1e-12) << zk;
}

}  // namespace
}  // namespace motobalance::lti
