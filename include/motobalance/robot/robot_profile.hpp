// What the simulated robot's controller sees and what its motor receives: the `ideal` profile of
// docs/contract.md ("Verdict") and the `kit` profile (sensors, actuator and timing of the real robot).
#pragma once

#include <cstdint>
#include <string>

#include "motobalance/plant/robot_hardware.hpp"

namespace motobalance::robot {

/// The timing, actuator and sensors of a simulated robot. Angles in radians inside (the sensor
/// parameters keep the robot file's units, degrees, and are converted when a run starts).
///
/// Timing: the controller samples at t_k = k ts; the command it computes from the sample is
/// applied from t_k + d_k (the previous command holds until then; the first one is 0) and held
/// until the next one (ZOH). d_k = computation_delay + computation_jitter u_k with u_k uniform in
/// [0, 1) from a stream of its own (RobotNoise keyed by the run's seed and a constant), so a
/// jitter leaves the sensor noise of a run as it was. Between breakpoints the plant is integrated by RK4 with
/// steps of at most ts / substeps (each piece between breakpoints, the delay instant and the
/// IMU's output instants, is cut into equal steps).
///
/// Actuator: the command is clipped to ±v_limit(); with `quantize_duty` it is then rounded to
/// whole duty steps of the rail voltage, u = round(duty_steps u / V_rail) V_rail / duty_steps,
/// the duty never exceeding v_limit(). With `power_chain` that voltage is d · V_rail (d the duty,
/// V_rail = power.rail_voltage, nominal) and the plant applies the chain (the rail's sag, the
/// driver's current limit: robot::RobotPlant); without it the motor gets it as it is.
///
/// Sensors: `exact_state` gives the controller y = [θ, θ̇, ω] at t_k exactly. Otherwise:
/// - the IMU refreshes its output at t = j imu_period − imu_output_age (j = 0, 1, ...; the output
///   of j = 0 is the initial state) with tilt and rate each read as value + per-run offset + white
///   noise, rounded to the resolution; the controller gets the latest output at t_k;
/// - the wheel speed is the difference of encoder counts floor(φ cpr / 2π) between t_k and
///   t_(k−1), times 2π / (cpr ts) (0 at k = 0).
/// Noise and offsets are drawn from a counter-based generator keyed by the run's seed
/// (robot::RobotNoise), so a run is a function of its seed alone.
struct RobotProfile {
  std::string name = "ideal";
  double ts = 0.01;                   ///< s, sampling period
  int substeps = 20;                  ///< RK4 steps per sample (the step is at most ts / substeps)
  double computation_delay = 0;       ///< s, in [0, ts]
  double computation_jitter = 0;      ///< s: sample k's delay is uniform in [delay, delay + jitter]
  double v_max = 12.0;                ///< V, the driver's limit (plant::RobotParameters::V_max)
  bool quantize_duty = false;         ///< apply whole duty steps of the rail voltage
  double rail_voltage = 12.0;         ///< V, limits the voltage when quantize_duty or rail_limits
  bool rail_limits = false;           ///< the largest voltage is min(v_max, rail_voltage)
  int duty_steps = 100;               ///< duty steps from 0 to the rail voltage
  bool power_chain = false;           ///< the motor gets d V_rail through `power`'s chain
  plant::PowerParameters power{};     ///< used when power_chain (rail_voltage is power.rail_voltage)
  bool motor_connected = true;        ///< false: open-circuit motor (robot::PlantOptions)
  bool clamped_frame = false;         ///< the frame held still, only the wheel turns (robot::PlantOptions)
  double viscous_friction = 0.0;      ///< N m s/rad
  double coulomb_friction = 0.0;      ///< N m
  double coulomb_smoothing = 0.1;     ///< rad/s
  bool exact_state = true;            ///< the controller sees the exact state
  plant::SensorParameters sensors{};  ///< used unless exact_state

  /// The largest voltage the actuator applies: v_max, or min(v_max, rail_voltage) when the
  /// rail limits it, or the largest duty step not above that when quantize_duty.
  double v_limit() const;
};

/// docs/contract.md, "Verdict", ideal profile: exact state at t_k, no delay, no noise, no quantization,
/// u_k held over [t_k, t_k + ts), limit ±v_max; `substeps` RK4 steps per sample.
/// Throws InvalidArgument for ts or v_max not finite and > 0, substeps < 1.
RobotProfile ideal_profile(double v_max, double ts, int substeps = 20);

/// The kit profile: `hw`'s sensors, actuator (duty steps of the rail, friction), power chain
/// ([power]: cell, boost rail, driver current limit) and computation delay and jitter (taken in
/// seconds, whatever `ts` is), at sampling period ts. Throws InvalidArgument when delay + jitter
/// exceeds ts (the loop cannot run that fast), and as plant::validate and ideal_profile.
RobotProfile kit_profile(const plant::RobotHardware& hw, double v_max, double ts, int substeps = 20);

/// Throws InvalidArgument naming the first field out of range (ranges as the robot file's keys).
void validate(const RobotProfile& p);

/// A counter-based random stream (SplitMix64, Steele, Lea & Flood, "Fast splittable pseudorandom
/// number generators", OOPSLA 2014): the n-th number is a fixed function of (key, n), so streams of
/// different keys are independent and a run's numbers do not depend on the thread it runs on.
class RobotNoise {
 public:
  explicit RobotNoise(std::uint64_t key) : state_(mix(key ^ 0x9E3779B97F4A7C15ULL)) {}
  /// The SplitMix64 finalizer: a bijective mixing of 64 bits.
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// The key of robot number `index` of a batch seeded with `seed` (for Monte Carlo).
  static std::uint64_t stream_key(std::uint64_t seed, std::uint64_t index) {
    return mix(seed + mix(index + 0x632BE59BD9B4E019ULL));
  }
  std::uint64_t next() { return mix(state_ += 0x9E3779B97F4A7C15ULL); }
  /// Uniform in (0, 1], 53 bits.
  double uniform() { return (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53; }
  /// Standard normal (Box-Muller, both values used), the same on every platform up to libm's
  /// log, sin and cos.
  double gaussian();

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace motobalance::robot
