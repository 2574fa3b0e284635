// Discrete-time forms of the parallel PID (thesis §3.2): the z-domain transfer function and the
// difference equation a microcontroller executes.
#pragma once

#include "motobalance/design/pid.hpp"
#include "motobalance/lti/transfer_function.hpp"

namespace motobalance::design {

/// How the integrator 1/s of a term is replaced by a discrete integrator F(z).
enum class DiscretizationMethod {
  kForwardEuler,   ///< F(z) = Ts / (z - 1)
  kBackwardEuler,  ///< F(z) = Ts z / (z - 1)
  kTustin,         ///< F(z) = (Ts / 2) (z + 1) / (z - 1) (bilinear, trapezoidal)
};

/// Options of discrete_pid: the formula for the integral term and for the derivative term.
struct DiscretePidOptions {
  DiscretizationMethod integral = DiscretizationMethod::kBackwardEuler;
  DiscretizationMethod derivative = DiscretizationMethod::kBackwardEuler;
};

/// The difference equation of C(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2):
/// u[k] = b0 e[k] + b1 e[k-1] + b2 e[k-2] - a1 u[k-1] - a2 u[k-2] (unused coefficients are 0).
struct DifferenceEquation {
  double b0, b1, b2;
  double a1, a2;
};

/// A discretized PID.
struct DiscretePid {
  lti::TransferFunction controller;  ///< C(z) on the timebase Ts (lti::tf(num, den, Ts))
  DifferenceEquation coefficients;   ///< the same C(z) as a recursion
};

/// C(z) = Kp + Ki F_I(z) + Kd / (Tf + F_D(z)), with F_I, F_D the discrete integrators of
/// `options` (the derivative term is Kd s / (Tf s + 1) = Kd / (Tf + 1/s) with 1/s -> F_D):
/// - integral: forward Euler Ki Ts / (z - 1), backward Euler Ki Ts z / (z - 1),
///   Tustin Ki (Ts/2) (z + 1) / (z - 1);
/// - derivative: forward Euler Kd (z - 1) / (Tf z + Ts - Tf), backward Euler
///   Kd (z - 1) / ((Tf + Ts) z - Tf), Tustin Kd (z - 1) / ((Tf + Ts/2) z + Ts/2 - Tf).
/// Terms with a zero gain are left out, so C(z) has at most the poles z = 1 (integral) and the
/// derivative pole. Forward Euler with Tf < Ts / 2 puts the derivative pole 1 - Ts/Tf outside the
/// unit circle (an unstable controller; not refused, but see the result's poles). Throws
/// InvalidArgument for invalid gains, for Ts not finite and > 0 (lti::check_sampling_time), and
/// for Kd != 0 with Tf = 0 unless the derivative uses backward Euler (forward Euler would be
/// non-causal, Kd (z - 1) / Ts; Tustin would put an undamped pole at z = -1).
/// Reference: Aström & Wittenmark, "Computer-Controlled Systems", 3rd ed., §8.3 (PID
/// discretization); Franklin, Powell & Workman, "Digital Control of Dynamic Systems", ch. 6.
DiscretePid discrete_pid(const Pid& c, double Ts, const DiscretePidOptions& options = {});

/// Runs the difference equation over an input sequence from rest (e[k] = u[k] = 0 for k < 0);
/// used to check the coefficients against the transfer function.
Vector run_difference_equation(const DifferenceEquation& eq, const Vector& e);

}  // namespace motobalance::design
