// lqe / dlqe / kalman: the scalar closed form, the thesis's gains (5.18), (5.21), duality with
// lqr, discrete filter identities, Octave reference data, errors.
#include "motobalance/design/kalman.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "design_fixtures.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/lqr.hpp"

namespace motobalance::design {
namespace {

using testing::Motorcycle;
using testing::rel_diff;
using testing::to_matrix;

// x' = a x + w, y = x + v: 2 a P - P^2 / r + q = 0, P = r (a + sqrt(a^2 + q / r)), L = P / r.
TEST(KalmanContinuous, ScalarClosedForm) {
  for (const double a : {-1.0, 0.0, 2.0}) {
    const double q = 0.3, r = 0.02;
    const LqeResult k = lqe(Matrix::Constant(1, 1, a), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                            Matrix::Constant(1, 1, q), Matrix::Constant(1, 1, r));
    const double P = r * (a + std::sqrt(a * a + q / r));
    EXPECT_NEAR(k.P(0, 0), P, 1e-13 * P) << "a = " << a;
    EXPECT_NEAR(k.L(0, 0), P / r, 1e-12 * P / r);
    EXPECT_NEAR(k.estimator_poles(0).real(), -std::sqrt(a * a + q / r), 1e-12);
  }
}

// Thesis §5.3: case 1 (5.17) gives L = [22.25 197.73 -175.61] (5.18), case 2 (5.20) gives
// L = [3163.3 3260.8 -70.7] (5.21); computed as lqr(A', C', Qn, Rn)' (appendix .6) and by lqe.
TEST(KalmanContinuous, ThesisGains) {
  const Motorcycle mc;
  const Matrix I = Matrix::Identity(3, 3);
  const LqeResult k1 = lqe(mc.A, I, mc.C, Vector{{1e-5, 1e-4, 1e-4}}.asDiagonal().toDenseMatrix(),
                           Matrix::Constant(1, 1, 1e-7));
  EXPECT_NEAR(k1.L(0, 0), 22.25, 0.01);
  EXPECT_NEAR(k1.L(1, 0), 197.73, 0.01);
  EXPECT_NEAR(k1.L(2, 0), -175.61, 0.01);
  const LqeResult k2 = lqe(mc.A, I, mc.C, 0.01 * I, Matrix::Constant(1, 1, 1e-9));
  EXPECT_NEAR(k2.L(0, 0), 3163.3, 0.1);
  EXPECT_NEAR(k2.L(1, 0), 3260.8, 0.1);
  EXPECT_NEAR(k2.L(2, 0), -70.7, 0.1);
  // The thesis's idiom, by duality (Table 5.1).
  const LqrResult dual =
      lqr(Matrix(mc.A.transpose()), Matrix(mc.C.transpose()), 0.01 * I, Matrix::Constant(1, 1, 1e-9));
  EXPECT_LT(rel_diff(dual.K.transpose(), k2.L), 1e-14);
  EXPECT_LT(rel_diff(dual.S, k2.P), 1e-14);
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_LT(k2.estimator_poles(i).real(), 0.0);
}

// With G != I the filter uses G Qn G'.
TEST(KalmanContinuous, NoiseInputMatrix) {
  testing::RandomSystems rnd(6);
  const Matrix A = rnd.normal(4, 4), G = rnd.normal(4, 2), C = rnd.normal(2, 4);
  const Matrix Qn = rnd.spd(2), Rn = rnd.spd(2);
  const LqeResult k = lqe(A, G, C, Qn, Rn);
  const LqeResult ref = lqe(A, Matrix::Identity(4, 4), C, G * Qn * G.transpose(), Rn);
  EXPECT_LT(rel_diff(k.L, ref.L), 1e-12);
  EXPECT_LT(k.residual, 1e-13);
  // Steady-state filter Riccati equation (5.9): A P + P A' - P C' Rn^{-1} C P + G Qn G' = 0.
  const Matrix res =
      A * k.P + k.P * A.transpose() - k.P * C.transpose() * Rn.inverse() * C * k.P + G * Qn * G.transpose();
  EXPECT_LT(res.norm(), 1e-11 * (A.norm() * k.P.norm()));
  EXPECT_LT(rel_diff(k.L, k.P * C.transpose() * Rn.inverse()), 1e-12);  // (5.10)
}

// Discrete filter identities, independent of the Riccati solver: M = P C'(CPC' + R)^{-1},
// Z = P - M C P, and the time update P = A Z A' + G Q G' (N = 0); L = A M.
TEST(KalmanDiscrete, FilterIdentities) {
  testing::RandomSystems rnd(12);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = rnd.integer(2, 5), p = rnd.integer(1, 2);
    const Matrix A = rnd.normal(n, n), C = rnd.normal(p, n), G = Matrix::Identity(n, n);
    const Matrix Qn = rnd.spd(n), Rn = rnd.spd(p, 0.5);
    const DlqeResult k = dlqe(A, G, C, Qn, Rn);
    const Matrix W = C * k.P * C.transpose() + Rn;
    EXPECT_LT(rel_diff(k.M, k.P * C.transpose() * W.inverse()), 1e-12) << "trial " << trial;
    EXPECT_LT(rel_diff(k.Z, k.P - k.M * C * k.P), 1e-12);
    EXPECT_LT(rel_diff(A * k.Z * A.transpose() + Qn, k.P), 1e-11);
    EXPECT_LT(rel_diff(k.L, A * k.M), 1e-11);
    EXPECT_TRUE(testing::is_psd(k.P));
    EXPECT_TRUE(testing::is_psd(k.Z));
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_LT(std::abs(k.estimator_poles(i)), 1.0);
  }
}

TEST(KalmanModel, EstimatorStateSpace) {
  const Motorcycle mc;
  const Matrix D{{0.5}};
  const lti::StateSpace sys(mc.A, mc.B, mc.C, D);
  const KalmanResult k = kalman(sys, 0.01 * Matrix::Identity(3, 3), Matrix::Constant(1, 1, 1e-9));
  EXPECT_EQ(k.M.cols(), 0);
  const lti::StateSpace& e = k.estimator;
  EXPECT_EQ(e.nu(), 2);  // [u; y]
  EXPECT_EQ(e.ny(), 4);  // [y_hat; x_hat]
  EXPECT_LT((e.A() - (mc.A - k.L * mc.C)).norm(), 1e-12 * e.A().norm());
  EXPECT_LT((e.B().col(0) - (mc.B - k.L * D)).norm(), 1e-9);
  EXPECT_EQ(e.B().col(1), k.L.col(0));
  EXPECT_EQ(e.C().topRows(1), mc.C);
  EXPECT_EQ(e.D()(0, 0), 0.5);
  EXPECT_EQ(e.D()(0, 1), 0.0);
  // Discrete model: predictor gain and the measurement-update gain.
  const lti::StateSpace ds(0.9 * Matrix::Identity(2, 2), Matrix::Ones(2, 1), Matrix{{1.0, 0.0}},
                           Matrix::Zero(1, 1), lti::Timebase::discrete(0.1));
  const KalmanResult kd = kalman(ds, Matrix::Identity(2, 2), Matrix::Identity(1, 1));
  EXPECT_EQ(kd.M.rows(), 2);
  EXPECT_TRUE(kd.estimator.is_discrete());
  EXPECT_LT(rel_diff(kd.L, 0.9 * kd.M), 1e-13);
}

TEST(KalmanErrors, BadCovariancesAndUndetectablePairs) {
  const Motorcycle mc;
  const Matrix I = Matrix::Identity(3, 3);
  const Matrix Rn = Matrix::Constant(1, 1, 1e-7);
  EXPECT_THROW(lqe(mc.A, I, mc.C, -I, Rn), InvalidArgument);                     // Qn indefinite
  EXPECT_THROW(lqe(mc.A, I, mc.C, I, Matrix::Zero(1, 1)), InvalidArgument);      // Rn singular
  EXPECT_THROW(lqe(mc.A, I, mc.C, I, -Rn), InvalidArgument);                     // Rn negative
  EXPECT_THROW(lqe(mc.A, I, mc.C, Matrix::Identity(2, 2), Rn), DimensionError);  // Qn size
  EXPECT_THROW(lqe(mc.A, Matrix::Identity(2, 2), mc.C, I, Rn), DimensionError);  // G rows
  EXPECT_THROW(lqe(mc.A, I, Matrix::Ones(1, 2), I, Rn), DimensionError);         // C columns
  EXPECT_THROW(lqe(mc.A, I, mc.C, I, Rn, Matrix::Ones(3, 1)), InvalidArgument);  // [Qn Nn; Nn' Rn] indefinite
  EXPECT_THROW(dlqe(mc.A, I, mc.C, -I, Rn), InvalidArgument);
  EXPECT_THROW(dlqe(mc.A, I, mc.C, I, Matrix::Zero(1, 1)), InvalidArgument);
  Matrix Qn = I;
  Qn(0, 0) = std::nan("");
  EXPECT_THROW(lqe(mc.A, I, mc.C, Qn, Rn), InvalidArgument);
  // (A, C) not detectable: the unstable mode 2 is invisible at the output.
  const Matrix A{{-1.0, 0.0}, {0.0, 2.0}}, C{{1.0, 0.0}};
  EXPECT_THROW(lqe(A, Matrix::Identity(2, 2), C, Matrix::Identity(2, 2), Matrix::Identity(1, 1)), NoSolution);
  EXPECT_THROW(dlqe(Matrix{{0.5, 0.0}, {0.0, 1.5}}, Matrix::Identity(2, 2), C, Matrix::Identity(2, 2),
                    Matrix::Identity(1, 1)),
               NoSolution);
}

// Octave reference (tests/oracle/data/design_<robot>.json, Newton-refined): continuous L, P for
// the two covariance cases of §5.3 and the discrete L, M, P, Z on the ZOH model.
TEST(KalmanOracle, AgreesWithOctave) {
  for (const std::string robot : {"thesis-printed", "arduino-kit-rev2", "appendix-geometry", "heavy-wheel"}) {
    const auto d = testing::oracle("design_" + robot);
    ASSERT_TRUE(d.has_value()) << robot;
    const Matrix A = to_matrix((*d)["plant"]["A"]), C = to_matrix((*d)["plant"]["C"]);
    const Matrix I = Matrix::Identity(3, 3);
    for (const auto& [id, v] : (*d)["kalman"].items()) {
      const LqeResult k = lqe(A, I, C, to_matrix(v["Qn"]), to_matrix(v["Rn"]));
      EXPECT_LT(rel_diff(k.L, to_matrix(v["L"])), 1e-10) << robot << " " << id;
      EXPECT_LT(rel_diff(k.P, to_matrix(v["P"])), 1e-10) << robot << " " << id;
      EXPECT_TRUE(
          testing::same_multiset(testing::to_cvector(v["estimator_poles"]), k.estimator_poles, 1e-10));
    }
    const auto& zoh = (*d)["discrete"]["zoh"];
    const Matrix Ad = to_matrix(zoh["A"]), Cd = to_matrix(zoh["C"]);
    for (const auto& [id, v] : (*d)["discrete"]["kalman"].items()) {
      const DlqeResult k = dlqe(Ad, I, Cd, to_matrix(v["Qn"]), to_matrix(v["Rn"]));
      EXPECT_LT(rel_diff(k.L, to_matrix(v["L"])), 1e-10) << robot << " discrete " << id;
      EXPECT_LT(rel_diff(k.M, to_matrix(v["M"])), 1e-10) << robot << " discrete " << id;
      EXPECT_LT(rel_diff(k.P, to_matrix(v["P"])), 1e-10) << robot << " discrete " << id;
      EXPECT_LT(rel_diff(k.Z, to_matrix(v["Z"])), 1e-10) << robot << " discrete " << id;
    }
  }
}

}  // namespace
}  // namespace motobalance::design
