// The firmware's settings that are not gains: the safety limits, the sensor conventions (which IMU
// axis is the lean, the signs, the encoder's counts per revolution) and what the exported gains
// header says about its controller. Board-independent, C++11, no heap.
#ifndef MOTOBALANCE_BALANCE_CORE_CONFIG_H
#define MOTOBALANCE_BALANCE_CORE_CONFIG_H

#include <stdint.h>

namespace motobalance {
namespace firmware {

/// The default low-battery cutoff of the kit's one Li-ion cell under load, V (an assumption in
/// 3.0 to 3.4 V; SafetyConfig::battery_min_v).
const float kOneCellCutoffV = 3.3f;

/// The Nano Motor Carrier's motor supply, V: its boost converter makes 12 V from the one cell
/// for the MP6522 motor drivers (Arduino's ABX00041 specification; thesis §1.3.6). A duty of
/// M3.setDuty() is a fraction of this rail, not of the battery.
const float kMotorRailV = 12.0f;

/// The Motor Carrier's battery reading: battery.getRaw() / 236 is the cell's voltage (the
/// carrier's divider as the ArduinoMotorCarrier library converts it); 10 bits, at most 4.33 V.
const int kBatteryLsbPerVolt = 236;

/// Degrees to radians (float, for the settings below).
inline float deg_to_rad(float deg) { return deg * 0.0174532925f; }

/// The safety supervisor's limits (docs/firmware.md "Safety"). The defaults are the kit's.
struct SafetyConfig {
  /// Motor off when |θ| exceeds this (rad): 12°, the kit example's limit.
  float lean_limit_rad = 0.20943951f;
  /// Arming: |θ| below arm_angle_rad and |θ̇| below arm_rate_rad_s for arm_hold_us, with the IMU
  /// calibrated and the battery good (the robot held near upright for a moment).
  float arm_angle_rad = 0.087266463f;  // 5°
  float arm_rate_rad_s = 0.17453293f;  // 10°/s
  uint32_t arm_hold_us = 500000UL;
  /// Soft start: the voltage limit ramps linearly from 0 to V_max over ramp_us after arming. Short,
  /// because the robot is let go as it arms: in the software-in-the-loop test a 0.2 s or 0.5 s ramp
  /// lets the kit fall from 3° (the unstable lean doubles in about 0.1 s), 0.1 s balances it.
  uint32_t ramp_us = 100000UL;
  /// Low battery: motor off when every reading for battery_low_us is below battery_min_v (V). A
  /// battery below it also prevents arming. The kit has ONE Li-ion cell, a Samsung INR18650-25R
  /// (thesis §1.3.6: 3.6 V nominal, 4.2 V full; the Nano Motor Carrier ABX00041 takes 4 V at most,
  /// 1S Li-ion), and battery.getRaw() / 236 cannot exceed 1023 / 236 = 4.33 V. The cutoff is an
  /// assumption: Samsung's discharge cutoff for the cell is 2.5 V, common firmware cutoffs for a
  /// Li-ion cell under load are 3.0 to 3.4 V; 3.3 V keeps a margin for the boost converter's sag.
  float battery_min_v = kOneCellCutoffV;
  uint32_t battery_low_us = 300000UL;
  /// Loop overrun: motor off when the measured period between two control steps exceeds this (µs);
  /// 0 means 1.5 sampling periods.
  uint32_t overrun_us = 0;
  /// Frozen IMU: motor off when the BNO055 returns the very same 12-byte sample (gyro and Euler,
  /// all axes) for this long (µs; 0: never). A balancing robot's gyro noise changes some word at
  /// nearly every 100 Hz read; 10 identical reads in a row mean stale data (a hung fusion core
  /// or a bus that repeats the last bytes), which the lean limit cannot see.
  uint32_t imu_stale_us = 100000UL;
  /// Failed carrier reads: motor off after this many control steps in a row without a usable
  /// encoder count (a failed or implausible read; one such step holds the previous wheel speed).
  uint32_t carrier_fail_limit = 3;
  /// The wheel experiment's frame on its stand: motor off (trip 9) when, while it runs, the
  /// measured |θ̇| exceeds still_rate_rad_s or θ moves more than still_lean_rad from its lean at
  /// arming. The stand holds the frame against the wheel's reaction torque; a frame that is not on
  /// it leans away under that torque at once, which the rate limit sees long before the 12° lean
  /// limit (FirmwareSil.WheelExperimentOffItsStandTrips measures it).
  float still_rate_rad_s = 0.17453293f;  // 10°/s, the arming rate limit
  float still_lean_rad = 0.034906585f;   // 2°
  /// The BNO055's calibration status (CALIB_STAT, 0..3 each) needed before arming.
  uint8_t min_system_calibration = 1;
  uint8_t min_gyro_calibration = 3;
};

/// How the IMU and the encoder map to the model's y = [θ, θ̇, ω] (rad, rad/s, rad/s), and the
/// motor's direction. Which BNO055 axis is the motorcycle's lean depends on how the board is
/// mounted: the defaults (Euler roll with the gyroscope's Y axis, all signs +1) are an assumption
/// to check on the robot (docs/firmware.md "Assumptions").
struct SensorConfig {
  int lean_euler_index = 1;   ///< 0 heading, 1 roll, 2 pitch (EUL_DATA order)
  int lean_sign = 1;          ///< +1 or -1
  int rate_gyro_index = 1;    ///< 0 X, 1 Y, 2 Z (GYR_DATA order)
  int rate_sign = 1;          ///< +1 or -1
  float encoder_cpr = 48.0f;  ///< encoder counts per wheel revolution (the kit's 1:1 wheel, x4 decoding)
  int encoder_sign = 1;       ///< +1 when counts increase as the wheel turns the model's positive way
  int motor_sign = 1;         ///< +1 when a positive duty is a positive model voltage
  /// V, the supply the duty is a fraction of: the carrier's 12 V boost rail (kMotorRailV).
  float motor_rail_v = kMotorRailV;
  /// rad/s, the fastest wheel speed a count difference may show; a larger step is a failed
  /// carrier read (a garbage count) and is ignored. Twice the kit motor's no-load speed at 12 V,
  /// 12 V / K_e (0.019 V·s/rad, thesis Table 2.1) = 632 rad/s. 0 disables the check.
  float encoder_max_rad_s = 1263.0f;
};

/// What the exported header (`motobalance export`) says about its controller besides the gains.
/// MOTOBALANCE_GAINS_INFO(ns) fills it from the header's namespace.
struct GainsInfo {
  float ts;                                       ///< s, the sampling period the gains were designed for
  uint32_t ts_us;                                 ///< the same in µs (the scheduler's period)
  float v_max;                                    ///< V, the largest voltage ever commanded
  int measured;                                   ///< 3: y = [θ, θ̇, ω]; 1: y = [θ]
  bool delay_aware;                               ///< the command of a step is for the next tick
  void (*start)(const float x0[3], float z0[3]);  ///< the controller's reset state from [θ0, 0, 0]
};

}  // namespace firmware
}  // namespace motobalance

/// The GainsInfo of a gains header's namespace (motobalance_gains for `motobalance export`).
#define MOTOBALANCE_GAINS_INFO(ns)                                                                       \
  ::motobalance::firmware::GainsInfo {                                                                   \
    ns::kTs, static_cast<uint32_t>(ns::kTsMicros), ns::kVMax, ns::kMeasured, ns::kDelayAware, &ns::start \
  }

#endif  // MOTOBALANCE_BALANCE_CORE_CONFIG_H
