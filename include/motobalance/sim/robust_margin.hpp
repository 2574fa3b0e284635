// A guaranteed robust stability margin of a sampled-data loop: the largest box of plant parameters
// over which the linear loop of a continuous plant behind a zero-order hold, run by a fixed digital
// controller, is Schur stable for every parameter vector of the box, certified (not sampled) by an
// interval enclosure of the plant, a rigorous bound of the ZOH map's deviation and a quadratic
// Lyapunov certificate or the zero exclusion on the unit circle, with branch and bound; and the smallest box
// in which an unstable plant is known. docs/robust.md has the method and its proof.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "motobalance/core/interval.hpp"
#include "motobalance/core/types.hpp"
#include "motobalance/design/digital_controller.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/sim/sampled_data.hpp"

namespace motobalance::sim {

/// When the command computed from the sample at t_k reaches the plant: it is applied from t_k + d
/// and held until t_(k+1) + d', with d in [lo, hi], 0 <= lo <= hi <= Ts. d may be a different value
/// of the interval at every tick (a jitter).
struct CommandDelay {
  double lo = 0.0, hi = 0.0;
};

/// The discrete loop of the continuous plant x' = A x + B u, y = C x (D = 0) run by `c`'s law
/// (c.law, from y, or from x when c.full_state(), to v), the command u = -v of the sample at t_k
/// applied from t_k + delay (0 <= delay <= c.Ts()), as the simulated robot applies it
/// (robot::RobotProfile): x[k+1] = Φ x[k] + Γ_a u[k-1] + Γ_b u[k] with Φ = e^{A Ts},
/// Γ_b = ∫_0^{Ts-d} e^{A s} ds B, Γ_a = Γ(Ts) - Γ_b. c.delay is the design's own model and is not
/// added (a delay-aware controller applied at once runs as the robot runs it). With delay = 0 the
/// loop is sampled_loop(plant, c) of the law with no delay; with delay > 0 the previous command is
/// a state of the plant, x_aug = [x; u[k-1]], and the loop is sampled_loop of that discrete plant.
/// Throws InvalidArgument for a delay outside [0, Ts], a plant that is not continuous or has D != 0,
/// and as sampled_loop.
SampledLoop delayed_sampled_loop(const lti::StateSpace& plant, const design::DigitalController& c,
                                 double delay);

/// The discrete plant that delayed_sampled_loop closes, open: x_aug = [x; u[k-1]],
/// x[k+1] = Φ x[k] + Γ_a u[k-1] + Γ_b u[k], u[k-1] carried as a state even for delay = 0 (then
/// Γ_a = 0 and the state only holds the last command), outputs C x. Throws InvalidArgument as
/// delayed_sampled_loop (a delay outside [0, Ts], a discrete plant, D != 0, Ts <= 0).
lti::StateSpace delayed_zoh(const lti::StateSpace& plant, double Ts, double delay);

/// A family of continuous plants x' = A(q) x + B(q) u, y = C x (D = 0) over parameter vectors q
/// (`parameters` entries):
/// - `at(q)`: A(q), B(q) at one vector (as the plant would be linearized);
/// - `enclose(lo, hi)`: a rigorous entrywise enclosure of A(q) and B(q) over the box lo <= q <= hi
///   (every A(q) of the box within enclosure.A: |A(q) - mid| <= radius entrywise, and B alike),
///   and optionally of the derivatives ∂A/∂q_i, ∂B/∂q_i over the box (`dA`, `dB`: one per parameter,
///   or empty) with the box's half-widths `half_width` and an enclosure of A and B at the box's
///   centre point (`A_centre`, `B_centre`: the point's own rounding): they give the certificate
///   its centred (mean-value) form, much tighter on large boxes (docs/robust.md).
/// The margin's box of level x is |q_i| <= x.
struct PlantFamily {
  struct Matrices {
    Matrix A, B;
  };
  struct Enclosure {
    IntervalMatrix A, B;
    std::vector<IntervalMatrix> dA{}, dB{};
    Vector half_width{};
    IntervalMatrix A_centre{}, B_centre{};
  };
  Eigen::Index parameters = 0;
  Matrix C;
  std::function<Matrices(const Vector& q)> at;
  std::function<Enclosure(const Vector& lo, const Vector& hi)> enclose;
};

/// How the delay of CommandDelay may move: one value of the interval for all time (each robot
/// with its own fixed delay), or a different value at every tick (the jitter's time variation).
enum class DelayVariation { kConstant, kTimeVarying };

/// Which certificate proved a box: none, the Lyapunov weight (holds also for a delay that changes
/// from tick to tick) or the zero exclusion on the unit circle (a constant delay only).
enum class CertificateMethod { kNone, kLyapunov, kZeroExclusion };

/// The certificate of one box (docs/robust.md):
/// - the Lyapunov one: the weight S (P = S^T S), ‖S M_c S^-1‖_2 (`centre_norm`) of the centre's loop
///   M_c, the bound `deviation` of ‖S (M - M_c) S^-1‖_2 over the box and the rounding allowance
///   `allowance`; it certifies iff centre_norm + deviation + allowance < 1, which proves every loop
///   of the box Schur stable and contractive in ‖S ·‖_2, also when the delay changes from tick to
///   tick within its interval;
/// - the zero exclusion: with |M - M_c| <= R entrywise over the box, no loop of the box has an
///   eigenvalue on the unit circle when ρ(|(z I - M_c)^-1| (R + h I)) < 1 on every arc of a grid of
///   the upper half circle (z the arc's midpoint, h its half chord); with M_c Schur stable (proven by
///   a weight) every loop of the box, each with a constant delay of the interval, is Schur stable.
///   `perron_bound` is the largest Collatz-Wielandt bound over the final arcs (>= 1 on the arc that
///   failed), `arcs` the arcs tested.
/// `certified` iff `method` is not kNone.
struct BoxCertificate {
  bool certified = false;
  CertificateMethod method = CertificateMethod::kNone;
  double centre_norm = 0.0;
  double deviation = 0.0;
  double allowance = 0.0;
  double centre_spectral_radius = 0.0;
  double perron_bound = 0.0;
  long arcs = 0;
};

/// The certificate of the loops of delayed_sampled_loop for every plant of `enclosure` (C fixed)
/// and every delay of `delay` (the centre is the enclosure's mid and the delay interval's
/// midpoint): the Lyapunov weights first (docs/robust.md; the first that certifies is returned),
/// then, for a constant delay, the zero exclusion. Not certified: the Lyapunov weight with the
/// smallest bound, with the zero exclusion's bound where it ran. Throws as delayed_sampled_loop.
BoxCertificate certify_box(const PlantFamily::Enclosure& enclosure, const MatrixRef& C,
                           const design::DigitalController& c, const CommandDelay& delay,
                           DelayVariation variation = DelayVariation::kConstant);

/// Settings of robust_margin.
/// - `x_max`: the largest level tried (the family must accept it), > 0.
/// - `tolerance`: the bisection on x stops when the levels known certified (lo) and not certified
///   (hi) are this close relative to hi: hi - lo <= tolerance hi, > 0.
/// - `box_budget`: boxes tested per level before the level is left undecided, >= 1.
/// - `corners`: evaluate the 2^parameters corners of each level's box (at both ends of the delay)
///   for a counterexample before the branch and bound (at most 16 parameters).
/// - `variation`: what the guarantee covers: a constant delay anywhere in the interval (the zero
///   exclusion may certify) or a delay changing from tick to tick (the Lyapunov certificate only).
struct RobustMarginOptions {
  double x_max = 0.99;
  double tolerance = 0.05;
  long box_budget = 400;
  bool corners = true;
  DelayVariation variation = DelayVariation::kConstant;
};

/// A plant of the family with an unstable loop: its parameter vector `q`, the delay `delay`, the
/// loop's spectral radius (> 1), and its level max |q_i| (`spread`).
struct Counterexample {
  Vector q;
  double delay = 0.0;
  double spectral_radius = 0.0;
  double spread = 0.0;
};

/// The result of robust_margin.
/// - `guaranteed`: the largest level x certified (every plant with |q_i| <= x, at every delay of
///   the interval, constant or time-varying as options.variation says, has a Schur-stable loop); 0
///   when only the nominal plant is.
/// - `nominal_stable`: false when the loop of q = 0 at the delay interval's centre is not
///   certified; then nothing is guaranteed (guaranteed = 0).
/// - `counterexample`: the unstable plant of smallest level found (moved towards the nominal plant
///   along its ray while it stays unstable), or nullopt when none was found up to x_max.
/// - `undecided`: the smallest level whose branch and bound ran out of boxes without a verdict.
/// - `boxes`: boxes tested in all; `levels`: levels tried; `evaluations`: exact loops evaluated;
///   `zero_exclusion_boxes`: the boxes the zero exclusion certified (the Lyapunov weight could not).
struct RobustMargin {
  double guaranteed = 0.0;
  bool nominal_stable = false;
  double nominal_spectral_radius = 0.0;
  std::optional<Counterexample> counterexample;
  std::optional<double> undecided;
  long boxes = 0;
  int levels = 0;
  long evaluations = 0;
  long zero_exclusion_boxes = 0;
};

/// The guaranteed margin of the loop of `c` (delayed_sampled_loop) over the family: bisection on
/// the level x in [0, x_max]; at each level the corners and centres are evaluated exactly (an
/// unstable one is a counterexample) and the box |q_i| <= x is certified by branch and bound
/// (certify_box; a box not certified is split in two along its widest side, ties to the parameter
/// whose side moves the loop most) within options.box_budget boxes. Throws InvalidArgument for bad
/// options (named) or delays, and as the family's functions and delayed_sampled_loop.
RobustMargin robust_margin(const PlantFamily& family, const design::DigitalController& c,
                           const CommandDelay& delay, const RobustMarginOptions& options = {});

}  // namespace motobalance::sim
