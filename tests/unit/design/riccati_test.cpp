// care / dare: closed forms, properties on seeded random problems, the errors bad input raises.
#include "motobalance/design/riccati.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "design_fixtures.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::design {
namespace {

using testing::is_psd;
using testing::RandomSystems;

// Scalar CARE 2as - b^2 s^2 / r + q = 0: s = r (a + sqrt(a^2 + b^2 q / r)) / b^2.
TEST(RiccatiCare, ScalarClosedForm) {
  for (const double a : {-2.0, 0.0, 0.5, 3.0}) {
    const double b = 1.5, q = 2.0, r = 0.3;
    const RiccatiResult res = care(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, b),
                                   Matrix::Constant(1, 1, q), Matrix::Constant(1, 1, r));
    const double s = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
    EXPECT_NEAR(res.S(0, 0), s, 1e-13 * s) << "a = " << a;
    EXPECT_NEAR(res.K(0, 0), b * s / r, 1e-13 * b * s / r);
    EXPECT_NEAR(res.closed_loop_poles(0).real(), -std::sqrt(a * a + b * b * q / r), 1e-12);
    EXPECT_LT(res.residual, 1e-14);
  }
}

// Scalar DARE: b^2 s^2 - ((a^2 - 1) r + q b^2) s - q r = 0, the positive root.
TEST(RiccatiDare, ScalarClosedForm) {
  for (const double a : {0.0, 0.5, 1.0, 2.5}) {
    const double b = 0.7, q = 1.3, r = 0.4;
    const RiccatiResult res = dare(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, b),
                                   Matrix::Constant(1, 1, q), Matrix::Constant(1, 1, r));
    const double p = (a * a - 1.0) * r + q * b * b;
    const double s = (p + std::sqrt(p * p + 4.0 * b * b * q * r)) / (2.0 * b * b);
    EXPECT_NEAR(res.S(0, 0), s, 1e-13 * s) << "a = " << a;
    const double k = b * s * a / (r + b * b * s);
    EXPECT_NEAR(res.K(0, 0), k, 1e-13 * std::max(1.0, std::abs(k)));
    EXPECT_LT(std::abs(res.closed_loop_poles(0)), 1.0);
    EXPECT_LT(res.residual, 1e-14);
  }
}

// With a cross term the scalar equation is 2as - (bs + n)^2 / r + q = 0.
TEST(RiccatiCare, ScalarWithCrossTerm) {
  const double a = 1.0, b = 2.0, q = 3.0, r = 1.0, n = 0.5;  // q r - n^2 > 0
  const RiccatiResult res =
      care(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, b), Matrix::Constant(1, 1, q),
           Matrix::Constant(1, 1, r), Matrix::Constant(1, 1, n));
  // b^2 s^2 + (2bn - 2ar) s + n^2 - qr = 0.
  const double bb = 2 * b * n - 2 * a * r, cc = n * n - q * r;
  const double s = (-bb + std::sqrt(bb * bb - 4 * b * b * cc)) / (2 * b * b);
  EXPECT_NEAR(res.S(0, 0), s, 1e-13 * s);
  EXPECT_NEAR(res.K(0, 0), (b * s + n) / r, 1e-12);
}

TEST(RiccatiCare, RandomProblemsHaveSmallResidual) {
  RandomSystems rnd(20240611);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = rnd.integer(1, 8), m = rnd.integer(1, 3);
    const Matrix A = rnd.normal(n, n), B = rnd.normal(n, m);
    const Matrix Q = rnd.spd(n), R = rnd.spd(m, 0.5);
    const RiccatiResult res = care(A, B, Q, R);
    EXPECT_LT(res.residual, 1e-13) << "trial " << trial;
    EXPECT_LT(care_residual(A, B, Q, R, Matrix::Zero(n, m), res.S), 1e-13);
    EXPECT_EQ((res.S - res.S.transpose()).norm(), 0.0);
    EXPECT_TRUE(is_psd(res.S));
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_LT(res.closed_loop_poles(i).real(), 0.0);
    // The gain is R^{-1} B'S.
    EXPECT_LT(testing::rel_diff(R * res.K, B.transpose() * res.S), 1e-12);
  }
}

TEST(RiccatiDare, RandomProblemsHaveSmallResidual) {
  RandomSystems rnd(777);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = rnd.integer(1, 8), m = rnd.integer(1, 3);
    const Matrix A = rnd.normal(n, n) * (1.5 / std::sqrt(n)), B = rnd.normal(n, m);
    const Matrix Q = rnd.spd(n), R = rnd.spd(m, 0.5);
    const RiccatiResult res = dare(A, B, Q, R);
    EXPECT_LT(res.residual, 1e-13) << "trial " << trial;
    EXPECT_TRUE(is_psd(res.S));
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_LT(std::abs(res.closed_loop_poles(i)), 1.0);
    const Matrix W = R + B.transpose() * res.S * B;
    EXPECT_LT(testing::rel_diff(W * res.K, B.transpose() * res.S * A), 1e-11);
  }
}

TEST(RiccatiDare, SingularStateMatrixNeedsNoInverse) {
  // A nilpotent: the pencil has infinite eigenvalues; the solution is still well defined.
  const Matrix A{{0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}};
  const Matrix B{{0.0}, {0.0}, {1.0}};
  const RiccatiResult res = dare(A, B, Matrix::Identity(3, 3), Matrix::Identity(1, 1));
  EXPECT_LT(res.residual, 1e-14);
  EXPECT_TRUE(is_psd(res.S));
}

TEST(RiccatiDare, RandomWithCrossTerm) {
  RandomSystems rnd(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = rnd.integer(2, 6), m = rnd.integer(1, 2);
    const Matrix A = rnd.normal(n, n), B = rnd.normal(n, m);
    const Matrix Mq = rnd.normal(n + m, n + m);
    const Matrix W = Mq * Mq.transpose() + 0.1 * Matrix::Identity(n + m, n + m);
    const Matrix Q = W.topLeftCorner(n, n), N = W.topRightCorner(n, m), R = W.bottomRightCorner(m, m);
    const RiccatiResult d = dare(A, B, Q, R, N);
    EXPECT_LT(d.residual, 1e-12) << "trial " << trial;
    EXPECT_LT(dare_residual(A, B, Q, R, N, d.S), 1e-12);
    const RiccatiResult c = care(A, B, Q, R, N);
    EXPECT_LT(c.residual, 1e-12) << "trial " << trial;
    for (Eigen::Index i = 0; i < n; ++i) {
      EXPECT_LT(std::abs(d.closed_loop_poles(i)), 1.0);
      EXPECT_LT(c.closed_loop_poles(i).real(), 0.0);
    }
  }
}

TEST(RiccatiCare, BadInputThrows) {
  const Matrix A = Matrix::Identity(2, 2), B = Matrix::Ones(2, 1), Q = Matrix::Identity(2, 2);
  const Matrix R = Matrix::Identity(1, 1);
  EXPECT_THROW(care(Matrix::Identity(2, 3), B, Q, R), DimensionError);
  EXPECT_THROW(care(A, Matrix::Ones(3, 1), Q, R), DimensionError);
  EXPECT_THROW(care(A, B, Matrix::Identity(3, 3), R), DimensionError);
  EXPECT_THROW(care(A, B, Q, Matrix::Identity(2, 2)), DimensionError);
  EXPECT_THROW(care(A, B, Q, R, Matrix::Zero(2, 2)), DimensionError);
  EXPECT_THROW(care(A, B, Q, -R), InvalidArgument);                               // R not positive definite
  EXPECT_THROW(care(A, B, Q, Matrix::Zero(1, 1)), InvalidArgument);               // R singular
  EXPECT_THROW(care(A, B, Matrix{{1.0, 2.0}, {0.0, 1.0}}, R), InvalidArgument);   // Q not symmetric
  EXPECT_THROW(care(A, B, Matrix{{1.0, 0.0}, {0.0, -1.0}}, R), InvalidArgument);  // Q indefinite
  // [Q N; N' R] indefinite although Q and R are definite.
  EXPECT_THROW(care(A, B, Q, R, Matrix{{2.0}, {0.0}}), InvalidArgument);
  Matrix An = A;
  An(0, 1) = std::nan("");
  EXPECT_THROW(care(An, B, Q, R), InvalidArgument);
  EXPECT_THROW(dare(An, B, Q, R), InvalidArgument);
  EXPECT_THROW(dare(A, B, Q, -R), InvalidArgument);
  EXPECT_THROW(dare(A, B, Matrix{{1.0, 0.0}, {0.0, -1.0}}, R), InvalidArgument);
}

TEST(RiccatiCare, NoStabilizingSolutionThrows) {
  const Matrix R = Matrix::Identity(1, 1);
  // (A, B) not stabilizable: the unstable mode 1 is not reached by B.
  EXPECT_THROW(care(Matrix{{1.0, 0.0}, {0.0, -1.0}}, Matrix{{0.0}, {1.0}}, Matrix::Identity(2, 2), R),
               NoSolution);
  // An uncontrollable mode on the imaginary axis.
  EXPECT_THROW(care(Matrix{{0.0, 1.0}, {-1.0, 0.0}}, Matrix::Zero(2, 1), Matrix::Identity(2, 2), R),
               NoSolution);
  // (A, Q) with an unobservable mode on the imaginary axis: A = 0, Q = 0.
  EXPECT_THROW(care(Matrix::Zero(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1), R), NoSolution);
  // Harmonic oscillator with Q = 0: Hamiltonian eigenvalues +-i.
  EXPECT_THROW(care(Matrix{{0.0, 1.0}, {-1.0, 0.0}}, Matrix{{0.0}, {1.0}}, Matrix::Zero(2, 2), R),
               NoSolution);
}

TEST(RiccatiDare, NoStabilizingSolutionThrows) {
  const Matrix R = Matrix::Identity(1, 1);
  // Unstable mode 2 not reached by B.
  EXPECT_THROW(dare(Matrix{{2.0, 0.0}, {0.0, 0.5}}, Matrix{{0.0}, {1.0}}, Matrix::Identity(2, 2), R),
               NoSolution);
  // Mode on the unit circle, unobservable through Q = 0.
  EXPECT_THROW(dare(Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1), R), NoSolution);
  // Rotation by 90 degrees with Q = 0: eigenvalues +-i on the circle.
  EXPECT_THROW(dare(Matrix{{0.0, 1.0}, {-1.0, 0.0}}, Matrix{{0.0}, {1.0}}, Matrix::Zero(2, 2), R),
               NoSolution);
}

// An unobservable but stable mode is allowed: Q = 0 on a stable system gives S = 0, K = 0.
TEST(RiccatiCare, ZeroWeightOnStableSystemGivesZeroGain) {
  const Matrix A{{-1.0, 0.5}, {0.0, -2.0}};
  const RiccatiResult res = care(A, Matrix{{0.0}, {1.0}}, Matrix::Zero(2, 2), Matrix::Identity(1, 1));
  EXPECT_LT(res.S.norm(), 1e-14);
  EXPECT_LT(res.K.norm(), 1e-14);
}

// Q = 0 on an unstable system: the stabilizing solution mirrors the unstable pole.
TEST(RiccatiCare, ZeroWeightMirrorsUnstablePoles) {
  const RiccatiResult res =
      care(Matrix::Constant(1, 1, 2.0), Matrix::Ones(1, 1), Matrix::Zero(1, 1), Matrix::Identity(1, 1));
  EXPECT_NEAR(res.S(0, 0), 4.0, 1e-13);
  EXPECT_NEAR(res.closed_loop_poles(0).real(), -2.0, 1e-13);
}

}  // namespace
}  // namespace motobalance::design
