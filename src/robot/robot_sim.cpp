// The simulated robot's sampled-data loop: sensors at t_k, the held and delayed command, RK4
// between breakpoints, and the run's summary.
#include "motobalance/robot/robot_sim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motobalance/core/enum_names.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double quantize(double v, double q) { return q > 0 ? std::round(v / q) * q : v; }

const RobotProfile& checked(const RobotProfile& p) {
  validate(p);
  return p;
}

}  // namespace

PlantOptions plant_options(const RobotProfile& p) {
  PlantOptions o;
  o.motor_connected = p.motor_connected;
  o.clamped_frame = p.clamped_frame;
  o.viscous_friction = p.viscous_friction;
  o.coulomb_friction = p.coulomb_friction;
  o.coulomb_smoothing = p.coulomb_smoothing;
  o.power_chain = p.power_chain;
  o.power = p.power;
  return o;
}

const char* to_string(RobotOutcome o) {
  static constexpr EnumNames<RobotOutcome, 4> kNames{{{RobotOutcome::kBalanced, "balanced"},
                                                      {RobotOutcome::kFell, "fell"},
                                                      {RobotOutcome::kDrifting, "drifting"},
                                                      {RobotOutcome::kLimitCycle, "limit_cycle"}}};
  return name_of(kNames, o);
}

void validate(const RobotRunOptions& o) {
  for (const auto& [name, v] : {std::pair<const char*, double>{"fall_angle", o.fall_angle},
                                {"settle_window", o.settle_window},
                                {"settled_angle", o.settled_angle},
                                {"settled_rate", o.settled_rate},
                                {"upright_angle", o.upright_angle}}) {
    if (!std::isfinite(v) || !(v > 0))
      throw InvalidArgument(
          fmt::format("robot run: RobotRunOptions::{} is {}: it must be finite and positive", name, v));
  }
  if (!(o.upright_angle >= o.settled_angle && o.upright_angle < o.fall_angle)) {
    throw InvalidArgument(
        fmt::format("robot run: RobotRunOptions::upright_angle = {} rad must lie in [settled_angle, "
                    "fall_angle) = [{}, {})",
                    o.upright_angle, o.settled_angle, o.fall_angle));
  }
}

RobotOutcome outcome_of(bool fell, bool finished, double window_theta, double window_rate,
                        const RobotRunOptions& o) {
  if (fell) return RobotOutcome::kFell;
  if (!finished) return RobotOutcome::kDrifting;
  if (window_theta < o.settled_angle && window_rate < o.settled_rate) return RobotOutcome::kBalanced;
  return window_theta < o.upright_angle ? RobotOutcome::kLimitCycle : RobotOutcome::kDrifting;
}

long settle_window_first(long samples, double ts, const RobotRunOptions& o) {
  const long n = std::clamp(std::lround(o.settle_window / ts), 1L, samples);
  return samples - n;
}

RobotSimulator::RobotSimulator(const plant::Motorcycle& m, const RobotProfile& profile,
                               const Eigen::Vector3d& x0, double horizon, std::uint64_t seed,
                               const RobotRunOptions& options)
    : plant_(m, plant_options(checked(profile))),
      p_(profile),
      o_(options),
      noise_(seed),
      jitter_(RobotNoise::mix(seed ^ 0xD1B54A32D192ED03ULL)) {
  if (!std::isfinite(horizon) || !(horizon > 0))
    throw InvalidArgument(fmt::format("robot run: horizon is {}: it must be finite and positive", horizon));
  validate(o_);
  if (!x0.allFinite()) throw InvalidArgument("robot run: the initial state must be finite");
  if (!std::isfinite(o_.push_time) || !std::isfinite(o_.push_rate)) {
    throw InvalidArgument("robot run: the push's time and rate must be finite");
  }
  if (!(std::abs(x0(0)) < o_.fall_angle)) {
    throw InvalidArgument(fmt::format("robot run: the initial lean {}° is not below the fall angle {}°",
                                      x0(0) / kDeg, o_.fall_angle / kDeg));
  }
  x_ = RobotState{x0(0), x0(1), x0(2), 0.0};
  samples_ = std::max(1L, std::lround(horizon / p_.ts));
  h_max_ = p_.ts / p_.substeps;
  v_limit_ = p_.v_limit();
  max_theta_ = std::abs(x_.theta);
  max_omega_ = std::abs(x_.omega);
  window_first_ = settle_window_first(samples_, p_.ts, o_);
  if (window_first_ == 0) {  // the window is the whole run: it starts at x0
    window_theta_ = max_theta_;
    window_rate_ = std::abs(x_.theta_dot);
  }
  if (!p_.exact_state) {
    const plant::SensorParameters& s = p_.sensors;
    tilt_res_ = s.tilt_resolution_deg * kDeg;
    rate_res_ = s.rate_resolution_dps * kDeg;
    tilt_sigma_ = s.tilt_noise_deg * kDeg;
    rate_sigma_ = s.rate_noise_density_dps * std::sqrt(s.rate_bandwidth_hz) * kDeg;
    // The per-run offsets come first in the stream, then two numbers per IMU output.
    tilt_bias_ = s.tilt_bias_deg * kDeg * noise_.gaussian();
    rate_bias_ = s.rate_bias_dps * kDeg * noise_.gaussian();
    counts_per_rad_ = s.encoder_cpr / (2.0 * std::numbers::pi);
    prev_count_ = static_cast<long long>(std::floor(x_.phi * counts_per_rad_));
    imu_j_ = 0;
    refresh_imu();  // the output of t = -imu_output_age: the robot held at x0 before the release
    imu_j_ = 1;
  }
  if (o_.record_trajectory) {
    RobotTrajectory tr;
    for (auto* v : {&tr.t, &tr.theta, &tr.theta_dot, &tr.omega, &tr.measured_theta, &tr.measured_theta_dot,
                    &tr.measured_omega, &tr.command})
      v->reserve(static_cast<size_t>(samples_));
    traj_ = std::move(tr);
  }
}

void RobotSimulator::refresh_imu() {
  imu_theta_ = quantize(x_.theta + tilt_bias_ + tilt_sigma_ * noise_.gaussian(), tilt_res_);
  imu_rate_ = quantize(x_.theta_dot + rate_bias_ + rate_sigma_ * noise_.gaussian(), rate_res_);
}

void RobotSimulator::measure(double y[3]) {
  if (p_.exact_state) {
    y[0] = x_.theta;
    y[1] = x_.theta_dot;
    y[2] = x_.omega;
  } else {
    y[0] = imu_theta_;
    y[1] = imu_rate_;
    const auto count = static_cast<long long>(std::floor(x_.phi * counts_per_rad_));
    y[2] = static_cast<double>(count - prev_count_) / (counts_per_rad_ * p_.ts);
    prev_count_ = count;
  }
  std::copy(y, y + 3, y_);
}

double RobotSimulator::actuate(double u) const {
  if (!std::isfinite(u)) {
    throw InvalidArgument(fmt::format("robot run: the controller returned {} V at t = {} s", u,
                                      static_cast<double>(k_) * p_.ts));
  }
  double v = std::clamp(u, -v_limit_, v_limit_);
  if (p_.quantize_duty) {
    const double steps = p_.duty_steps;
    // Whole duty steps of the rail: with a power chain the plant gets d · V_rail (nominal) and
    // applies the rail's sag and the driver's limit itself (RobotPlant::motor_voltage).
    const double dmax = std::round(steps * v_limit_ / p_.rail_voltage);
    const double duty = std::clamp(std::round(steps * v / p_.rail_voltage), -dmax, dmax);
    v = duty * p_.rail_voltage / steps;
  }
  return v;
}

bool RobotSimulator::step_to(double h, double u) {
  const double before = std::abs(x_.theta);
  plant_.rk4_step(x_, u, h, driver_, t_);
  const double a = std::abs(x_.theta);
  double used = h;
  if (a >= o_.fall_angle) {
    used = h * std::clamp((o_.fall_angle - before) / (a - before), 0.0, 1.0);
    fell_ = true;
    fell_at_ = t_ + used;
  }
  max_theta_ = std::max(max_theta_, std::min(a, o_.fall_angle));
  max_omega_ = std::max(max_omega_, std::abs(x_.omega));
  if (k_ >= window_first_) {
    window_theta_ = std::max(window_theta_, std::min(a, o_.fall_angle));
    window_rate_ = std::max(window_rate_, std::abs(x_.theta_dot));
  }
  const double au = std::abs(u);
  peak_u_ = std::max(peak_u_, au);
  u2_integral_ += u * u * used;
  if (au >= v_limit_ * (1.0 - 1e-12)) saturated_time_ += used;
  t_ += h;
  return !fell_;
}

void RobotSimulator::integrate(double t_end, double u) {
  const double eps = 1e-9 * p_.ts;
  for (;;) {
    double target = t_end;
    bool refresh = false;
    if (!p_.exact_state) {
      const double r = static_cast<double>(imu_j_) * p_.sensors.imu_period - p_.sensors.imu_output_age;
      if (r <= t_end + eps) {
        target = std::max(r, t_);
        refresh = true;
      }
    }
    const double piece = target - t_;
    if (piece > eps) {
      const long n = std::max(1L, static_cast<long>(std::ceil(piece / h_max_ - 1e-9)));
      // A whole number of full steps (a sample without breakpoints) uses ts / substeps itself.
      const double h =
          std::abs(piece - static_cast<double>(n) * h_max_) <= eps ? h_max_ : piece / static_cast<double>(n);
      for (long i = 0; i < n; ++i)
        if (!step_to(h, u)) return;
    }
    t_ = target;  // removes the rounding of the sum of steps
    if (!refresh) return;
    refresh_imu();
    ++imu_j_;
  }
}

bool RobotSimulator::advance(double u) {
  if (fell_ || k_ >= samples_) return false;
  const double ua = actuate(u);
  if (traj_) {
    traj_->t.push_back(t_);
    traj_->theta.push_back(x_.theta);
    traj_->theta_dot.push_back(x_.theta_dot);
    traj_->omega.push_back(x_.omega);
    traj_->measured_theta.push_back(y_[0]);
    traj_->measured_theta_dot.push_back(y_[1]);
    traj_->measured_omega.push_back(y_[2]);
    traj_->command.push_back(ua);
  }
  const double t_k = static_cast<double>(k_) * p_.ts;
  const double t_next = static_cast<double>(k_ + 1) * p_.ts;
  const double delay = p_.computation_delay + (p_.computation_jitter > 0
                                                   ? p_.computation_jitter * (jitter_.uniform() - 0x1.0p-53)
                                                   : 0.0);  // uniform() is in (0, 1]: [0, 1) here
  const double t_apply = t_k + delay;
  t_ = t_k;
  if (!pushed_ && o_.push_time >= 0 && t_k >= o_.push_time - 1e-9 * p_.ts) {
    pushed_ = true;
    x_.theta_dot += o_.push_rate;
    x_.omega -= o_.push_rate;  // the wheel keeps its speed in space
  }
  if (delay > 0) integrate(std::min(t_apply, t_next), u_prev_);
  if (!fell_ && t_apply < t_next) integrate(t_next, ua);
  u_prev_ = ua;
  ++k_;
  return !fell_ && k_ < samples_;
}

RobotRun RobotSimulator::finish() {
  RobotRun run;
  RobotSummary& s = run.summary;
  s.duration = fell_ ? *fell_at_ : static_cast<double>(k_) * p_.ts;
  s.fell_at = fell_at_;
  s.outcome = outcome_of(fell_, k_ >= samples_, window_theta_, window_rate_, o_);
  s.window_max_theta = window_theta_;
  s.window_max_theta_dot = window_rate_;
  s.max_abs_theta = max_theta_;
  s.peak_wheel_speed = max_omega_;
  s.peak_voltage = peak_u_;
  s.rms_voltage = s.duration > 0 ? std::sqrt(u2_integral_ / s.duration) : 0.0;
  // The summed step lengths can exceed the duration by a rounding; a fraction stays <= 1.
  s.saturated_fraction = s.duration > 0 ? std::min(1.0, saturated_time_ / s.duration) : 0.0;
  s.final_state = x_;
  run.trajectory = std::move(traj_);
  traj_.reset();
  return run;
}

}  // namespace motobalance::robot
