// Parallel PID: transfer function, realization, and the thesis's closed loop feedback(G, C).
#include "motobalance/design/pid.hpp"

#include <fmt/format.h>

#include <vector>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "motobalance/lti/polynomial.hpp"

namespace motobalance::design {

void validate(const Pid& c) {
  check::finite("Kp", c.Kp);
  check::finite("Ki", c.Ki);
  check::finite("Kd", c.Kd);
  check::finite("Tf", c.Tf);
  if (c.Tf < 0.0) {
    throw InvalidArgument(fmt::format("Tf = {}: the derivative filter time constant must be >= 0", c.Tf));
  }
}

lti::TransferFunction pid_tf(const Pid& c) {
  validate(c);
  using lti::Polynomial;
  const bool integral = c.Ki != 0.0;
  const bool filter = c.Kd != 0.0 && c.Tf > 0.0;
  // Common denominator s^[integral] (Tf s + 1)^[filter].
  Polynomial den = Polynomial::Ones(1);
  Polynomial s(2), f(2);
  s << 1.0, 0.0;
  f << c.Tf, 1.0;
  if (integral) den = lti::poly_mul(den, s);
  if (filter) den = lti::poly_mul(den, f);
  // Kp den + Ki den / s + Kd s den / (Tf s + 1).
  Polynomial num = c.Kp * den;
  if (integral) {
    Polynomial d_over_s = filter ? f : Polynomial(Polynomial::Ones(1));
    num = lti::poly_add(num, c.Ki * d_over_s);
  }
  if (c.Kd != 0.0) {
    Polynomial d_term = integral ? lti::poly_mul(s, s) : s;  // Kd s * den / (Tf s + 1)
    num = lti::poly_add(num, c.Kd * d_term);
  }
  return lti::TransferFunction(num, den);
}

lti::StateSpace pid_ss(const Pid& c) {
  validate(c);
  if (c.Kd != 0.0 && c.Tf == 0.0) {
    throw InvalidArgument(
        fmt::format("pid_ss: Kd = {} with Tf = 0 is an ideal derivative, an improper C(s) without a "
                    "state-space realization; give a filter time constant Tf > 0",
                    c.Kd));
  }
  const bool integral = c.Ki != 0.0;
  const bool filter = c.Kd != 0.0;
  const Eigen::Index n = (integral ? 1 : 0) + (filter ? 1 : 0);
  Matrix A = Matrix::Zero(n, n), B(n, 1), C(1, n), D(1, 1);
  D(0, 0) = c.Kp;
  Eigen::Index k = 0;
  if (integral) {
    B(k, 0) = 1.0;
    C(0, k) = c.Ki;
    ++k;
  }
  if (filter) {
    A(k, k) = -1.0 / c.Tf;
    B(k, 0) = 1.0 / c.Tf;
    C(0, k) = -c.Kd / c.Tf;
    D(0, 0) += c.Kd / c.Tf;
  }
  return lti::StateSpace(A, B, C, D);
}

Complex pid_response(const Pid& c, double omega) {
  check::finite("omega", omega);
  return pid_tf(c)(Complex(0.0, omega));
}

ClosedLoop closed_loop(const lti::TransferFunction& G, const lti::TransferFunction& C) {
  const lti::TransferFunction T = lti::feedback(G, C, -1);
  const lti::TransferFunction L = lti::series(C, G);
  const CVector poles = analysis::sort_desc_real(lti::poly_roots(T.den()));
  return ClosedLoop{T, L, poles, analysis::classify(poles, G.timebase())};
}

ClosedLoop pid_closed_loop(const lti::TransferFunction& G, const Pid& c) {
  lti::require_continuous(G.timebase(), "pid_closed_loop (discretize the PID and the plant first)");
  return closed_loop(G, pid_tf(c));
}

}  // namespace motobalance::design
