// lqr / dlqr / bryson: closed forms, the thesis's printed gains, properties, Octave reference data.
#include "motobalance/design/lqr.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

#include "design_fixtures.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/bryson.hpp"
#include "motobalance/design/riccati.hpp"

namespace motobalance::design {
namespace {

using testing::Motorcycle;
using testing::oracle;
using testing::RandomSystems;
using testing::rel_diff;
using testing::to_matrix;

// Double integrator, Q = diag(q1, q2), R = r: K = [sqrt(q1/r), sqrt(q2/r + 2 sqrt(q1/r))],
// S = r [k1 k2, k1; k1, k2].
TEST(LqrContinuous, DoubleIntegratorClosedForm) {
  const Matrix A{{0.0, 1.0}, {0.0, 0.0}}, B{{0.0}, {1.0}};
  for (const double r : {1.0, 0.1, 25.0}) {
    const double q1 = 4.0, q2 = 0.5;
    const LqrResult res = lqr(A, B, Matrix(Vector{{q1, q2}}.asDiagonal()), Matrix::Constant(1, 1, r));
    const double k1 = std::sqrt(q1 / r), k2 = std::sqrt(q2 / r + 2.0 * k1);
    EXPECT_NEAR(res.K(0, 0), k1, 1e-13 * k1) << "r = " << r;
    EXPECT_NEAR(res.K(0, 1), k2, 1e-13 * k2);
    const Matrix S{{r * k1 * k2, r * k1}, {r * k1, r * k2}};
    EXPECT_LT(rel_diff(res.S, S), 1e-13);
    EXPECT_LT(res.residual, 1e-14);
  }
}

// The gains of a one-row K against their printed values, each within its tolerance (printed
// value, tolerance).
void expect_printed_gain(const Matrix& K, std::initializer_list<std::pair<double, double>> printed) {
  ASSERT_EQ(K.cols(), static_cast<Eigen::Index>(printed.size()));
  Eigen::Index i = 0;
  for (const auto& [value, tolerance] : printed) {
    EXPECT_NEAR(K(0, i), value, tolerance) << "K(0, " << i << ")";
    ++i;
  }
}

// Thesis §4.5: eq. (4.23) (Q = I, r = 0.01), (4.29) (Bryson, r = 0.0069), (4.30) (r = 0.000069),
// gains and closed-loop poles as printed (each within one unit of its last printed digit; the
// printed poles are truncated, e.g. -347 for -347.90).
TEST(LqrContinuous, ThesisPrintedGains) {
  const Motorcycle mc;
  const Matrix Qb = Vector{{100.0, 0.25, 1e-5}}.asDiagonal();
  const LqrResult c1 = lqr(mc.A, mc.B, Matrix::Identity(3, 3), Matrix::Constant(1, 1, 0.01));
  expect_printed_gain(c1.K, {{-6758.2, 0.1}, {-698, 1}, {-10, 1}});
  EXPECT_NEAR(c1.closed_loop_poles(2).real(), -347, 1);
  EXPECT_NEAR(c1.closed_loop_poles(0).real(), -9.67, 0.01);
  EXPECT_NEAR(std::abs(c1.closed_loop_poles(0).imag()), 0.14, 0.01);
  const LqrResult c2 = lqr(mc.A, mc.B, Qb, Matrix::Constant(1, 1, 0.0069));
  expect_printed_gain(c2.K, {{-267.93, 0.01}, {-25.13, 0.01}, {-0.0612, 0.0001}});
  EXPECT_NEAR(c2.closed_loop_poles(0).real(), -0.88, 0.01);
  EXPECT_NEAR(c2.closed_loop_poles(1).real(), -11, 1);
  EXPECT_NEAR(std::abs(c2.closed_loop_poles(1).imag()), 4.53, 0.01);
  const LqrResult c3 = lqr(mc.A, mc.B, Qb, Matrix::Constant(1, 1, 0.000069));
  expect_printed_gain(c3.K, {{-1391.8, 0.1}, {-93.5, 0.1}, {-0.4, 0.1}});
  EXPECT_NEAR(c3.closed_loop_poles(0).real(), -0.99, 0.01);
  EXPECT_NEAR(c3.closed_loop_poles(1).real(), -20.3, 0.1);
  EXPECT_NEAR(c3.closed_loop_poles(2).real(), -61.2, 0.1);
}

// Optimality check independent of the Riccati solver: the cost matrix of the closed loop,
// (A-BK)'P + P(A-BK) + Q + K'RK = 0 (solved here by Kronecker products), equals S.
TEST(LqrContinuous, RandomClosedLoopCostEqualsRiccatiSolution) {
  RandomSystems rnd(31);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = rnd.integer(1, 5), m = rnd.integer(1, 2);
    const Matrix A = rnd.normal(n, n), B = rnd.normal(n, m), Q = rnd.spd(n), R = rnd.spd(m, 0.5);
    const LqrResult res = lqr(A, B, Q, R);
    const Matrix F = A - B * res.K;
    const Matrix I = Matrix::Identity(n, n);
    Matrix Kr = Matrix::Zero(n * n, n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        Kr.block(i * n, j * n, n, n) += F(j, i) * I;  // I (x) F' + F' (x) I acting on vec(P)
        Kr.block(i * n, j * n, n, n) += (i == j ? 1.0 : 0.0) * F.transpose();
      }
    const Matrix W = -(Q + res.K.transpose() * R * res.K);
    const Vector p = Kr.fullPivLu().solve(Eigen::Map<const Vector>(W.data(), n * n));
    const Matrix P = Eigen::Map<const Matrix>(p.data(), n, n);
    EXPECT_LT(rel_diff(P, res.S), 1e-10) << "trial " << trial;
    EXPECT_TRUE(testing::is_psd(res.S));
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_LT(res.closed_loop_poles(i).real(), 0.0);
  }
}

// With a cross term, lqr(A, B, Q, R, N) is lqr on A - B R^{-1} N', Q - N R^{-1} N' plus R^{-1} N'.
TEST(LqrContinuous, CrossTermEquivalence) {
  RandomSystems rnd(17);
  const int n = 4, m = 2;
  const Matrix A = rnd.normal(n, n), B = rnd.normal(n, m);
  const Matrix W0 = rnd.normal(n + m, n + m);
  const Matrix W = W0 * W0.transpose() + 0.2 * Matrix::Identity(n + m, n + m);
  const Matrix Q = W.topLeftCorner(n, n), N = W.topRightCorner(n, m), R = W.bottomRightCorner(m, m);
  const LqrResult withN = lqr(A, B, Q, R, N);
  const Matrix RiNt = R.llt().solve(N.transpose());
  const Matrix Qt = Q - N * RiNt;
  const LqrResult plain = lqr(A - B * RiNt, B, 0.5 * (Qt + Qt.transpose()), R);
  EXPECT_LT(rel_diff(withN.S, plain.S), 1e-12);
  EXPECT_LT(rel_diff(withN.K, plain.K + RiNt), 1e-12);
}

// dlqr of a finely sampled system with weights Q Ts, R Ts tends to the continuous LQR (error O(Ts)).
TEST(LqrDiscrete, ApproachesContinuousForSmallSamplingTime) {
  const Motorcycle mc;
  const Matrix Q = Matrix::Identity(3, 3), R = Matrix::Constant(1, 1, 0.01);
  const LqrResult kc = lqr(mc.A, mc.B, Q, R);
  double last = 1.0;
  for (const double Ts : {1e-3, 1e-4}) {
    Matrix M = Matrix::Zero(4, 4);
    M.topLeftCorner(3, 3) = mc.A * Ts;
    M.topRightCorner(3, 1) = mc.B * Ts;
    const Matrix E = M.exp();
    const LqrResult kd = dlqr(E.topLeftCorner(3, 3), E.topRightCorner(3, 1), Q * Ts, R * Ts);
    const double d = rel_diff(kd.K, kc.K);
    EXPECT_LT(d, 400.0 * Ts) << "Ts = " << Ts;  // |pole| * Ts scale: the fast pole is -348
    EXPECT_LT(d, last);
    last = d;
    EXPECT_LT(kd.residual, 1e-13);
    for (Eigen::Index i = 0; i < 3; ++i) EXPECT_LT(std::abs(kd.closed_loop_poles(i)), 1.0);
  }
}

TEST(LqrDiscrete, RandomSystemsStableAndPsd) {
  RandomSystems rnd(2718);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = rnd.integer(1, 6), m = rnd.integer(1, 3);
    const Matrix A = rnd.normal(n, n), B = rnd.normal(n, m), Q = rnd.spd(n), R = rnd.spd(m, 0.5);
    const LqrResult res = dlqr(A, B, Q, R);
    EXPECT_LT(res.residual, 1e-12) << "trial " << trial;
    EXPECT_TRUE(testing::is_psd(res.S));
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_LT(std::abs(res.closed_loop_poles(i)), 1.0);
  }
}

TEST(LqrErrors, TimebaseAndSolvability) {
  const Motorcycle mc;
  const lti::StateSpace cont(mc.A, mc.B, mc.C, mc.D);
  const lti::StateSpace disc(mc.A * 0.01, mc.B, mc.C, mc.D, lti::Timebase::discrete(0.01));
  const Matrix Q = Matrix::Identity(3, 3), R = Matrix::Identity(1, 1);
  EXPECT_THROW(lqr(disc, Q, R), TimebaseError);
  EXPECT_THROW(dlqr(cont, Q, R), TimebaseError);
  EXPECT_THROW(lqr(disc, Q, R, Matrix::Zero(3, 1)), TimebaseError);
  EXPECT_THROW(dlqr(cont, Q, R, Matrix::Zero(3, 1)), TimebaseError);
  EXPECT_NO_THROW(lqr(cont, Q, R));
  EXPECT_NO_THROW(dlqr(disc, Q, R));
  // Uncontrollable unstable mode: no stabilizing gain.
  EXPECT_THROW(lqr(Matrix{{1.0, 0.0}, {0.0, -1.0}}, Matrix{{0.0}, {1.0}}, Matrix::Identity(2, 2), R),
               NoSolution);
  EXPECT_THROW(dlqr(Matrix{{1.5, 0.0}, {0.0, 0.5}}, Matrix{{0.0}, {1.0}}, Matrix::Identity(2, 2), R),
               NoSolution);
  EXPECT_THROW(lqr(mc.A, mc.B, Q, Matrix::Zero(1, 1)), InvalidArgument);
  EXPECT_THROW(lqr(mc.A, mc.B, Matrix::Identity(2, 2), R), DimensionError);
}

// Bryson's rule with the thesis's limits (4.24)-(4.27): theta 0.1 rad, theta_dot 2 rad/s,
// omega 300 rad/s, V_m 12 V. The thesis prints q33 = 1e-5 and r = 0.0069 (rounded from
// 1/300^2 = 1.11e-5 and 1/144 = 0.00694).
TEST(LqrBryson, ThesisWeights) {
  const BrysonWeights w = bryson(Vector{{0.1, 2.0, 300.0}}, Vector{{12.0}});
  ASSERT_EQ(w.Q.rows(), 3);
  EXPECT_NEAR(w.Q(0, 0), 100.0, 1e-12);
  EXPECT_NEAR(w.Q(1, 1), 0.25, 1e-15);
  EXPECT_NEAR(w.Q(2, 2), 1.0 / 90000.0, 1e-20);
  EXPECT_NEAR(w.Q(2, 2), 1e-5, 0.2e-5);
  EXPECT_EQ(w.Q(0, 1), 0.0);
  EXPECT_NEAR(w.R(0, 0), 0.0069, 0.0001);
  EXPECT_NEAR(w.R(0, 0), 1.0 / 144.0, 1e-16);
  // The gain from the exact Bryson weights is close to the thesis's (4.29).
  const Motorcycle mc;
  const LqrResult r = lqr(mc.A, mc.B, w.Q, w.R);
  EXPECT_NEAR(r.K(0, 0), -267.93, 2.0);
  EXPECT_THROW(bryson(Vector{{0.1, 0.0}}, Vector{{12.0}}), InvalidArgument);
  EXPECT_THROW(bryson(Vector{{0.1, -2.0}}, Vector{{12.0}}), InvalidArgument);
  EXPECT_THROW(bryson(Vector{{0.1}}, Vector{{std::nan("")}}), InvalidArgument);
  EXPECT_THROW(bryson(Vector(0), Vector{{1.0}}), DimensionError);
}

// Octave 7.3.0 / control 3.4.0 reference data (tests/oracle/data/design_<robot>.json), the
// Newton-refined solutions (README there): lqr §4.5 cases, care with cross and coupled weights,
// dlqr on the ZOH model, for each robot file.
TEST(LqrOracle, ContinuousAndDiscreteAgreeWithOctave) {
  for (const std::string robot : {"thesis-printed", "arduino-kit-rev2", "appendix-geometry", "heavy-wheel"}) {
    const auto d = oracle("design_" + robot);
    ASSERT_TRUE(d.has_value()) << robot;
    const Matrix A = to_matrix((*d)["plant"]["A"]), B = to_matrix((*d)["plant"]["B"]);
    for (const auto& [id, v] : (*d)["lqr"].items()) {
      const LqrResult r = lqr(A, B, to_matrix(v["Q"]), to_matrix(v["R"]));
      EXPECT_LT(rel_diff(r.K, to_matrix(v["K"])), 1e-10) << robot << " " << id;
      EXPECT_LT(rel_diff(r.S, to_matrix(v["S"])), 1e-10) << robot << " " << id;
      EXPECT_LT(r.residual, 1e-13);
    }
    for (const auto& [id, v] : (*d)["care"].items()) {
      const Matrix N = v["S"].empty() ? Matrix::Zero(3, 1) : to_matrix(v["S"]);
      const RiccatiResult r = care(A, B, to_matrix(v["Q"]), to_matrix(v["R"]), N);
      EXPECT_LT(rel_diff(r.S, to_matrix(v["X"])), 1e-10) << robot << " care " << id;
      EXPECT_LT(rel_diff(r.K, to_matrix(v["G"])), 1e-10) << robot << " care " << id;
    }
    const auto& zoh = (*d)["discrete"]["zoh"];
    const Matrix Ad = to_matrix(zoh["A"]), Bd = to_matrix(zoh["B"]);
    for (const auto& [id, v] : (*d)["discrete"]["dlqr"].items()) {
      const LqrResult r = dlqr(Ad, Bd, to_matrix(v["Q"]), to_matrix(v["R"]));
      EXPECT_LT(rel_diff(r.K, to_matrix(v["K"])), 1e-10) << robot << " dlqr " << id;
      EXPECT_LT(rel_diff(r.S, to_matrix(v["S"])), 1e-10) << robot << " dlqr " << id;
      EXPECT_NEAR(std::abs(r.closed_loop_poles(0)), v["spectral_radius"].get<double>(), 1e-12);
    }
  }
}

// Three plants that are not the motorcycle (tests/oracle/data/generic.json): lqr, lqr with a
// cross term, care, dlqr, dare with the cross term.
TEST(LqrOracle, GenericPlantsAgreeWithOctave) {
  const auto g = oracle("generic");
  ASSERT_TRUE(g.has_value());
  for (const std::string id : {"mimo4", "double_integrator", "oscillator"}) {
    const auto& v = (*g)[id];
    const Matrix A = to_matrix(v["A"]), B = to_matrix(v["B"]);
    const auto& l = v["lqr"];
    EXPECT_LT(rel_diff(lqr(A, B, to_matrix(l["Q"]), to_matrix(l["R"])).K, to_matrix(l["K"])), 1e-10) << id;
    const auto& lc = v["lqr_cross"];
    const LqrResult rc = lqr(A, B, to_matrix(lc["Q"]), to_matrix(lc["R"]), to_matrix(lc["N"]));
    EXPECT_LT(rel_diff(rc.K, to_matrix(lc["K"])), 1e-10) << id;
    EXPECT_LT(rel_diff(rc.S, to_matrix(lc["S"])), 1e-10) << id;
    const auto& dd = v["discrete"];
    const Matrix Ad = to_matrix(dd["zoh"]["A"]), Bd = to_matrix(dd["zoh"]["B"]);
    const auto& dl = dd["dlqr"];
    EXPECT_LT(rel_diff(dlqr(Ad, Bd, to_matrix(dl["Q"]), to_matrix(dl["R"])).K, to_matrix(dl["K"])), 1e-10)
        << id;
    const auto& da = dd["dare"];
    const Matrix N = da["S"].empty() ? Matrix::Zero(Bd.rows(), Bd.cols()) : to_matrix(da["S"]);
    const RiccatiResult r = dare(Ad, Bd, to_matrix(da["Q"]), to_matrix(da["R"]), N);
    EXPECT_LT(rel_diff(r.S, to_matrix(da["X"])), 1e-10) << id;
    EXPECT_LT(rel_diff(r.K, to_matrix(da["G"])), 1e-10) << id;
  }
}

}  // namespace
}  // namespace motobalance::design
