// Luenberger observers and observer-based compensators: thesis Tables 4.6-4.14, the closed loop
// against lti::feedback, discrete predictor and current forms, Octave reference data, errors.
#include "motobalance/design/observer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "design_fixtures.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/expm.hpp"
#include "motobalance/design/compensator.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/design/place.hpp"
#include "motobalance/lti/interconnect.hpp"

namespace motobalance::design {
namespace {

using testing::Motorcycle;
using testing::rel_diff;
using testing::same_multiset;
using testing::to_cvector;
using testing::to_matrix;

CVector real_poles(std::initializer_list<double> p) {
  CVector v(static_cast<Eigen::Index>(p.size()));
  Eigen::Index i = 0;
  for (const double x : p) v(i++) = Complex(x, 0.0);
  return v;
}

// ZOH model of the motorcycle at Ts (matrix exponential of [A B; 0 0] Ts).
lti::StateSpace zoh_motorcycle(double Ts) {
  const Motorcycle mc;
  Matrix M = Matrix::Zero(4, 4);
  M.topLeftCorner(3, 3) = mc.A * Ts;
  M.topRightCorner(3, 1) = mc.B * Ts;
  const Matrix E = M.exp();
  return lti::StateSpace(E.topLeftCorner(3, 3), E.topRightCorner(3, 1), mc.C, mc.D,
                         lti::Timebase::discrete(Ts));
}

CVector concat(const CVector& a, const CVector& b) {
  CVector c(a.size() + b.size());
  c << a, b;
  return c;
}

// Thesis tables of observer gains, computed with the printed (rounded) observer poles; each gain
// within 0.1 % (the tables print 4-5 significant digits).
TEST(ObserverGain, ThesisTables) {
  const Motorcycle mc;
  struct Case {
    const char* table;
    CVector poles;
    std::vector<double> L;
  };
  const std::vector<Case> cases = {
      {"4.6 x5", real_poles({-300, -150, -100}), {549, 89730, 228880000}},
      {"4.6 x10", real_poles({-600, -300, -200}), {1099, 359360, 1843300000}},
      {"4.8 x5", real_poles({-49.17, -49.08, -3.23}), {100.8, 2759, 310130}},
      {"4.10 x5", real_poles({-49.17, -49.08, -500}), {597.5, 51236, 60439000}},
      {"4.12 x5",
       CVector{{Complex(-1735, 0), Complex(-48.35, 0.7), Complex(-48.35, -0.7)}},
       {1831, 168990, 203310000}},
      {"4.12 x10",
       CVector{{Complex(-3470, 0), Complex(-96.7, 1.4), Complex(-96.7, -1.4)}},
       {3662, 678100, 1649600000}},
      {"4.14 x5", real_poles({-306, -101, -4.95}), {411, 32743, 6763300}},
      {"4.14 x10", real_poles({-612, -203, -9.9}), {824, 131850, 58869000}},
  };
  for (const Case& c : cases) {
    const ObserverResult r = observer_gain(mc.A, mc.C, c.poles);
    ASSERT_EQ(r.L.rows(), 3);
    ASSERT_EQ(r.L.cols(), 1);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(r.L(i, 0), c.L[i], 1e-3 * std::abs(c.L[i])) << "Table " << c.table;
    EXPECT_LT(r.max_relative_error, 1e-10) << "Table " << c.table;
  }
}

TEST(ObserverGain, DualOfPlacement) {
  testing::RandomSystems rnd(3);
  const Matrix A = rnd.normal(5, 5), C = rnd.normal(2, 5);
  const CVector p = real_poles({-1, -2, -3, -4, -5});
  const ObserverResult o = observer_gain(A, C, p);
  const PlaceResult d = place(Matrix(A.transpose()), Matrix(C.transpose()), p);
  EXPECT_EQ((o.L - d.K.transpose()).norm(), 0.0);
  EXPECT_LT(o.max_relative_error, 1e-10);
  EXPECT_EQ(o.L.rows(), 5);
  EXPECT_EQ(o.L.cols(), 2);
}

TEST(ObserverGain, FasterPoles) {
  const CVector p{{Complex(-347.9, 0), Complex(-9.68, 0.14), Complex(-9.68, -0.14)}};
  const CVector f = faster_poles(p, 2.0);
  EXPECT_EQ(f(0), Complex(-695.8, 0));
  EXPECT_EQ(f(1), Complex(-19.36, 0.28));
  EXPECT_THROW(faster_poles(p, 0.0), InvalidArgument);
  EXPECT_THROW(faster_poles(p, -1.0), InvalidArgument);
  EXPECT_THROW(faster_poles(p, std::nan("")), InvalidArgument);
  // Discrete: z = e^{sT} maps N s to z^N.
  const double Ts = 0.01;
  CVector z(3);
  for (int i = 0; i < 3; ++i) z(i) = std::exp(p(i) * Ts);
  const CVector fz = faster_poles(z, 5.0, lti::Timebase::discrete(Ts));
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(fz(i) - std::exp(5.0 * p(i) * Ts)), 1e-14);
  EXPECT_EQ(fz(0).imag(), 0.0);
  EXPECT_EQ(std::conj(fz(1)), fz(2));
  EXPECT_EQ(faster_poles(p, 3.0, lti::Timebase::continuous())(2), 3.0 * p(2));
  EXPECT_THROW(faster_poles(real_poles({-0.5}), 2.5, lti::Timebase::discrete(Ts)), InvalidArgument);
  EXPECT_EQ(faster_poles(real_poles({-0.5}), 2.0, lti::Timebase::discrete(Ts))(0), Complex(0.25, 0.0));
}

TEST(ObserverGain, Errors) {
  const Motorcycle mc;
  EXPECT_THROW(observer_gain(mc.A, Matrix::Ones(1, 2), real_poles({-1, -2, -3})), DimensionError);
  EXPECT_THROW(observer_gain(mc.A, mc.C, real_poles({-1, -2})), DimensionError);
  // Unobservable: the second mode never reaches the output.
  EXPECT_THROW(observer_gain(Matrix{{-1.0, 0.0}, {0.0, 2.0}}, Matrix{{1.0, 0.0}}, real_poles({-1, -2})),
               NoSolution);
  EXPECT_THROW(observer_gain(mc.A, mc.C, real_poles({-2, -2, -3})), NoSolution);  // multiplicity > rank(C)
  EXPECT_THROW(current_observer_gain(lti::StateSpace(mc.A, mc.B, mc.C, mc.D), real_poles({-1, -2, -3})),
               TimebaseError);
}

// Eq. (4.40) and appendix .5: Ac = A - BK - LC, Bc = L, Cc = K; closing it with feedback(G, comp)
// gives the [x; x_c] closed loop, whose poles are eig(A - BK) and eig(A - LC).
TEST(ObserverCompensator, ThesisFormAndFeedbackLoop) {
  const Motorcycle mc;
  const lti::StateSpace plant(mc.A, mc.B, mc.C, mc.D);
  const CVector pc = real_poles({-9.835, -9.816, -0.6475});
  const PlaceResult ctrl = place(mc.A, mc.B, pc);
  const ObserverResult obs = observer_gain(mc.A, mc.C, faster_poles(pc, 10.0));
  const lti::StateSpace comp = compensator(plant, ctrl.K, obs.L);
  EXPECT_EQ((comp.A() - (mc.A - mc.B * ctrl.K - obs.L * mc.C)).norm(), 0.0);
  EXPECT_EQ(comp.B(), obs.L);
  EXPECT_EQ(comp.C(), ctrl.K);
  EXPECT_EQ(comp.D().norm(), 0.0);
  const lti::StateSpace raw = compensator(mc.A, mc.B, mc.C, ctrl.K, obs.L);
  EXPECT_EQ(raw.A(), comp.A());

  const lti::StateSpace fb = lti::feedback(plant, comp);
  const lti::StateSpace est = compensator_closed_loop(plant, ctrl.K, obs.L, EstimatorForm::kPredictor,
                                                      LoopCoordinates::kStateEstimate)
                                  .system;
  EXPECT_LT((fb.A() - est.A()).norm(), 1e-12 * fb.A().norm());
  EXPECT_LT((fb.B() - est.B()).norm(), 1e-15);

  const CompensatorLoop loop = compensator_closed_loop(plant, ctrl.K, obs.L);
  const lti::StateSpace& err = loop.system;
  EXPECT_EQ(err.A().bottomLeftCorner(3, 3).norm(), 0.0);  // block triangular, eq. (4.39)
  EXPECT_EQ(err.nx(), 6);
  EXPECT_EQ(err.ny(), 6);
  const CVector poles = concat(ctrl.achieved_poles, obs.achieved_poles);
  const CVector cl = testing::balanced_eigenvalues(err.A());
  EXPECT_TRUE(same_multiset(poles, cl, 1e-9));
  EXPECT_TRUE(same_multiset(concat(pc, faster_poles(pc, 10.0)), cl, 1e-9));
  EXPECT_TRUE(same_multiset(concat(pc, faster_poles(pc, 10.0)), loop.poles, 1e-10));
  EXPECT_GE(loop.poles(0).real(), loop.poles(5).real());
}

// The response of the [x; e] loop to an impulse at the plant input equals that of
// feedback(plant, comp) in its own coordinates (x is common to both).
TEST(ObserverCompensator, ImpulseResponsesAgreeAcrossCoordinates) {
  const Motorcycle mc;
  const lti::StateSpace plant(mc.A, mc.B, mc.C, mc.D);
  const LqrResult ctrl =
      lqr(mc.A, mc.B, Matrix(Vector{{100.0, 0.25, 1e-5}}.asDiagonal()), Matrix::Constant(1, 1, 6.9e-5));
  const ObserverResult obs = observer_gain(mc.A, mc.C, faster_poles(ctrl.closed_loop_poles, 5.0));
  const lti::StateSpace err = compensator_closed_loop(plant, ctrl.K, obs.L).system;
  const lti::StateSpace fb = lti::feedback(plant, compensator(plant, ctrl.K, obs.L));
  for (const double t : {0.01, 0.1, 0.5}) {
    // The balanced exponential (core/expm.hpp): Eigen's unbalanced one differs between the two
    // coordinates of this stiff loop by ~1e-7 relative, depending on the last bits of K.
    const Vector xe = expm(err.A() * t) * err.B();
    const Vector xf = expm(fb.A() * t) * fb.B();
    EXPECT_LT((xe.head(3) - xf.head(3)).norm(), 1e-7 * xf.head(3).norm() + 1e-12) << "t = " << t;
    EXPECT_LT((xe.tail(3) - (xf.head(3) - xf.tail(3))).norm(), 1e-6 * xf.norm() + 1e-12) << "t = " << t;
  }
}

// Discrete predictor observer on the ZOH model: eig(A - LC) placed, closed-loop poles the union.
TEST(ObserverDiscrete, PredictorCompensator) {
  const double Ts = 0.01;
  const lti::StateSpace sys = zoh_motorcycle(Ts);
  const CVector sp = real_poles({-30, -60, -20});
  CVector zp(3);
  for (int i = 0; i < 3; ++i) zp(i) = std::exp(sp(i) * Ts);
  const PlaceResult ctrl = place(sys, zp);
  const CVector zo = faster_poles(zp, 2.5, sys.timebase());  // N = 3 would make e^{-0.6} double
  const ObserverResult obs = observer_gain(sys, zo);
  EXPECT_LT(obs.max_relative_error, 1e-10);
  const lti::StateSpace comp = compensator(sys, ctrl.K, obs.L);
  EXPECT_TRUE(comp.is_discrete());
  EXPECT_EQ(comp.ts(), Ts);
  const lti::StateSpace cl = compensator_closed_loop(sys, ctrl.K, obs.L).system;
  EXPECT_TRUE(cl.is_discrete());
  EXPECT_TRUE(same_multiset(concat(zp, zo), testing::balanced_eigenvalues(cl.A()), 1e-9));
  const lti::StateSpace fb = lti::feedback(sys, comp);
  EXPECT_TRUE(same_multiset(concat(zp, zo), testing::balanced_eigenvalues(fb.A()), 1e-9))
      << concat(zp, zo).transpose() << "\n"
      << testing::balanced_eigenvalues(fb.A()).transpose();
}

// Current estimator (Franklin-Powell): eig(A - MCA) placed; the compensator and the closed-loop
// model reproduce a step-by-step simulation of x̄[k] = A x̂[k-1] + B u[k-1],
// x̂[k] = x̄[k] + M (y[k] - C x̄[k]), u[k] = r[k] - K x̂[k].
TEST(ObserverDiscrete, CurrentEstimatorMatchesRecursion) {
  const double Ts = 0.01;
  const lti::StateSpace sys = zoh_motorcycle(Ts);
  const Matrix& A = sys.A();
  const Matrix& B = sys.B();
  const Matrix& C = sys.C();
  CVector zp(3), zo(3);
  const CVector sp = real_poles({-30, -60, -20});
  for (int i = 0; i < 3; ++i) zp(i) = std::exp(sp(i) * Ts), zo(i) = std::exp(2.5 * sp(i) * Ts);
  const PlaceResult ctrl = place(sys, zp);
  const ObserverResult cur = current_observer_gain(sys, zo);
  EXPECT_LT(cur.max_relative_error, 1e-10);
  const Matrix& K = ctrl.K;
  const Matrix& M = cur.L;
  EXPECT_TRUE(same_multiset(zo, testing::balanced_eigenvalues(A - M * C * A), 1e-9));

  const CompensatorLoop loop = compensator_closed_loop(sys, K, M, EstimatorForm::kCurrent);
  const lti::StateSpace& cl = loop.system;
  EXPECT_TRUE(same_multiset(concat(zp, zo), loop.poles, 1e-10));
  const lti::StateSpace cle =
      compensator_closed_loop(sys, K, M, EstimatorForm::kCurrent, LoopCoordinates::kStateEstimate).system;
  const lti::StateSpace comp = compensator(sys, K, M, EstimatorForm::kCurrent);
  EXPECT_EQ(cl.A().bottomLeftCorner(3, 3).norm(), 0.0);
  EXPECT_TRUE(same_multiset(concat(zp, zo), testing::balanced_eigenvalues(cl.A()), 1e-9));

  // Recursion from x[0] = x0, x̄[0] = 0, with an input pulse r[0] = 1.
  const Vector x0{{0.05, 0.1, 0.0}};
  Vector x = x0, xbar = Vector::Zero(3);
  Vector z(6), ze(6), xc = Vector::Zero(3);  // loop models and the stand-alone compensator
  z << x0, x0;                               // [x; e], e = x - x̄
  ze << x0, Vector::Zero(3);                 // [x; x̄]
  for (int k = 0; k < 20; ++k) {
    const double r = k == 0 ? 1.0 : 0.0;
    const Vector y = C * x;
    const Vector xhat = xbar + M * (y - C * xbar);
    const Vector u = Vector::Constant(1, r) - K * xhat;
    // Stand-alone compensator: -u_c = Cc xc + Dc y. It is open-loop unstable (|eig| ~ 40), so
    // rounding differences grow 40-fold per step: compared over the first steps only.
    const Vector uc = -(comp.C() * xc + comp.D() * y);
    if (k < 4) {
      EXPECT_LT((uc - (u - Vector::Constant(1, r))).norm(), 1e-8 * (1.0 + u.norm())) << "k = " << k;
      EXPECT_LT((xc - xbar).norm(), 1e-8 * (1.0 + x.norm())) << "k = " << k;
    }
    xc = comp.A() * xc + comp.B() * y;
    const Vector xn = A * x + B * u;
    xbar = A * xhat + B * (u - Vector::Constant(1, r));  // the estimator sees only its own u_c
    x = xn;
    z = cl.A() * z + cl.B() * r;
    ze = cle.A() * ze + cle.B() * r;
    EXPECT_LT((z.head(3) - x).norm(), 1e-10 * (1.0 + x.norm())) << "k = " << k;
    EXPECT_LT((z.tail(3) - (x - xbar)).norm(), 1e-10 * (1.0 + x.norm())) << "k = " << k;
    EXPECT_LT((ze.tail(3) - xbar).norm(), 1e-10 * (1.0 + x.norm())) << "k = " << k;
  }
  EXPECT_THROW(compensator(lti::StateSpace(A, B, C, sys.D()), K, M, EstimatorForm::kCurrent), TimebaseError);
}

TEST(ObserverCompensator, Errors) {
  const Motorcycle mc;
  const lti::StateSpace plant(mc.A, mc.B, mc.C, mc.D);
  const Matrix K = Matrix::Ones(1, 3), L = Matrix::Ones(3, 1);
  EXPECT_THROW(compensator(plant, Matrix::Ones(1, 2), L), DimensionError);
  EXPECT_THROW(compensator(plant, K, Matrix::Ones(3, 2)), DimensionError);
  EXPECT_THROW(compensator_closed_loop(plant, Matrix::Ones(2, 3), L), DimensionError);
  EXPECT_THROW(compensator_closed_loop(plant, K, L, EstimatorForm::kCurrent), TimebaseError);
  Matrix Kn = K;
  Kn(0, 1) = INFINITY;
  EXPECT_THROW(compensator(plant, Kn, L), InvalidArgument);
}

// Octave place(A', C', N p)' for the 15 observers of §4.7 on every robot (Tables 4.6-4.15), the
// compensator poles of [A - BK, BK; 0, A - LC] included.
TEST(ObserverOracle, FastObserversAgreeWithOctave) {
  double worst_l = 0.0;
  for (const std::string robot : {"thesis-printed", "arduino-kit-rev2", "appendix-geometry", "heavy-wheel"}) {
    const auto d = testing::oracle("design_" + robot);
    ASSERT_TRUE(d.has_value()) << robot;
    const Matrix A = to_matrix((*d)["plant"]["A"]), B = to_matrix((*d)["plant"]["B"]);
    const Matrix C = to_matrix((*d)["plant"]["C"]), D = to_matrix((*d)["plant"]["D"]);
    const lti::StateSpace plant(A, B, C, D);
    for (const auto& [id, v] : (*d)["observers"].items()) {
      const ObserverResult o = observer_gain(A, C, to_cvector(v["observer_poles"]));
      const double dl = rel_diff(o.L, to_matrix(v["L"]));
      worst_l = std::max(worst_l, dl);
      EXPECT_LT(dl, 1e-10) << robot << " " << id;
      EXPECT_LT(o.max_relative_error, 1e-10) << robot << " " << id;
      const CompensatorLoop cl = compensator_closed_loop(plant, to_matrix(v["K"]), o.L);
      EXPECT_TRUE(same_multiset(to_cvector(v["compensator_poles"]), cl.poles, 1e-10)) << robot << " " << id;
      EXPECT_TRUE(same_multiset(to_cvector(v["compensator_poles"]),
                                testing::balanced_eigenvalues(cl.system.A()), 1e-9))
          << robot << " " << id;
    }
  }
  RecordProperty("worst_L_rel_diff", std::to_string(worst_l));
}

}  // namespace
}  // namespace motobalance::design
