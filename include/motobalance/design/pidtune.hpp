// PID tuning for an exact crossover frequency and phase margin (the targets of the thesis's
// MATLAB pidtune, §3.1.3), solved in closed form, with the true closed-loop stability reported.
//
// The default rule Ti = 4 Td is the ratio of the thesis's pidtune gains (docs/thesis-findings.md).
#pragma once

#include "motobalance/analysis/margins.hpp"
#include "motobalance/analysis/stability.hpp"
#include "motobalance/design/pid.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"

namespace motobalance::design {

/// Which terms the tuned controller has.
enum class PidForm { kPI, kPD, kPID };

/// How the third PID parameter is fixed (two equations, three gains).
enum class PidFreedom {
  kTiOverTd,        ///< Ti = ti_over_td * Td (Ti = Kp / Ki, Td = Kd / Kp), default 4
  kIntegralCorner,  ///< 1 / Ti = wc / corner_ratio: the integral corner a factor below wc
};

/// Options of pidtune.
struct PidtuneOptions {
  PidFreedom freedom = PidFreedom::kTiOverTd;  ///< used by PidForm::kPID only
  double ti_over_td = 4.0;                     ///< > 0
  double corner_ratio = 10.0;                  ///< > 0
  double Tf = 0.0;  ///< fixed derivative filter time constant (s), >= 0; 0 = ideal derivative
};

/// A tuned controller and what it achieves on the plant.
struct PidtuneResult {
  Pid pid;                        ///< gains, with the Tf of the options
  double Ti;                      ///< Kp / Ki (infinite without integral term)
  double Td;                      ///< Kd / Kp (0 without derivative term)
  Complex loop_at_wc;             ///< L(j wc) = G(j wc) C(j wc), equal to exp(j(-180 + PM) deg)
  double magnitude_error;         ///< | |L(j wc)| - 1 |
  double phase_error_deg;         ///< |arg(-L(j wc)) - PM| in degrees
  analysis::Margins margins;      ///< margin(L): every crossover, the closed-loop poles, P, Z, N
  CVector closed_loop_poles;      ///< of feedback(G, C), every pole (== margins.closed_loop_poles)
  analysis::Stability stability;  ///< classification of closed_loop_poles
};

/// Gains that make the loop L = G C (negative feedback, u = -C y, thesis convention
/// feedback(G, C)) satisfy exactly |L(j wc)| = 1 and arg L(j wc) = -180 deg + PM.
///
/// With c = exp(j(-180 + PM) deg) / G(j wc) the required controller response and
/// C(jw) = Kp + Ki / (jw) + Kd (a + j b), a = w^2 Tf / (1 + w^2 Tf^2), b = w / (1 + w^2 Tf^2):
/// - PI: Kp = Re c, Ki = -wc Im c (needs phase lag, Ti > 0);
/// - PD: Kd = Im c / b, Kp = Re c - a Kd (needs phase lead, Td > 0);
/// - PID, kIntegralCorner: Ki = Kp wc / corner_ratio, then the linear pair
///   Kp + a Kd = Re c, -Kp / corner_ratio + b Kd = Im c;
/// - PID, kTiOverTd (rho = ti_over_td): Ki = Kp^2 / (rho Kd) turns the pair into the quadratic
///   (b - a^2/q) Kd^2 + (2 a Re c / q - Im c) Kd - (Re c)^2 / q = 0, q = rho wc, of which the root
///   with Kd / Kp > 0 is taken (for Tf = 0 exactly one root qualifies; otherwise the smaller |Kd|).
/// The sign of the gains is that of Re c, so a plant with negative gain gets negative gains.
/// Throws InvalidArgument for wc <= 0 or non-finite, PM outside (0, 180) deg, a discrete G,
/// invalid options; NoSolution when G(j wc) is 0 or infinite, Re c = 0, or the form cannot give
/// the required phase with positive Ti and Td. The phase margin alone proves nothing for an
/// open-loop unstable plant: read `stability` and `margins.closed_loop_poles`.
PidtuneResult pidtune(const lti::TransferFunction& G, double wc, double phase_margin_deg,
                      PidForm form = PidForm::kPID, const PidtuneOptions& options = {});
/// The same for a SISO state-space plant (via lti::tf). Throws DimensionError for MIMO.
PidtuneResult pidtune(const lti::StateSpace& G, double wc, double phase_margin_deg,
                      PidForm form = PidForm::kPID, const PidtuneOptions& options = {});

}  // namespace motobalance::design
