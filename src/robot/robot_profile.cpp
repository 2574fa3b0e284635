// The ideal and kit profiles of the simulated robot, their checks, and the noise generator.
#include "motobalance/robot/robot_profile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motobalance/core/error.hpp"

namespace motobalance::robot {
namespace {

void require(bool ok, const char* field, double v, const char* rule) {
  if (!ok) throw InvalidArgument(fmt::format("robot profile: {} is {}: it must be {}", field, v, rule));
}

}  // namespace

double RobotProfile::v_limit() const {
  double lim = v_max;
  if (rail_limits || quantize_duty) lim = std::min(lim, rail_voltage);
  if (quantize_duty) {
    // The largest whole duty step whose voltage does not exceed the limit.
    const double dmax = std::floor(duty_steps * lim / rail_voltage + 1e-9);
    lim = dmax * rail_voltage / duty_steps;
  }
  return lim;
}

void validate(const RobotProfile& p) {
  const auto finite = [](double v) { return std::isfinite(v); };
  require(finite(p.ts) && p.ts > 0, "ts", p.ts, "finite and positive");
  require(p.substeps >= 1, "substeps", p.substeps, "at least 1");
  require(finite(p.computation_delay) && p.computation_delay >= 0 && p.computation_delay <= p.ts,
          "computation_delay", p.computation_delay, fmt::format("in [0, ts] = [0, {}] s", p.ts).c_str());
  require(
      finite(p.computation_jitter) && p.computation_jitter >= 0 &&
          p.computation_delay + p.computation_jitter <= p.ts,
      "computation_jitter", p.computation_jitter,
      fmt::format("not negative, with computation_delay + computation_jitter <= ts = {} s", p.ts).c_str());
  require(finite(p.v_max) && p.v_max > 0, "v_max", p.v_max, "finite and positive");
  require(finite(p.rail_voltage) && p.rail_voltage > 0, "rail_voltage", p.rail_voltage,
          "finite and positive");
  if (p.power_chain && p.rail_voltage != p.power.rail_voltage) {
    throw InvalidArgument(fmt::format(
        "robot profile: rail_voltage is {} V but the power chain's rail is {} V: they must be the same",
        p.rail_voltage, p.power.rail_voltage));
  }
  require(p.duty_steps >= 1, "duty_steps", p.duty_steps, "at least 1");
  require(finite(p.viscous_friction) && p.viscous_friction >= 0, "viscous_friction", p.viscous_friction,
          "finite and not negative");
  require(finite(p.coulomb_friction) && p.coulomb_friction >= 0, "coulomb_friction", p.coulomb_friction,
          "finite and not negative");
  require(finite(p.coulomb_smoothing) && p.coulomb_smoothing > 0, "coulomb_smoothing", p.coulomb_smoothing,
          "finite and positive");
  require(p.v_limit() > 0, "v_limit()", p.v_limit(), "positive (a duty step is larger than v_max)");
  plant::RobotHardware hw;
  hw.sensors = p.sensors;
  hw.power = p.power;
  try {
    plant::validate(hw);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("robot profile: {}", e.what()));
  }
}

RobotProfile ideal_profile(double v_max, double ts, int substeps) {
  RobotProfile p;
  p.name = "ideal";
  p.ts = ts;
  p.substeps = substeps;
  p.v_max = v_max;
  validate(p);
  return p;
}

RobotProfile kit_profile(const plant::RobotHardware& hw, double v_max, double ts, int substeps) {
  plant::validate(hw);
  RobotProfile p = ideal_profile(v_max, ts, substeps);
  p.name = "kit";
  if (hw.timing.computation_delay + hw.timing.computation_jitter > ts) {
    throw InvalidArgument(fmt::format(
        "[timing] computation_delay + computation_jitter is {} s: a loop at ts = {} s cannot run with it (it "
        "must be at most ts)",
        hw.timing.computation_delay + hw.timing.computation_jitter, ts));
  }
  p.computation_delay = hw.timing.computation_delay;
  p.computation_jitter = hw.timing.computation_jitter;
  p.quantize_duty = true;
  p.rail_limits = true;
  p.rail_voltage = hw.power.rail_voltage;
  p.power_chain = true;
  p.power = hw.power;
  p.duty_steps = static_cast<int>(hw.actuator.duty_steps);
  p.viscous_friction = hw.actuator.viscous_friction;
  p.coulomb_friction = hw.actuator.coulomb_friction;
  p.coulomb_smoothing = hw.actuator.coulomb_smoothing;
  p.exact_state = false;
  p.sensors = hw.sensors;
  validate(p);
  return p;
}

double RobotNoise::gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  const double a = 2.0 * std::numbers::pi * uniform();
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

}  // namespace motobalance::robot
