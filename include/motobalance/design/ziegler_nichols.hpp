// Ziegler-Nichols ultimate-cycle tuning (thesis §3.1.2, Table 3.2), with the ultimate gain and
// period computed exactly from the model instead of by experiment.
//
// Sign convention (thesis §3.1.2): the proportional loop is feedback(G, K) = G / (1 + K G), i.e.
// u = -K y, with characteristic polynomial den G + K num G. Its roots reach the imaginary axis
// s = j w only where den(jw) + K num(jw) = 0: with num(jw) = Nr + j Ni, den(jw) = Dr + j Di the
// frequencies are the real roots w >= 0 of Dr Ni - Di Nr (eliminating K), and K = -den/num there.
//
// An open-loop unstable plant may violate the method's premise (stable at small gains, oscillating
// at Ku): the result reports that (premise_holds, reason, the stabilizing gain intervals) next to
// Ku and Pu. What it finds for the thesis's plant is in docs/thesis-findings.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "motobalance/core/types.hpp"
#include "motobalance/design/pid.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"

namespace motobalance::design {

/// How a closed-loop root moves through the imaginary axis as the gain K increases.
enum class CrossingDirection {
  kEntersRhp,  ///< Re ds/dK > 0: it moves into the right half plane as K grows
  kLeavesRhp,  ///< Re ds/dK < 0: it moves into the left half plane as K grows
  kTouches,    ///< Re ds/dK = 0 (within 1e-9 |ds/dK|) or a multiple root: no clear direction
};

/// A gain K for which den G + K num G has the root s = j w (and its conjugate) on the axis.
struct AxisCrossing {
  double gain;                  ///< K (u = -K y)
  double frequency;             ///< w >= 0, rad/s
  Complex root_velocity;        ///< ds/dK = -num(s) / (den'(s) + K num'(s)) at s = j w
  CrossingDirection direction;  ///< as K increases
};

/// An open interval of gains (lower, upper); either end may be infinite.
struct GainInterval {
  double lower;
  double upper;
};

/// Every imaginary-axis crossing of the proportional loop feedback(G, K), ascending gain.
/// Includes w = 0 (K = -den(0)/num(0)) when num(0) != 0. Throws TimebaseError for a discrete G,
/// InvalidArgument when num G is the zero polynomial.
std::vector<AxisCrossing> axis_crossings(const lti::TransferFunction& G);

/// The open intervals of K for which every root of den G + K num G has Re s < -1e-9
/// (analysis::classify), ascending. The boundaries are the crossing gains and, when
/// deg num = deg den, the gain at which the leading coefficient vanishes; each interval between
/// them is tested once (midpoint, or a point beyond the last boundary). Empty when no
/// proportional gain stabilizes the loop. Throws as axis_crossings.
std::vector<GainInterval> stabilizing_gains(const lti::TransferFunction& G);

/// The sign of the gains the ultimate-cycle experiment raises.
enum class GainSign {
  kAuto,  ///< the sign of the plant's high-frequency gain (leading num / leading den)
  kPositive,
  kNegative,
};

/// The ultimate gain and period of the proportional loop, computed exactly.
struct ZieglerNicholsResult {
  /// The gain of the chosen sign, smallest in magnitude, at which a closed-loop root reaches the
  /// imaginary axis; empty when no gain of that sign does.
  std::optional<double> Ku;
  /// 2 pi / w of that crossing when w > 0 (a sustained oscillation); empty when the crossing is
  /// at w = 0 (a real root through s = 0: no oscillation, no ultimate period) or Ku is empty.
  std::optional<double> Pu;
  /// True when every gain strictly between 0 and Ku gives a stable loop, the premise of the
  /// method (the loop is stable for small gains and goes unstable at Ku).
  bool premise_holds = false;
  /// Why Ku / Pu are what they are, in words, with the stabilizing range.
  std::string reason;
  std::vector<AxisCrossing> crossings;    ///< all of them (axis_crossings)
  std::vector<GainInterval> stabilizing;  ///< stabilizing_gains
  CVector boundary_poles;                 ///< closed-loop poles at K = Ku (empty without Ku)
  /// At K = Ku, 2 pi / Im p of the least damped complex pole pair p off the axis, if any: the
  /// period a simulated impulse response at Ku shows (what a peak search on such a response
  /// reports when Pu itself is empty).
  std::optional<double> boundary_oscillation_period;
};

/// Ultimate gain Ku and period Pu of feedback(G, K) for gains of sign `sign` (see
/// ZieglerNicholsResult). Throws TimebaseError for a discrete G, InvalidArgument when num G is
/// zero. Reference: J. G. Ziegler, N. B. Nichols, "Optimum settings for automatic controllers",
/// Trans. ASME 64 (1942); Aström & Hägglund, "PID Controllers: Theory, Design and Tuning" (1995).
ZieglerNicholsResult ziegler_nichols(const lti::TransferFunction& G, GainSign sign = GainSign::kAuto);
/// The same for a SISO state-space plant (via lti::tf). Throws DimensionError for MIMO.
ZieglerNicholsResult ziegler_nichols(const lti::StateSpace& G, GainSign sign = GainSign::kAuto);

/// The controller types of Table 3.2.
enum class ZieglerNicholsRule { kP, kPI, kPD, kPID };

/// Gains from Table 3.2: P: Kp = 0.5 Ku; PI: Kp = 0.45 Ku, Ti = Pu / 1.2; PD: Kp = 0.8 Ku,
/// Td = Pu / 8; PID: Kp = 0.6 Ku, Ti = Pu / 2, Td = Pu / 8; Ki = Kp / Ti, Kd = Kp Td (zero for
/// the absent terms; Ti, Td empty for them).
struct ZieglerNicholsGains {
  double Kp;
  std::optional<double> Ti;
  std::optional<double> Td;
  double Ki;
  double Kd;
  /// The ideal-derivative PID (Tf = 0) with these gains.
  Pid pid() const { return Pid{Kp, Ki, Kd, 0.0}; }
};

/// Table 3.2 for the given Ku (any sign, non-zero, finite) and Pu (> 0). Throws InvalidArgument
/// otherwise.
ZieglerNicholsGains ziegler_nichols_gains(ZieglerNicholsRule rule, double Ku, double Pu);

}  // namespace motobalance::design
