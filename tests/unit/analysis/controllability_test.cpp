// The dimension of the controllable subspace by the staircase form, against systems whose answer
// is known by construction, including ones whose Krylov matrix overflows or loses rank.
#include "motobalance/analysis/controllability.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>

#include "motobalance/core/error.hpp"

namespace motobalance::analysis {
namespace {

// diag(-1, -2, ..., -n) * scale driven by B = ones except the rows listed as zero (each such mode is
// uncontrollable: n minus their count is the controllable dimension).
Matrix diagonal(int n, double scale) {
  Matrix A = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) A(i, i) = -scale * (i + 1);
  return A;
}

TEST(Controllability, StaircaseCountsTheReachableModes) {
  const Matrix A = diagonal(5, 1.0);
  Matrix B = Matrix::Ones(5, 1);
  EXPECT_EQ(controllable_dimension(A, B), 5);
  EXPECT_TRUE(is_controllable(A, B));
  B(1) = 0;
  B(3) = 0;
  EXPECT_EQ(controllable_dimension(A, B), 3);
  EXPECT_FALSE(is_controllable(A, B));
  EXPECT_EQ(controllable_dimension(A, Matrix::Zero(5, 2)), 0);
  // Two equal eigenvalues with one input: only one direction of their eigenspace is reachable.
  Matrix R = diagonal(4, 1.0);
  R(1, 1) = R(0, 0);
  EXPECT_EQ(controllable_dimension(R, Matrix::Ones(4, 1)), 3);
  // With two inputs both are.
  Matrix B2 = Matrix::Zero(4, 2);
  B2.col(0).setOnes();
  B2(1, 1) = 1;
  EXPECT_EQ(controllable_dimension(R, B2), 4);
}

// The answer does not depend on the basis: Q A Q^T, Q B for an orthogonal Q.
TEST(Controllability, StaircaseIsBasisIndependent) {
  Matrix B = Matrix::Ones(6, 1);
  B(2) = 0;
  const Matrix M = Matrix::Random(6, 6);
  const Matrix Q = Eigen::HouseholderQR<Matrix>(M).householderQ();
  EXPECT_EQ(controllable_dimension(Q * diagonal(6, 1.0) * Q.transpose(), Q * B), 5);
}

// Units do not decide the answer: B -> s B (the inputs' units) and A -> s A (the time's) keep the
// controllable dimension, 4 of 5 here. One tolerance n eps max(||A||, ||B||) called B = 1e-20 ones
// zero (dimension 0) and A = 1e-20 diag uncoupled (dimension 1).
TEST(Controllability, StaircaseIsScaleInvariant) {
  const Matrix A = diagonal(5, 1.0);
  Matrix B = Matrix::Ones(5, 1);
  B(3) = 0;
  for (const double s : {1e-20, 1e-8, 1.0, 1e8, 1e20}) {
    EXPECT_EQ(controllable_dimension(A, s * B), 4) << "B scaled by " << s;
    EXPECT_EQ(controllable_dimension(s * A, B), 4) << "A scaled by " << s;
    EXPECT_EQ(controllable_dimension(s * A, s * B), 4) << "both scaled by " << s;
  }
  // A coupling far below the other entries but far above rounding is a coupling.
  Matrix W(2, 2);
  W << -1, 0, 1e-10, -2;
  EXPECT_EQ(controllable_dimension(W, Vector::Unit(2, 0)), 2);
  W(1, 0) = 0;
  EXPECT_EQ(controllable_dimension(W, Vector::Unit(2, 0)), 1);
}

// The rounding of the transformations is not a coupling: here the last block is 2.7e-15 where it
// is 0 exactly, above n eps ||A||_F = 2.5e-15 (that tolerance found the unreachable s = 1).
TEST(Controllability, RoundingOfTheStaircaseIsNotACoupling) {
  Matrix A = Matrix::Zero(3, 3);
  A.diagonal() << 1, -2, -3;
  Matrix B(3, 1);
  B << 0, 1, 1;
  EXPECT_EQ(controllable_dimension(A, B), 2);
  EXPECT_FALSE(is_observable(A, B.transpose()));
}

// A 60-state model whose ctrb overflows (1e6^59 > 1e308) and a 200-state one whose Krylov matrix
// loses numerical rank: both controllable.
TEST(Controllability, LargeModelsNeitherOverflowNorLoseRank) {
  const Matrix A = diagonal(60, 1e6), B = Matrix::Ones(60, 1);
  EXPECT_FALSE(ctrb(A, B).allFinite());
  EXPECT_EQ(controllable_dimension(A, B), 60);
  EXPECT_TRUE(is_observable(A, B.transpose()));
  const Matrix A200 = diagonal(200, 0.01);
  EXPECT_EQ(controllable_dimension(A200, Matrix::Ones(200, 1)), 200);
  EXPECT_THROW(controllable_dimension(A, Matrix::Ones(59, 1)), DimensionError);
}

}  // namespace
}  // namespace motobalance::analysis
