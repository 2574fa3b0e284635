// The scenario sets of a robot file and the provenance of every hardware number
// (docs/robot-files.md, "Scenarios and sources").
#include "motobalance/plant/robot_scenarios.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/error.hpp"

namespace motobalance::plant {

std::vector<ScenarioSet> kit_scenario_sets() {
  // Each range is the one docs/robot-files.md gives with the key's default.
  return {
      {"encoder_cpr", {12, 48}},                // x1 or x4 decoding of 12 pulses per revolution
      {"imu_output_age", {0.0, 0.009}},         // from fresh to almost one output period old
      {"computation_delay", {0.0024, 0.0038}},  // the bus at 100 kHz: its estimate and the longest tick
      {"computation_jitter", {0.0, 0.0016}},    // none, and the 100 kHz bus's spread
      {"coulomb_friction", {0.0, 0.001, 0.003}},
  };
}

const HardwareKey* find_hardware_key(std::string_view key) {
  for (const HardwareKey& k : hardware_keys())
    if (key == k.key) return &k;
  return nullptr;
}

std::vector<Scenario> expand_scenarios(const RobotHardware& nominal, const std::vector<ScenarioSet>& sets) {
  std::vector<Scenario> out;
  for (const ScenarioSet& set : sets) {
    const HardwareKey* k = find_hardware_key(set.key);
    if (k == nullptr) {
      throw InvalidArgument(
          fmt::format("[scenarios] {}: not a key of [sensors], [actuator], [power] or [timing]", set.key));
    }
    if (set.values.empty()) {
      throw InvalidArgument(
          fmt::format("[scenarios] {}: the set is empty; give at least one value", set.key));
    }
    for (size_t i = 0; i < set.values.size(); ++i) {
      const double v = set.values[i];
      if (const char* why = rule_violation(k->rule, v)) {
        throw InvalidArgument(fmt::format("[scenarios] {}[{}] is {}: it must be {} ({}, {})", set.key, i, v,
                                          why, k->description, k->unit));
      }
      Scenario s;
      s.key = set.key;
      s.value = v;
      s.name = fmt::format("{} = {:g}", set.key, v);
      s.hardware = nominal;
      *k->field(s.hardware) = v;
      try {
        validate(s.hardware);
      } catch (const InvalidArgument& e) {
        throw InvalidArgument(fmt::format("[scenarios] {}[{}] = {:g} with the file's other values: {}",
                                          set.key, i, v, e.what()));
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

const std::vector<std::string>& provenance_kinds() {
  static const std::vector<std::string> kinds{"measured", "datasheet",  "specification", "thesis",
                                              "firmware", "assumption", "prior"};
  return kinds;
}

Provenance default_provenance(std::string_view key) {
  static const std::map<std::string, Provenance, std::less<>> table{
      {"tilt_resolution_deg", {"datasheet", "BNO055 data sheet Table 3-29: 1° = 16 LSB"}},
      {"tilt_noise_deg", {"assumption", "the data sheet gives no noise figure for the fused angle"}},
      {"tilt_bias_deg", {"assumption", "mounting and calibration offset, no source"}},
      {"rate_resolution_dps", {"datasheet", "BNO055 data sheet Table 3-22: 1 dps = 16 LSB"}},
      {"rate_noise_density_dps", {"datasheet", "BNO055 data sheet Table 0-2 (the BMI055's gyroscope)"}},
      {"rate_bandwidth_hz", {"datasheet", "BNO055 data sheet Table 3-7: 32 Hz in the fusion modes"}},
      {"rate_bias_dps", {"datasheet", "BNO055 data sheet Table 0-2: ±1 °/s as ±3σ (pessimistic)"}},
      {"imu_period", {"datasheet", "BNO055 data sheet Table 3-14: fusion output at 100 Hz"}},
      {"imu_output_age",
       {"assumption", "the IMU runs on its own clock: half an output period on average; set [0, 9 ms]"}},
      {"encoder_cpr",
       {"assumption", "12 pulses per revolution decoded x4; no figure for the TRK-370CA; set {12, 48}"}},
      {"duty_steps", {"specification", "ArduinoMotorCarrier setDuty takes whole percent"}},
      {"viscous_friction", {"assumption", "not measured; off"}},
      {"coulomb_friction", {"assumption", "not measured; set {0, 1, 3} mN m"}},
      {"coulomb_smoothing", {"assumption", "numerical smoothing of the sign, no stiction"}},
      {"cell_voltage", {"thesis", "§1.3.6: one Samsung INR18650-25R, 3.6 V nominal"}},
      {"cell_resistance",
       {"assumption", "Samsung gives <= 18 mOhm at 1 kHz AC; with holder and wiring 0.02-0.15 Ohm"}},
      {"cell_max_current", {"thesis", "§1.3.6: the INR18650-25R's 20 A"}},
      {"rail_voltage", {"specification", "Arduino ABX00041 (Nano Motor Carrier): 12 V motor supply"}},
      {"boost_efficiency", {"assumption", "no figure published; 0.75-0.92"}},
      {"boost_input_current_limit", {"assumption", "the converter's part is not published; 2-8 A"}},
      {"driver_current_limit",
       {"assumption", "Arduino ABX00041 gives 0.5 A in one table and 1 A in another; set {0.5, 1}"}},
      {"driver_retry_time", {"assumption", "shutdown mode only; 0.1-10 ms"}},
      {"ts", {"firmware", "the firmware's loop runs at 100 Hz"}},
      {"computation_delay",
       {"assumption",
        "estimated from the I2C bit times at 400 kHz and the step's instruction count; set "
        "{2.4, 3.8} ms (100 kHz bus)"}},
      {"computation_jitter", {"assumption", "a quarter of the 100 kHz bus's 1.6 ms spread; set {0, 1.6} ms"}},
  };
  const auto it = table.find(key);
  if (it == table.end()) throw InvalidArgument(fmt::format("no provenance for the hardware key '{}'", key));
  return it->second;
}

}  // namespace motobalance::plant
