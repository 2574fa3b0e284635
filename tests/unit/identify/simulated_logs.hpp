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

#include "motobalance/design/lqr.hpp"
#include "motobalance/embedded/experiment.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/experiment_log.hpp"
#include "motobalance/robot/robot_controller.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/sim/sampled_data.hpp"

namespace motobalance::identify::testing {

inline constexpr double kDeg = 0.017453292519943295;

/// The balance experiment's controller: a discrete LQR (Q = diag(100, 0.25, 1e-5), R = 0.0069, as
/// the robot layer's tests balance with) designed on the kit's model at 10 ms, as a design for the
/// nominal robot runs on a robot unlike it.
inline robot::RobotController balance_controller() {
  const plant::Motorcycle kit(plant::kit_rev2());
  const lti::StateSpace full = plant::full_state_model(kit.linearize());
  const Matrix Q = Eigen::Vector3d(100.0, 0.25, 1e-5).asDiagonal();
  const Matrix K = design::dlqr(sim::zoh_model(full, 0.01), Q, Matrix::Constant(1, 1, 0.0069)).K;
  return robot::RobotController(design::realize_state_feedback(K, 0.01, "dlqr"), 12.0);
}

/// The log of `kind` for the robot `truth` (a [robot] file) with the run's `seed`, as the robot
/// layer's log simulator makes it (robot::simulate_experiment under `profile`, by default the kit
/// profile of `truth`): wheel (the frame clamped), release from `theta0` (rad) at rest with the motor
/// at 0 V, ended at the catch (10°), or balance from `theta0` at rest under balance_controller(),
/// with the experiment's `plan` (by default the firmware's: for the balance a ±2 V PRBS of 10 ms
/// bits for 20 s).
inline std::string simulated_log(const plant::RobotSource& truth, embedded::ExperimentKind kind,
                                 std::uint64_t seed, double theta0 = 1.0 * kDeg,
                                 const robot::RobotProfile* profile = nullptr,
                                 const embedded::ExperimentPlan& plan = {}) {
  const plant::Motorcycle m(*truth.robot);
  const robot::RobotProfile p =
      profile ? *profile : robot::kit_profile(truth.hardware, truth.robot->V_max, truth.hardware.timing.ts);
  robot::ExperimentLogOptions o;
  o.kind = kind;
  o.seed = seed;
  o.plan = plan;
  o.theta0 = kind == embedded::ExperimentKind::kWheel ? 0.0 : theta0;
  if (kind != embedded::ExperimentKind::kBalance) return robot::simulate_experiment(m, p, o).text;
  const robot::RobotController c = balance_controller();
  return robot::simulate_experiment(m, p, o, &c).text;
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

/// random_robot(seed) with a computation delay unlike the kit's too, uniform in [0.5, 3] ms (the
/// kit's 0.7 ms, the jitter kept at the kit's 0.4 ms): for the logs that inform the delay (balance).
/// A generator of its own, so that the other numbers are random_robot(seed)'s.
inline plant::RobotSource random_robot_with_delay(std::uint64_t seed) {
  plant::RobotSource r = random_robot(seed);
  std::mt19937_64 gen(seed ^ 0x9e3779b97f4a7c15ULL);
  r.hardware.timing.computation_delay = std::uniform_real_distribution<double>(0.5e-3, 3e-3)(gen);
  return r;
}

}  // namespace motobalance::identify::testing
