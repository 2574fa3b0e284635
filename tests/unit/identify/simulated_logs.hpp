// Logs of the identification experiments made by the robot simulator (robot::RobotSimulator with
// the kit profile: its sensor noise, quantization, IMU age, duty steps, delay and jitter), written
// in the firmware's identification telemetry format, for the identify layer's tests.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "motobalance/embedded/experiment.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/robot/robot_sim.hpp"

namespace motobalance::identify::testing {

inline constexpr double kDeg = 0.017453292519943295;

inline std::string log_header(const plant::RobotHardware& hw) {
  return fmt::format(
      "# motobalance-telemetry raw 1 ts_us={} lsb_per_deg={} tilt_euler=1 tilt_sign=1 rate_gyro=1 "
      "rate_sign=1 "
      "cpr_milli={} encoder_sign=1 motor_sign=1 rail_mv={} battery_lsb_per_v=236\n"
      "t_us,tilt_lsb,rate_lsb,count,duty,battery_raw,state,reason,drops\n",
      std::lround(hw.timing.ts * 1e6), std::lround(1.0 / hw.sensors.tilt_resolution_deg),
      std::lround(hw.sensors.encoder_cpr * 1000), std::lround(hw.power.rail_voltage * 1000));
}

/// The log of `kind` for the robot `truth` (a [robot] file) with the run's `seed`: wheel (the frame
/// held: the simulated robot's body given an inertia a million times the kit's, so that the motor's
/// torque cannot move it: θ stays below 10⁻⁴ rad) or release from `theta0` (rad) at rest with the
/// motor at 0 V, ended at the first sample whose measured lean reaches 10°.
inline std::string simulated_log(const plant::RobotSource& truth, embedded::ExperimentKind kind,
                                 std::uint64_t seed, double theta0 = 1.0 * kDeg) {
  plant::RobotParameters p = *truth.robot;
  const bool wheel = kind == embedded::ExperimentKind::kWheel;
  if (wheel) p.I_r_B = 3e3;  // the frame held on its stand
  const plant::Motorcycle m(p);
  const plant::RobotHardware& hw = truth.hardware;
  const double ts = hw.timing.ts;
  const robot::RobotProfile profile = robot::kit_profile(hw, p.V_max, ts);
  embedded::ExperimentSchedule schedule(kind, embedded::ExperimentPlan{}, static_cast<float>(ts));
  robot::RobotRunOptions run;
  run.fall_angle = 80 * kDeg;
  robot::RobotSimulator sim(m, profile, Eigen::Vector3d(wheel ? 0.0 : theta0, 0.0, 0.0),
                            static_cast<double>(schedule.ticks()) * ts + ts, seed, run);
  const double counts_per_rad = hw.sensors.encoder_cpr / (2.0 * 3.141592653589793);
  const double lsb = 1.0 / hw.sensors.tilt_resolution_deg;
  std::string text = log_header(hw);
  long long count = 0;
  for (std::uint32_t k = 0; k < schedule.ticks(); ++k) {
    double y[3];
    sim.measure(y);
    count += std::llround(y[2] * ts * counts_per_rad);
    const double u = schedule.command(k);
    const long duty = std::lround(100.0 * u / hw.power.rail_voltage);
    const long tilt = std::lround(y[0] / kDeg * lsb);
    text +=
        fmt::format("{},{},{},{},{},873,2,0,0\n", 1000000 + std::lround(static_cast<double>(k) * ts * 1e6),
                    tilt, std::lround(y[1] / kDeg * lsb), count, duty);
    if (!wheel && std::abs(static_cast<double>(tilt) / lsb) >= 10.0) break;
    if (!sim.advance(static_cast<double>(duty) * hw.power.rail_voltage / 100.0)) break;
  }
  return text;
}

/// A robot unlike the kit: each Table 2.1 parameter (masses, lengths, inertias, motor constants)
/// the kit's times a factor uniform in [0.8, 1.2], Coulomb friction uniform in [0, 3] mN m and the
/// driver's current limit in [0.5, 1] A; the rest the kit's.
inline plant::RobotSource random_robot(std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> f(0.8, 1.2);
  plant::RobotSource r = plant::builtin_robot();
  plant::RobotParameters& p = *r.robot;
  for (double* v : {&p.m_r, &p.m_w, &p.l_AB, &p.l_AC, &p.I_r_B, &p.I_w_C, &p.K_e, &p.K_t, &p.R_m})
    *v *= f(gen);
  r.hardware.actuator.coulomb_friction = std::uniform_real_distribution<double>(0.0, 3e-3)(gen);
  r.hardware.power.driver_current_limit = std::uniform_real_distribution<double>(0.5, 1.0)(gen);
  r.name = fmt::format("random robot {}", seed);
  return r;
}

}  // namespace motobalance::identify::testing
