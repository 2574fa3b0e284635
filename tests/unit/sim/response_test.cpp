// impulse / step / initial / lsim against closed-form responses, cross-checks between the
// continuous and discrete paths, and the errors bad input must raise.
#include "motobalance/sim/response.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/lti/c2d.hpp"
#include "motobalance/lti/conversions.hpp"

namespace motobalance::sim {
namespace {

lti::Polynomial poly(std::initializer_list<double> c) {
  lti::Polynomial p(static_cast<Eigen::Index>(c.size()));
  Eigen::Index i = 0;
  for (double v : c) p(i++) = v;
  return p;
}

lti::StateSpace first_order(double a, double Ts = 0.0) {
  return lti::ss(Matrix::Constant(1, 1, -a), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1), Ts);
}

TEST(TimeGrid, InclusiveAndRobustToRounding) {
  const Vector t = time_grid(5.0, 0.01);
  ASSERT_EQ(t.size(), 501);
  EXPECT_EQ(t(0), 0.0);
  EXPECT_DOUBLE_EQ(t(500), 5.0);
  EXPECT_DOUBLE_EQ(t(137), 1.37);
  EXPECT_EQ(time_grid(0.3, 0.1).size(), 4);      // 0.3 / 0.1 = 2.9999999999999996
  EXPECT_EQ(time_grid(0.105, 0.01).size(), 11);  // not a multiple: floor
  EXPECT_EQ(time_grid(0.0, 0.01).size(), 1);
  EXPECT_THROW(time_grid(-1.0, 0.01), InvalidArgument);
  EXPECT_THROW(time_grid(1.0, 0.0), InvalidArgument);
  EXPECT_THROW(time_grid(std::nan(""), 0.01), InvalidArgument);
  EXPECT_THROW(time_grid(1.0, INFINITY), InvalidArgument);
}

TEST(Impulse, FirstOrderIsExponential) {
  const double a = 2.5;
  const Response r = impulse(first_order(a), 3.0);
  ASSERT_EQ(r.t.size(), 301);
  ASSERT_EQ(r.y.size(), 1u);
  ASSERT_EQ(r.y[0].rows(), 301);
  ASSERT_EQ(r.y[0].cols(), 1);
  ASSERT_EQ(r.x[0].cols(), 1);
  for (Eigen::Index k = 0; k < r.t.size(); ++k) EXPECT_NEAR(r.y[0](k, 0), std::exp(-a * r.t(k)), 1e-12);
  EXPECT_EQ(r.x[0](0, 0), 1.0);  // x(0+) = B
  // The transfer-function overload, with a custom step.
  const Response g = impulse(lti::tf(poly({1}), poly({1, a})), 1.0, 0.05);
  ASSERT_EQ(g.t.size(), 21);
  for (Eigen::Index k = 0; k < g.t.size(); ++k) EXPECT_NEAR(g.output(0)(k), std::exp(-a * g.t(k)), 1e-12);
}

TEST(ImpulseAndStep, SecondOrderClosedForms) {
  // w^2 / (s^2 + 2 zeta w s + w^2), underdamped.
  const double w = 5.0, zeta = 0.3, wd = w * std::sqrt(1 - zeta * zeta);
  const lti::TransferFunction g = lti::tf(poly({w * w}), poly({1, 2 * zeta * w, w * w}));
  const Response ri = impulse(g, 4.0);
  const Response rs = step(g, 4.0);
  for (Eigen::Index k = 0; k < ri.t.size(); ++k) {
    const double t = ri.t(k), e = std::exp(-zeta * w * t);
    EXPECT_NEAR(ri.output(0)(k), w / std::sqrt(1 - zeta * zeta) * e * std::sin(wd * t), 1e-12 * w);
    EXPECT_NEAR(rs.output(0)(k),
                1 - e * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)), 1e-12);
  }
}

TEST(Step, FeedthroughIsIncluded) {
  // (s + 2) / (s + 1) = 1 + 1/(s + 1): unit step 2 - e^{-t}.
  const Response r = step(lti::tf(poly({1, 2}), poly({1, 1})), 2.0);
  for (Eigen::Index k = 0; k < r.t.size(); ++k) EXPECT_NEAR(r.output(0)(k), 2 - std::exp(-r.t(k)), 1e-13);
}

TEST(ImpulseAndStep, MimoChannels) {
  // x1' = -a x1 + u1 + 2 u2, x2' = -b x2 + u2; y = [x1; x1 + x2].
  const double a = 1.0, b = 3.0;
  Matrix A(2, 2), B(2, 2), C(2, 2);
  A << -a, 0, 0, -b;
  B << 1, 2, 0, 1;
  C << 1, 0, 1, 1;
  const lti::StateSpace s = lti::ss(A, B, C, Matrix::Zero(2, 2));
  const Response r = impulse(s, 2.0, 0.1);
  ASSERT_EQ(r.y.size(), 2u);
  ASSERT_EQ(r.x.size(), 2u);
  ASSERT_EQ(r.y[1].cols(), 2);
  ASSERT_EQ(r.x[1].cols(), 2);
  const Response st = step(s, 2.0, 0.1);
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    const double t = r.t(k), ea = std::exp(-a * t), eb = std::exp(-b * t);
    EXPECT_NEAR(r.y[0](k, 0), ea, 1e-13);
    EXPECT_NEAR(r.y[0](k, 1), ea, 1e-13);
    EXPECT_NEAR(r.x[0](k, 1), 0.0, 1e-13);
    EXPECT_NEAR(r.y[1](k, 0), 2 * ea, 1e-13);
    EXPECT_NEAR(r.y[1](k, 1), 2 * ea + eb, 1e-13);
    EXPECT_NEAR(st.y[1](k, 1), 2 * (1 - ea) / a + (1 - eb) / b, 1e-13);
    EXPECT_NEAR(st.x[0](k, 0), (1 - ea) / a, 1e-13);
  }
  EXPECT_THROW(r.output(2, 0), DimensionError);
  EXPECT_THROW(r.output(0, 2), DimensionError);
  EXPECT_THROW(r.state(0, -1), DimensionError);
}

TEST(Initial, HarmonicOscillator) {
  const double w = 7.0;
  Matrix A(2, 2);
  A << 0, 1, -w * w, 0;
  const lti::StateSpace s = lti::ss(A, Matrix::Zero(2, 1), Matrix::Identity(2, 2), Matrix::Zero(2, 1));
  const Response r = initial(s, Vector::Unit(2, 0), 5.0);
  ASSERT_EQ(r.y.size(), 1u);
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    EXPECT_NEAR(r.y[0](k, 0), std::cos(w * r.t(k)), 1e-12);
    EXPECT_NEAR(r.x[0](k, 1), -w * std::sin(w * r.t(k)), 1e-12 * w);
  }
  EXPECT_THROW(initial(s, Vector::Ones(3), 1.0), DimensionError);
  EXPECT_THROW(initial(s, Vector::Constant(2, std::nan("")), 1.0), InvalidArgument);
}

TEST(Lsim, FohIsExactForRampsZohForSteps) {
  const double a = 2.0;
  const lti::StateSpace s = first_order(a);
  const Vector t = Vector::LinSpaced(201, 0.0, 2.0);
  const Response ramp = lsim(s, t, t);  // u(t) = t, first-order hold by default
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(ramp.output(0)(k), t(k) / a - (1 - std::exp(-a * t(k))) / (a * a), 1e-14);
  }
  // Zero-order hold of the same samples lags by about half a step: x' = -a x + t vs held t_k.
  const Response held = lsim(s, t, t, InputHold::kZoh);
  EXPECT_GT((held.output(0) - ramp.output(0)).cwiseAbs().maxCoeff(), 1e-3);
  // A step held constant equals step().
  const Response one = lsim(s, Vector::Ones(t.size()), t, InputHold::kZoh);
  const Response st = step(s, 2.0);
  EXPECT_LT((one.output(0) - st.output(0)).cwiseAbs().maxCoeff(), 1e-14);
  const Response one_foh = lsim(s, Vector::Ones(t.size()), t);
  EXPECT_LT((one_foh.output(0) - st.output(0)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Lsim, InitialStateFeedthroughAndStartTime) {
  // y = x + 0.5 u, x(t0) = 1, u = 0 -> e^{-(t - t0)}; with u = 1 adds 0.5 + (1 - e^{-(t-t0)}).
  const lti::StateSpace s = lti::ss(Matrix::Constant(1, 1, -1.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                                    Matrix::Constant(1, 1, 0.5));
  const Vector t = Vector::LinSpaced(51, 10.0, 11.0);
  const Response r = lsim(s, Vector::Ones(t.size()), t, Vector::Ones(1));
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const double e = std::exp(-(t(k) - 10.0));
    EXPECT_NEAR(r.output(0)(k), e + 0.5 + (1 - e), 1e-13);
  }
  EXPECT_EQ(r.t(0), 10.0);
}

TEST(Lsim, Errors) {
  const lti::StateSpace s = first_order(1.0);
  const Vector t = Vector::LinSpaced(11, 0.0, 1.0);
  EXPECT_THROW(lsim(s, Vector::Ones(10), t), DimensionError);
  EXPECT_THROW(lsim(s, Matrix::Ones(11, 2), t), DimensionError);
  EXPECT_THROW(lsim(s, Vector::Ones(11), t, Vector::Ones(2)), DimensionError);
  Vector bad = t;
  bad(5) += 0.01;
  EXPECT_THROW(lsim(s, Vector::Ones(11), bad), InvalidArgument);
  EXPECT_THROW(lsim(s, Vector::Ones(11), Vector::Constant(11, 1.0)), InvalidArgument);
  EXPECT_THROW(lsim(s, Vector::Ones(0), Vector(0)), InvalidArgument);
  Vector u = Vector::Ones(11);
  u(3) = INFINITY;
  EXPECT_THROW(lsim(s, u, t), InvalidArgument);
  // Discrete model on a grid that is not its Ts.
  EXPECT_THROW(lsim(first_order(0.5, 0.2), Vector::Ones(11), t), TimebaseError);
}

TEST(Discrete, ImpulseIsMatlabUnitAreaPulse) {
  // x[k+1] = p x[k] + u[k], y = x + d u: impulse = response to u[0] = 1/Ts.
  const double p = 0.8, Ts = 0.1, d = 0.3;
  const lti::StateSpace s = lti::ss(Matrix::Constant(1, 1, p), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                                    Matrix::Constant(1, 1, d), Ts);
  const Response r = impulse(s, 1.0);
  ASSERT_EQ(r.t.size(), 11);
  EXPECT_DOUBLE_EQ(r.t(10), 1.0);
  EXPECT_DOUBLE_EQ(r.output(0)(0), d / Ts);
  EXPECT_EQ(r.x[0](0, 0), 0.0);
  for (Eigen::Index k = 1; k < 11; ++k) EXPECT_NEAR(r.output(0)(k), std::pow(p, k - 1) / Ts, 1e-13);
  // Step: y[k] = (1 - p^k) / (1 - p) + d.
  const Response st = step(s, 1.0, Ts);
  for (Eigen::Index k = 0; k < 11; ++k)
    EXPECT_NEAR(st.output(0)(k), (1 - std::pow(p, k)) / (1 - p) + d, 1e-13);
  // Initial and lsim.
  const Response in = initial(s, Vector::Constant(1, 2.0), 0.5);
  for (Eigen::Index k = 0; k < in.t.size(); ++k) EXPECT_NEAR(in.output(0)(k), 2 * std::pow(p, k), 1e-14);
  EXPECT_THROW(impulse(s, 1.0, 0.01), TimebaseError);
}

TEST(Discrete, ZohStepAgreesWithContinuous) {
  // The ZOH discretization is exact for steps: both paths give the same samples.
  Matrix A(3, 3), B(3, 1), C(1, 3);
  A << 0, 1, 0, 96.524, 0, 0.0194, -96.524, 0, -0.667;
  B << 0, -1.0235, 34.7743;
  C << 1, 0, 0;
  Matrix K(1, 3);
  K << -3607, -486, -11.1;
  const lti::StateSpace cl = lti::ss(A - B * K, B, C, Matrix::Zero(1, 1));
  const Response rc = step(cl, 1.0);
  const Response rd = step(lti::c2d(cl, 0.01), 1.0);
  ASSERT_EQ(rc.t.size(), rd.t.size());
  EXPECT_LT((rc.y[0] - rd.y[0]).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((rc.x[0] - rd.x[0]).cwiseAbs().maxCoeff(), 1e-12);
  // The discrete impulse (unit-area pulse of width Ts) approaches the continuous one as Ts -> 0:
  // at Ts = 1 ms the samples agree to a few percent of the peak.
  const Response ic = impulse(cl, 0.5, 0.001);
  const Response id = impulse(lti::c2d(cl, 0.001), 0.5);
  const double peak = ic.output(0).cwiseAbs().maxCoeff();
  EXPECT_LT((ic.output(0).tail(400) - id.output(0).tail(400)).cwiseAbs().maxCoeff(), 0.05 * peak);
}

TEST(Impulse, Errors) {
  EXPECT_THROW(impulse(first_order(1.0), -1.0), InvalidArgument);
  EXPECT_THROW(impulse(first_order(1.0), 1.0, 0.0), InvalidArgument);
  EXPECT_THROW(step(first_order(1.0), 1.0, -0.1), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::sim
