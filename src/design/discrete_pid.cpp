// Forward Euler / backward Euler / Tustin PID in z, and its difference equation.
#include "motobalance/design/discrete_pid.hpp"

#include <fmt/format.h>

#include "motobalance/core/error.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "motobalance/lti/polynomial.hpp"

namespace motobalance::design {

namespace {

using lti::Polynomial;

Polynomial poly2(double a, double b) {
  Polynomial p(2);
  p << a, b;
  return p;
}

// Ki F_I(z) as num / den.
lti::TransferFunction integral_term(double Ki, double Ts, DiscretizationMethod m) {
  switch (m) {
    case DiscretizationMethod::kForwardEuler:
      return lti::tf(Polynomial::Constant(1, Ki * Ts), poly2(1.0, -1.0), Ts);
    case DiscretizationMethod::kBackwardEuler:
      return lti::tf(poly2(Ki * Ts, 0.0), poly2(1.0, -1.0), Ts);
    case DiscretizationMethod::kTustin:
      return lti::tf(poly2(0.5 * Ki * Ts, 0.5 * Ki * Ts), poly2(1.0, -1.0), Ts);
  }
  throw InvalidArgument("discrete_pid: unknown integral discretization method");
}

// Kd / (Tf + F_D(z)).
lti::TransferFunction derivative_term(double Kd, double Tf, double Ts, DiscretizationMethod m) {
  const Polynomial num = poly2(Kd, -Kd);
  switch (m) {
    case DiscretizationMethod::kForwardEuler:
      return lti::tf(num, poly2(Tf, Ts - Tf), Ts);
    case DiscretizationMethod::kBackwardEuler:
      return lti::tf(num, poly2(Tf + Ts, -Tf), Ts);
    case DiscretizationMethod::kTustin:
      return lti::tf(num, poly2(Tf + 0.5 * Ts, 0.5 * Ts - Tf), Ts);
  }
  throw InvalidArgument("discrete_pid: unknown derivative discretization method");
}

}  // namespace

DiscretePid discrete_pid(const Pid& c, double Ts, const DiscretePidOptions& options) {
  validate(c);
  lti::check_sampling_time("Ts", Ts);
  if (c.Kd != 0.0 && c.Tf == 0.0 && options.derivative != DiscretizationMethod::kBackwardEuler) {
    throw InvalidArgument(fmt::format(
        "discrete_pid: Kd = {} with Tf = 0 needs the backward-Euler derivative: forward Euler gives the "
        "non-causal Kd (z - 1) / Ts and Tustin an undamped controller pole at z = -1; give Tf > 0",
        c.Kd));
  }
  lti::TransferFunction C = lti::tf(Polynomial::Constant(1, c.Kp), Polynomial::Ones(1), Ts);
  if (c.Ki != 0.0) C = lti::parallel(C, integral_term(c.Ki, Ts, options.integral));
  if (c.Kd != 0.0) C = lti::parallel(C, derivative_term(c.Kd, c.Tf, Ts, options.derivative));

  // Coefficients of z^-k after dividing numerator and denominator by z^deg(den).
  const Eigen::Index nd = C.den().size() - 1;
  Polynomial b = Polynomial::Zero(3), a = Polynomial::Zero(3);
  const Eigen::Index pad = nd + 1 - C.num().size();
  b.segment(pad, C.num().size()) = C.num();
  a.head(nd + 1) = C.den();
  return DiscretePid{C, DifferenceEquation{b(0), b(1), b(2), a(1), a(2)}};
}

Vector run_difference_equation(const DifferenceEquation& q, const Vector& e) {
  Vector u = Vector::Zero(e.size());
  for (Eigen::Index k = 0; k < e.size(); ++k) {
    auto E = [&](Eigen::Index i) { return i >= 0 ? e(i) : 0.0; };
    auto U = [&](Eigen::Index i) { return i >= 0 ? u(i) : 0.0; };
    u(k) = q.b0 * E(k) + q.b1 * E(k - 1) + q.b2 * E(k - 2) - q.a1 * U(k - 1) - q.a2 * U(k - 2);
  }
  return u;
}

}  // namespace motobalance::design
