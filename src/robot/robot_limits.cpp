// The robot's physical limits: the static limit and the from-rest limit by a full push and a
// one-switch bang-bang on the nonlinear plant (docs/robot-simulation.md, "Physical limits").
#include "motobalance/robot/robot_limits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motobalance/core/error.hpp"

namespace motobalance::robot {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

double resolved_v_max(const plant::Motorcycle& m, const LimitOptions& o) {
  return o.v_max > 0 ? o.v_max : m.parameters().V_max;
}

void check_options(const RobotPlant& plant, const LimitOptions& o) {
  const auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0)) {
      throw InvalidArgument(fmt::format("limit option {} is {}: it must be finite and positive", name, v));
    }
  };
  if (!std::isfinite(o.v_max) || o.v_max < 0) {
    throw InvalidArgument(
        fmt::format("limit option v_max is {}: it must be finite and >= 0 (0: the robot's)", o.v_max));
  }
  positive(o.step, "step");
  positive(o.resolution, "resolution");
  positive(o.horizon, "horizon");
  if (!std::isfinite(o.search_max) || o.search_max < 0) {
    throw InvalidArgument(
        fmt::format("limit option search_max is {}: it must be finite and >= 0 (0: no cap)", o.search_max));
  }
  if (!std::isfinite(o.dead_time) || o.dead_time < 0) {
    throw InvalidArgument(
        fmt::format("limit option dead_time is {}: it must be finite and >= 0", o.dead_time));
  }
  if (!plant.options().motor_connected) {
    throw InvalidArgument("the physical limits need a plant with its motor connected");
  }
}

void check_lean(double theta0) {
  if (!std::isfinite(theta0) || !(theta0 > 0) || !(theta0 < kHalfPi)) {
    throw InvalidArgument(fmt::format("initial lean {} rad: it must lie in (0, pi/2)", theta0));
  }
}

// From `x` (where crossed(x) is false) one RK4 step of length h at V ends where crossed is true:
// the state where it first becomes true, by bisection on the length of a single RK4 step from x
// (the RK4 step as its own interpolant). Returns the step length `s` and the state there.
template <class Crossed>
std::pair<double, RobotState> locate(const RobotPlant& plant, const RobotState& x, double V, double h,
                                     Crossed crossed) {
  double lo = 0.0, hi = h;
  RobotState at_hi = x;
  plant.rk4_step(at_hi, V, h);
  for (int i = 0; i < 200 && hi - lo > 1e-15 * h; ++i) {
    const double mid = 0.5 * (lo + hi);
    RobotState y = x;
    plant.rk4_step(y, V, mid);
    if (crossed(y)) {
      hi = mid;
      at_hi = y;
    } else {
      lo = mid;
    }
  }
  return {hi, at_hi};
}

// The state at t = dead_time from rest at θ_0 with 0 V (RK4 steps of o.step, the last one shortened).
RobotState dead_start(const RobotPlant& plant, double theta0, const LimitOptions& o) {
  RobotState x{theta0, 0.0, 0.0, 0.0};
  if (o.dead_time <= 0) return x;
  const long n = std::max(1L, static_cast<long>(std::ceil(o.dead_time / o.step - 1e-9)));
  plant.advance(x, 0.0, o.dead_time, static_cast<int>(n));
  return x;
}

// Brake at −V from the switch state until θ̇ comes back to 0: the state there (or at the horizon).
RobotState brake_to_rest(const RobotPlant& plant, RobotState x, double V, const LimitOptions& o,
                         double& elapsed, double& peak_omega) {
  const auto stopped = [](const RobotState& y) { return y.theta_dot >= 0.0; };
  elapsed = 0.0;
  if (stopped(x)) return x;
  while (elapsed < o.horizon) {
    const RobotState before = x;
    plant.rk4_step(x, -V, o.step);
    if (stopped(x)) {
      const auto [s, at] = locate(plant, before, -V, o.step, stopped);
      elapsed += s;
      peak_omega = std::max(peak_omega, std::abs(at.omega));
      return at;
    }
    elapsed += o.step;
    peak_omega = std::max(peak_omega, std::abs(x.omega));
  }
  return x;
}

}  // namespace

double static_limit(const plant::Motorcycle& m, double v_max) {
  if (!std::isfinite(v_max) || !(v_max > 0)) {
    throw InvalidArgument(fmt::format("static_limit: v_max is {}: it must be finite and positive", v_max));
  }
  const plant::RobotParameters& p = m.parameters();
  const double stall = m.motor_torque(v_max, 0.0);  // eq. (2.11) at ω = 0: K_t v_max / R_m
  const double gravity = p.g * m.B1();              // eq. (2.6) at rest: g B_1 sin θ
  return stall >= gravity ? kHalfPi : std::asin(stall / gravity);
}

double static_limit(const plant::Motorcycle& m) { return static_limit(m, m.parameters().V_max); }

double static_limit(const RobotPlant& plant_in, double v_max) {
  if (!std::isfinite(v_max) || !(v_max > 0)) {
    throw InvalidArgument(fmt::format("static_limit: v_max is {}: it must be finite and positive", v_max));
  }
  // At rest the bridge of a shutdown driver holds at most its limit too.
  const RobotPlant plant = plant_in.with_limiting_driver();
  const plant::Motorcycle& m = plant.motorcycle();
  // Without a chain, eq. (2.11) as static_limit(m, v_max) computes it (the same rounding).
  const double motor =
      plant.options().power_chain ? plant.motor_torque(v_max, 0.0) : m.motor_torque(v_max, 0.0);
  const double stall = motor - plant.friction_torque(0.0);
  const double gravity = m.parameters().g * m.B1();
  if (stall <= 0) return 0.0;
  return stall >= gravity ? kHalfPi : std::asin(stall / gravity);
}

FullPush full_push_from_rest(const RobotPlant& plant, double theta0, const LimitOptions& o) {
  check_options(plant, o);
  check_lean(theta0);
  const double V = resolved_v_max(plant.motorcycle(), o);
  RobotState x = dead_start(plant, theta0, o);
  const auto upright = [](const RobotState& y) { return y.theta <= 0.0; };
  double t = o.dead_time;
  // θ > 0, θ̇ >= 0 and θ̈ >= 0 under the full push: the invariant set of the doc; from here θ never
  // decreases under the full push, and by the comparison argument no input does better.
  const auto turned_back = [&](const RobotState& y) {
    return y.theta > 0.0 && y.theta_dot >= 0.0 && plant.derivative(y, V).theta_dot >= 0.0;
  };
  if (x.theta >= kHalfPi || turned_back(x)) return {false, t, x};
  while (t < o.horizon + o.dead_time) {
    const RobotState before = x;
    plant.rk4_step(x, V, o.step);
    if (upright(x)) {
      const auto [s, at] = locate(plant, before, V, o.step, upright);
      return {true, t + s, at};
    }
    t += o.step;
    if (x.theta >= kHalfPi || turned_back(x)) return {false, t, x};
  }
  return {false, t, x};
}

Recovery bang_bang_recovery(const RobotPlant& plant, double theta0, const LimitOptions& o) {
  const FullPush push = full_push_from_rest(plant, theta0, o);
  Recovery r;
  if (!push.reaches_upright) return r;
  const double V = resolved_v_max(plant.motorcycle(), o);

  // θ at the end of the brake for a switch at t1 after the dead start: θ > 0 for t1 = 0 (at rest
  // already, or braking at once stops the fall at a larger lean), < 0 for t1 = the full push's
  // arrival at θ = 0 (θ̇ < 0 there); continuous in between.
  const RobotState start = dead_start(plant, theta0, o);
  struct Shot {
    RobotState end;
    double time, peak_omega;
  };
  const auto shoot = [&](double t1) {
    const int n = std::max(1, static_cast<int>(std::ceil(t1 / o.step)));
    RobotState x = start;
    double peak = std::abs(start.omega);
    for (int i = 0; i < n; ++i) {
      plant.rk4_step(x, V, t1 / n);
      peak = std::max(peak, std::abs(x.omega));
    }
    double braking = 0.0;
    const RobotState end = brake_to_rest(plant, x, V, o, braking, peak);
    return Shot{end, o.dead_time + t1 + braking, peak};
  };

  double lo = 0.0, hi = push.time - o.dead_time;
  Shot best = shoot(hi);
  double best_t1 = hi;
  for (int i = 0; i < 100 && hi - lo > 1e-14 * (push.time - o.dead_time); ++i) {
    const double mid = 0.5 * (lo + hi);
    const Shot s = shoot(mid);
    if (std::abs(s.end.theta) < std::abs(best.end.theta)) {
      best = s;
      best_t1 = mid;
    }
    if (s.end.theta > 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const plant::RobotParameters& p = plant.motorcycle().parameters();
  r.recovers = true;
  r.switch_time = o.dead_time + best_t1;
  r.time = best.time;
  r.peak_wheel_speed = best.peak_omega;
  r.final_state = best.end;
  // Holding (0, 0, ω_f) needs T = 0 in eq. (2.12): K_t / R_m (V − K_e ω_f) = T_f(ω_f).
  const double omega_f = best.end.omega;
  const double friction = plant.friction_torque(omega_f);
  r.hold_voltage = p.K_e * omega_f + friction * p.R_m / p.K_t;
  // The motor torque is nondecreasing in the input: some input in [−V, V] gives T_f(ω_f) when T_f
  // lies between the torques of the two extremes (through the power chain, if any).
  r.holdable = plant.motor_torque(-V, omega_f) <= friction && friction <= plant.motor_torque(V, omega_f);
  return r;
}

FromRestLimit from_rest_limit(const RobotPlant& plant_in, const LimitOptions& o) {
  check_options(plant_in, o);
  FromRestLimit out;
  // A shutdown driver: the limiting driver's limit, an upper bound (see FromRestLimit::upper_bound).
  out.upper_bound = plant_in.shuts_down();
  const RobotPlant plant = plant_in.with_limiting_driver();
  const double V = resolved_v_max(plant.motorcycle(), o);
  out.static_limit = static_limit(plant, V);
  // Beyond the static limit the robot at rest is already in the invariant set (θ̈ > 0 under any
  // input), so the search runs on (0, θ_s); just below π/2 when the motor holds any lean.
  double lo = 0.0, hi = std::min(out.static_limit, kHalfPi * (1.0 - 1e-9));
  const bool cap = o.search_max > 0 && o.search_max < hi;
  if (cap) hi = o.search_max;
  ++out.evaluations;
  if (full_push_from_rest(plant, hi, o).reaches_upright) {
    lo = hi;
    out.capped = cap;
  } else {
    // The recovering leans are an interval (monotonicity in θ_0), so bisection finds its end.
    while (hi - lo > o.resolution) {
      const double mid = 0.5 * (lo + hi);
      ++out.evaluations;
      (full_push_from_rest(plant, mid, o).reaches_upright ? lo : hi) = mid;
    }
  }
  out.theta0 = lo;
  out.upper = hi;
  if (lo > 0 && o.recovery) out.recovery = bang_bang_recovery(plant, lo, o);
  return out;
}

FromRestLimit from_rest_limit(const plant::Motorcycle& m, const LimitOptions& o) {
  return from_rest_limit(RobotPlant(m), o);
}

}  // namespace motobalance::robot
