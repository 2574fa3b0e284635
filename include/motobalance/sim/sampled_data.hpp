// Sampled-data closed loops: a continuous plant behind a zero-order hold and a sampler, closed by a
// discrete controller running at Ts (a microcontroller), with or without one sample of
// computation delay; and the largest sampling period for which such a loop stays stable.
//
// This is not c2d(feedback(G, C), Ts, 'zoh'), which samples the continuous closed loop (its poles
// are e^{s_cl Ts}, stable for every Ts whenever the continuous loop is) instead of closing the loop
// around the sampled plant with a discrete controller (thesis §3.2 uses the former: see
// docs/thesis-findings.md).
#pragma once

#include <functional>
#include <optional>

#include "motobalance/analysis/frequency.hpp"
#include "motobalance/analysis/margins.hpp"
#include "motobalance/analysis/stability.hpp"
#include "motobalance/core/types.hpp"
#include "motobalance/design/compensator.hpp"
#include "motobalance/design/digital_controller.hpp"
#include "motobalance/design/discrete_pid.hpp"
#include "motobalance/design/pid.hpp"
#include "motobalance/lti/c2d.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::sim {

/// When the command computed from the sample y[k] reaches the plant (design::ComputationDelay):
/// with kOneSample the held command is an extra state w[k] (m entries) of the loop.
using design::ComputationDelay;

/// A sampled-data closed loop (sign convention: negative feedback, as lti::feedback(plant,
/// controller) and MATLAB's feedback(G, C)).
///
/// The plant's discrete model is the zero-order-hold equivalent x[k+1] = Ad x[k] + Bd u[k],
/// y[k] = C x[k] + D u[k] (lti::c2d kZoh, exact at the sampling instants). The controller
/// x_c[k+1] = Ac x_c[k] + Bc y[k], v[k] = Cc x_c[k] + Dc y[k] produces v, and the plant receives
/// - kNone:      u[k] = r[k] - v[k];
/// - kOneSample: u[k] = r[k] - w[k], w[k+1] = v[k] (so u[k] = r[k] - v[k-1]).
/// `r` (m entries) is a signal added at the plant input (an input disturbance or impulse).
///
/// - `closed_loop`: the discrete model on the timebase Ts with states [x; x_c; w] (n + nc + nd,
///   none removed or cancelled; nd = m with a delay, 0 without), input r, outputs [y; u] (p + m).
///   It is lti::feedback(Pd, controller), the controller followed by the delay block
///   w[k+1] = v[k] with kOneSample, with u = r - v appended as an output; with kNone and
///   D Dc != 0 feedback solves the algebraic loop u = r - Cc x_c - Dc (C x + D u).
/// - `plant`: the discrete plant model the loop was built with (the ZOH equivalent).
/// - `plant_states`, `controller_states`, `delay_states`: n, nc, nd (the blocks of the state).
/// - `poles`: eig of the closed-loop A (sorted by descending real part, then imaginary part).
/// - `spectral_radius`: max |pole|.
/// - `stability`: analysis::classify(poles, discrete timebase): "stable" iff the spectral radius
///   is below 1 - analysis::kStabilityTolerance.
struct SampledLoop {
  lti::StateSpace closed_loop;
  lti::StateSpace plant;
  Eigen::Index plant_states = 0;
  Eigen::Index controller_states = 0;
  Eigen::Index delay_states = 0;
  CVector poles;
  double spectral_radius = 0.0;
  analysis::Stability stability = analysis::Stability::kUnstable;
};

/// The discrete model of `plant` at Ts seen through a zero-order hold and a sampler:
/// lti::c2d(plant, Ts, kZoh) for a continuous plant; a discrete plant is taken as that model
/// already and returned unchanged when its sampling time equals Ts (relative tolerance 1e-12).
/// Throws InvalidArgument unless Ts is finite and > 0, TimebaseError for a discrete plant on
/// another sampling time.
lti::StateSpace zoh_model(const lti::StateSpace& plant, double Ts);

/// The sampled-data loop of `plant` (continuous, discretized at the controller's Ts by zoh_model,
/// or already discrete on that Ts) and the discrete `controller` from y (p inputs) to v
/// (m outputs). See SampledLoop for the equations and the sign.
///
/// Sizes: plant n states, m inputs, p outputs; controller nc states, p inputs, m outputs.
/// Throws TimebaseError when the controller is continuous or the discrete plant's Ts differs from
/// the controller's, DimensionError when the sizes do not fit, NoSolution when I + Dc D is
/// singular (kNone).
SampledLoop sampled_loop(const lti::StateSpace& plant, const lti::StateSpace& controller,
                         ComputationDelay delay = ComputationDelay::kNone);

/// The sampled-data loop of `plant` run by the digital controller `c` with its computation delay
/// c.delay: sampled_loop(plant, c.law, c.delay), the plant's C and D replaced by I and 0 when the
/// controller measures the full state. Every realization of a design (design::realize_*) is
/// analysed here. Throws InvalidArgument for a delay-aware controller without its delay, and as
/// sampled_loop.
SampledLoop sampled_loop(const lti::StateSpace& plant, const design::DigitalController& c);

/// Case (a), state feedback through a zero-order hold: every state measured (the plant's C and D
/// are replaced by C = I, D = 0), controller the static gain v[k] = K x[k] (lti::ss(K, Ts)), so
/// u[k] = r[k] - K x[k] (kNone) or u[k] = r[k] - K x[k-1] (kOneSample). A continuous K gives the
/// natural digital realization of a continuous design (the same gain, sampled and held).
///
/// Closed-loop A: Ad - Bd K (kNone); [[Ad, -Bd], [K, 0]] in [x; w] (kOneSample).
/// Sizes: K m x n. Throws InvalidArgument for Ts not finite and > 0 or non-finite K,
/// DimensionError for K's size, TimebaseError for a discrete plant on another Ts.
SampledLoop sampled_state_feedback(const lti::StateSpace& plant, const MatrixRef& K, double Ts,
                                   ComputationDelay delay = ComputationDelay::kNone);

/// State feedback that knows its one-sample computation delay: the gain K_ξ = [K_x, K_u]
/// (m x (n + m)) of design::redesign_lqr_delayed (or any gain for the model
/// design::zoh_with_input_delay), run with the delay. The controller keeps its previous output
/// c[k] = v[k-1] (the command being applied is u_a = -c): c[k+1] = v[k], v[k] = K_x x[k] - K_u c[k],
/// i.e. Ac = -K_u, Bc = K_x, Cc = -K_u, Dc = K_x on the full state; closed with kOneSample.
/// The loop's states are [x; c; w]; since c = w along every trajectory from equal initial
/// values, its poles are eig of the augmented design loop plus m poles at z = 0.
/// Throws DimensionError unless K_ξ is m x (n + m), and as sampled_state_feedback.
SampledLoop sampled_delay_aware_state_feedback(const lti::StateSpace& plant, const MatrixRef& K, double Ts);

/// Case (b), an observer-based compensator designed on the ZOH model Pd = zoh_model(plant, Ts):
/// controller design::compensator(Pd, K, L, form), the predictor x̂[k+1] = Ad x̂ + Bd u + L (y - C x̂)
/// or the current estimate (L is then the measurement-update gain M of
/// design::current_observer_gain), with v = K x̂. Both K and L are discrete-time gains for Pd
/// (for instance from design::redesign_place / redesign_observer). With kOneSample the observer
/// still assumes its own command is applied at once (the delay is not modelled by the observer).
///
/// Sizes: K m x n, L n x p. Throws as zoh_model, design::compensator and sampled_loop.
SampledLoop sampled_compensator(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& L,
                                double Ts, design::EstimatorForm form = design::EstimatorForm::kPredictor,
                                ComputationDelay delay = ComputationDelay::kNone);

/// Case (c), a PID in a named discrete form in the feedback path of the SISO plant
/// (feedback(G, C), negative feedback, as design::closed_loop):
/// controller design::pid_realization(pid, Ts, options) (= design::discrete_pid), u[k] = r[k] - C(z) y.
/// The continuous gains Kp, Ki, Kd, Tf are used as they are (the PID "realized digitally").
/// Throws DimensionError for a non-SISO plant, and as design::discrete_pid (InvalidArgument,
/// e.g. a Tustin or forward-Euler derivative with Tf = 0) and sampled_loop.
SampledLoop sampled_pid(const lti::StateSpace& plant, const design::Pid& pid, double Ts,
                        const design::DiscretePidOptions& options = {},
                        ComputationDelay delay = ComputationDelay::kNone);

/// A continuous controller (from y to v, closed as lti::feedback(plant, controller)) realized
/// digitally by discretizing it: sampled_loop(plant, lti::c2d(controller, Ts, method), delay).
/// kTustin (the default; Franklin, Powell & Workman, "Digital Control of Dynamic Systems", ch. 6,
/// emulation design) maps the controller's stable poles inside the unit circle and keeps a
/// direct feedthrough, so v[k] depends on y[k]; kZoh treats the sampled y as held (the
/// discretized controller is strictly proper when the continuous one is, which adds in effect
/// one sample of lag). Throws TimebaseError unless `controller` is continuous, and as lti::c2d
/// and sampled_loop.
SampledLoop emulated_controller(const lti::StateSpace& plant, const lti::StateSpace& controller, double Ts,
                                lti::C2dMethod method = lti::C2dMethod::kTustin,
                                ComputationDelay delay = ComputationDelay::kNone);

/// The continuous observer-based compensator (eq. (4.40)) with continuous gains K and L,
/// realized digitally: emulated_controller(plant, design::compensator(plant, K, L), Ts, method,
/// delay) for a continuous plant. Throws TimebaseError for a discrete plant, and as
/// design::compensator and emulated_controller.
SampledLoop emulated_compensator(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& L,
                                 double Ts, lti::C2dMethod method = lti::C2dMethod::kTustin,
                                 ComputationDelay delay = ComputationDelay::kNone);

/// Search settings of ts_max.
struct TsMaxOptions {
  double ts_lo = 1e-6;    ///< smallest sampling period considered (s), > 0
  double ts_hi = 0.1;     ///< largest sampling period considered (s), > ts_lo
  int grid_points = 200;  ///< points of the logarithmic scan, >= 2
  /// The scan tests every coarse_stride-th grid point first and then the points before the first
  /// failure one by one (see ts_max); 1 tests every point in order. >= 1.
  int coarse_stride = 8;
  double rel_tol = 1e-4;  ///< bisection stops when hi - lo <= rel_tol * lo, in (0, 1)
  double stability_tol = analysis::kStabilityTolerance;  ///< stable iff rho < 1 - stability_tol
};

/// The result of ts_max.
///
/// - `ts_max`: the estimate of T* = sup { T in [ts_lo, ts_hi] : the loop is stable for every
///   Ts in [ts_lo, T] }: the largest sampling period found stable (the lower end of the final
///   bisection bracket), `ts_hi` when every scanned point is stable, nullopt when the loop is
///   not stable at ts_lo already.
/// - `first_unstable`: the upper end of the final bracket, the smallest period found not stable
///   (ts_max < T* <= first_unstable up to the scan's resolution); nullopt when none was found.
/// - `evaluations`: the number of calls of the criterion.
///
/// The scan has a finite resolution: a stability loss and recovery entirely between two
/// neighbouring grid points (a ratio of (ts_hi / ts_lo)^(1 / (grid_points - 1)) apart) is not
/// seen, nor, with coarse_stride s > 1, one entirely between two coarse points (s grid steps
/// apart) that are both stable.
///
/// Numerical reach: at small Ts a pole s of the loop sits at |z| = e^{Re(s) Ts}, so
/// 1 - |z| ~ |Re s| Ts must exceed both the stability tolerance and the eigenvalue error of the
/// loop matrix (about eps ||A_cl|| times the eigenvalue condition number). A PID loop with a
/// slowest pole at Re s = -0.003 has 1 - rho = 3e-9 at Ts = 1e-6, resolved only by a realization
/// that keeps Kp and Ki in entries of their own (design::pid_realization); loops with observer
/// gains of 1e7 or more lose all accuracy near Ts = 1e-7 in the [x; x_c] coordinates used here
/// (the thesis's cases with their numbers: docs/thesis-findings.md).
struct TsMaxResult {
  std::optional<double> ts_max;
  std::optional<double> first_unstable;
  int evaluations = 0;
};

/// The largest sampling period below which a sampled-data loop is stable, from a function
/// returning the loop's spectral radius at a sampling period Ts (for instance
/// `[&](double Ts) { return sampled_state_feedback(plant, K, Ts).spectral_radius; }`, or one that
/// redesigns the controller at every Ts). Stable means rho(Ts) < 1 - options.stability_tol, the
/// rule of analysis::classify.
///
/// Algorithm: the first grid point that is not stable among `grid_points` logarithmically
/// spaced periods from ts_lo to ts_hi (log_grid) is found by testing ts_lo, every
/// coarse_stride-th point and ts_hi in order, then one by one the points after the last stable
/// coarse point. The bracket from the grid point before it (stable) is then narrowed in ln Ts
/// until hi - lo <= rel_tol * lo: by regula falsi on rho - (1 - stability_tol) (Illinois variant,
/// a new point never closer to an end than half the tolerance), with a bisection step whenever
/// two steps have not halved the bracket; on a smooth rho this takes about half the bisection's
/// evaluations. Without a loss and recovery between two stable coarse points the scan is the
/// point-by-point scan's answer, with about 1/coarse_stride of its evaluations.
/// A radius of +inf means "not stable" (a loop that cannot be built at that Ts).
/// Throws InvalidArgument for invalid options or a NaN or negative spectral radius (naming the
/// Ts); exceptions of `spectral_radius` propagate.
TsMaxResult ts_max(const std::function<double(double)>& spectral_radius, const TsMaxOptions& options = {});
/// The sampled-data loop broken at the plant input, L(z) = H(z) Pd(z) from the plant input u to
/// the controller's output v (H: the law, followed by the one-sample hold when the controller runs
/// with kOneSample; Pd: zoh_model(plant), with every state as output for a full-state law), so
/// that the loop closed by u = -v is 1 + L = 0. SISO plants only (DimensionError otherwise).
lti::StateSpace plant_input_loop(const lti::StateSpace& plant, const design::DigitalController& c);

/// The margins at the plant input of a sampled-data loop (of plant_input_loop):
/// - `gain_lower`, `gain_upper`: the loop stays as stable as it is for every gain k in
///   (gain_lower, gain_upper) multiplying the plant input; the phase crossovers next to k = 1
///   (gain_lower is 0 when no crossover lies below 1, nullopt gain_upper: no limit above). An
///   open-loop unstable plant needs gain_lower > 0: too little gain loses it too.
/// - `phase_margin_deg`, `crossover` (rad/s): the critical phase margin (smallest |PM|) and its
///   gain crossover; nullopt when |L| never equals 1.
/// - `delay_margin`: the smallest PM_i (rad) / w_i over the gain crossovers with PM_i > 0, the
///   extra delay at the plant input that the loop tolerates (s); nullopt without such crossovers.
/// - `margins`: analysis::margin(L) with every crossover and the Nyquist counts.
struct SampledMargins {
  std::optional<double> gain_lower, gain_upper;
  std::optional<double> phase_margin_deg, crossover, delay_margin;
  analysis::Margins margins;
};
/// Throws as plant_input_loop and analysis::margin.
SampledMargins sampled_margins(const lti::StateSpace& plant, const design::DigitalController& c);

/// ts_max with a stability verdict per sampling period (stable iff `verdict(Ts)` is kStable;
/// options.stability_tol is not used). With no size to interpolate, the final bracket is bisected
/// (geometric midpoints), about log2(grid step / rel_tol) evaluations more than the scan.
TsMaxResult ts_max(const std::function<analysis::Stability(double)>& verdict,
                   const TsMaxOptions& options = {});

/// Logarithmically spaced sampling periods (analysis::log_grid: both ends included exactly).
using analysis::log_grid;

/// A spectral radius against the sampling period, for a figure.
struct SpectralRadiusCurve {
  Vector Ts;               ///< the sampling periods (s), as given
  Vector spectral_radius;  ///< rho at each of them
};

/// Evaluates `spectral_radius` at every entry of `Ts_grid` (each finite and > 0). Throws
/// InvalidArgument for an invalid Ts or a non-finite result; exceptions of the function propagate.
SpectralRadiusCurve spectral_radius_curve(const std::function<double(double)>& spectral_radius,
                                          const VectorRef& Ts_grid);

}  // namespace motobalance::sim
