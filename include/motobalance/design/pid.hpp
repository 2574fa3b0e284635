// The PID controller of thesis §3.1 in parallel form, its transfer-function and state-space
// forms, and its closed loop feedback(G, C) with the controller in the feedback path (as thesis
// appendix .4, tfPID = feedback(tfu, Cpi)).
#pragma once

#include "motobalance/analysis/stability.hpp"
#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"

namespace motobalance::design {

/// Parallel-form PID gains: C(s) = Kp + Ki / s + Kd s / (Tf s + 1). Tf = 0 is the ideal
/// derivative of eq. (3.2), C(s) = Kp + Ki / s + Kd s. In the negative-feedback loop
/// closed_loop(G, C) a plant with a negative high-frequency gain needs negative gains
/// (the motorcycle's case: docs/conventions.md).
struct Pid {
  double Kp = 0.0;  ///< proportional gain
  double Ki = 0.0;  ///< integral gain (1/s)
  double Kd = 0.0;  ///< derivative gain (s)
  double Tf = 0.0;  ///< derivative filter time constant (s), >= 0
};

/// Throws InvalidArgument unless every gain is finite and Tf is finite and >= 0.
void validate(const Pid& c);

/// C(s) as a continuous transfer function, with only the terms that are present (as MATLAB's
/// tf(pid(...))): the integrator pole s = 0 only when Ki != 0, the filter pole s = -1/Tf only
/// when Kd != 0 and Tf > 0. So PD (Ki = 0, Tf = 0) is Kd s + Kp, improper, and the ideal PID is
/// (Kd s^2 + Kp s + Ki) / s. Throws InvalidArgument for invalid gains (validate).
lti::TransferFunction pid_tf(const Pid& c);
/// A state-space realization of C(s): states [integrator (if Ki != 0); filter (if Kd != 0)],
/// x_i' = e, x_f' = (e - x_f) / Tf, u = Ki x_i - (Kd / Tf) x_f + (Kp + Kd / Tf) e.
/// Throws InvalidArgument when C is improper (Kd != 0 with Tf = 0), or for invalid gains.
lti::StateSpace pid_ss(const Pid& c);
/// C(j omega), the controller's frequency response (omega in rad/s).
Complex pid_response(const Pid& c, double omega);

/// A SISO closed loop of plant G and controller C with the CONTROLLER IN THE FEEDBACK PATH:
/// G in the forward path, C measuring y, negative feedback, u = r - C y:
/// T = feedback(G, C) = G / (1 + G C), the transfer from a signal r added at the PLANT INPUT
/// (an input disturbance, or the impulse of an impulse response taken there) to the output y.
/// It is not the reference-to-output loop C G / (1 + C G) = lti::feedback(C * G, 1) (controller
/// in the forward path): both have the poles of 1 + G C, but the numerator is nG dC here and
/// nC nG there. The thesis's PID loops are this one (docs/thesis-findings.md).
struct ClosedLoop {
  lti::TransferFunction closed_loop;  ///< nG dC / (dG dC + nG nC), no factor cancelled
  lti::TransferFunction loop;         ///< L = G C = nG nC / (dG dC)
  CVector poles;                      ///< roots of dG dC + nG nC, descending real part
  analysis::Stability stability;      ///< classify(poles) with kStabilityTolerance
};

/// The closed loop of a continuous plant G with the PID `c`: T = feedback(G, pid_tf(c)), every
/// pole kept (MATLAB's feedback of tf objects does not cancel common factors either): for a
/// plant of order n the closed loop has order n + 1 with an integral term (n + 2 with Ki != 0
/// and a derivative filter), n for PD. Throws TimebaseError when G is discrete, InvalidArgument
/// for invalid gains, NoSolution when 1 + G C is identically zero.
ClosedLoop pid_closed_loop(const lti::TransferFunction& G, const Pid& c);
/// The same arrangement (C in the feedback path, input at the plant input: T = G / (1 + G C)) with
/// any controller transfer function C on G's timebase (for example a discretized PID with a
/// discretized plant). Throws TimebaseError on mixed timebases, NoSolution as pid_closed_loop.
ClosedLoop closed_loop(const lti::TransferFunction& G, const lti::TransferFunction& C);

}  // namespace motobalance::design
