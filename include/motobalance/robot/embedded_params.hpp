// The parameters of the embedded layer's controllers, filled from the library's value of a
// digital controller (design::DigitalController): the numbers the simulator runs in float and
// the firmware exporter prints, so that none is typed in by hand.
//
// Each controller kind has a function in double (Eigen) that checks the form and the sizes and
// computes the combined matrices the embedded step uses, and a template that rounds them into
// the embedded Params<T, N, P>. The voltage limit v_max is the robot's (plant::RobotSource::V_max).
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/design/digital_controller.hpp"
#include "motobalance/embedded/complementary_filter.hpp"
#include "motobalance/embedded/observer.hpp"
#include "motobalance/embedded/observer_compensator.hpp"
#include "motobalance/embedded/pid.hpp"
#include "motobalance/embedded/state_feedback.hpp"
#include "motobalance/embedded/state_space_law.hpp"

namespace motobalance::robot {

/// The gains of a delay-aware state feedback: K = [K_x, K_u].
struct DelayAwareGains {
  Matrix Kx;  ///< 1 x n
  double Ku = 0.0;
};

/// The recursion of embedded::Pid: I[k] = I[k-1] + ci0 y[k] + ci1 y[k-1],
/// D[k] = ad D[k-1] + bd (y[k] - y[k-1]), v = kp y + I + D.
struct PidCoefficients {
  double kp = 0.0, ci0 = 0.0, ci1 = 0.0, ad = 0.0, bd = 0.0;
};

/// The recursion of embedded::ObserverCompensator / embedded::Observer:
/// v = Kz z + Ky y, z+ = F z + Ly y + G u (sizes n x n, n x p, n x 1, 1 x n, 1 x p).
struct ObserverCompensatorMatrices {
  Matrix F, Ly, G, Kz, Ky;
};

/// The gain K (1 x n) of a kStateFeedback controller. Throws InvalidArgument for another form,
/// DimensionError when K is not 1 x n ("the state feedback has 4 states, the embedded controller 3").
Matrix state_feedback_gain(const design::DigitalController& c, Eigen::Index n);

/// K_x (1 x n) and K_u of a kDelayAwareStateFeedback controller (K = [K_x, K_u]). Throws
/// InvalidArgument for another form, DimensionError when K is not 1 x (n + 1).
DelayAwareGains delay_aware_gains(const design::DigitalController& c, Eigen::Index n);

/// The recursion of a kPid controller, from design::discrete_pid of each term alone (the terms of
/// design::pid_realization): the integral Ki F_I(z) = (n0 z + n1) / (z - 1) gives ci0 = n0,
/// ci1 = n1; the derivative Kd (z - 1) / (a z + b) gives bd = Kd / a, ad = -b / a.
/// Throws InvalidArgument for another form, and as design::discrete_pid.
PidCoefficients pid_coefficients(const design::DigitalController& c);

/// The observer recursion of a kObserverCompensator controller on its model (A, B, C, D) with
/// gains K (1 x n) and L (n x p):
/// predictor F = A - LC, Ly = L, G = B - LD, Kz = K, Ky = 0;
/// current estimate (L is M) F = A (I - MC), Ly = A M, G = B, Kz = K (I - MC), Ky = K M.
/// Throws InvalidArgument for another form or for the current form with D != 0 (the
/// measurement update would depend on the saturated input it computes), DimensionError unless the
/// model has n states, p outputs and one input ("the observer compensator has 3 states, the
/// embedded controller 4").
ObserverCompensatorMatrices observer_compensator_matrices(const design::DigitalController& c, Eigen::Index n,
                                                          Eigen::Index p);

/// The controller's law (A, B, C, D) for embedded::StateSpaceLaw (any form; meant for kEmulation).
/// Throws DimensionError unless it has n states, p inputs and one output.
lti::StateSpace state_space_law(const design::DigitalController& c, Eigen::Index n, Eigen::Index p);

/// Throws InvalidArgument unless v_max is finite and > 0.
void check_voltage_limit(double v_max);

namespace detail {
template <typename T>
void copy(const MatrixRef& m, T* out) {
  for (Eigen::Index j = 0; j < m.size(); ++j) out[j] = static_cast<T>(m(j / m.cols(), j % m.cols()));
}
}  // namespace detail

/// embedded::StateFeedback<T, N>::Params of a kStateFeedback controller (throws as
/// state_feedback_gain and check_voltage_limit).
template <typename T, int N>
typename embedded::StateFeedback<T, N>::Params embedded_state_feedback(const design::DigitalController& c,
                                                                       double v_max) {
  check_voltage_limit(v_max);
  const Matrix K = state_feedback_gain(c, N);
  typename embedded::StateFeedback<T, N>::Params p{};
  detail::copy(K, p.K);
  p.v_max = static_cast<T>(v_max);
  return p;
}

/// embedded::DelayAwareStateFeedback<T, N>::Params of a kDelayAwareStateFeedback controller.
template <typename T, int N>
typename embedded::DelayAwareStateFeedback<T, N>::Params embedded_delay_aware_state_feedback(
    const design::DigitalController& c, double v_max) {
  check_voltage_limit(v_max);
  const DelayAwareGains g = delay_aware_gains(c, N);
  typename embedded::DelayAwareStateFeedback<T, N>::Params p{};
  detail::copy(g.Kx, p.Kx);
  p.Ku = static_cast<T>(g.Ku);
  p.v_max = static_cast<T>(v_max);
  return p;
}

/// embedded::Pid<T>::Params of a kPid controller, with conditional integration unless
/// `anti_windup` is false.
template <typename T>
typename embedded::Pid<T>::Params embedded_pid(const design::DigitalController& c, double v_max,
                                               bool anti_windup = true) {
  check_voltage_limit(v_max);
  const PidCoefficients q = pid_coefficients(c);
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

/// embedded::ObserverCompensator<T, N, P>::Params of a kObserverCompensator controller (an LQG
/// controller when L is a steady-state Kalman gain).
template <typename T, int N, int P>
typename embedded::ObserverCompensator<T, N, P>::Params embedded_observer_compensator(
    const design::DigitalController& c, double v_max) {
  check_voltage_limit(v_max);
  const ObserverCompensatorMatrices m = observer_compensator_matrices(c, N, P);
  typename embedded::ObserverCompensator<T, N, P>::Params p{};
  detail::copy(m.F, &p.F[0][0]);
  detail::copy(m.Ly, &p.Ly[0][0]);
  detail::copy(m.G, p.G);
  detail::copy(m.Kz, p.Kz);
  detail::copy(m.Ky, p.Ky);
  p.v_max = static_cast<T>(v_max);
  return p;
}

/// embedded::Observer<T, N, P>::Params: the observer of a kObserverCompensator controller alone.
template <typename T, int N, int P>
typename embedded::Observer<T, N, P>::Params embedded_observer(const design::DigitalController& c) {
  const ObserverCompensatorMatrices m = observer_compensator_matrices(c, N, P);
  typename embedded::Observer<T, N, P>::Params p{};
  detail::copy(m.F, &p.F[0][0]);
  detail::copy(m.Ly, &p.Ly[0][0]);
  detail::copy(m.G, p.G);
  return p;
}

/// embedded::StateSpaceLaw<T, N, P>::Params of a controller's law (kEmulation: a continuous
/// controller discretized by Tustin or ZOH).
template <typename T, int N, int P>
typename embedded::StateSpaceLaw<T, N, P>::Params embedded_state_space_law(const design::DigitalController& c,
                                                                           double v_max) {
  check_voltage_limit(v_max);
  const lti::StateSpace law = state_space_law(c, N, P);
  typename embedded::StateSpaceLaw<T, N, P>::Params p{};
  detail::copy(law.A(), &p.A[0][0]);
  detail::copy(law.B(), &p.B[0][0]);
  detail::copy(law.C(), p.C);
  detail::copy(law.D(), p.D);
  p.v_max = static_cast<T>(v_max);
  return p;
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
