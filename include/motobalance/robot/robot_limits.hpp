// The robot's physical limits, whatever the controller: the static limit (the stall torque against
// gravity) and the largest lean at rest from which some admissible voltage history brings the
// nonlinear robot upright (docs/contract.md, "Verdict", `limits`). The reasoning that makes the search
// below exact is in docs/robot-simulation.md, "Physical limits".
#pragma once

#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/robot_plant.hpp"

namespace motobalance::robot {

/// The static limit θ_s (rad): the lean at which the stall torque at `v_max`, T_s = K_t v_max / R_m
/// (eq. (2.11) at ω = 0), just holds gravity g B_1 sin θ (eq. (2.6) at rest): θ_s = asin(T_s / (g B_1)).
/// When T_s ≥ g B_1 the motor holds even the horizontal robot and the result is π/2.
/// Throws InvalidArgument unless v_max is finite and positive.
double static_limit(const plant::Motorcycle& m, double v_max);
/// static_limit at the robot's own V_max.
double static_limit(const plant::Motorcycle& m);
/// The static limit of `plant` at plant input v_max: the stall torque through its actuator,
/// T_s = plant.motor_torque(v_max, 0) − T_f(0) (with a power chain K_t min(v_max, R_m I_lim,
/// sqrt(R_m P_avail)) / R_m: the driver's current limit and the rail sagged to the boost converter's
/// power; T_f(0) = 0 for the smooth friction of PlantOptions), against gravity: asin(T_s / (g B_1)),
/// π/2 when T_s ≥ g B_1, 0 when T_s ≤ 0. A "shutdown" driver holds at most its limit as well.
/// Throws InvalidArgument unless v_max is finite and positive.
double static_limit(const RobotPlant& plant, double v_max);

/// How the from-rest search runs (SI units, radians).
/// - `v_max`: the voltage bound |u| ≤ v_max; 0 takes the robot's V_max.
/// - `step`: the fixed RK4 step of RobotPlant (events are then located inside a step by bisection
///   on a shortened RK4 step).
/// - `resolution`: the bisection in θ_0 stops when the bracket is this narrow (0.001°, the
///   contract's resolution).
/// - `horizon`: the longest full push simulated; a push that neither reaches θ = 0 nor turns back
///   within it counts as not recovering (it never happened on the robot files: recoveries take < 2 s).
/// - `dead_time`: the plant gets 0 V for t in [0, dead_time) before any input acts (the simulated
///   robot's start: its first command acts at t = computation_delay); 0: the input acts at once.
/// - `recovery`: from_rest_limit also runs the bang-bang recovery from the limit it found
///   (FromRestLimit::recovery); false leaves it empty. Its switch search simulates about a hundred
///   pushes, several times the bracket's own cost, which a limit per Monte Carlo robot does not need.
/// - `search_max` (rad): 0 searches the whole range below the static limit; > 0 asks only whether
///   the limit lies below search_max: from_rest_limit first pushes from min(search_max, its range's
///   top) and, when that recovers, stops there (FromRestLimit::capped), else bisects below it. A
///   question about leans up to search_max then costs one push for a robot that recovers from it.
struct LimitOptions {
  double v_max = 0.0;
  double step = 1e-4;
  double resolution = 0.001 * 0.017453292519943295;
  double horizon = 10.0;
  double dead_time = 0.0;
  bool recovery = true;
  double search_max = 0.0;
};

/// The full push u ≡ +v_max (the restoring direction for θ_0 > 0) from rest at θ_0, after
/// `dead_time` at 0 V:
/// - `reaches_upright`: θ reached 0 (at `time`, with `state` there, located to rounding);
///   otherwise θ > 0, θ̇ ≥ 0 and θ̈ ≥ 0 under the push (at `time`), after which θ never decreases
///   again, or the horizon ran out.
struct FullPush {
  bool reaches_upright = false;
  double time = 0.0;
  RobotState state{};
};
/// Throws InvalidArgument for θ_0 outside (0, π/2), bad options or a plant without motor.
FullPush full_push_from_rest(const RobotPlant& plant, double theta0, const LimitOptions& options = {});

/// The one-switch bang-bang recovery from rest at θ_0: (0 V until dead_time,) +v_max until
/// `switch_time` (from t = 0), then −v_max until θ̇ = 0 again, the switch found by bisection so that
/// this happens at θ = 0.
/// - `recovers`: such a switch exists (exactly when full_push_from_rest reaches upright);
/// - `time`: the arrival at θ = 0, θ̇ = 0; `final_state` there (θ ≈ 0 to ~1e-10 rad);
/// - `peak_wheel_speed`: max |ω| on the way (at the switch: braking slows the wheel);
/// - `hold_voltage`: the voltage that makes (0, 0, ω_f) an equilibrium, T = 0:
///   V = K_e ω_f + T_f(ω_f) R_m / K_t (T_f: the plant's wheel friction, 0 by default);
///   `holdable`: some input in [−v_max, v_max] gives the motor torque T_f(ω_f) at ω_f through the
///   plant's actuator (without a power chain: |hold_voltage| ≤ v_max), so that the robot can stay
///   upright there.
struct Recovery {
  bool recovers = false;
  double switch_time = 0.0;
  double time = 0.0;
  double peak_wheel_speed = 0.0;
  double hold_voltage = 0.0;
  bool holdable = false;
  RobotState final_state{};
};
/// Throws as full_push_from_rest.
Recovery bang_bang_recovery(const RobotPlant& plant, double theta0, const LimitOptions& options = {});

/// The from-rest limit: the largest θ_0 such that from x_0 = [θ_0, 0, 0] some input history with
/// |u| ≤ v_max reaches θ = 0, θ̇ = 0 (where V = K_e ω holds it, see Recovery::holdable).
/// - `theta0`: the largest lean found to recover (the bracket's lower end), `upper`: the
///   smallest found not to (upper − theta0 ≤ resolution); the limit lies in [theta0, upper).
/// - `recovery`: the bang-bang recovery from `theta0` (its time, wheel speed, hold voltage); not
///   run (recovers false) with LimitOptions::recovery false.
/// - `static_limit`: static_limit at v_max, an upper bound (beyond it nothing recovers from rest).
/// - `evaluations`: full pushes simulated by the bisection.
/// - `upper_bound`: the plant's driver shuts down at its limit: the full push is then not known to
///   be the best input, and what is computed is the limit of the same plant with a limiting driver
///   (no history of a shutdown driver gives more torque at the same state), an upper bound.
/// - `capped`: LimitOptions::search_max stopped the search: the push from it recovers, so the
///   limit is at least theta0 = upper = that lean (not searched further).
/// The recovering set of leans is the interval (0, limit), the full push is the best input, and
/// the recovery never leans beyond θ_0 (docs/robot-simulation.md "Physical limits"); a result
/// with `recovery.holdable` false is only an upper bound.
struct FromRestLimit {
  double theta0 = 0.0;
  double upper = 0.0;
  Recovery recovery{};
  double static_limit = 0.0;
  int evaluations = 0;
  bool upper_bound = false;
  bool capped = false;
};
/// On the plant as it is: its friction and power chain (a "shutdown" driver: see upper_bound).
/// Throws InvalidArgument for bad options or a plant without motor.
FromRestLimit from_rest_limit(const RobotPlant& plant, const LimitOptions& options = {});
/// from_rest_limit of the frictionless plant of `m`.
FromRestLimit from_rest_limit(const plant::Motorcycle& m, const LimitOptions& options = {});

}  // namespace motobalance::robot
