// A discrete control law as a value: what a microcontroller runs at Ts, in which form, with which
// computation delay. Made by the realize_* functions from a continuous design (emulation) or a
// discrete one (redesign); read by the sampled-data analysis (sim::sampled_loop), by the
// stepping simulator and by the gains exporter, so that all three use the same numbers.
#pragma once

#include <string>

#include "motobalance/core/types.hpp"
#include "motobalance/design/compensator.hpp"
#include "motobalance/design/discrete_pid.hpp"
#include "motobalance/design/pid.hpp"
#include "motobalance/lti/c2d.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::design {

/// When the command computed from the sample y[k] reaches the plant.
enum class ComputationDelay {
  /// Immediately: u[k] is computed from y[k] and held on [k Ts, (k+1) Ts) (the textbook loop).
  kNone,
  /// One sample later: the command computed from y[k] is applied on [(k+1) Ts, (k+2) Ts) (the
  /// controller computes during the interval and writes its output at the next tick).
  kOneSample,
};

/// The structure of a digital controller, which decides what its numbers mean.
enum class DigitalForm {
  /// v[k] = K x[k] from the measured state (K m x n).
  kStateFeedback,
  /// State feedback that knows its one-sample delay (K = [K_x, K_u], m x (n + m)): the
  /// controller keeps its previous output c[k] = v[k-1] and computes v[k] = K_x x[k] - K_u c[k].
  kDelayAwareStateFeedback,
  /// The parallel PID Kp + Ki F_I(z) + Kd / (Tf + F_D(z)) on the measured output (design::discrete_pid).
  kPid,
  /// An observer on the discrete plant model with v = K x̂ (design::compensator, predictor or
  /// current estimate).
  kObserverCompensator,
  /// A continuous controller discretized by lti::c2d (Tustin or ZOH emulation).
  kEmulation,
};

/// A discrete controller from the measurement to v, closed as u = r - v (negative feedback, as
/// lti::feedback(plant, controller)).
///
/// - `form`, `method`: the structure and its name in the study's results (docs/contract.md
///   "discrete": "state_feedback_zoh", "pid_backward_euler", "compensator_tustin", "dlqr", ...).
/// - `delay`: the computation delay it runs with (kOneSample for kDelayAwareStateFeedback).
/// - `full_state`: the measurement is the plant state x (state-feedback forms), otherwise the
///   plant output y.
/// - `law`: the controller as a discrete state-space model on the timebase Ts, from the
///   measurement to v; every form is this model, the fields below are its parameters.
/// - `K`: the state-feedback gain (both state-feedback forms, the observer compensator).
/// - `L`: the observer gain (predictor L, or current-estimate M), n x p.
/// - `model`: kObserverCompensator: the discrete plant model (Ad, Bd, C, D) the observer runs.
/// - `estimator`: kObserverCompensator: predictor or current estimate.
/// - `pid`, `pid_options`: kPid: the gains and the discretization of each term.
/// - `continuous`, `emulation`: kEmulation: the continuous controller and the c2d method.
struct DigitalController {
  DigitalForm form = DigitalForm::kStateFeedback;
  std::string method;
  ComputationDelay delay = ComputationDelay::kNone;
  bool full_state = false;
  lti::StateSpace law{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), lti::Timebase{}};
  Matrix K, L;
  lti::StateSpace model{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), lti::Timebase{}};
  EstimatorForm estimator = EstimatorForm::kPredictor;
  Pid pid{};
  DiscretePidOptions pid_options{};
  lti::StateSpace continuous{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), lti::Timebase{}};
  lti::C2dMethod emulation = lti::C2dMethod::kTustin;

  /// The sampling period (s).
  double Ts() const { return law.ts(); }
  /// The same controller run with another computation delay (InvalidArgument for a
  /// delay-aware controller without its delay).
  DigitalController with_delay(ComputationDelay d) const;
};

/// State feedback v[k] = K x[k] at Ts: a continuous design's gain sampled and held, or a
/// discrete design's gain (method names it: "state_feedback_zoh", "dlqr", "place_mapped_poles").
/// Throws InvalidArgument for a non-finite K or Ts not finite and > 0.
DigitalController realize_state_feedback(const MatrixRef& K, double Ts,
                                         std::string method = "state_feedback_zoh",
                                         ComputationDelay delay = ComputationDelay::kNone);

/// State feedback that knows its one-sample delay (design::redesign_lqr_delayed's K_ξ = [K_x, K_u]
/// for n states and m = K.rows() inputs): law Ac = -K_u, Bc = K_x, Cc = -K_u, Dc = K_x, run with
/// kOneSample. Throws DimensionError unless K has n + m columns, InvalidArgument as above.
DigitalController realize_delay_aware_state_feedback(const MatrixRef& K, Eigen::Index n, double Ts,
                                                     std::string method = "dlqr_delay_aware");

/// The discrete PID in parallel form: the static Kp, then the integral term Ki F_I(z) (one
/// state, if Ki != 0) and the derivative term Kd / (Tf + F_D(z)) (one state, if Kd != 0), each
/// discretized by design::discrete_pid alone, realized by lti::ss and joined by lti::parallel
/// (states [integral; derivative]). Its transfer function is discrete_pid's; the realization
/// keeps Kp and Ki in entries of their own: in the single companion form of the combined
/// polynomial they survive only in the low digits of Kd / Ts-sized coefficients (for a PID with
/// Ki Ts much smaller than Kd / Ts, as at a tiny Ts), and they decide the slow closed-loop poles
/// (an example with numbers: docs/thesis-findings.md).
/// Throws as design::discrete_pid.
lti::StateSpace pid_realization(const Pid& pid, double Ts, const DiscretePidOptions& options = {});

/// The PID run digitally (form kPid, law pid_realization). `method` "pid_<rule>" when both terms
/// use one rule ("pid_backward_euler"), else "pid_<integral rule>_<derivative rule>".
/// Throws as design::discrete_pid.
DigitalController realize_pid(const Pid& pid, double Ts, const DiscretePidOptions& options = {},
                              ComputationDelay delay = ComputationDelay::kNone);

/// An observer-based compensator designed in discrete time on the discrete plant model `model`
/// (law design::compensator(model, K, L, form)); the sampling period is the model's.
/// Throws TimebaseError for a continuous model, and as design::compensator.
DigitalController realize_observer_compensator(const lti::StateSpace& model, const MatrixRef& K,
                                               const MatrixRef& L, std::string method,
                                               EstimatorForm form = EstimatorForm::kPredictor,
                                               ComputationDelay delay = ComputationDelay::kNone);

/// A continuous controller from y to v realized by discretizing it, lti::c2d(controller, Ts,
/// method) (kTustin: stable poles stay inside the unit circle and the direct feedthrough is kept;
/// kZoh: strictly proper, in effect one more sample of lag). `name` is the result's method.
/// Throws TimebaseError unless `controller` is continuous, and as lti::c2d.
DigitalController realize_emulation(const lti::StateSpace& controller, double Ts, lti::C2dMethod method,
                                    std::string name, ComputationDelay delay = ComputationDelay::kNone);

/// The continuous observer-based compensator (eq. (4.40)) of a continuous plant with
/// continuous gains K, L, emulated: realize_emulation(design::compensator(plant, K, L), Ts, method,
/// "compensator_tustin" / "compensator_zoh"). Throws TimebaseError for a discrete plant.
DigitalController realize_emulated_compensator(const lti::StateSpace& plant, const MatrixRef& K,
                                               const MatrixRef& L, double Ts,
                                               lti::C2dMethod method = lti::C2dMethod::kTustin,
                                               ComputationDelay delay = ComputationDelay::kNone);

/// The state-feedback closed loop of a design, x' = (A - BK) x + B r with every state as output:
/// lti::feedback(ss(A, B, I, 0), ss(K)) on the plant's timebase (the loop of an impulse response
/// taken at the plant input r). Throws DimensionError unless K is
/// m x n.
lti::StateSpace state_feedback_loop(const lti::StateSpace& plant, const MatrixRef& K);

}  // namespace motobalance::design
