// Closed-form PI / PD / PID tuning for an exact crossover frequency and phase margin.
#include "motobalance/design/pidtune.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "motobalance/core/check.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/interconnect.hpp"

namespace motobalance::design {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

void check_inputs(const lti::TransferFunction& G, double wc, double pm, const PidtuneOptions& o) {
  lti::require_continuous(G.timebase(), "pidtune");
  check::positive("wc", wc);
  check::finite("phase_margin_deg", pm);
  if (!(pm > 0.0 && pm < 180.0)) {
    throw InvalidArgument(
        fmt::format("phase_margin_deg = {}: the phase margin must lie in (0, 180) degrees", pm));
  }
  check::positive("options.ti_over_td", o.ti_over_td);
  check::positive("options.corner_ratio", o.corner_ratio);
  check::finite("options.Tf", o.Tf);
  if (o.Tf < 0.0) throw InvalidArgument(fmt::format("options.Tf = {}: it must be >= 0", o.Tf));
}

// The real roots of alpha x^2 + beta x + gamma = 0 (a linear equation when alpha = 0).
std::vector<double> real_roots(double alpha, double beta, double gamma) {
  std::vector<double> r;
  if (alpha == 0.0) {
    if (beta != 0.0) r.push_back(-gamma / beta);
    return r;
  }
  const double disc = beta * beta - 4.0 * alpha * gamma;
  if (disc < 0.0) return r;
  // The cancellation-free pair: q / alpha and gamma / q.
  const double q = -0.5 * (beta + std::copysign(std::sqrt(disc), beta));
  if (q == 0.0) {
    r.push_back(0.0);
  } else {
    r.push_back(q / alpha);
    r.push_back(gamma / q);
  }
  return r;
}

// The PID gains that give the controller response c at wc (a = wc² Tf / (1 + wc² Tf²),
// b = wc / (1 + wc² Tf²)): two equations, the third freedom fixed by options.freedom.
void solve_pid(Pid& pid, Complex c, double wc, double a, double b, double Tf, const PidtuneOptions& options) {
  if (options.freedom == PidFreedom::kIntegralCorner) {
    const double rho = options.corner_ratio;
    // [1 a; -1/rho b] [Kp; Kd] = [Re c; Im c].
    const double det = b + a / rho;
    pid.Kp = (b * c.real() - a * c.imag()) / det;
    pid.Kd = (c.imag() + c.real() / rho) / det;
    pid.Ki = pid.Kp * wc / rho;
    if (!(pid.Kd * pid.Kp > 0.0)) {
      throw NoSolution(
          fmt::format("pidtune: with the integral corner at wc / {} the derivative time would be {:.6g} s "
                      "(not positive); use PidFreedom::kTiOverTd or a PI",
                      rho, pid.Kd / pid.Kp));
    }
  } else {
    const double q = options.ti_over_td * wc;
    // Of the roots with Td = Kd / Kp > 0, the one with the smaller derivative gain.
    double kd = std::numeric_limits<double>::quiet_NaN(), kp = 0.0;
    for (double x : real_roots(b - a * a / q, 2.0 * a * c.real() / q - c.imag(), -c.real() * c.real() / q)) {
      const double p = c.real() - a * x;
      if (p * x > 0.0 && (std::isnan(kd) || std::abs(x) < std::abs(kd))) {
        kd = x;
        kp = p;
      }
    }
    if (std::isnan(kd)) {
      throw NoSolution(fmt::format("pidtune: no PID with Ti = {} Td > 0 and Tf = {} meets the targets",
                                   options.ti_over_td, Tf));
    }
    pid.Kd = kd;
    pid.Kp = kp;
    pid.Ki = kp * kp / (options.ti_over_td * kd);
  }
}

}  // namespace

PidtuneResult pidtune(const lti::TransferFunction& G, double wc, double pm, PidForm form,
                      const PidtuneOptions& options) {
  check_inputs(G, wc, pm, options);
  const Complex g = G(Complex(0.0, wc));
  if (!std::isfinite(std::abs(g)) || std::abs(g) == 0.0) {
    throw NoSolution(
        fmt::format("pidtune: G(j wc) = {}{:+}i at wc = {} rad/s, no controller gives |L| = 1 there",
                    g.real(), g.imag(), wc));
  }
  const Complex c = std::polar(1.0, (pm - 180.0) / kDeg) / g;
  if (c.real() == 0.0) {
    throw NoSolution("pidtune: the required controller response is purely imaginary (Kp would be 0)");
  }
  const double sgn = c.real() > 0.0 ? 1.0 : -1.0;
  const double Tf = options.Tf;
  const double den = 1.0 + wc * wc * Tf * Tf;
  const double a = wc * wc * Tf / den, b = wc / den;
  Pid pid{0.0, 0.0, 0.0, Tf};
  switch (form) {
    case PidForm::kPI:
      pid.Kp = c.real();
      pid.Ki = -wc * c.imag();
      if (!(pid.Ki * sgn > 0.0)) {
        throw NoSolution(
            fmt::format("pidtune: the loop needs {:.6g} deg of controller phase at wc, a PI with Ti > 0 "
                        "only gives phase lag",
                        std::arg(c / sgn) * kDeg));
      }
      pid.Tf = 0.0;
      break;
    case PidForm::kPD:
      pid.Kd = c.imag() / b;
      pid.Kp = c.real() - a * pid.Kd;
      if (!(pid.Kd * pid.Kp > 0.0)) {
        throw NoSolution(
            fmt::format("pidtune: the loop needs {:.6g} deg of controller phase at wc, a PD with Td > 0 "
                        "only gives phase lead",
                        std::arg(c / sgn) * kDeg));
      }
      break;
    case PidForm::kPID:
      solve_pid(pid, c, wc, a, b, Tf, options);
      break;
  }

  PidtuneResult r{};
  r.pid = pid;
  r.Ti = pid.Ki != 0.0 ? pid.Kp / pid.Ki : std::numeric_limits<double>::infinity();
  r.Td = pid.Kd / pid.Kp;
  const lti::TransferFunction C = pid_tf(pid);
  r.loop_at_wc = g * C(Complex(0.0, wc));
  r.magnitude_error = std::abs(std::abs(r.loop_at_wc) - 1.0);
  r.phase_error_deg = std::abs(std::arg(-r.loop_at_wc) * kDeg - pm);
  r.margins = analysis::margin(lti::series(C, G));
  const ClosedLoop cl = pid_closed_loop(G, pid);
  r.closed_loop_poles = cl.poles;
  r.stability = cl.stability;
  return r;
}

PidtuneResult pidtune(const lti::StateSpace& G, double wc, double pm, PidForm form,
                      const PidtuneOptions& options) {
  lti::require_siso(G, "pidtune");
  return pidtune(lti::tf(G), wc, pm, form, options);
}

}  // namespace motobalance::design
