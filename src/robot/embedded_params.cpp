// The embedded controllers' numbers from the library's digital controllers.
#include "motobalance/robot/embedded_params.hpp"

#include <fmt/format.h>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/discrete_pid.hpp"

namespace motobalance::robot {

namespace {

using design::DigitalController;
using design::DigitalForm;

const char* form_name(DigitalForm f) {
  switch (f) {
    case DigitalForm::kStateFeedback:
      return "state feedback";
    case DigitalForm::kDelayAwareStateFeedback:
      return "delay-aware state feedback";
    case DigitalForm::kPid:
      return "PID";
    case DigitalForm::kObserverCompensator:
      return "observer compensator";
    case DigitalForm::kEmulation:
      return "emulated controller";
  }
  return "unknown";
}

void require_form(const DigitalController& c, DigitalForm form, const char* function) {
  if (c.form != form) {
    throw InvalidArgument(fmt::format("{}: the controller `{}` is a {}, not a {}", function, c.method,
                                      form_name(c.form), form_name(form)));
  }
}

void require_count(const char* function, const char* what, const char* unit, Eigen::Index have,
                   Eigen::Index want) {
  if (have != want) {
    throw DimensionError(
        fmt::format("{}: the {} has {} {}, the embedded controller {}", function, what, have, unit, want));
  }
}

void require_one_input(const char* function, const char* what, Eigen::Index inputs) {
  if (inputs != 1) {
    throw DimensionError(
        fmt::format("{}: the {} has {} inputs; the embedded controllers drive one motor (one input)",
                    function, what, inputs));
  }
}

}  // namespace

void check_voltage_limit(double v_max) { check::positive("v_max", v_max); }

Matrix state_feedback_gain(const DigitalController& c, Eigen::Index n) {
  const char* f = "embedded_state_feedback";
  require_form(c, DigitalForm::kStateFeedback, f);
  require_one_input(f, "state feedback", c.K.rows());
  require_count(f, "state feedback", "states", c.K.cols(), n);
  return c.K;
}

DelayAwareGains delay_aware_gains(const DigitalController& c, Eigen::Index n) {
  const char* f = "embedded_delay_aware_state_feedback";
  require_form(c, DigitalForm::kDelayAwareStateFeedback, f);
  require_one_input(f, "delay-aware state feedback", c.K.rows());
  require_count(f, "delay-aware state feedback", "states (plant and held input)", c.K.cols(), n + 1);
  return DelayAwareGains{c.K.leftCols(n), c.K(0, n)};
}

PidCoefficients pid_coefficients(const DigitalController& c) {
  require_form(c, DigitalForm::kPid, "embedded_pid");
  const double Ts = c.Ts();
  PidCoefficients q;
  q.kp = c.pid.Kp;
  if (c.pid.Ki != 0.0) {
    // Ki F_I(z) = (n0 z + n1) / (z - 1): I[k] - I[k-1] = n0 y[k] + n1 y[k-1].
    const lti::TransferFunction t =
        design::discrete_pid({0.0, c.pid.Ki, 0.0, 0.0}, Ts, c.pid_options).controller;
    const Eigen::Index nn = t.num().size();
    if (t.den().size() != 2 || nn > 2)
      throw InvalidArgument("embedded_pid: the integral term is not first order");
    q.ci0 = nn == 2 ? t.num()(0) : 0.0;
    q.ci1 = t.num()(nn - 1);
  }
  if (c.pid.Kd != 0.0) {
    // Kd (z - 1) / (a z + b), stored monic: num = Kd / a [1, -1], den = [1, b / a].
    const lti::TransferFunction t =
        design::discrete_pid({0.0, 0.0, c.pid.Kd, c.pid.Tf}, Ts, c.pid_options).controller;
    if (t.den().size() != 2 || t.num().size() != 2) {
      throw InvalidArgument("embedded_pid: the derivative term is not first order");
    }
    q.bd = t.num()(0);
    q.ad = -t.den()(1);
  }
  return q;
}

ObserverCompensatorMatrices observer_compensator_matrices(const DigitalController& c, Eigen::Index n,
                                                          Eigen::Index p) {
  const char* f = "embedded_observer_compensator";
  require_form(c, DigitalForm::kObserverCompensator, f);
  const lti::StateSpace& m = c.model;
  require_one_input(f, "observer compensator", m.nu());
  require_count(f, "observer compensator", "states", m.nx(), n);
  require_count(f, "observer compensator", "measurements", m.ny(), p);
  check::size("K", c.K, 1, n);
  check::size("L", c.L, n, p);
  const Matrix& A = m.A();
  const Matrix& B = m.B();
  const Matrix& C = m.C();
  ObserverCompensatorMatrices r;
  if (c.estimator == design::EstimatorForm::kPredictor) {
    r.F = A - c.L * C;
    r.Ly = c.L;
    r.G = B - c.L * m.D();
    r.Kz = c.K;
    r.Ky = Matrix::Zero(1, p);
  } else {
    if (!m.D().isZero(0.0)) {
      throw InvalidArgument(fmt::format(
          "{}: `{}`: the current-estimate observer of a model with D != 0 is not supported (its measurement "
          "update would need the saturated input it computes)",
          f, c.method));
    }
    const Matrix E = Matrix::Identity(n, n) - c.L * C;
    r.F = A * E;
    r.Ly = A * c.L;
    r.G = B;
    r.Kz = c.K * E;
    r.Ky = c.K * c.L;
  }
  return r;
}

lti::StateSpace state_space_law(const DigitalController& c, Eigen::Index n, Eigen::Index p) {
  const char* f = "embedded_state_space_law";
  require_count(f, "controller's law", "states", c.law.nx(), n);
  require_count(f, "controller's law", "measurements", c.law.nu(), p);
  if (c.law.ny() != 1) {
    throw DimensionError(
        fmt::format("{}: the controller's law has {} outputs; the embedded controllers drive one "
                    "motor (one output)",
                    f, c.law.ny()));
  }
  return c.law;
}

embedded::ComplementaryFilter<double>::Params complementary_filter(double tau, double Ts) {
  check::finite("tau", tau);
  if (tau < 0.0) throw InvalidArgument(fmt::format("complementary_filter: tau = {} must be >= 0", tau));
  check::positive("Ts", Ts);
  return embedded::ComplementaryFilter<double>::Params{tau / (tau + Ts), Ts};
}

}  // namespace motobalance::robot
