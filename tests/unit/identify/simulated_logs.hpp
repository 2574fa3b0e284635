// Logs of the identification experiments made by the robot layer's log simulator
// (robot::simulate_experiment with the kit profile: its sensor noise, quantization, IMU age, duty
// steps, delay and jitter), in the firmware's identification telemetry format, and robots unlike
// the kit, for the identify layer's tests.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "motobalance/embedded/experiment.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/experiment_log.hpp"
#include "motobalance/robot/robot_profile.hpp"

namespace motobalance::identify::testing {

inline constexpr double kDeg = 0.017453292519943295;

/// The log of `kind` for the robot `truth` (a [robot] file) with the run's `seed`, as the robot
/// layer's log simulator makes it (robot::simulate_experiment under the kit profile of `truth`):
/// wheel (the frame clamped) or release from `theta0` (rad) at rest with the motor at 0 V, ended at
/// the catch (10°).
inline std::string simulated_log(const plant::RobotSource& truth, embedded::ExperimentKind kind,
                                 std::uint64_t seed, double theta0 = 1.0 * kDeg) {
  const plant::Motorcycle m(*truth.robot);
  const robot::RobotProfile profile =
      robot::kit_profile(truth.hardware, truth.robot->V_max, truth.hardware.timing.ts);
  robot::ExperimentLogOptions o;
  o.kind = kind;
  o.seed = seed;
  o.theta0 = kind == embedded::ExperimentKind::kRelease ? theta0 : 0.0;
  return robot::simulate_experiment(m, profile, o).text;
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
