// The parameters of the embedded layer's controllers, filled from the library's value of a
// digital controller (design::DigitalController): the numbers the simulator runs in float and
// the firmware exporter prints, so that none is typed in by hand.
//
// The numbers are the law's own (design::DigitalForm: each form's numbers computed once by its
// realize_* function); here they are checked against the embedded template's sizes and rounded
// into its Params<T, N, P>. Which class runs which law is robot::Binding
// (controller_binding.hpp). The voltage limit v_max is the robot's (plant::RobotSource::V_max).
#pragma once

#include <string>
#include <variant>

#include "motobalance/core/types.hpp"
#include "motobalance/design/digital_controller.hpp"
#include "motobalance/embedded/complementary_filter.hpp"
#include "motobalance/embedded/observer.hpp"
#include "motobalance/embedded/observer_compensator.hpp"
#include "motobalance/embedded/pid.hpp"
#include "motobalance/embedded/state_feedback.hpp"
#include "motobalance/embedded/state_space_law.hpp"

namespace motobalance::robot {

/// Throws InvalidArgument unless v_max is finite and > 0.
void check_voltage_limit(double v_max);

/// Throws InvalidArgument: `function`: the controller `method` is a `have`, not a `want`.
[[noreturn]] void wrong_form(const char* function, const std::string& method, const char* have,
                             const char* want);

/// The law of a controller of form Law (InvalidArgument naming `function` for another form).
template <class Law>
const Law& law_of(const design::DigitalController& c, const char* function) {
  if (const Law* law = std::get_if<Law>(&c.form)) return *law;
  wrong_form(function, c.method, c.form_name(), Law::kName);
}

/// The checks of a law's sizes against the embedded template's N (states) and P (measurements),
/// in double: DimensionError naming the controller's sizes and the template's ("the observer
/// compensator has 3 states, the embedded controller 4"), or more than one input.
/// The gain K (1 x n) of a state feedback.
const Matrix& checked_gain(const design::StateFeedbackLaw& law, Eigen::Index n);
/// A delay-aware state feedback with K_x 1 x n and K_u 1 x 1.
void check_sizes(const design::DelayAwareStateFeedbackLaw& law, Eigen::Index n);
/// The observer recursion of a compensator on a model with n states, p outputs and one input;
/// InvalidArgument when it has none (the current form with D != 0).
const design::ObserverRecursion& checked_recursion(const design::DigitalCommon& c,
                                                   const design::ObserverCompensatorLaw& law, Eigen::Index n,
                                                   Eigen::Index p);
/// The controller's law (A, B, C, D) with n states, p inputs and one output (any form; meant for
/// an emulation).
const lti::StateSpace& state_space_law(const design::DigitalCommon& c, Eigen::Index n, Eigen::Index p);

namespace detail {
template <typename T>
void copy(const MatrixRef& m, T* out) {
  for (Eigen::Index j = 0; j < m.size(); ++j) out[j] = static_cast<T>(m(j / m.cols(), j % m.cols()));
}
}  // namespace detail

/// The Params of each embedded controller from a law: sizes checked as above, numbers rounded to T.
template <typename T, int N>
typename embedded::StateFeedback<T, N>::Params state_feedback_params(const design::StateFeedbackLaw& law,
                                                                     double v_max) {
  check_voltage_limit(v_max);
  typename embedded::StateFeedback<T, N>::Params p{};
  detail::copy(checked_gain(law, N), p.K);
  p.v_max = static_cast<T>(v_max);
  return p;
}

template <typename T, int N>
typename embedded::DelayAwareStateFeedback<T, N>::Params delay_aware_params(
    const design::DelayAwareStateFeedbackLaw& law, double v_max) {
  check_voltage_limit(v_max);
  check_sizes(law, N);
  typename embedded::DelayAwareStateFeedback<T, N>::Params p{};
  detail::copy(law.Kx, p.Kx);
  p.Ku = static_cast<T>(law.Ku(0, 0));
  p.v_max = static_cast<T>(v_max);
  return p;
}

/// With conditional integration unless `anti_windup` is false.
template <typename T>
typename embedded::Pid<T>::Params pid_params(const design::PidLaw& law, double v_max,
                                             bool anti_windup = true) {
  check_voltage_limit(v_max);
  const design::PidRecursion& q = law.recursion;
  typename embedded::Pid<T>::Params p{};
  p.kp = static_cast<T>(q.kp);
  p.ci0 = static_cast<T>(q.ci0);
  p.ci1 = static_cast<T>(q.ci1);
  p.ad = static_cast<T>(q.ad);
  p.bd = static_cast<T>(q.bd);
  p.v_max = static_cast<T>(v_max);
  p.anti_windup = anti_windup;
  return p;
}

template <typename T, int N, int P>
typename embedded::ObserverCompensator<T, N, P>::Params observer_compensator_params(
    const design::DigitalCommon& c, const design::ObserverCompensatorLaw& law, double v_max) {
  check_voltage_limit(v_max);
  const design::ObserverRecursion& m = checked_recursion(c, law, N, P);
  typename embedded::ObserverCompensator<T, N, P>::Params p{};
  detail::copy(m.F, &p.F[0][0]);
  detail::copy(m.Ly, &p.Ly[0][0]);
  detail::copy(m.G, p.G);
  detail::copy(m.Kz, p.Kz);
  detail::copy(m.Ky, p.Ky);
  p.v_max = static_cast<T>(v_max);
  return p;
}

template <typename T, int N, int P>
typename embedded::StateSpaceLaw<T, N, P>::Params state_space_law_params(const design::DigitalCommon& c,
                                                                         double v_max) {
  check_voltage_limit(v_max);
  const lti::StateSpace& law = state_space_law(c, N, P);
  typename embedded::StateSpaceLaw<T, N, P>::Params p{};
  detail::copy(law.A(), &p.A[0][0]);
  detail::copy(law.B(), &p.B[0][0]);
  detail::copy(law.C(), p.C);
  detail::copy(law.D(), p.D);
  p.v_max = static_cast<T>(v_max);
  return p;
}

/// The same from a digital controller, which must have the form (InvalidArgument otherwise).
/// embedded::StateFeedback<T, N>::Params of a state feedback.
template <typename T, int N>
typename embedded::StateFeedback<T, N>::Params embedded_state_feedback(const design::DigitalController& c,
                                                                       double v_max) {
  return state_feedback_params<T, N>(law_of<design::StateFeedbackLaw>(c, "embedded_state_feedback"), v_max);
}

/// embedded::DelayAwareStateFeedback<T, N>::Params of a delay-aware state feedback.
template <typename T, int N>
typename embedded::DelayAwareStateFeedback<T, N>::Params embedded_delay_aware_state_feedback(
    const design::DigitalController& c, double v_max) {
  return delay_aware_params<T, N>(
      law_of<design::DelayAwareStateFeedbackLaw>(c, "embedded_delay_aware_state_feedback"), v_max);
}

/// embedded::Pid<T>::Params of a PID.
template <typename T>
typename embedded::Pid<T>::Params embedded_pid(const design::DigitalController& c, double v_max,
                                               bool anti_windup = true) {
  return pid_params<T>(law_of<design::PidLaw>(c, "embedded_pid"), v_max, anti_windup);
}

/// embedded::ObserverCompensator<T, N, P>::Params of an observer compensator (an LQG controller
/// when L is a steady-state Kalman gain).
template <typename T, int N, int P>
typename embedded::ObserverCompensator<T, N, P>::Params embedded_observer_compensator(
    const design::DigitalController& c, double v_max) {
  return observer_compensator_params<T, N, P>(
      c, law_of<design::ObserverCompensatorLaw>(c, "embedded_observer_compensator"), v_max);
}

/// embedded::Observer<T, N, P>::Params: the observer of an observer compensator alone.
template <typename T, int N, int P>
typename embedded::Observer<T, N, P>::Params embedded_observer(const design::DigitalController& c) {
  const design::ObserverRecursion& m =
      checked_recursion(c, law_of<design::ObserverCompensatorLaw>(c, "embedded_observer"), N, P);
  typename embedded::Observer<T, N, P>::Params p{};
  detail::copy(m.F, &p.F[0][0]);
  detail::copy(m.Ly, &p.Ly[0][0]);
  detail::copy(m.G, p.G);
  return p;
}

/// embedded::StateSpaceLaw<T, N, P>::Params of a controller's law (an emulation: a continuous
/// controller discretized by Tustin or ZOH).
template <typename T, int N, int P>
typename embedded::StateSpaceLaw<T, N, P>::Params embedded_state_space_law(const design::DigitalController& c,
                                                                           double v_max) {
  return state_space_law_params<T, N, P>(c, v_max);
}

/// embedded::ComplementaryFilter<T>::Params for the time constant tau (s) at Ts (s):
/// alpha = tau / (tau + Ts) computed in double. Throws InvalidArgument unless tau >= 0 and Ts > 0
/// are finite.
embedded::ComplementaryFilter<double>::Params complementary_filter(double tau, double Ts);
template <typename T>
typename embedded::ComplementaryFilter<T>::Params embedded_complementary_filter(double tau, double Ts) {
  const embedded::ComplementaryFilter<double>::Params d = complementary_filter(tau, Ts);
  return typename embedded::ComplementaryFilter<T>::Params{static_cast<T>(d.alpha), static_cast<T>(d.Ts)};
}

}  // namespace motobalance::robot
