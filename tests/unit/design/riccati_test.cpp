// care / dare: closed forms, properties on seeded random problems, the errors bad input raises.
#include "motobalance/design/riccati.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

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

// Benner, Laub, Mehrmann, "A collection of benchmark examples for the numerical solution of
// algebraic Riccati equations I: continuous-time case" (TU Chemnitz SPC 95_22), Example 7:
// A = [1 0; 0 -2], B = [d; 0], Q = ones, R = 1. The unstable mode is weakly controllable, so
// ||S|| ~ 2 / d^2 (2e14 here); the analytic solution is below. Refused before as "not
// stabilizable" by an absolute threshold on the basis.
TEST(RiccatiCare, CarexLargeSolutionAnalytic) {
  for (const double d : {1e-6, 1e-7}) {
    const double dd = d * d, s = std::sqrt(1.0 + dd), s2 = 2.0 + s;
    const Matrix X{{(1.0 + s) / dd, 1.0 / s2}, {1.0 / s2, (1.0 - dd / (s2 * s2)) / 4.0}};
    const RiccatiResult r =
        care(Matrix{{1.0, 0.0}, {0.0, -2.0}}, Matrix{{d}, {0.0}}, Matrix::Ones(2, 2), Matrix::Identity(1, 1));
    EXPECT_LT(testing::rel_diff(r.S, X), 1e-12) << "d = " << d;
    EXPECT_NEAR(r.S(1, 1), X(1, 1), 1e-12);
    EXPECT_LT(r.residual, 1e-14);
    // Closed loop: -sqrt(1 + d^2) and -2.
    EXPECT_NEAR(r.closed_loop_poles(0).real(), -std::sqrt(1.0 + dd), 1e-12);
    EXPECT_NEAR(r.closed_loop_poles(1).real(), -2.0, 1e-12);
  }
}

// CAREX Example 12 (badly scaled: A ~ d, R = d I, Q = C diag(1/d, 1, d) C, ||S|| ~ d^2) with its
// analytic solution S = C diag(x) C, closed loop C diag(-d, -2d, -3d) C.
TEST(RiccatiCare, CarexBadlyScaledAnalytic) {
  for (const double d : {1e6, 1e8}) {
    const Matrix C = Matrix::Identity(3, 3) - (2.0 / 3.0) * Matrix::Ones(3, 3);
    const Matrix A = d * (C * Vector{{1.0, 2.0, 3.0}}.asDiagonal() * C);
    const Matrix Q0 = C * Vector{{1.0 / d, 1.0, d}}.asDiagonal() * C;
    const Matrix Q = 0.5 * (Q0 + Q0.transpose());
    const double dd = d * d;
    const Vector x{{dd + std::sqrt(1.0 + dd * dd), 2.0 * dd + std::sqrt(d + 4.0 * dd * dd),
                    3.0 * dd + d * std::sqrt(1.0 + 9.0 * dd)}};
    const Matrix X = C * x.asDiagonal() * C;
    const RiccatiResult r = care(A, Matrix::Identity(3, 3), Q, d * Matrix::Identity(3, 3));
    EXPECT_LT(testing::rel_diff(r.S, X), 1e-12) << "d = " << d;
    EXPECT_LT(r.residual, 1e-14);
    EXPECT_NEAR(r.closed_loop_poles(2).real(), -3.0 * d, 1e-9 * d);
  }
}

// Cheap control on the kit's linearization (A, B of `motobalance model`), Q = 1e8 I, R = 1e-6:
// B R^-1 B' ~ 1e9 rounds the slow Hamiltonian eigenvalues to 9.62 and 9.75 (real) and the Schur
// route gives an unstable loop; the extended pencil keeps them. Reference: the stable
// eigenvalues of that pencil from GNU Octave, eig([A zeros(3) B; -Q -A' zeros(3,1);
// zeros(1,3) B' R], blkdiag(eye(6), 0)); the fast one is also the cheap-control asymptote
// -sqrt(B'QB / R) = -3.4818e8. (Octave's own lqr returns a pole at -3.74e8 here.)
TEST(RiccatiCare, CheapControlKeepsTheSlowPoles) {
  const Matrix A{{0.0, 1.0, 0.0},
                 {96.51250837380675, 0.0, 0.019437655802772385},
                 {-96.51250837380675, 0.0, -0.661256509987218}};
  const Matrix B{{0.0}, {-1.0230345159353886}, {34.80297420985358}};
  const RiccatiResult r = care(A, B, 1e8 * Matrix::Identity(3, 3), Matrix::Constant(1, 1, 1e-6));
  ASSERT_EQ(r.closed_loop_poles.size(), 3);
  EXPECT_NEAR(r.closed_loop_poles(0).real(), -9.675488490988778, 1e-6);
  // A near-double pair of eig(A - BK), ||A - BK|| ~ 2e11: its split is sensitive (sqrt of the
  // rounding), computed to about 5e-5 relative.
  EXPECT_NEAR(std::abs(r.closed_loop_poles(0).imag()), 0.1414137045091396, 1e-5);
  EXPECT_NEAR(r.closed_loop_poles(2).real(), -3.481800704188665e8, 1e-6 * 3.5e8);
  EXPECT_NEAR(r.closed_loop_poles(2).real(), -std::sqrt(1e14 * B.squaredNorm()), 1e-4 * 3.5e8);
  EXPECT_LT(r.residual, 1e-8);
  EXPECT_TRUE(is_psd(r.S));
}

// Closed-loop poles 1e-13 from the imaginary axis at |s| = 1 (stable A = [-e 1; -1 -e], Q = 0:
// S = 0, K = 0). Refused before: "on the axis" was |Re| <= 1e-8 ||H||.
TEST(RiccatiCare, PolesVeryCloseToTheAxisZeroWeight) {
  for (const double e : {1e-8, 1e-13}) {
    const RiccatiResult r =
        care(Matrix{{-e, 1.0}, {-1.0, -e}}, Matrix{{0.0}, {1.0}}, Matrix::Zero(2, 2), Matrix::Identity(1, 1));
    EXPECT_LT(r.S.norm(), 1e-14) << "e = " << e;
    EXPECT_NEAR(r.closed_loop_poles(0).real(), -e, 1e-3 * e);
  }
}

// A = [0 1; -1 0], B = R = I, Q = q I: by rotational symmetry S = sqrt(q) I, closed loop
// -sqrt(q) +- i; q = 1e-26 puts the poles 1e-13 from the axis.
TEST(RiccatiCare, PolesVeryCloseToTheAxisAnalytic) {
  for (const double q : {1e-20, 1e-26}) {
    const RiccatiResult r = care(Matrix{{0.0, 1.0}, {-1.0, 0.0}}, Matrix::Identity(2, 2),
                                 q * Matrix::Identity(2, 2), Matrix::Identity(2, 2));
    EXPECT_LT(testing::rel_diff(r.S, std::sqrt(q) * Matrix::Identity(2, 2)), 1e-4) << "q = " << q;
    EXPECT_LT(r.residual, 1e-14);
    for (Eigen::Index i = 0; i < 2; ++i) {
      EXPECT_LT(r.closed_loop_poles(i).real(), 0.0);
      EXPECT_NEAR(r.closed_loop_poles(i).real(), -std::sqrt(q), 1e-3 * std::sqrt(q));
    }
  }
}

// CAREX Example 14: two oscillators at -d +- i and d +- i driven by one input; for small d the
// Hamiltonian has four eigenvalues within d of +-i. No closed form: residual and closed loop.
// (Refused before for d = 1e-6: "-5e-13+1i on the imaginary axis".) At d = 1e-13 the problem is
// within rounding of d = 0, which has no stabilizing solution: the Hamiltonian's double eigenvalues
// d +- i move by about sqrt(eps ||H||) ~ 1e-8 under rounding, so which side of the axis they fall
// on is not determined by the data. Both answers are then right, and which one comes depends on
// the LAPACK's rounding: a refusal, or a result that verifies (roundoff residual, S >= 0, no
// closed-loop pole in the open right half-plane).
void expect_verified(const Matrix& A, const RiccatiResult& r, const std::string& what) {
  const Matrix B = Matrix::Ones(4, 1), Q = Matrix::Ones(4, 4), R = Matrix::Identity(1, 1);
  EXPECT_LT(r.residual, 1e-14) << what;
  EXPECT_LT(care_residual(A, B, Q, R, Matrix::Zero(4, 1), r.S), 1e-14) << what;
  EXPECT_TRUE(is_psd(r.S)) << what;
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_LT(r.closed_loop_poles(i).real(), 0.0) << what;
}

Matrix carex14(double d) {
  return Matrix{{-d, 1.0, 0.0, 0.0}, {-1.0, -d, 0.0, 0.0}, {0.0, 0.0, d, 1.0}, {0.0, 0.0, -1.0, d}};
}

TEST(RiccatiCare, CarexNearAxisOscillators) {
  const Matrix A = carex14(1e-6);
  expect_verified(A, care(A, Matrix::Ones(4, 1), Matrix::Ones(4, 4), Matrix::Identity(1, 1)), "d = 1e-6");
}

TEST(RiccatiCare, CarexOscillatorsWithinRoundingOfTheAxis) {
  const Matrix A = carex14(1e-13);
  try {
    expect_verified(A, care(A, Matrix::Ones(4, 1), Matrix::Ones(4, 4), Matrix::Identity(1, 1)), "d = 1e-13");
  } catch (const NoSolution& e) {
    // The refusal names what it found: an eigenvalue within rounding of the axis.
    EXPECT_NE(std::string(e.what()).find("imaginary axis"), std::string::npos) << e.what();
  }
}

// The discrete analogue: A a rotation by 1 rad shrunk by 1 - e, Q = 0: S = 0, poles at |z| = 1 - e.
// Refused before for e = 1e-13 ("on the unit circle" was ||z| - 1| <= 1e-8).
TEST(RiccatiDare, PolesVeryCloseToTheCircleZeroWeight) {
  for (const double e : {1e-8, 1e-13}) {
    const Matrix A = (1.0 - e) * Matrix{{std::cos(1.0), std::sin(1.0)}, {-std::sin(1.0), std::cos(1.0)}};
    const RiccatiResult r = dare(A, Matrix{{0.0}, {1.0}}, Matrix::Zero(2, 2), Matrix::Identity(1, 1));
    EXPECT_LT(r.S.norm(), 1e-14) << "e = " << e;
    EXPECT_NEAR(std::abs(r.closed_loop_poles(0)), 1.0 - e, 1e-3 * e);
  }
}

// Benner, Laub, Mehrmann, discrete-time collection (SPC 95_23), Example 12: A = [0 d; 0 0],
// B = [0; 1], Q = I, R = 1: S = diag(1, 1 + d^2), ||S|| = 1e12.
TEST(RiccatiDare, DarexLargeSolutionAnalytic) {
  const double d = 1e6;
  const RiccatiResult r = dare(Matrix{{0.0, d}, {0.0, 0.0}}, Matrix{{0.0}, {1.0}}, Matrix::Identity(2, 2),
                               Matrix::Identity(1, 1));
  EXPECT_LT(testing::rel_diff(r.S, Matrix{{1.0, 0.0}, {0.0, 1.0 + d * d}}), 1e-14);
  EXPECT_NEAR(r.S(0, 0), 1.0, 1e-10);
}

// DAREX Example 13: A = U diag(0, 1, 3) U, B = I, Q = R = d I, S = d U diag(1, (1 + sqrt 5)/2,
// (9 + sqrt 85)/2) U.
TEST(RiccatiDare, DarexScaledWeightsAnalytic) {
  const double d = 1e6;
  const Matrix U = Matrix::Identity(3, 3) - (2.0 / 3.0) * Matrix::Ones(3, 3);
  const Matrix A = U * Vector{{0.0, 1.0, 3.0}}.asDiagonal() * U;
  const Matrix X =
      d * U * Vector{{1.0, (1.0 + std::sqrt(5.0)) / 2.0, (9.0 + std::sqrt(85.0)) / 2.0}}.asDiagonal() * U;
  const RiccatiResult r =
      dare(A, Matrix::Identity(3, 3), d * Matrix::Identity(3, 3), d * Matrix::Identity(3, 3));
  EXPECT_LT(testing::rel_diff(r.S, X), 1e-13);
  EXPECT_LT(r.residual, 1e-14);
}

// A refusal says what was found: the eigenvalue closest to the boundary and its distance.
TEST(RiccatiCare, RefusalNamesTheEigenvalueOnTheAxis) {
  try {
    (void)care(Matrix{{0.0, 1.0}, {-1.0, 0.0}}, Matrix::Zero(2, 1), Matrix::Identity(2, 2),
               Matrix::Identity(1, 1));
    ADD_FAILURE() << "no exception";
  } catch (const NoSolution& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("closest to the imaginary axis is"), std::string::npos) << msg;
    EXPECT_NE(msg.find("|Re| / |s|"), std::string::npos) << msg;
  }
  try {
    (void)dare(Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1), Matrix::Identity(1, 1));
    ADD_FAILURE() << "no exception";
  } catch (const NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("closest to the unit circle is 1+0i"), std::string::npos)
        << e.what();
  }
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
