// A discrete control law as a value: what a microcontroller runs at Ts, in which form, with which
// computation delay. Made by the realize_* functions from a continuous design (emulation) or a
// discrete one (redesign); read by the sampled-data analysis (sim::sampled_loop), by the
// stepping simulator and by the gains exporter, so that all three use the same numbers.
#pragma once

#include <optional>
#include <string>
#include <variant>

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

/// The forms of a digital controller: one law type per form, each holding only the numbers of
/// its form, computed once by its realize_* function. Every law type says which signal it
/// measures (`kFullState`: the plant state x, else the plant output y) and how its form is named
/// in messages (`kName`). The embedded class that runs a law on the robot is its binding
/// (robot::Binding, include/motobalance/robot/controller_binding.hpp).

/// v[k] = K x[k] from the measured state.
struct StateFeedbackLaw {
  static constexpr bool kFullState = true;
  static constexpr const char* kName = "state feedback";
  Matrix K;  ///< m x n
};

/// State feedback that knows its one-sample delay (K = [K_x, K_u], m x (n + m)): the controller
/// keeps its previous output c[k] = v[k-1] and computes v[k] = K_x x[k] - K_u c[k]; it runs only
/// with ComputationDelay::kOneSample.
struct DelayAwareStateFeedbackLaw {
  static constexpr bool kFullState = true;
  static constexpr const char* kName = "delay-aware state feedback";
  Matrix Kx;  ///< m x n, the gain on the measured state
  Matrix Ku;  ///< m x m, the gain on the held command
  /// The designed gain [K_x, K_u].
  Matrix K() const;
};

/// The recursion a PID runs: I[k] = I[k-1] + ci0 y[k] + ci1 y[k-1],
/// D[k] = ad D[k-1] + bd (y[k] - y[k-1]), v = kp y + I + D. From design::discrete_pid of each
/// term alone: the integral Ki F_I(z) = (n0 z + n1) / (z - 1) gives ci0 = n0, ci1 = n1; the
/// derivative Kd (z - 1) / (a z + b) gives bd = Kd / a, ad = -b / a.
struct PidRecursion {
  double kp = 0.0, ci0 = 0.0, ci1 = 0.0, ad = 0.0, bd = 0.0;
};

/// The parallel PID Kp + Ki F_I(z) + Kd / (Tf + F_D(z)) on the measured output
/// (design::discrete_pid).
struct PidLaw {
  static constexpr bool kFullState = false;
  static constexpr const char* kName = "PID";
  Pid pid{};
  DiscretePidOptions options{};
  PidRecursion recursion{};
};

/// The observer recursion of an observer compensator: v = Kz z + Ky y, z+ = F z + Ly y + G u
/// (sizes n x n, n x p, n x m, m x n, m x p), u the input the plant got:
/// predictor F = A - LC, Ly = L, G = B - LD, Kz = K, Ky = 0;
/// current estimate (L is M) F = A (I - MC), Ly = A M, G = B, Kz = K (I - MC), Ky = K M.
struct ObserverRecursion {
  Matrix F, Ly, G, Kz, Ky;
};

/// An observer on the discrete plant model with v = K x̂ (design::compensator, predictor or
/// current estimate).
/// - `model`: the discrete plant model (A, B, C, D) the observer runs.
/// - `K`, `L`: the state-feedback gain (m x n) and the observer gain (predictor L or current M,
///   n x p).
/// - `recursion`: the recursion above; empty for the current estimate of a model with D != 0
///   (its measurement update would need the input it computes), which only the analysis runs.
struct ObserverCompensatorLaw {
  static constexpr bool kFullState = false;
  static constexpr const char* kName = "observer compensator";
  lti::StateSpace model{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), lti::Timebase{}};
  Matrix K, L;
  EstimatorForm estimator = EstimatorForm::kPredictor;
  std::optional<ObserverRecursion> recursion;
};

/// The initial state of an emulated compensator's law from the plant-state estimate x̂_0 and the
/// first measurement y_0: z_0 = M x̂_0 + N y_0 (one measurement). lti::c2d's Tustin realization
/// holds z = ((I - αA) x - α B y) / √(2α), α = Ts/2, its ZOH one z = x.
struct EmulationStart {
  Matrix M;  ///< nc x n
  Vector N;  ///< nc
};

/// The gains of the continuous observer compensator an emulation discretizes, and the map to its
/// law's initial state (empty for a compensator of more than one measurement).
struct EmulatedCompensator {
  Matrix K, L;
  std::optional<EmulationStart> start;
};

/// A continuous controller discretized by lti::c2d (Tustin or ZOH emulation).
/// - `continuous`, `method`: the continuous controller and the c2d method.
/// - `compensator`: when it is the continuous observer compensator of the plant
///   (realize_emulated_compensator, one measurement), its gains and the map to its initial state.
struct EmulationLaw {
  static constexpr bool kFullState = false;
  static constexpr const char* kName = "emulated controller";
  lti::StateSpace continuous{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), lti::Timebase{}};
  lti::C2dMethod method = lti::C2dMethod::kTustin;
  std::optional<EmulatedCompensator> compensator;
};

/// Two laws of one form are equal when every number they hold is equal bit for bit (matrices of
/// other sizes are different).
bool operator==(const StateFeedbackLaw& a, const StateFeedbackLaw& b);
bool operator==(const DelayAwareStateFeedbackLaw& a, const DelayAwareStateFeedbackLaw& b);
bool operator==(const PidLaw& a, const PidLaw& b);
bool operator==(const ObserverCompensatorLaw& a, const ObserverCompensatorLaw& b);
bool operator==(const EmulationLaw& a, const EmulationLaw& b);

/// The form of a digital controller, which decides what its numbers mean.
using DigitalForm =
    std::variant<StateFeedbackLaw, DelayAwareStateFeedbackLaw, PidLaw, ObserverCompensatorLaw, EmulationLaw>;

/// What every digital controller has, whatever its form: a controller from the measurement to v,
/// closed as u = r - v (negative feedback, as lti::feedback(plant, controller)).
/// - `method`: its name in the study's results (docs/contract.md "discrete":
///   "state_feedback_zoh", "pid_backward_euler", "compensator_tustin", "dlqr", ...).
/// - `delay`: the computation delay it runs with.
/// - `law`: the controller as a discrete state-space model on the timebase Ts, from the
///   measurement to v: every form is this model (what sim::sampled_loop analyses).
struct DigitalCommon {
  std::string method;
  ComputationDelay delay = ComputationDelay::kNone;
  lti::StateSpace law{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), lti::Timebase{}};

  /// The sampling period (s).
  double Ts() const { return law.ts(); }
};

/// A discrete controller: the common part and its form's law.
struct DigitalController : DigitalCommon {
  DigitalForm form;

  /// The measurement is the plant state x (the state-feedback forms), otherwise the plant output y.
  bool full_state() const;
  /// The form's name in messages ("state feedback", "PID", ...).
  const char* form_name() const;
  /// The same controller run with another computation delay (InvalidArgument for a
  /// delay-aware controller without its delay).
  DigitalController with_delay(ComputationDelay d) const;
};

/// The state-feedback and observer gains of a controller, empty where its form has none:
/// K of both state-feedback forms ([K_x, K_u] for the delay-aware one), K and L of an observer
/// compensator and of an emulated compensator; none for a PID or another emulated controller.
struct StateGains {
  Matrix K, L;
};
StateGains state_gains(const DigitalController& c);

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

/// The PID run digitally (PidLaw with its recursion, law pid_realization). `method` "pid_<rule>" when both
/// terms use one rule ("pid_backward_euler"), else "pid_<integral rule>_<derivative rule>". Throws as
/// design::discrete_pid.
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
