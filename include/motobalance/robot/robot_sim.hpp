// The simulated robot: the nonlinear plant (robot::RobotPlant, double) in a sampled-data loop with a
// controller object (float on the robot), under a profile (robot::RobotProfile: ideal or kit), and
// the outcome of a run in the terms of docs/contract.md, "Verdict" ("from_2deg" and the recovery rule).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "motobalance/robot/robot_plant.hpp"
#include "motobalance/robot/robot_profile.hpp"

namespace motobalance::robot {

/// The plant options a profile runs its plant with: its motor, friction and power chain.
PlantOptions plant_options(const RobotProfile& p);

/// The thresholds of a run (docs/contract.md, "Verdict"), radians.
/// - `fall_angle`: the robot has fallen when |θ| reaches it (12°: the kit's example switches the
///   motor off beyond 12° of lean); the run stops there.
/// - `settle_window` (s): the last part of the horizon that decides the outcome of a run that
///   did not fall: its last round(settle_window / ts) samples (at least 1, at most the run); the
///   state is checked at the end of every RK4 step inside it (the window's "samples").
/// - `settled_angle`, `settled_rate`: the run is balanced when it never fell and |θ| <
///   settled_angle (0.1°) and |θ̇| < settled_rate (1°/s) at every sample of the window, not only
///   at the last instant.
/// - `upright_angle`: the near-upright band (1°) of a limit cycle: a run that never fell, kept
///   |θ| < upright_angle over the whole window but did not settle (the chatter of a coarse
///   encoder, a limit cycle, or a convergence slower than the window).
/// - `record_trajectory`: keep the samples (for figures).
/// - `push_time`, `push_rate`: a push on the running loop. At the first sample instant t_k >=
///   push_time (after the controller's sample there), an impulse on the body changes θ̇ by
///   push_rate (rad/s) while the wheel keeps its speed in space, so ω (relative to the body)
///   changes by −push_rate. A negative push_time (the default) means no push.
/// - `stop_unbalanced`: simulate_robot stops the run as soon as a sample of the settle window
///   leaves the settled thresholds (it can no longer be balanced); its outcome is then `drifting`
///   (stopped before the horizon), not which of limit_cycle or drifting it would have been. For
///   searches that only ask "balanced or not".
/// - `stop_off_upright`: likewise, as soon as a sample of the settle window leaves the upright
///   band (|θ| >= upright_angle: it can no longer stay up, see stays_up); its outcome is then
///   `drifting`. For searches that ask "does it stay up" (the region of attraction).
struct RobotRunOptions {
  double fall_angle = 12.0 * 0.017453292519943295;
  double settle_window = 2.0;
  double settled_angle = 0.1 * 0.017453292519943295;
  double settled_rate = 1.0 * 0.017453292519943295;
  double upright_angle = 1.0 * 0.017453292519943295;
  bool record_trajectory = false;
  double push_time = -1.0;
  double push_rate = 0.0;
  bool stop_unbalanced = false;
  bool stop_off_upright = false;
};

/// Throws InvalidArgument naming the option when a threshold or the settle window is not finite
/// and positive, or upright_angle is below settled_angle or not below fall_angle.
void validate(const RobotRunOptions& options);

/// How a run ended (docs/contract.md, "Verdict": the outcome of `from_2deg`).
/// The outcome is decided over the settle window (RobotRunOptions), in this order: fell,
/// balanced, limit_cycle, drifting. A run its driver stopped before the horizon is drifting.
enum class RobotOutcome {
  kBalanced,    ///< never fell, settled at every sample of the window (the contract's "recovers")
  kFell,        ///< |θ| reached fall_angle
  kDrifting,    ///< stayed up but left the near-upright band within the window
  kLimitCycle,  ///< stayed up and in the near-upright band over the window, but not settled
};
/// The robot stays up: it never fell and kept within the upright band over the settle window,
/// settled (`balanced`) or not (`limit_cycle`). What the region of attraction, the Monte Carlo's
/// up fraction and the verdict's push tolerance count as a recovery: a robot that chatters on its
/// encoder's quantum near upright has not fallen.
inline bool stays_up(RobotOutcome o) {
  return o == RobotOutcome::kBalanced || o == RobotOutcome::kLimitCycle;
}

/// "balanced", "fell", "drifting" or "limit_cycle".
const char* to_string(RobotOutcome o);

/// The outcome of a run (the rule of RobotOutcome): `fell`, `finished` (it reached the horizon)
/// and the window's amplitude, max |θ| and max |θ̇| over the settle window. Shared by
/// RobotSimulator and RobotBatch so that they decide alike.
RobotOutcome outcome_of(bool fell, bool finished, double window_theta, double window_rate,
                        const RobotRunOptions& options);

/// The index of the first sample of the settle window of a run of `samples` samples of period ts:
/// samples − clamp(round(settle_window / ts), 1, samples). A sample k is in the window when k >=
/// it: the RK4 steps of [t_k, t_(k+1)] count (with k = 0, also the initial state).
long settle_window_first(long samples, double ts, const RobotRunOptions& options);

/// The summary a verdict needs, SI units, radians.
/// - `fell_at`: the time |θ| reached fall_angle (linear interpolation within the RK4 step).
/// - `max_abs_theta`, `peak_wheel_speed`: max |θ| and |ω| over the RK4 steps' ends.
/// - `peak_voltage`, `rms_voltage`: max |u| and sqrt(∫u² dt / duration) of the voltage commanded
///   to the motor after the actuator (clipped, quantized: with a power chain the duty times the
///   nominal rail, before the rail's sag and the driver's current limit); piecewise constant, so
///   the integral is exact.
/// - `saturated_fraction`: the fraction of the time the applied voltage was at the actuator's
///   limit (RobotProfile::v_limit()).
/// - `window_max_theta`, `window_max_theta_dot`: the amplitude over the settle window, max |θ|
///   and max |θ̇| at its samples (|θ| capped at fall_angle, as max_abs_theta).
/// - `duration`: the simulated time (the horizon, or fell_at).
/// - `final_state`: the state at the end.
struct RobotSummary {
  RobotOutcome outcome = RobotOutcome::kDrifting;
  std::optional<double> fell_at;
  double max_abs_theta = 0.0;
  double peak_voltage = 0.0;
  double rms_voltage = 0.0;
  double saturated_fraction = 0.0;
  double peak_wheel_speed = 0.0;
  double window_max_theta = 0.0;
  double window_max_theta_dot = 0.0;
  double duration = 0.0;
  RobotState final_state{};
};

/// The samples of a run: at t_k, the true state, what the controller measured (y = [θ, θ̇, ω] as
/// sensed) and the command it returned (applied from t_k + delay, after the actuator).
struct RobotTrajectory {
  std::vector<double> t, theta, theta_dot, omega;
  std::vector<double> measured_theta, measured_theta_dot, measured_omega;
  std::vector<double> command;  ///< V, the command as the motor receives it (clipped, quantized)
};

/// A run: its summary and, when asked for, its samples.
struct RobotRun {
  RobotSummary summary;
  std::optional<RobotTrajectory> trajectory;
};

/// One run of the simulated robot, advanced sample by sample by a driver (simulate_robot):
/// `measure` gives the controller's input at t_k, `advance` applies its output and integrates to
/// t_(k+1). No allocation after construction (except the trajectory, reserved up front).
class RobotSimulator {
 public:
  /// x0 = [θ, θ̇, ω] at t = 0 (φ = 0), `horizon` in seconds (rounded to whole samples, at least 1),
  /// `seed` keys the run's noise. Throws InvalidArgument for a bad profile, horizon or options, a
  /// non-finite x0, or |θ_0| >= fall_angle.
  RobotSimulator(const plant::Motorcycle& m, const RobotProfile& profile, const Eigen::Vector3d& x0,
                 double horizon, std::uint64_t seed, const RobotRunOptions& options = {});

  /// The number of samples of the run.
  long samples() const { return samples_; }
  /// The sample index k of the next measure/advance.
  long sample() const { return k_; }
  /// The controller's input at t_k: y = [θ, θ̇, ω] (exact or as sensed). Call once per sample.
  void measure(double y[3]);
  /// Applies the controller's output u (V) through the actuator and integrates to t_(k+1).
  /// Returns false when the robot fell (the run is over) or the horizon is reached.
  bool advance(double u);
  /// The run's result (after the last advance).
  RobotRun finish();

  /// True when a step of the settle window so far left the settled thresholds: the run cannot
  /// end balanced.
  bool unbalanced() const { return window_theta_ >= o_.settled_angle || window_rate_ >= o_.settled_rate; }
  /// True when a step of the settle window so far left the upright band: the run cannot stay up.
  bool off_upright() const { return window_theta_ >= o_.upright_angle; }

  const RobotState& state() const { return x_; }
  double time() const { return t_; }

 private:
  double actuate(double u) const;
  void integrate(double t_end, double u);  // to t_end at voltage u, refreshing the IMU on the way
  bool step_to(double t_end, double u);    // one RK4 step; false when the robot fell
  void refresh_imu();

  RobotPlant plant_;
  RobotProfile p_;
  RobotRunOptions o_;
  RobotNoise noise_;
  RobotNoise jitter_;  // the delays' own stream (RobotProfile::computation_jitter)
  RobotState x_;
  DriverState driver_;
  long samples_ = 0, k_ = 0;
  double t_ = 0.0, h_max_ = 0.0, v_limit_ = 0.0;
  double u_prev_ = 0.0;
  bool fell_ = false, pushed_ = false;
  std::optional<double> fell_at_;
  // sensors
  double tilt_res_ = 0, rate_res_ = 0, tilt_sigma_ = 0, rate_sigma_ = 0, tilt_bias_ = 0, rate_bias_ = 0;
  double imu_theta_ = 0, imu_rate_ = 0;
  long imu_j_ = 0;
  double counts_per_rad_ = 0;
  long long prev_count_ = 0;
  double y_[3] = {0, 0, 0};
  // statistics
  double max_theta_ = 0, max_omega_ = 0, peak_u_ = 0, u2_integral_ = 0, saturated_time_ = 0;
  long window_first_ = 0;  // the first sample of the settle window
  double window_theta_ = 0, window_rate_ = 0;
  std::optional<RobotTrajectory> traj_;
};

/// Runs `controller` on the simulated robot for `horizon` seconds from x0 = [θ, θ̇, ω]:
/// controller.reset(x̂_0) with x̂_0 = [θ_0, 0, 0] (docs/contract.md: observer-based designs start from
/// it; state feedback ignores it), then every sample u = controller.step(y) with y the measured
/// [θ, θ̇, ω] (a controller on the tilt alone reads y[0]), u the plant input in volts, already
/// saturated by the controller (u = sat(−v)); the actuator clips again at its own limit.
///
/// `Controller` needs `void reset(const T*)` and `T step(const T*)` (the embedded layer's
/// classes); T is the controller's scalar, float on the robot. The plant runs in double.
/// Throws as RobotSimulator.
template <class T = float, class Controller>
RobotRun simulate_robot(const plant::Motorcycle& m, const RobotProfile& profile, Controller& controller,
                        const Eigen::Vector3d& x0, double horizon, std::uint64_t seed,
                        const RobotRunOptions& options = {}) {
  RobotSimulator sim(m, profile, x0, horizon, seed, options);
  const T x0_estimate[3] = {static_cast<T>(x0(0)), T(0), T(0)};
  controller.reset(x0_estimate);
  double yd[3];
  T y[3];
  for (;;) {
    sim.measure(yd);
    y[0] = static_cast<T>(yd[0]);
    y[1] = static_cast<T>(yd[1]);
    y[2] = static_cast<T>(yd[2]);
    const T u = controller.step(y);
    if (!sim.advance(static_cast<double>(u))) break;
    if (options.stop_unbalanced && sim.unbalanced()) break;
    if (options.stop_off_upright && sim.off_upright()) break;
  }
  return sim.finish();
}

}  // namespace motobalance::robot
