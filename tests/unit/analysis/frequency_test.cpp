// Frequency response, Bode data and the boundary polynomials, against analytic values.
#include "motobalance/analysis/frequency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../design/thesis_plant.hpp"
#include "motobalance/core/error.hpp"
#include "support/polynomial.hpp"

namespace motobalance::analysis {
namespace {

using lti::Polynomial;

using motobalance::testing::poly;

TEST(Frequency, FirstOrderLagIsAnalytic) {
  const auto g = lti::tf(poly({2.0}), poly({1.0, 1.0}));  // 2 / (s + 1)
  Vector w(4);
  w << 0.0, 0.5, 1.0, 10.0;
  const CVector h = freqresp(g, w);
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    const Complex expect = 2.0 / Complex(1.0, w(k));
    EXPECT_NEAR(std::abs(h(k) - expect), 0.0, 1e-15);
  }
}

TEST(Frequency, DiscreteEvaluatesOnTheUnitCircle) {
  const double Ts = 0.1;
  const auto g = lti::tf(poly({1.0}), poly({1.0, -0.5}), Ts);  // 1 / (z - 0.5)
  Vector w(3);
  w << 0.0, 3.0, std::numbers::pi / Ts;
  const CVector h = freqresp(g, w);
  EXPECT_NEAR(std::abs(h(0) - 2.0), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(h(1) - 1.0 / (std::polar(1.0, 0.3) - 0.5)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(h(2) - 1.0 / -1.5), 0.0, 1e-15);
}

TEST(Frequency, StateSpaceZpkAndTransferFunctionAgree) {
  const lti::StateSpace sys = testing::thesis_plant_ss();
  const lti::TransferFunction g = lti::tf(sys);
  const lti::Zpk z = lti::zpk(sys);
  const Vector w = log_grid(0.01, 1000.0, 41);
  const CVector a = freqresp(sys, w), b = freqresp(g, w), c = freqresp(z, w);
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    EXPECT_NEAR(std::abs(a(k) - b(k)), 0.0, 1e-10 * std::abs(a(k)));
    EXPECT_NEAR(std::abs(a(k) - c(k)), 0.0, 1e-10 * std::abs(a(k)));
  }
}

TEST(Frequency, LogGridEndpointsAndSpacing) {
  const Vector w = log_grid(0.1, 1000.0, 5);
  ASSERT_EQ(w.size(), 5);
  EXPECT_DOUBLE_EQ(w(0), 0.1);
  EXPECT_NEAR(w(1), 1.0, 1e-14);
  EXPECT_NEAR(w(2), 10.0, 1e-13);
  EXPECT_DOUBLE_EQ(w(4), 1000.0);
  EXPECT_THROW(log_grid(0.0, 1.0, 5), InvalidArgument);
  EXPECT_THROW(log_grid(2.0, 1.0, 5), InvalidArgument);
  EXPECT_THROW(log_grid(1.0, 2.0, 1), InvalidArgument);
}

TEST(Frequency, BodePhaseIsUnwrapped) {
  // 1 / (s + 1)^4: phase -4 atan(w) runs continuously to -360 deg; wrapped it would jump.
  const auto g = lti::tf(poly({1.0}), poly({1.0, 4.0, 6.0, 4.0, 1.0}));
  const Vector w = log_grid(0.01, 1000.0, 200);
  const Bode b = bode(g, w);
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    EXPECT_NEAR(b.phase_deg(k), -4.0 * std::atan(w(k)) * 180.0 / std::numbers::pi, 1e-9);
    EXPECT_NEAR(b.magnitude_db(k), -80.0 * std::log10(std::hypot(1.0, w(k))), 1e-9);
  }
}

TEST(Frequency, AutomaticBodeGridCoversTheDynamics) {
  const Bode b = bode(testing::thesis_plant());
  // Features from the zero at 0.0079 to the poles near 9.8 rad/s: one decade beyond each.
  EXPECT_LE(b.omega(0), 0.00079);
  EXPECT_GE(b.omega(b.omega.size() - 1), 98.0);
  // Integrator-free, the plant's DC gain is positive (num(0)/den(0) > 0): phase starts near 0.
  EXPECT_NEAR(b.phase_deg(0), 0.0, 10.0);
  const Bode bd = bode(lti::tf(poly({1.0}), poly({1.0, -0.5}), 0.01));
  EXPECT_DOUBLE_EQ(bd.omega(bd.omega.size() - 1), std::numbers::pi / 0.01);
}

TEST(Frequency, ImaginaryAxisSplit) {
  // s^3 + 2 s^2 + 3 s + 4 at s = jw: (4 - 2 w^2) + j (3 w - w^3).
  const ComplexPolynomial p = on_imaginary_axis(poly({1.0, 2.0, 3.0, 4.0}));
  for (double w : {0.0, 0.7, 2.0}) {
    EXPECT_NEAR(lti::poly_eval(p.re, w).real(), 4.0 - 2.0 * w * w, 1e-14);
    EXPECT_NEAR(lti::poly_eval(p.im, w).real(), 3.0 * w - w * w * w, 1e-14);
  }
}

TEST(Frequency, UnitCircleSplit) {
  const Polynomial p = poly({2.0, -1.0, 0.25, 3.0});
  const Eigen::Index m = 4;  // more than deg p: a common factor (1 - jv)^m
  const ComplexPolynomial q = on_unit_circle(p, m);
  for (double v : {0.0, 0.3, 1.0, 7.5}) {
    const Complex z = Complex(1.0, v) / Complex(1.0, -v);
    const Complex lhs(lti::poly_eval(q.re, v).real(), lti::poly_eval(q.im, v).real());
    const Complex rhs = std::pow(Complex(1.0, -v), static_cast<double>(m)) * lti::poly_eval(p, z);
    EXPECT_NEAR(std::abs(lhs - rhs), 0.0, 1e-12 * std::abs(rhs));
  }
  EXPECT_THROW(on_unit_circle(p, 2), InvalidArgument);
}

TEST(Frequency, NonnegativeRealRoots) {
  // x (x - 1)(x - 2)(x + 3)(x^2 + 1) = x^6 - 0 x^5 ... built from roots.
  CVector r(6);
  r << 0.0, 1.0, 2.0, -3.0, Complex(0, 1), Complex(0, -1);
  const Vector x = nonnegative_real_roots(lti::poly_from_roots(r));
  ASSERT_EQ(x.size(), 3);
  EXPECT_EQ(x(0), 0.0);
  EXPECT_NEAR(x(1), 1.0, 1e-14);
  EXPECT_NEAR(x(2), 2.0, 1e-14);
  // Widely spread roots survive the rescaling.
  CVector s(3);
  s << 1e-4, 50.0, 3e3;
  const Vector y = nonnegative_real_roots(lti::poly_from_roots(s));
  ASSERT_EQ(y.size(), 3);
  EXPECT_NEAR(y(0), 1e-4, 1e-16);
  EXPECT_NEAR(y(1), 50.0, 1e-11);
  EXPECT_NEAR(y(2), 3e3, 1e-9);
  // A double root is reported once.
  const Vector d = nonnegative_real_roots(poly({1.0, -2.0, 1.0}));
  ASSERT_EQ(d.size(), 1);
  EXPECT_NEAR(d(0), 1.0, 1e-7);
}

TEST(Frequency, BadInputIsRejected) {
  const auto g = lti::tf(poly({1.0}), poly({1.0, 1.0}));
  Vector w(1);
  w << std::nan("");
  EXPECT_THROW(freqresp(g, w), InvalidArgument);
  w << 1.0;
  EXPECT_THROW(freqresp(testing::thesis_plant_ss(), w, 1, 0), DimensionError);
}

}  // namespace
}  // namespace motobalance::analysis
