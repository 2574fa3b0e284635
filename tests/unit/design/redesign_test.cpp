// Discrete redesign on the ZOH model: against Octave's dlqr/place at Ts = 0.01 s
// (design_<robot>.json) and its sampled Kalman filters (sampled_<robot>.json, Qd by Gauss-Legendre
// quadrature), the closed form of the scalar noise integral, and the limits Ts -> 0.
#include "motobalance/design/redesign.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/lti/c2d.hpp"
#include "support/oracle.hpp"
#include "thesis_plant.hpp"

namespace motobalance::design {
namespace {

using testing::complex_of;
using testing::load_oracle;
using testing::matrix_of;
using testing::multiset_rel_diff;
using testing::rel_diff;

lti::StateSpace plant_of(const nlohmann::json& j) {
  return lti::ss(matrix_of(j["A"]), matrix_of(j["B"]), matrix_of(j["C"]), matrix_of(j["D"]));
}

class RedesignOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(RedesignOracle, DlqrAndPlaceOnTheZohModelAgreeWithOctave) {
  const nlohmann::json j = load_oracle("design_" + GetParam() + ".json");
  const lti::StateSpace P = plant_of(j["plant"]);
  const nlohmann::json& di = j["discrete"];
  const double Ts = di["Ts"].get<double>();
  for (int k = 1; k <= 3; ++k) {
    const nlohmann::json& c = di["dlqr"]["case" + std::to_string(k)];
    const LqrResult r = redesign_lqr(P, matrix_of(c["Q"]), matrix_of(c["R"]), Ts);
    EXPECT_LT(rel_diff(r.K, matrix_of(c["K"])), 1e-9) << k;
    EXPECT_LT(rel_diff(r.S, matrix_of(c["S"])), 1e-9) << k;
    EXPECT_LT(multiset_rel_diff(r.closed_loop_poles, complex_of(c["closed_loop_poles"])), 1e-10) << k;
  }
  for (int k = 1; k <= 5; ++k) {
    const std::string id = "case" + std::to_string(k);
    const CVector s_poles = complex_of(j["place"][id]["poles"]);
    const nlohmann::json& c = di["place"][id];
    EXPECT_LT(multiset_rel_diff(map_poles(s_poles, Ts), complex_of(c["poles"])), 1e-15) << k;
    const PlaceResult r = redesign_place(P, s_poles, Ts);
    EXPECT_LT(rel_diff(r.K, matrix_of(c["K"])), 1e-8) << k;
    EXPECT_LT(r.max_relative_error, 1e-9) << k;
  }
}

TEST_P(RedesignOracle, KalmdAgreesWithOctave) {
  const nlohmann::json s = load_oracle("sampled_" + GetParam() + ".json");
  const lti::StateSpace P = plant_of(load_oracle("design_" + GetParam() + ".json")["plant"]);
  for (const std::string id : {"lqg.case1", "lqg.case2"}) {
    const nlohmann::json& c = s["kalmd"][id];
    const double Ts = c["Ts"].get<double>();
    const KalmdResult r = kalmd(P, matrix_of(c["Qn"]), matrix_of(c["Rn"]), Ts);
    EXPECT_LT(rel_diff(r.Qd, matrix_of(c["Qd"])), 1e-12) << id;
    EXPECT_LT(rel_diff(r.Rd, matrix_of(c["Rd"])), 1e-15) << id;
    EXPECT_LT(rel_diff(r.filter.M, matrix_of(c["M"])), 1e-8) << id;
    EXPECT_LT(rel_diff(r.filter.L, matrix_of(c["L"])), 1e-8) << id;
    EXPECT_LT(rel_diff(r.filter.P, matrix_of(c["P"])), 1e-8) << id;
    EXPECT_LT(multiset_rel_diff(r.filter.estimator_poles, complex_of(c["estimator_poles"])), 1e-9) << id;
    EXPECT_LT(r.filter.residual, 1e-12) << id;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, RedesignOracle, ::testing::Values("thesis-printed", "arduino-kit-rev2"));

TEST(Redesign, MapPoles) {
  const CVector s = (CVector(3) << Complex(-2.0, 3.0), Complex(-2.0, -3.0), Complex(0.5, 0.0)).finished();
  const CVector z = map_poles(s, 0.1);
  for (Eigen::Index i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::abs(z(i)), std::exp(0.1 * s(i).real()), 1e-15);
    EXPECT_NEAR(std::arg(z(i)), 0.1 * s(i).imag(), 1e-15);
  }
  EXPECT_NEAR(map_poles(Vector(Vector::Constant(1, -10.0)), 0.01)(0).real(), std::exp(-0.1), 1e-16);
  EXPECT_THROW(map_poles(s, 0.0), InvalidArgument);
  EXPECT_THROW(map_poles(s, std::nan("")), InvalidArgument);
  EXPECT_THROW(map_poles(Vector(Vector::Constant(1, INFINITY)), 0.01), InvalidArgument);
}

TEST(Redesign, DlqrTendsToTheContinuousGain) {
  // Same Q, R: K_d(Ts) = K_c + O(Ts).
  const lti::StateSpace P = testing::thesis_plant_ss();
  Matrix Q = Matrix::Zero(3, 3);
  Q.diagonal() << 100.0, 0.25, 1e-5;
  const Matrix R = Matrix::Constant(1, 1, 0.000069);
  const Matrix Kc = lqr(P, Q, R).K;
  const double e1 = rel_diff(redesign_lqr(P, Q, R, 1e-3).K, Kc);
  const double e2 = rel_diff(redesign_lqr(P, Q, R, 1e-4).K, Kc);
  EXPECT_LT(e1, 0.1);
  EXPECT_GT(e1 / e2, 8.0);
  EXPECT_LT(e1 / e2, 12.0);
}

TEST(Redesign, ZohWithInputDelay) {
  const lti::StateSpace P = testing::thesis_plant_ss();
  const double Ts = 0.01;
  const lti::StateSpace Pd = lti::c2d(P, Ts);
  const lti::StateSpace Pa = zoh_with_input_delay(P, Ts);
  ASSERT_EQ(Pa.nx(), 4);
  EXPECT_DOUBLE_EQ(Pa.ts(), Ts);
  EXPECT_EQ(Pa.A().topLeftCorner(3, 3), Pd.A());
  EXPECT_EQ(Pa.A().topRightCorner(3, 1), Pd.B());
  EXPECT_TRUE(Pa.A().bottomRows(1).isZero());
  EXPECT_EQ(Pa.B(), (Matrix(4, 1) << 0.0, 0.0, 0.0, 1.0).finished());
  // The impulse of u reaches y two samples later (one of delay, one of the hold).
  EXPECT_EQ((Pa.C() * Pa.B())(0, 0), 0.0);
  EXPECT_EQ((Pa.C() * Pa.A() * Pa.B())(0, 0), (Pd.C() * Pd.B())(0, 0));
  const LqrResult d = redesign_lqr_delayed(P, Matrix::Identity(3, 3), Matrix::Constant(1, 1, 0.01), Ts);
  EXPECT_EQ(d.K.cols(), 4);
  EXPECT_LT(d.residual, 1e-10);
  for (auto p : d.closed_loop_poles) EXPECT_LT(std::abs(p), 1.0);
  EXPECT_THROW(zoh_with_input_delay(Pd, Ts), TimebaseError);
  EXPECT_THROW(redesign_lqr_delayed(P, Matrix::Identity(4, 4), Matrix::Constant(1, 1, 0.01), Ts),
               DimensionError);
}

TEST(Redesign, ObserversPlaceTheMappedPoles) {
  const lti::StateSpace P = testing::thesis_plant_ss();
  const CVector s = (CVector(3) << -98.35, -98.16, -6.475).finished();
  // Two observer poles 2e-4 apart in z make the eigenvalues sensitive (about 1e4 eps ||A||).
  for (double Ts : {0.001, 0.01}) {
    const lti::StateSpace Pd = lti::c2d(P, Ts);
    const CVector z = map_poles(s, Ts);
    const ObserverResult pr = redesign_observer(P, s, Ts, EstimatorForm::kPredictor);
    const Matrix Ep = Pd.A() - pr.L * Pd.C();
    EXPECT_LT(multiset_rel_diff(Eigen::EigenSolver<Matrix>(Ep).eigenvalues(), z), 2e-8) << Ts;
    EXPECT_LT(pr.max_relative_error, 2e-8) << Ts;
    const ObserverResult cu = redesign_observer(P, s, Ts, EstimatorForm::kCurrent);
    EXPECT_LT(cu.max_relative_error, 2e-8) << Ts;
    const Matrix Ec = Pd.A() - cu.L * Pd.C() * Pd.A();
    EXPECT_LT(multiset_rel_diff(Eigen::EigenSolver<Matrix>(Ec).eigenvalues(), z), 2e-8) << Ts;
    // The two gains are related by L = Ad M (prediction of the current estimate).
    EXPECT_LT(rel_diff(pr.L, Pd.A() * cu.L), 1e-8) << Ts;
  }
}

TEST(DiscreteProcessNoise, ScalarClosedForm) {
  // x' = a x + g w: Qd = g^2 qn (e^{2 a Ts} - 1) / (2 a).
  for (double a : {-3.0, 0.7, 9.8}) {
    for (double Ts : {1e-4, 0.01, 0.3}) {
      const double g = 1.7, qn = 0.2;
      const Matrix Qd = discrete_process_noise(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, g),
                                               Matrix::Constant(1, 1, qn), Ts);
      const double expected = g * g * qn * std::expm1(2.0 * a * Ts) / (2.0 * a);
      EXPECT_NEAR(Qd(0, 0), expected, 1e-13 * expected) << a << " " << Ts;
    }
  }
}

TEST(DiscreteProcessNoise, MatrixPropertiesAndLimits) {
  const lti::StateSpace P = testing::thesis_plant_ss();
  const Matrix Qn = Matrix::Identity(3, 3) * 0.01;
  // Ts -> 0: Qd = G Qn G' Ts + O(Ts^2).
  const double Ts = 1e-6;
  const Matrix Qd = discrete_process_noise(P.A(), Matrix::Identity(3, 3), Qn, Ts);
  EXPECT_LT(rel_diff(Qd, Qn * Ts), 1e-4);
  EXPECT_EQ(Qd, Qd.transpose());
  // Noise through G = B with intensity q: the same as G = I with intensity B q B'.
  const Matrix q = Matrix::Constant(1, 1, 0.3);
  const Matrix viaB = discrete_process_noise(P.A(), P.B(), q, 0.01);
  const Matrix viaI =
      discrete_process_noise(P.A(), Matrix::Identity(3, 3), P.B() * q * P.B().transpose(), 0.01);
  EXPECT_LT(rel_diff(viaB, viaI), 1e-14);
  // Positive semidefinite (rank 3 here: (A, B) controllable).
  const Eigen::SelfAdjointEigenSolver<Matrix> es(viaB);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

TEST(Kalmd, TendsToTheContinuousFilter) {
  // Qd ~ Qn Ts and Rd = Rn / Ts make the sampled filter's poles e^{s Ts} with s -> the
  // continuous lqe poles (thesis eq. (5.17): Qn = diag(1e-5, 1e-4, 1e-4), Rn = 1e-7).
  const lti::StateSpace P = testing::thesis_plant_ss();
  Matrix Qn = Matrix::Zero(3, 3);
  Qn.diagonal() << 1e-5, 1e-4, 1e-4;
  const Matrix Rn = Matrix::Constant(1, 1, 1e-7);
  const CVector sc = lqe(P.A(), Matrix::Identity(3, 3), P.C(), Qn, Rn).estimator_poles;
  double previous = 0.0;
  for (double Ts : {1e-3, 1e-4}) {
    const KalmdResult r = kalmd(P, Qn, Rn, Ts);
    EXPECT_LT(rel_diff(r.Rd, Rn / Ts), 1e-16);
    CVector s(r.filter.estimator_poles.size());
    for (Eigen::Index i = 0; i < s.size(); ++i) s(i) = std::log(r.filter.estimator_poles(i)) / Ts;
    const double e = multiset_rel_diff(s, sc);
    EXPECT_LT(e, 0.05) << Ts;
    if (previous > 0.0) {
      EXPECT_GT(previous / e, 5.0);
    }
    previous = e;
  }
}

TEST(Redesign, Errors) {
  const lti::StateSpace P = testing::thesis_plant_ss();
  const lti::StateSpace Pd = lti::c2d(P, 0.01);
  const Matrix Q = Matrix::Identity(3, 3), R = Matrix::Constant(1, 1, 0.01);
  const CVector poles = (CVector(3) << -1.0, -2.0, -3.0).finished();
  EXPECT_THROW(redesign_lqr(Pd, Q, R, 0.01), TimebaseError);
  EXPECT_THROW(redesign_place(Pd, poles, 0.01), TimebaseError);
  EXPECT_THROW(redesign_observer(Pd, poles, 0.01), TimebaseError);
  EXPECT_THROW(kalmd(Pd, Q, R, 0.01), TimebaseError);
  for (double Ts : {0.0, -1.0, std::nan("")}) {
    EXPECT_THROW(redesign_lqr(P, Q, R, Ts), InvalidArgument);
    EXPECT_THROW(redesign_place(P, poles, Ts), InvalidArgument);
    EXPECT_THROW(redesign_observer(P, poles, Ts), InvalidArgument);
    EXPECT_THROW(kalmd(P, Q, R, Ts), InvalidArgument);
    EXPECT_THROW(discrete_process_noise(P.A(), Q, Q, Ts), InvalidArgument);
  }
  EXPECT_THROW(discrete_process_noise(P.A(), Matrix::Identity(2, 2), Matrix::Identity(2, 2), 0.01),
               DimensionError);
  EXPECT_THROW(discrete_process_noise(P.A(), Q, Matrix::Identity(2, 2), 0.01), DimensionError);
  EXPECT_THROW(discrete_process_noise(P.A(), Q, -Q, 0.01), InvalidArgument);
  EXPECT_THROW(kalmd(P, Q, Matrix::Identity(2, 2), 0.01), DimensionError);
  EXPECT_THROW(kalmd(P, Q, Matrix::Zero(1, 1), 0.01), InvalidArgument);  // Rn not positive definite
}

}  // namespace
}  // namespace motobalance::design
