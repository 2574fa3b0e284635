// The embedded controllers' numbers from the library's digital controllers.
#include "motobalance/robot/embedded_params.hpp"

#include <fmt/format.h>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::robot {

namespace {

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

void wrong_form(const char* function, const std::string& method, const char* have, const char* want) {
  throw InvalidArgument(
      fmt::format("{}: the controller `{}` is a {}, not a {}", function, method, have, want));
}

const Matrix& checked_gain(const design::StateFeedbackLaw& law, Eigen::Index n) {
  const char* f = "embedded_state_feedback";
  require_one_input(f, "state feedback", law.K.rows());
  require_count(f, "state feedback", "states", law.K.cols(), n);
  return law.K;
}

void check_sizes(const design::DelayAwareStateFeedbackLaw& law, Eigen::Index n) {
  const char* f = "embedded_delay_aware_state_feedback";
  require_one_input(f, "delay-aware state feedback", law.Kx.rows());
  require_count(f, "delay-aware state feedback", "states (plant and held input)",
                law.Kx.cols() + law.Ku.cols(), n + 1);
}

const design::ObserverRecursion& checked_recursion(const design::DigitalCommon& c,
                                                   const design::ObserverCompensatorLaw& law, Eigen::Index n,
                                                   Eigen::Index p) {
  const char* f = "embedded_observer_compensator";
  const lti::StateSpace& m = law.model;
  require_one_input(f, "observer compensator", m.nu());
  require_count(f, "observer compensator", "states", m.nx(), n);
  require_count(f, "observer compensator", "measurements", m.ny(), p);
  if (!law.recursion) {
    throw InvalidArgument(fmt::format(
        "{}: `{}`: the current-estimate observer of a model with D != 0 is not supported (its measurement "
        "update would need the saturated input it computes)",
        f, c.method));
  }
  return *law.recursion;
}

const lti::StateSpace& state_space_law(const design::DigitalCommon& c, Eigen::Index n, Eigen::Index p) {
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
