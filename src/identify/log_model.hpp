// The model of one experiment's log (private to the identify layer): the robot simulator's plant
// driven by the logged commands, sampled as the firmware reads its sensors.
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

#include "motobalance/identify/experiment_log.hpp"
#include "motobalance/identify/groups.hpp"
#include "motobalance/identify/identify.hpp"
#include "motobalance/robot/robot_plant.hpp"

namespace motobalance::identify::detail {

/// A log prepared for the fit: the used samples' inputs and measurements (SI units) and the sensor
/// model's expected noise of each signal.
struct LogData {
  const ExperimentLog* log = nullptr;
  std::size_t n = 0;         ///< samples used
  bool clamped = false;      ///< the frame held (wheel experiment)
  std::vector<double> t, u;  ///< s from the first sample, V (model sign)
  std::vector<double> theta, theta_dot, phi;
  double sigma_theta = 0, sigma_theta_dot = 0, sigma_phi = 0;  ///< expected noise (rad, rad/s, rad)
};

/// The used samples of `log` with the prior robot's sensor noise.
LogData prepare(const ExperimentLog& log, const plant::RobotSource& prior, const IdentifyOptions& options);

/// The IMU's and the encoder's outputs predicted at each used sample for the robot `robot` (the
/// prior with some groups: robot_with_groups), the delay `delay` of the command within the tick and
/// a release's initial lean and rate. `shift`, when given, moves one tick's command instant: tick
/// `shift->tick` applies its command at `delay + shift->by` (the sensitivity to the delay's jitter).
struct DelayShift {
  std::size_t tick = 0;
  double by = 0;  ///< s
};
PredictedLog simulate(const LogData& d, const plant::RobotSource& robot, double delay, double theta0,
                      double theta_dot0, int substeps, std::optional<DelayShift> shift = std::nullopt);

/// The IMU's latest output as the firmware reads it.
struct ImuOutput {
  double theta = 0, theta_dot = 0;
};

/// One control tick of the model, [t_k, t_end): the previous command `u_prev` until `t_switch`,
/// then `u`, integrated by `advance(from, to, V)` (which moves `x`), split at the IMU's refresh
/// instants refresh_at(j) that fall in the tick, where `imu` takes x's lean and rate and j moves
/// on; an output due at the tick's end (within eps) is the next sample's.
template <class Advance, class RefreshAt>
void model_tick(double t_k, double t_end, double t_switch, double eps, double u_prev, double u,
                const robot::RobotState& x, Advance&& advance, RefreshAt&& refresh_at, long& j,
                ImuOutput& imu) {
  double t = t_k;
  while (t < t_end - eps) {
    const double r = refresh_at(j);
    double next = t_end;
    if (t_switch > t + eps) next = std::min(next, t_switch);
    const bool refresh = r <= next + eps;
    if (refresh) next = std::max(r, t);
    advance(t, next, t < t_switch - eps ? u_prev : u);
    t = next;
    if (refresh) {
      imu = {x.theta, x.theta_dot};
      ++j;
    }
  }
  while (refresh_at(j) <= t_end + eps) {
    imu = {x.theta, x.theta_dot};
    ++j;
  }
}

}  // namespace motobalance::identify::detail
