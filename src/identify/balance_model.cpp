// The windows of a balance log and their simulation: simulate()'s tick loop from a window's own
// initial state, over the window's ticks only.
#include "balance_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/robot/robot_sim.hpp"

namespace motobalance::identify::detail {

namespace {

// The ticks a window starts before its first sample: an IMU output read at tick k was refreshed
// within the last imu_period, so the state must be known from that long before.
std::size_t lead_ticks(const plant::RobotSource& prior) {
  const double periods = prior.hardware.sensors.imu_period / prior.hardware.timing.ts;
  return static_cast<std::size_t>(std::max(1.0, std::ceil(periods - 1e-9)));
}

robot::RobotPlant window_plant(const plant::RobotSource& robot) {
  const plant::Motorcycle m(*robot.robot);
  const double ts = robot.hardware.timing.ts;
  // As simulate(): the drive's "shutdown" mode fitted as "limit".
  const robot::PlantOptions options =
      robot::plant_options(robot::kit_profile(robot.hardware, robot.V_max, ts));
  return robot::RobotPlant(m, options).with_limiting_driver();
}

}  // namespace

std::vector<Window> balance_windows(const LogData& d, const plant::RobotSource& prior, double length) {
  const double ts = prior.hardware.timing.ts;
  if (!std::isfinite(length) || length < 5.0 * ts) {
    throw InvalidArgument(fmt::format(
        "identify: the balance log's window is {} s: it must be at least 5 control periods ({} s)", length,
        5.0 * ts));
  }
  const auto per = static_cast<std::size_t>(std::lround(length / ts));
  const std::size_t lead = lead_ticks(prior);
  std::vector<Window> w;
  for (std::size_t first = 0; first < d.n; first += per) {
    const std::size_t count = std::min(per, d.n - first);
    if (!w.empty() && 2 * count < per) {
      w.back().count += count;  // a short tail joins the last window
      break;
    }
    w.push_back({first == 0 ? 0 : first - std::min(first, lead), first, count});
  }
  return w;
}

WindowModel::WindowModel(const plant::RobotSource& robot, double delay, int substeps)
    : plant_(window_plant(robot)),
      ts_(robot.hardware.timing.ts),
      period_(robot.hardware.sensors.imu_period),
      age_(robot.hardware.sensors.imu_output_age),
      delay_(delay),
      h_max_(ts_ / substeps) {}

void WindowModel::predict(const LogData& d, const Window& w, const robot::RobotState& x0, PredictedLog& out,
                          std::optional<DelayShift> shift) const {
  const double eps = 1e-9 * ts_;
  robot::RobotState x = x0;
  ImuOutput imu{x.theta, x.theta_dot};  // the output before the window: its start
  const auto refresh_at = [&](long j) { return static_cast<double>(j) * period_ - age_; };
  const double t_start = static_cast<double>(w.start) * ts_;
  // The first IMU output refreshed after the window's start (j = 1 for a window from tick 0).
  long j = std::max(1L, static_cast<long>(std::floor((t_start + age_) / period_)) + 1);
  while (j > 1 && refresh_at(j - 1) > t_start + eps) --j;
  while (refresh_at(j) <= t_start + eps && w.start > 0) ++j;
  const auto advance = [&](double from, double to, double V) {
    const double piece = to - from;
    if (piece <= eps) return;
    const long n = std::max(1L, static_cast<long>(std::ceil(piece / h_max_ - 1e-9)));
    const double h = piece / static_cast<double>(n);
    for (long i = 0; i < n; ++i) plant_.rk4_step(x, V, h);
  };
  const std::size_t end = w.first + w.count;
  for (std::size_t k = w.start; k < end; ++k) {
    if (k >= w.first) {
      out.theta[k] = imu.theta;
      out.theta_dot[k] = imu.theta_dot;
      out.phi[k] = x.phi;
    }
    if (k + 1 == end) break;  // the last sample is read at its tick: nothing after it is needed
    // The tick as simulate() integrates it: the previous command until the delay, then this one,
    // split at the IMU's refresh instants.
    const double u_prev = k > 0 ? d.u[k - 1] : 0.0;
    const double t_k = static_cast<double>(k) * ts_;
    const double t_end = t_k + ts_;
    const double t_switch = t_k + delay_ + (shift && shift->tick == k ? shift->by : 0.0);
    model_tick(t_k, t_end, t_switch, eps, u_prev, d.u[k], x, advance, refresh_at, j, imu);
  }
}

robot::RobotState window_start_guess(const LogData& d, const Window& w, double count_angle) {
  const std::size_t k = w.start;
  const std::size_t a = k > 0 ? k - 1 : 0, b = std::min(d.n - 1, k + 3);
  const double speed = b > a ? (d.phi[b] - d.phi[a]) / (d.t[b] - d.t[a]) : 0.0;
  return {d.theta[k], d.theta_dot[k], speed, d.phi[k] + 0.5 * count_angle};
}

}  // namespace motobalance::identify::detail
