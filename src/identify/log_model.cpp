// The model of a log: one tick after the other, the plant integrated between the tick's
// breakpoints (the command's delay, the IMU's output instants) as the robot simulator does.
#include "log_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/robot/robot_sim.hpp"

namespace motobalance::identify::detail {

namespace {

constexpr double kDeg = 0.017453292519943295;

}  // namespace

LogData prepare(const ExperimentLog& log, const plant::RobotSource& prior, const IdentifyOptions& options) {
  LogData d;
  d.log = &log;
  const plant::TelemetryCapture& c = log.capture;
  d.clamped = log.kind == embedded::ExperimentKind::kWheel;
  d.n = log.kind == embedded::ExperimentKind::kRelease ? release_samples(c, options.catch_angle)
                                                       : c.samples.size();
  const double t0 = c.samples.front().t;
  for (std::size_t i = 0; i < d.n; ++i) {
    const plant::TelemetrySample& s = c.samples[i];
    d.t.push_back(s.t - t0);
    d.u.push_back(s.u);
    d.theta.push_back(s.theta);
    d.theta_dot.push_back(s.theta_dot);
    d.phi.push_back(s.phi);
  }
  const plant::SensorParameters& sp = prior.hardware.sensors;
  const double tilt_q = sp.tilt_resolution_deg * kDeg;
  const double rate_q = sp.rate_resolution_dps * kDeg;
  const double rate_noise = sp.rate_noise_density_dps * std::sqrt(sp.rate_bandwidth_hz) * kDeg;
  const double phi_q = 2.0 * 3.141592653589793 / sp.encoder_cpr;
  // Quantization as white noise of variance Δ²/12 beside the sensor's own.
  d.sigma_theta = std::sqrt(std::pow(sp.tilt_noise_deg * kDeg, 2) + tilt_q * tilt_q / 12.0);
  d.sigma_theta_dot = std::sqrt(rate_noise * rate_noise + rate_q * rate_q / 12.0);
  d.sigma_phi = phi_q / std::sqrt(12.0);
  return d;
}

PredictedLog simulate(const LogData& d, const plant::RobotSource& robot, double delay, double theta0,
                      double theta_dot0, int substeps, std::optional<DelayShift> shift) {
  const plant::Motorcycle m(*robot.robot);
  const double ts = robot.hardware.timing.ts;
  // The drive's "shutdown" mode is fitted as "limit": both cap the current at the same threshold.
  robot::PlantOptions options = robot::plant_options(robot::kit_profile(robot.hardware, robot.V_max, ts));
  options.clamped_frame = d.clamped;  // the wheel experiment: θ = θ̇ = 0, I_w ω̇ = T
  const robot::RobotPlant plant = robot::RobotPlant(m, options).with_limiting_driver();
  const double period = robot.hardware.sensors.imu_period;
  const double age = robot.hardware.sensors.imu_output_age;
  const double h_max = ts / substeps;
  const double eps = 1e-9 * ts;

  PredictedLog out;
  out.theta.resize(d.n);
  out.theta_dot.resize(d.n);
  out.phi.resize(d.n);
  robot::RobotState x{d.clamped ? 0.0 : theta0, d.clamped ? 0.0 : theta_dot0, 0.0, 0.0};
  ImuOutput imu{x.theta, x.theta_dot};  // the output of j = 0: the robot held at x0
  long j = 1;
  const auto refresh_at = [&](long i) { return static_cast<double>(i) * period - age; };
  double u_prev = 0.0;
  const auto advance = [&](double from, double to, double V) {
    const double piece = to - from;
    if (piece <= eps) return;
    const long n = std::max(1L, static_cast<long>(std::ceil(piece / h_max - 1e-9)));
    const double h = piece / static_cast<double>(n);
    for (long i = 0; i < n; ++i) {
      plant.rk4_step(x, V, h);
    }
  };
  for (std::size_t k = 0; k < d.n; ++k) {
    out.theta[k] = imu.theta;
    out.theta_dot[k] = imu.theta_dot;
    out.phi[k] = x.phi;
    const double t_k = static_cast<double>(k) * ts;
    const double t_end = t_k + ts;
    const double t_switch = t_k + delay + (shift && shift->tick == k ? shift->by : 0.0);
    model_tick(t_k, t_end, t_switch, eps, u_prev, d.u[k], x, advance, refresh_at, j, imu);
    u_prev = d.u[k];
  }
  return out;
}

}  // namespace motobalance::identify::detail
