// Discrete PID: the substitutions s -> f(z) hold exactly, the difference equation reproduces
// analytic sequences, and GNU Octave's Tustin c2d of the same PID agrees.
#include "motobalance/design/discrete_pid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "motobalance/core/error.hpp"

namespace motobalance::design {
namespace {

TEST(DiscretePid, BackwardEulerCoefficients) {
  const double Ts = 0.01;
  const Pid c{-280.0, -60.0, -23.0, 0.0};
  const DiscretePid d = discrete_pid(c, Ts);
  EXPECT_EQ(d.controller.ts(), Ts);
  // Kp + Ki Ts z / (z - 1) + Kd (z - 1) / (Ts z) over z (z - 1).
  const DifferenceEquation& q = d.coefficients;
  const double tol = 1e-12 * std::abs(c.Kd / Ts);
  EXPECT_NEAR(q.b0, c.Kp + c.Ki * Ts + c.Kd / Ts, tol);
  EXPECT_NEAR(q.b1, -c.Kp - 2.0 * c.Kd / Ts, tol);
  EXPECT_NEAR(q.b2, c.Kd / Ts, tol);
  EXPECT_NEAR(q.a1, -1.0, 1e-15);
  EXPECT_NEAR(q.a2, 0.0, 1e-15);
}

TEST(DiscretePid, StepResponseOfTheRecursion) {
  // Backward Euler, unit step: u[k] = Kp + Ki Ts (k + 1) + (Kd / Ts) delta[k].
  const double Ts = 0.02;
  const Pid c{1.5, 4.0, 0.3, 0.0};
  const DiscretePid d = discrete_pid(c, Ts);
  const Vector u = run_difference_equation(d.coefficients, Vector::Ones(20));
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    const double expect = c.Kp + c.Ki * Ts * static_cast<double>(k + 1) + (k == 0 ? c.Kd / Ts : 0.0);
    EXPECT_NEAR(u(k), expect, 1e-12);
  }
}

TEST(DiscretePid, SubstitutionsHoldExactly) {
  const double Ts = 0.01;
  const Pid c{-256.0, -733.0, -22.4, 0.02};
  auto C = [&](Complex s) { return c.Kp + c.Ki / s + c.Kd * s / (c.Tf * s + 1.0); };
  const Complex z(0.7, 0.4);
  struct Case {
    DiscretizationMethod m;
    Complex s;
  };
  for (const Case& k : {Case{DiscretizationMethod::kForwardEuler, (z - 1.0) / Ts},
                        Case{DiscretizationMethod::kBackwardEuler, (z - 1.0) / (Ts * z)},
                        Case{DiscretizationMethod::kTustin, 2.0 / Ts * (z - 1.0) / (z + 1.0)}}) {
    const DiscretePid d = discrete_pid(c, Ts, DiscretePidOptions{k.m, k.m});
    EXPECT_NEAR(std::abs(d.controller(z) - C(k.s)), 0.0, 1e-10 * std::abs(C(k.s)));
  }
}

TEST(DiscretePid, TustinWarpsFrequencyAndMatchesOctave) {
  // Tustin maps z = exp(j w Ts) to s = j (2/Ts) tan(w Ts / 2).
  const double Ts = 0.01;
  const Pid c{-280.0, -60.0, -23.0, 0.005};
  const DiscretePid d = discrete_pid(c, Ts, {DiscretizationMethod::kTustin, DiscretizationMethod::kTustin});
  for (double w : {0.5, 30.0, 250.0}) {
    const Complex s(0.0, 2.0 / Ts * std::tan(w * Ts / 2.0));
    const Complex expect = c.Kp + c.Ki / s + c.Kd * s / (c.Tf * s + 1.0);
    EXPECT_NEAR(std::abs(d.controller(std::polar(1.0, w * Ts)) - expect), 0.0, 1e-10 * std::abs(expect));
  }
  // GNU Octave 7.3 / control 3.4.0: c2d(tf([-23 0], [0.005 1]) + tf(-60, [1 0]) - 280, 0.01,
  // 'tustin') = (-2580.3 z^2 + 4879.7 z - 2300) / (z^2 - z) (Tf = Ts / 2 puts the filter pole at 0).
  EXPECT_NEAR(d.coefficients.b0, -2580.3, 1e-9);
  EXPECT_NEAR(d.coefficients.b1, 4879.7, 1e-9);
  EXPECT_NEAR(d.coefficients.b2, -2300.0, 1e-9);
  EXPECT_NEAR(d.coefficients.a1, -1.0, 1e-14);
  EXPECT_NEAR(d.coefficients.a2, 0.0, 1e-14);
}

TEST(DiscretePid, RecursionImplementsTheTransferFunction) {
  // Impulse response of the recursion equals the power series of C(z) in z^-1: check through
  // the z-transform of the first samples against C at a point far outside the unit circle.
  const double Ts = 0.01;
  const Pid c{2.0, 5.0, 0.1, 0.03};
  const DiscretePid d =
      discrete_pid(c, Ts, {DiscretizationMethod::kTustin, DiscretizationMethod::kForwardEuler});
  Vector e = Vector::Zero(60);
  e(0) = 1.0;
  const Vector h = run_difference_equation(d.coefficients, e);
  const Complex z(8.0, 3.0);
  Complex sum = 0.0;
  for (Eigen::Index k = 0; k < h.size(); ++k) sum += h(k) * std::pow(z, -static_cast<double>(k));
  EXPECT_NEAR(std::abs(sum - d.controller(z)), 0.0, 1e-12 * std::abs(d.controller(z)));
}

TEST(DiscretePid, ProportionalOnlyAndForwardEulerFilterPole) {
  const DiscretePid p = discrete_pid(Pid{3.0, 0.0, 0.0, 0.0}, 0.01);
  EXPECT_EQ(p.coefficients.b0, 3.0);
  EXPECT_EQ(p.coefficients.b1, 0.0);
  EXPECT_EQ(p.coefficients.a1, 0.0);
  // Forward Euler derivative pole 1 - Ts / Tf: outside the unit circle for Tf < Ts / 2.
  const DiscretePid f =
      discrete_pid(Pid{0.0, 0.0, 1.0, 0.004}, 0.01,
                   {DiscretizationMethod::kForwardEuler, DiscretizationMethod::kForwardEuler});
  EXPECT_NEAR(-f.coefficients.a1, 1.0 - 0.01 / 0.004, 1e-14);
}

TEST(DiscretePid, BadInput) {
  const Pid c{1.0, 1.0, 1.0, 0.0};
  EXPECT_THROW(discrete_pid(c, 0.0), InvalidArgument);
  EXPECT_THROW(discrete_pid(c, -0.01), InvalidArgument);
  EXPECT_THROW(discrete_pid(c, std::nan("")), InvalidArgument);
  EXPECT_THROW(
      discrete_pid(c, 0.01, {DiscretizationMethod::kBackwardEuler, DiscretizationMethod::kForwardEuler}),
      InvalidArgument);
  EXPECT_THROW(discrete_pid(c, 0.01, {DiscretizationMethod::kBackwardEuler, DiscretizationMethod::kTustin}),
               InvalidArgument);
  EXPECT_THROW(discrete_pid(Pid{1.0, 0.0, 0.0, -1.0}, 0.01), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::design
