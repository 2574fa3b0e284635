// The robot's identification telemetry as the host reads it: a capture of the firmware's serial
// output in the identification format (docs/firmware.md "Identification telemetry"), its lines
// checked, counted and converted to the model's units.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace motobalance::plant {

/// The plan of an identification experiment, from its scales line (docs/firmware.md "Identification
/// experiments"): the integers as the firmware printed them, each 0 when the capture's experiment
/// does not have that key.
struct TelemetryPlan {
  // wheel: voltage steps (+V, -V, +V/2, 0, each step_ms), a PRBS (±prbs_mv, a bit every
  // prbs_bit_ms, for prbs_ms), then 0 V for coast_ms
  std::int64_t step_mv = 0, step_ms = 0, prbs_mv = 0, prbs_bit_ms = 0, prbs_ms = 0, coast_ms = 0;
  // release: ends at the lean catch_mdeg (millidegrees) or after max_ms
  std::int64_t catch_mdeg = 0, max_ms = 0;
  // balance: a PRBS of ±excitation_mv, a bit every bit_ms, added to the command for length_ms
  std::int64_t excitation_mv = 0, bit_ms = 0, length_ms = 0;
};

/// The scales of a capture, from its first line ("# motobalance-telemetry raw 1 ts_us=... ..."):
/// how the firmware was configured when it streamed it.
struct TelemetryScales {
  std::int64_t ts_us = 0;     ///< the control period, µs
  int lsb_per_deg = 0;        ///< BNO055 LSB per degree and per °/s (16)
  int tilt_euler = 0;         ///< which Euler word is the lean (0 heading, 1 roll, 2 pitch)
  int tilt_sign = 0;          ///< ±1: θ = tilt_sign · tilt_lsb / lsb_per_deg °
  int rate_gyro = 0;          ///< which gyro word is the lean rate (0 X, 1 Y, 2 Z)
  int rate_sign = 0;          ///< ±1: θ̇ = rate_sign · rate_lsb / lsb_per_deg °/s
  double encoder_cpr = 0;     ///< encoder counts per wheel revolution (cpr_milli / 1000)
  int encoder_sign = 0;       ///< ±1: φ = encoder_sign · count · 2π / cpr
  int motor_sign = 0;         ///< ±1: V_m = motor_sign · duty · rail / 100
  double rail_v = 0;          ///< V, the motor rail a duty of 100 % applies (rail_mv / 1000)
  int battery_lsb_per_v = 0;  ///< battery_raw per volt (236)
  /// The experiment the capture is a log of: "wheel", "release", "balance", or "none" (a plain
  /// capture: no experiment key, or experiment=none).
  std::string experiment = "none";
  TelemetryPlan plan;  ///< that experiment's numbers (all 0 for "none")
};

/// One control tick of a capture: the raw columns and the same in SI units.
struct TelemetrySample {
  std::size_t line = 0;   ///< 1-based line of the capture
  std::int64_t t_us = 0;  ///< µs since the board started, unwrapped (the board's t_us wraps at 2^32)
  int tilt_lsb = 0, rate_lsb = 0;
  std::int32_t count = 0;
  int duty = 0;          ///< what M3.setDuty() got, percent
  int battery_raw = -1;  ///< -1: no reading yet
  /// The supervisor's state (0 waiting for the IMU, 1 disarmed, 2 running, 3 tripped, 4 experiment
  /// finished) and trip reason (0 none ... 8 carrier reads, 9 the frame moved) codes.
  int state = 0, reason = 0;
  std::uint32_t drops = 0;  ///< the board's count of dropped lines so far
  double t = 0;             ///< s, t_us / 10^6
  double theta = 0;         ///< rad, the measured lean
  double theta_dot = 0;     ///< rad/s, the measured lean rate
  double phi = 0;           ///< rad, the wheel's angle relative to the body from the count
  double u = 0;             ///< V, the motor voltage the duty applies (model sign)
  double battery_v = 0;     ///< V, the cell's reading; NaN when there is none yet
};

/// A stretch of the capture where lines are missing: the time between two consecutive samples is
/// more than 1.5 control periods.
struct TelemetryGap {
  std::size_t line = 0;      ///< the line of the sample after the gap
  double t = 0;              ///< s, that sample's time
  std::int64_t missing = 0;  ///< round(Δt / Ts) − 1 lines missing before it
  std::int64_t dropped = 0;  ///< how many of them the board counted as dropped (its drops column)
};

/// A capture read and checked.
struct TelemetryCapture {
  std::string name;  ///< how messages name it (the file)
  TelemetryScales scales;
  std::vector<TelemetrySample> samples;
  std::vector<TelemetryGap> gaps;
  /// Lines skipped because they are not a whole sample (wrong number of columns, not an integer,
  /// a value out of its column's range, the last line without its newline): their line numbers.
  std::vector<std::size_t> garbled;
  std::size_t garbled_between = 0;  ///< of those, the ones between the first and the last sample
  std::size_t before_header = 0;    ///< lines before the capture's first line (skipped)
  double duration = 0;              ///< s, last sample's t − first's
  std::int64_t missing_lines = 0;   ///< Σ gaps' missing: ticks without a line in the capture
  std::int64_t dropped_lines = 0;   ///< the drops column's increase from the first to the last sample
  /// missing_lines − dropped_lines − garbled_between (at least 0): ticks that left no line the board
  /// counted or the host received: control ticks the board missed, or lines lost on the way.
  std::int64_t unexplained_missing = 0;
};

/// Reads a capture's text (`name` for the messages). Lines before the scales line are skipped and
/// counted; then the scales line and the column line "t_us,tilt_lsb,rate_lsb,count,duty,battery_raw,
/// state,reason,drops" must follow; then one sample per line ("\r\n" or "\n"). A garbled line is
/// skipped and counted (TelemetryCapture::garbled). An experiment's header (experiment=wheel,
/// release or balance) after a plain one starts the capture again: what came before it (the
/// board's start and the wait for the experiment) is counted in before_header. Throws ParseError,
/// naming `name`, the line and the reason, when the scales line is missing, malformed or out of
/// range (an unknown experiment, one of its plan keys missing), the column line is not that one,
/// any other header appears again (the board restarted or left the experiment), time does not
/// increase from one sample to the next (modulo 2^32, a step of at least 2^31 µs counts as a step
/// back), the drops counter decreases, or there is no sample.
TelemetryCapture read_telemetry(std::string_view text, const std::string& name);

/// read_telemetry of a file's text; ParseError naming the file when it cannot be read.
TelemetryCapture read_telemetry_file(const std::filesystem::path& path);

}  // namespace motobalance::plant
