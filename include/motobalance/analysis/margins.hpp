// Gain and phase margins of a SISO open loop L (negative unity feedback 1 + L = 0), at every
// crossover, for continuous and discrete loops, together with the closed-loop poles that decide
// stability.
//
// A warning for open-loop unstable plants: the classical margins describe distances of the
// Nyquist curve from -1, not stability. For a loop with open-loop poles in the unstable region
// the Nyquist criterion requires the curve to encircle -1 counter-clockwise once per such pole, and positive
// margins can belong to an unstable loop (or negative ones to a stable one). Margins therefore carries the
// closed-loop poles (roots of den L + num L, nothing cancelled), their classification, and the open- and
// closed-loop unstable pole counts P and Z with the Nyquist encirclement count N = Z - P they imply. A gain
// margin below 1 (negative dB) is a "lower" gain margin: the loop reaches -1 when its gain is reduced by that
// factor, as happens for open-loop unstable plants.
#pragma once

#include <optional>
#include <vector>

#include "motobalance/analysis/stability.hpp"
#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"

namespace motobalance::analysis {

/// A phase crossover: arg L(jw) = -180 deg (L real and negative there). The loop reaches -1 when
/// multiplied by `gain` = 1 / |L(jw)|.
struct GainMargin {
  double frequency;  ///< rad/s (0 and the Nyquist frequency pi/Ts included when they qualify)
  double gain;       ///< 1 / |L| (> 1: gain may grow; < 1: gain may shrink by this factor)
  double gain_db;    ///< 20 log10(gain)
  Complex loop;      ///< L at that frequency
};

/// A gain crossover: |L(jw)| = 1. The phase margin is arg(-L) in degrees, in (-180, 180]:
/// 180 deg + arg L, so that L = exp(j(-180 + PM) deg).
struct PhaseMargin {
  double frequency;  ///< rad/s
  double phase_deg;  ///< phase margin, degrees
  Complex loop;      ///< L at that frequency
};

/// All margins of a loop and the facts that decide its stability.
struct Margins {
  std::vector<GainMargin> gain_margins;    ///< every phase crossover, ascending frequency
  std::vector<PhaseMargin> phase_margins;  ///< every gain crossover, ascending frequency
  /// The critical gain margin: the one with the smallest |gain_db| (as MATLAB's margin reports);
  /// empty when L never reaches the negative real axis (an infinite gain margin).
  std::optional<GainMargin> gain_margin;
  /// The critical phase margin: the smallest |phase_deg|; empty when |L| never equals 1.
  std::optional<PhaseMargin> phase_margin;
  CVector closed_loop_poles;          ///< roots of den L + num L, sorted by descending real part
  Stability closed_loop_stability;    ///< classify(closed_loop_poles) (kStabilityTolerance)
  Eigen::Index open_loop_unstable;    ///< P: poles of L strictly outside the stable region
  Eigen::Index closed_loop_unstable;  ///< Z: closed-loop poles strictly outside it
  /// N = Z - P, the net number of clockwise encirclements of -1 by the Nyquist curve (argument
  /// principle). Meaningful only when no open- or closed-loop pole lies on the boundary.
  Eigen::Index nyquist_encirclements;
};

/// Every gain and phase margin of the open loop `L`, found exactly rather than on a grid.
/// Continuous: with num(jw) = Nr + j Ni and den(jw) = Dr + j Di (analysis::on_imaginary_axis),
/// the gain crossovers are the roots w > 0 of Nr^2 + Ni^2 - Dr^2 - Di^2 and the phase crossovers
/// the roots w >= 0 of Ni Dr - Nr Di with Nr Dr + Ni Di < 0. Discrete: the same in
/// v = tan(w Ts / 2) (analysis::on_unit_circle) for 0 <= w < pi/Ts, and z = -1 (w = pi/Ts)
/// checked directly. Frequencies are the polished real roots (analysis::nonnegative_real_roots).
/// A loop that is real for every frequency (a static gain) reports only its phase crossover at
/// w = 0; an all-pass |L| = 1 reports no gain crossover. w = infinity is never a crossover.
/// Throws InvalidArgument when num L is the zero polynomial.
/// References: the Nyquist criterion and margin definitions as in Franklin, Powell &
/// Emami-Naeini, "Feedback Control of Dynamic Systems", ch. 6; Aström & Murray, "Feedback
/// Systems", ch. 9-10.
Margins margin(const lti::TransferFunction& L);
/// The same for a SISO state-space loop (through lti::tf). Throws DimensionError for MIMO.
Margins margin(const lti::StateSpace& L);

}  // namespace motobalance::analysis
