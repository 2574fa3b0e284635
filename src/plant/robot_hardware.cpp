// The robot's sensors, actuator, power chain and timing: the keys of the robot file's hardware
// tables, their rules and the kit's defaults (the sources of the numbers are in robot_hardware.hpp).
#include "motobalance/plant/robot_hardware.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/enum_names.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::plant {

RobotHardware kit_hardware() { return RobotHardware{}; }

namespace {

// The words of [power] driver_overcurrent: the file's choices and to_string's names.
constexpr EnumNames<DriverOvercurrent, 2> kDriverOvercurrentNames{
    {{DriverOvercurrent::kLimit, "limit"}, {DriverOvercurrent::kShutdown, "shutdown"}}};

}  // namespace

const char* to_string(DriverOvercurrent o) { return name_of(kDriverOvercurrentNames, o); }

const std::vector<HardwareKey>& hardware_keys() {
  using R = HardwareRule;
  using H = RobotHardware;
  static const std::vector<HardwareKey> keys{
      {"sensors", "tilt_resolution_deg", "deg", "quantum of the tilt reading (0: not quantized)",
       R::kNonNegative, [](H& h) { return &h.sensors.tilt_resolution_deg; }},
      {"sensors", "tilt_noise_deg", "deg", "white noise of a tilt reading (standard deviation)",
       R::kNonNegative, [](H& h) { return &h.sensors.tilt_noise_deg; }},
      {"sensors", "tilt_bias_deg", "deg", "per-run tilt offset (standard deviation)", R::kNonNegative,
       [](H& h) { return &h.sensors.tilt_bias_deg; }},
      {"sensors", "rate_resolution_dps", "deg/s", "quantum of the tilt-rate reading (0: not quantized)",
       R::kNonNegative, [](H& h) { return &h.sensors.rate_resolution_dps; }},
      {"sensors", "rate_noise_density_dps", "(deg/s)/sqrt(Hz)", "gyroscope noise density", R::kNonNegative,
       [](H& h) { return &h.sensors.rate_noise_density_dps; }},
      {"sensors", "rate_bandwidth_hz", "Hz", "gyroscope bandwidth", R::kPositive,
       [](H& h) { return &h.sensors.rate_bandwidth_hz; }},
      {"sensors", "rate_bias_dps", "deg/s", "per-run tilt-rate offset (standard deviation)", R::kNonNegative,
       [](H& h) { return &h.sensors.rate_bias_dps; }},
      {"sensors", "imu_period", "s", "the IMU's output period", R::kPositive,
       [](H& h) { return &h.sensors.imu_period; }},
      {"sensors", "imu_output_age", "s",
       "age of the IMU's latest output at t = k imu_period, below imu_period", R::kNonNegative,
       [](H& h) { return &h.sensors.imu_output_age; }},
      {"sensors", "encoder_cpr", "counts", "encoder counts per wheel revolution", R::kPositiveInteger,
       [](H& h) { return &h.sensors.encoder_cpr; }},
      {"actuator", "duty_steps", "steps", "PWM duty steps from 0 to the full rail voltage",
       R::kPositiveInteger, [](H& h) { return &h.actuator.duty_steps; }},
      {"actuator", "viscous_friction", "N m s/rad", "viscous wheel friction", R::kNonNegative,
       [](H& h) { return &h.actuator.viscous_friction; }},
      {"actuator", "coulomb_friction", "N m", "Coulomb wheel friction", R::kNonNegative,
       [](H& h) { return &h.actuator.coulomb_friction; }},
      {"actuator", "coulomb_smoothing", "rad/s", "wheel speed over which the Coulomb friction changes sign",
       R::kPositive, [](H& h) { return &h.actuator.coulomb_smoothing; }},
      {"power", "cell_voltage", "V", "the cell's open-circuit voltage", R::kPositive,
       [](H& h) { return &h.power.cell_voltage; }},
      {"power", "cell_resistance", "ohm", "the cell's internal resistance (with its wiring)", R::kNonNegative,
       [](H& h) { return &h.power.cell_resistance; }},
      {"power", "cell_max_current", "A", "the largest current the cell may deliver", R::kPositive,
       [](H& h) { return &h.power.cell_max_current; }},
      {"power", "rail_voltage", "V", "the motor rail the boost converter regulates", R::kPositive,
       [](H& h) { return &h.power.rail_voltage; }},
      {"power", "boost_efficiency", "1", "the boost converter's output over input power, in (0, 1]",
       R::kFraction, [](H& h) { return &h.power.boost_efficiency; }},
      {"power", "boost_input_current_limit", "A", "the boost converter's input current limit", R::kPositive,
       [](H& h) { return &h.power.boost_input_current_limit; }},
      {"power", "driver_current_limit", "A", "the motor driver's current limit", R::kPositive,
       [](H& h) { return &h.power.driver_current_limit; }},
      {"power", "driver_retry_time", "s", "driver_overcurrent = \"shutdown\": time off before a retry",
       R::kPositive, [](H& h) { return &h.power.driver_retry_time; }},
      {"timing", "ts", "s", "sampling period the computation delay refers to", R::kPositive,
       [](H& h) { return &h.timing.ts; }},
      {"timing", "computation_delay", "s", "from the sample instant to the new command, in [0, ts]",
       R::kNonNegative, [](H& h) { return &h.timing.computation_delay; }},
      {"timing", "computation_jitter", "s",
       "spread of the delay: each sample's is uniform in [delay, delay + jitter]", R::kNonNegative,
       [](H& h) { return &h.timing.computation_jitter; }},
  };
  return keys;
}

const std::vector<HardwareChoiceKey>& hardware_choice_keys() {
  static const std::vector<HardwareChoiceKey> keys{
      {"power", "driver_overcurrent",
       "what the motor driver does at its current limit: \"limit\" (regulates the current at it) or "
       "\"shutdown\" (turns the bridge off and retries after driver_retry_time)",
       words_of(kDriverOvercurrentNames),
       [](const RobotHardware& h) { return index_of(kDriverOvercurrentNames, h.power.driver_overcurrent); },
       [](RobotHardware& h, std::size_t i) {
         h.power.driver_overcurrent = kDriverOvercurrentNames.at(i).value;
       }},
  };
  return keys;
}

const std::vector<RemovedHardwareKey>& removed_hardware_keys() {
  static const std::vector<RemovedHardwareKey> keys{
      {"actuator", "battery_voltage",
       "the motor no longer runs from the battery: the kit's one Li-ion cell feeds the Motor Carrier's boost "
       "converter, whose 12 V rail drives the H-bridge, and the duty is a fraction of that rail. Set "
       "[power] rail_voltage (the motor rail, 12 V by default) and [power] cell_voltage (the cell's "
       "open-circuit voltage, 3.6 V by default) instead (docs/robot-files.md, [power])"},
  };
  return keys;
}

const char* rule_violation(HardwareRule rule, double v) {
  switch (rule) {
    case HardwareRule::kPositive:
      if (!std::isfinite(v) || !(v > 0)) return "finite and positive";
      break;
    case HardwareRule::kNonNegative:
      if (!std::isfinite(v) || !(v >= 0)) return "finite and not negative";
      break;
    case HardwareRule::kPositiveInteger:
      if (!std::isfinite(v) || !(v >= 1) || v != std::floor(v) || v > 1e9)
        return "a whole number in [1, 1e9]";
      break;
    case HardwareRule::kFraction:
      if (!std::isfinite(v) || !(v > 0) || !(v <= 1)) return "in (0, 1]";
      break;
  }
  return nullptr;
}

void validate(const RobotHardware& hw_in) {
  RobotHardware hw = hw_in;  // the key table hands out mutable pointers
  for (const auto& k : hardware_keys()) {
    const double v = *k.field(hw);
    const char* why = rule_violation(k.rule, v);
    if (why != nullptr) {
      throw InvalidArgument(fmt::format("[{}] {} is {}: it must be {} ({}, {})", k.table, k.key, v, why,
                                        k.description, k.unit));
    }
  }
  for (const auto& k : hardware_choice_keys()) {
    if (k.get(hw) >= k.choices.size()) {
      throw InvalidArgument(fmt::format("[{}] {} has no valid value ({})", k.table, k.key, k.description));
    }
  }
  if (!(hw.sensors.imu_output_age < hw.sensors.imu_period)) {
    throw InvalidArgument(fmt::format("[sensors] imu_output_age is {} s: it must be below imu_period ({} s)",
                                      hw.sensors.imu_output_age, hw.sensors.imu_period));
  }
  if (!(hw.timing.computation_delay <= hw.timing.ts)) {
    throw InvalidArgument(
        fmt::format("[timing] computation_delay is {} s: it must lie in [0, ts] = [0, {}] s",
                    hw.timing.computation_delay, hw.timing.ts));
  }
  if (!(hw.timing.computation_delay + hw.timing.computation_jitter <= hw.timing.ts)) {
    throw InvalidArgument(fmt::format(
        "[timing] computation_jitter is {} s: computation_delay + computation_jitter = {} s must not exceed "
        "ts = {} s",
        hw.timing.computation_jitter, hw.timing.computation_delay + hw.timing.computation_jitter,
        hw.timing.ts));
  }
}

}  // namespace motobalance::plant
