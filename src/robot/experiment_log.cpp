// Simulated identification experiments as the firmware's raw telemetry: the schedule of the
// firmware's experiments run on the simulated robot, one line per control tick.
#include "motobalance/robot/experiment_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "motobalance/core/error.hpp"
#include "motobalance/robot/robot_sim.hpp"

namespace motobalance::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// The firmware's words: 16 LSB per degree and per °/s (BNO055 Tables 3-29 and 3-22).
constexpr int kLsbPerDeg = 16;
// The firmware's lean limit and arming angle (SafetyConfig: 12° and 5°).
constexpr double kLeanLimit = 12.0 * kDeg;
constexpr double kArmAngle = 5.0 * kDeg;
// The supervisor's codes (docs/firmware.md): running, tripped; trip reason "lean".
constexpr int kRunning = 2, kTripped = 3, kReasonLean = 1;

std::int64_t milli(double v) { return std::llround(1000.0 * v); }
float from_milli(std::int64_t v) { return static_cast<float>(static_cast<double>(v) / 1000.0); }

// The raw word of a measured value that the profile quantized to 1/16 of a unit: a whole number
// of LSB up to the rounding of the unit conversion, saturated as the sensor's signed 16 bits.
int lsb(double measured_rad) {
  const double w = std::round(measured_rad / kDeg * kLsbPerDeg);
  return static_cast<int>(std::clamp(w, -32768.0, 32767.0));
}

void check_profile(const RobotProfile& p) {
  const auto fail = [](const std::string& why) {
    throw InvalidArgument(
        fmt::format("experiment log: {} (the firmware's raw telemetry cannot say it)", why));
  };
  if (p.exact_state) fail("the profile gives the exact state: a log needs the kit profile's sensors");
  if (!p.quantize_duty || p.duty_steps != 100) {
    fail(
        fmt::format("the actuator must apply whole percent of the rail (quantize_duty, duty_steps = 100; "
                    "duty_steps is {})",
                    p.duty_steps));
  }
  const plant::SensorParameters& s = p.sensors;
  if (s.tilt_resolution_deg != 1.0 / kLsbPerDeg) {
    fail(fmt::format("[sensors] tilt_resolution_deg is {}: the firmware's tilt word is 1/16°",
                     s.tilt_resolution_deg));
  }
  if (s.rate_resolution_dps != 1.0 / kLsbPerDeg) {
    fail(fmt::format("[sensors] rate_resolution_dps is {}: the firmware's rate word is 1/16 °/s",
                     s.rate_resolution_dps));
  }
  if (static_cast<double>(milli(s.encoder_cpr)) != 1000.0 * s.encoder_cpr) {
    fail(fmt::format("[sensors] encoder_cpr is {}: the header gives it in whole millicounts", s.encoder_cpr));
  }
}

}  // namespace

embedded::ExperimentPlan experiment_plan_of(const embedded::ExperimentPlan& p) {
  embedded::ExperimentPlan q;
  q.wheel_step_v = from_milli(milli(p.wheel_step_v));
  q.wheel_step_s = from_milli(milli(p.wheel_step_s));
  q.wheel_prbs_v = from_milli(milli(p.wheel_prbs_v));
  q.wheel_prbs_bit_s = from_milli(milli(p.wheel_prbs_bit_s));
  q.wheel_prbs_s = from_milli(milli(p.wheel_prbs_s));
  q.wheel_coast_s = from_milli(milli(p.wheel_coast_s));
  q.release_catch_rad =
      static_cast<float>(static_cast<double>(milli(p.release_catch_rad / kDeg)) / 1000.0 * kDeg);
  q.release_max_s = from_milli(milli(p.release_max_s));
  q.balance_excitation_v = from_milli(milli(p.balance_excitation_v));
  q.balance_bit_s = from_milli(milli(p.balance_bit_s));
  q.balance_s = from_milli(milli(p.balance_s));
  return q;
}

std::string experiment_scales_line(const RobotProfile& profile, embedded::ExperimentKind kind,
                                   const embedded::ExperimentPlan& plan) {
  std::string line = fmt::format(
      "# motobalance-telemetry raw 1 ts_us={} lsb_per_deg={} tilt_euler=1 tilt_sign=1 rate_gyro=1 "
      "rate_sign=1 "
      "cpr_milli={} encoder_sign=1 motor_sign=1 rail_mv={} battery_lsb_per_v={} experiment={}",
      std::llround(profile.ts * 1e6), kLsbPerDeg, milli(profile.sensors.encoder_cpr),
      milli(profile.rail_voltage), kBatteryLsbPerVolt, embedded::experiment_name(kind));
  switch (kind) {
    case embedded::ExperimentKind::kWheel:
      line += fmt::format(" step_mv={} step_ms={} prbs_mv={} prbs_bit_ms={} prbs_ms={} coast_ms={}",
                          milli(plan.wheel_step_v), milli(plan.wheel_step_s), milli(plan.wheel_prbs_v),
                          milli(plan.wheel_prbs_bit_s), milli(plan.wheel_prbs_s), milli(plan.wheel_coast_s));
      break;
    case embedded::ExperimentKind::kRelease:
      line += fmt::format(" catch_mdeg={} max_ms={}", milli(plan.release_catch_rad / kDeg),
                          milli(plan.release_max_s));
      break;
    case embedded::ExperimentKind::kBalance:
      line += fmt::format(" excitation_mv={} bit_ms={} length_ms={}", milli(plan.balance_excitation_v),
                          milli(plan.balance_bit_s), milli(plan.balance_s));
      break;
    case embedded::ExperimentKind::kNone:
      break;
  }
  return line;
}

ExperimentLog simulate_experiment(const plant::Motorcycle& m, const RobotProfile& profile,
                                  const ExperimentLogOptions& o, const RobotController* controller) {
  using embedded::ExperimentKind;
  validate(profile);
  check_profile(profile);
  if (o.kind == ExperimentKind::kNone) throw InvalidArgument("experiment log: the experiment is none");
  const bool wheel = o.kind == ExperimentKind::kWheel, release = o.kind == ExperimentKind::kRelease,
             balance = o.kind == ExperimentKind::kBalance;
  if (balance && controller == nullptr) {
    throw InvalidArgument("experiment log: the balance experiment needs a controller (a design)");
  }
  if (!std::isfinite(o.soft_start) || o.soft_start < 0) {
    throw InvalidArgument(fmt::format(
        "experiment log: the soft start is {} s: it must be finite and not negative", o.soft_start));
  }
  const embedded::ExperimentPlan plan = experiment_plan_of(o.plan);
  const double theta0 = wheel ? 0.0 : o.theta0;
  // The firmware arms only near upright (|θ| below 5°, SafetyConfig::arm_angle_rad).
  if (!std::isfinite(theta0) || !(std::abs(theta0) < kArmAngle)) {
    throw InvalidArgument(
        fmt::format("experiment log: the initial lean is {}°: the firmware arms an experiment only below {}°",
                    theta0 / kDeg, kArmAngle / kDeg));
  }

  RobotProfile p = profile;
  p.clamped_frame = wheel;
  embedded::ExperimentSchedule schedule(o.kind, plan, static_cast<float>(p.ts));
  const long last = static_cast<long>(schedule.ticks());  // the tick whose line is state 4
  RobotRunOptions ro;
  // The firmware's supervisor, not the simulator, ends the run: no fall stops it before the
  // lean limit or the catch (an upside-down robot stops it as a broken run).
  ro.fall_angle = 0.5 * std::numbers::pi;
  RobotSimulator sim(m, p, Eigen::Vector3d(theta0, 0.0, 0.0), static_cast<double>(last + 1) * p.ts, o.seed,
                     ro);
  std::optional<RobotController> c;
  if (balance) {
    c.emplace(*controller);
    const float x0[3] = {static_cast<float>(theta0), 0.0f, 0.0f};
    c->reset(x0);
  }

  const std::int64_t ts_us = std::llround(p.ts * 1e6);
  const double rail = p.rail_voltage, v_limit = p.v_limit();
  const double counts_per_rad = p.sensors.encoder_cpr / (2.0 * std::numbers::pi);  // as RobotSimulator
  const int battery = static_cast<int>(std::lround(kBatteryLsbPerVolt * p.power.cell_voltage));
  const double catch_angle = plan.release_catch_rad;

  ExperimentLog log;
  log.text = experiment_scales_line(p, o.kind, plan) +
             "\nt_us,tilt_lsb,rate_lsb,count,duty,battery_raw,state,reason,drops\n";
  log.text.reserve(log.text.size() + static_cast<std::size_t>(last + 1) * 32);
  for (long k = 0; k <= last; ++k) {
    double y[3];
    sim.measure(y);
    const auto count = static_cast<long long>(std::floor(sim.state().phi * counts_per_rad));
    const float command = schedule.command(static_cast<std::uint32_t>(k));
    int state = kRunning, reason = 0, duty = 0;
    // The supervisor's lean limit (balance) and the release's catch act on the measured lean.
    const bool tripped = balance && std::abs(y[0]) >= kLeanLimit;
    const bool caught = release && std::abs(y[0]) >= catch_angle;
    const bool end = k == last || tripped || caught;
    if (tripped) {
      state = kTripped;
      reason = kReasonLean;
    } else if (end) {
      state = kExperimentFinishedState;
    }
    if (!end) {
      double u = command;
      double limit = v_limit;
      if (balance) {
        float yf[3] = {static_cast<float>(y[0]), static_cast<float>(y[1]), static_cast<float>(y[2])};
        u = static_cast<double>(c->step(yf)) + static_cast<double>(command);
        if (o.soft_start > 0) limit = std::min(limit, p.v_max * static_cast<double>(k) * p.ts / o.soft_start);
      }
      // Whole percent of the rail, as the actuator of RobotSimulator rounds (half away from zero).
      const double dmax = std::floor(100.0 * limit / rail + 1e-9);
      duty =
          static_cast<int>(std::clamp(std::round(100.0 * std::clamp(u, -limit, limit) / rail), -dmax, dmax));
    }
    const double applied = duty * rail / 100.0;
    if (balance && !end) c->applied(static_cast<float>(applied));
    log.text += fmt::format("{},{},{},{},{},{},{},{},0\n", o.start_us + k * ts_us, lsb(y[0]), lsb(y[1]),
                            count, duty, battery, state, reason);
    ++log.ticks;
    if (end) {
      log.end = tripped ? "fell" : (release && !caught ? "time" : "finished");
      break;
    }
    if (!sim.advance(applied)) {
      // Only a robot past 90° stops the simulator before the last tick: no firmware line follows.
      log.end = "fell";
      break;
    }
  }
  return log;
}

}  // namespace motobalance::robot
