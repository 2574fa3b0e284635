// Simulated identification experiments: the robot of any robot file runs the firmware's experiment
// schedule (embedded::ExperimentSchedule) on the simulated robot, and the capture comes out as the
// firmware's raw identification telemetry (docs/firmware.md, "Identification telemetry").
#pragma once

#include <cstdint>
#include <string>

#include "motobalance/embedded/experiment.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/robot_controller.hpp"
#include "motobalance/robot/robot_profile.hpp"

namespace motobalance::robot {

/// The supervisor state of a line once an experiment has ended normally (the motor off): the
/// firmware's RunState 4, "finished".
inline constexpr int kExperimentFinishedState = 4;
/// battery_raw per volt of the Motor Carrier's battery reading (docs/firmware.md).
inline constexpr int kBatteryLsbPerVolt = 236;

/// What an experiment log is made of.
/// - `kind`, `plan`: the experiment and its numbers. The header gives the plan in integers (mV,
///   ms, millidegrees, round(value · 1000)); the run uses the plan those integers describe
///   (experiment_plan_of), so the log's header says exactly what ran.
/// - `seed`: keys the run's sensor noise and jitter (robot::RobotNoise).
/// - `theta0` (rad): release: the lean the robot is held at until tick 0 (the IMU's output before
///   the release is of that lean at rest); balance: the lean at tick 0, at rest; wheel: unused
///   (the frame is held upright, θ = 0).
/// - `start_us`: the board's micros() at tick 0 (lines are at start_us + k ts_us).
/// - `soft_start` (s): balance: the firmware's soft start, the voltage limit ramping from 0 at
///   tick 0 to v_max over this time (the firmware's SafetyConfig::ramp_us, 0.1 s); 0: none.
struct ExperimentLogOptions {
  embedded::ExperimentKind kind = embedded::ExperimentKind::kWheel;
  embedded::ExperimentPlan plan{};
  std::uint64_t seed = 1;
  double theta0 = 0.0;
  std::int64_t start_us = 1000000;
  double soft_start = 0.1;
};

/// A simulated experiment's capture.
/// - `text`: the capture (the scales line with the experiment's keys, the column line, one line
///   per tick from tick 0 to the tick that ends it, that one included).
/// - `ticks`: the number of sample lines.
/// - `end`: how it ended: "finished" (the schedule's end, or a release's catch: state 4),
///   "fell" (a balance whose measured lean reached the lean limit: state 3, reason 1), "time" (a release
///   that reached its time limit before the catch: state 4 too).
struct ExperimentLog {
  std::string text;
  long ticks = 0;
  std::string end;
};

/// The plan the header's integers describe: each number of `plan` rounded to mV, ms or
/// millidegrees and converted back (what a host rebuilds from the header).
embedded::ExperimentPlan experiment_plan_of(const embedded::ExperimentPlan& plan);

/// The scales line of an experiment capture (without its newline): the firmware's keys for
/// `profile` (ts_us, lsb_per_deg = 16, every sign +1, cpr_milli, rail_mv, battery_lsb_per_v) then
/// `experiment=<kind>` and the kind's plan keys (wheel: step_mv step_ms prbs_mv prbs_bit_ms
/// prbs_ms coast_ms; release: catch_mdeg max_ms; balance: excitation_mv bit_ms length_ms).
std::string experiment_scales_line(const RobotProfile& profile, embedded::ExperimentKind kind,
                                   const embedded::ExperimentPlan& plan);

/// Simulates experiment `o.kind` on robot `m` under `profile` (the kit profile of a robot file:
/// robot::kit_profile) and returns the capture as the firmware streams it.
///
/// Every tick k (t_k = k ts) the sensors are read as RobotSimulator reads them; the line holds
/// t_us = start_us + k ts_us, tilt_lsb = round(16 θ_measured / 1°) and rate_lsb likewise (whole
/// LSBs: the profile quantizes to 1/16° and 1/16 °/s), count = floor(φ cpr / 2π) (the encoder's
/// cumulative count), duty = the whole percent of the rail applied from t_k + d_k,
/// battery_raw = round(236 V_cell) (the cell's open-circuit voltage, power.cell_voltage), state
/// 2, reason 0, drops 0. The duty is round(100 v / V_rail) of v = clamp(c, ±limit) (the
/// actuator's rounding, robot::RobotProfile), with c:
/// - wheel: the schedule's command at tick k, the frame clamped (PlantOptions::clamped_frame);
/// - release: 0 V (the motor short-circuited) from the lean θ0 at rest;
/// - balance: `controller`'s command from the measured [θ, θ̇, ω] plus the schedule's excitation,
///   the limit min(v_limit, v_max k ts / soft_start) during the soft start; the controller is
///   reset with [θ0, 0, 0] at tick 0 and told the voltage applied (RobotController::applied).
/// The experiment ends at tick schedule.ticks() (wheel, balance), at the first tick whose measured
/// |θ| reaches the catch angle or at the time limit (release): that tick's line has duty 0 and
/// state 4 and is the last. A balance whose measured |θ| reaches the firmware's lean limit (12°)
/// ends at that tick with a line of duty 0, state 3, reason 1 ("lean").
///
/// Throws InvalidArgument when the profile does not describe the firmware's words: exact_state,
/// no quantize_duty or duty_steps != 100, tilt or rate resolution not 1/16 (° or °/s), an encoder
/// cpr that is not a whole number of millicounts; for kind kNone, a balance without a controller,
/// a non-finite theta0 or one the firmware would not arm at (|θ0| >= 5°), a negative or non-finite
/// soft_start; as RobotSimulator otherwise.
ExperimentLog simulate_experiment(const plant::Motorcycle& m, const RobotProfile& profile,
                                  const ExperimentLogOptions& o, const RobotController* controller = nullptr);

}  // namespace motobalance::robot
