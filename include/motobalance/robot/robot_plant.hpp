// The nonlinear motorcycle as the simulated robot integrates it: eqs. (2.6)-(2.12) with sin θ,
// optional wheel friction, an optional power chain (cell, boost rail, current-limited driver), a
// fixed-step RK4 and the wheel angle the encoder counts.
#pragma once

#include <algorithm>
#include <cmath>

#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/plant/robot_hardware.hpp"

namespace motobalance::robot {

/// The simulated robot's state: plant::Motorcycle's x = [θ, θ̇, ω] and the wheel angle φ relative to
/// the body (φ' = ω, what the encoder counts). SI units, radians.
struct RobotState {
  double theta = 0.0;      ///< rad, lean
  double theta_dot = 0.0;  ///< rad/s
  double omega = 0.0;      ///< rad/s, wheel speed relative to the body
  double phi = 0.0;        ///< rad, wheel angle relative to the body
};

/// How the plant is run.
/// - `motor_connected`: false leaves the motor open-circuit (no torque at all, not even the
///   back-EMF braking K_t K_e ω / R_m that a short circuit V_m = 0 gives): the plant is then a
///   frictionless double pendulum whose energy is conserved.
/// - `viscous_friction` b (N m s/rad), `coulomb_friction` τ_c (N m), `coulomb_smoothing` ω_c
///   (rad/s, > 0): the wheel-bearing torque T_f = b ω + τ_c tanh(ω / ω_c) opposing the wheel's motion
///   relative to the body. tanh instead of sign(ω) keeps the right-hand side smooth, so RK4 keeps its
///   order and there is no chattering at ω = 0; below |ω| ≈ ω_c the Coulomb term acts like a
///   viscous one of slope τ_c / ω_c (there is no true stiction).
/// - `power_chain`: the voltage V the plant is given is the duty times the nominal rail,
///   d · power.rail_voltage, and what reaches the motor goes through the chain of `power`
///   (RobotPlant::motor_voltage); false: V reaches the motor as it is (the ideal actuator).
/// - `clamped_frame`: the frame held still on its stand (the wheel experiment): θ and θ̇ keep
///   their values (θ̇ = 0 expected) and only the wheel moves, I_w ω̇ = T, T = K_t I − T_f(ω); the
///   motor, friction and power chain as above.
struct PlantOptions {
  bool motor_connected = true;
  bool clamped_frame = false;
  double viscous_friction = 0.0;
  double coulomb_friction = 0.0;
  double coulomb_smoothing = 0.1;
  bool power_chain = false;
  plant::PowerParameters power{};
};

/// The motor driver's state under driver_overcurrent = "shutdown": the bridge is off (the motor
/// open-circuit) until `retry_at` (s, the run's time).
struct DriverState {
  bool off = false;
  double retry_at = 0.0;
};

/// plant::Motorcycle::dynamics with its coefficients computed once, plus friction:
///   J θ̈ = g B_1 sin θ − T,   I_w (ω̇ + θ̈) = T,   T = K_t I − T_f(ω),   I = (V_m − K_e ω) / R_m,
/// with J = A_1 − I_w (the body's inertia about the pivot) and V_m = V without a power chain
/// (then, with no friction, it equals Motorcycle::dynamics (d = 0) to rounding).
///
/// With a power chain (PlantOptions::power_chain; docs/robot-simulation.md, "Power chain") V is
/// d · V_rail (V_rail the nominal rail) and the motor gets V_m = motor_voltage(V, ω):
/// - the boost converter holds the rail while the power the bridge draws, P = V_m I, stays within
///   P_avail = η (V_oc − R_c I_in) I_in, I_in = min(boost_input_current_limit, cell_max_current,
///   V_oc / (2 R_c)) (the cell's power at the largest input current); beyond it the rail sags so that
///   P = P_avail: V_m (V_m − K_e ω) = R_m P_avail, whose root of the sign of V is
///   V_m = (K_e ω ± sqrt((K_e ω)² + 4 R_m P_avail)) / 2 (closed form, no iteration). A bridge that
///   returns power (P < 0) does not load the rail.
/// - driver_overcurrent = "limit": the current is clamped to ±I_lim, V_m within
///   K_e ω ± R_m I_lim, inside the right-hand side (so it is continuous in the state and RK4 sees it);
/// - "shutdown": the current is not clamped in the right-hand side; rk4_step with a DriverState turns
///   the bridge off (open-circuit motor) when |I| at the start of a step exceeds I_lim and on again
///   at the first step that starts at or after the retry time: the driver acts at the resolution of
///   the RK4 steps.
/// The motor torque K_t I is nondecreasing in V and nonincreasing in ω under every clamp (the proof
/// of docs/robot-simulation.md, "Physical limits", needs this).
class RobotPlant {
 public:
  /// Throws InvalidArgument for negative or non-finite friction, ω_c not finite and > 0, or a power
  /// chain whose parameters break the rules of the robot file's [power] keys.
  explicit RobotPlant(const plant::Motorcycle& m, const PlantOptions& options = {});

  /// The voltage the motor gets for the plant input V at wheel speed ω (V itself without a power
  /// chain; with one, after the rail sag and, in "limit" mode, the driver's current clamp).
  double motor_voltage(double V, double omega) const {
    if (!chain_) return V;
    const double E = ke_ * omega;
    double Vm = V;
    if (clamp_current_) Vm = std::clamp(Vm, E - rm_ * i_drv_, E + rm_ * i_drv_);
    if (Vm * (Vm - E) > rm_ * p_avail_) {
      const double root = std::sqrt(E * E + 4.0 * rm_ * p_avail_);
      Vm = Vm > 0 ? 0.5 * (E + root) : 0.5 * (E - root);
    }
    return Vm;
  }

  /// The motor current I = (V_m − K_e ω) / R_m at plant input V and wheel speed ω (bridge on).
  double motor_current(double V, double omega) const { return (motor_voltage(V, omega) - ke_ * omega) / rm_; }

  /// The motor's torque K_t I at plant input V and wheel speed ω (bridge on; without friction).
  double motor_torque(double V, double omega) const {
    return motor_ ? km_ * (motor_voltage(V, omega) - ke_ * omega) : 0.0;
  }

  /// The wheel-friction torque T_f(ω) = b ω + τ_c tanh(ω / ω_c).
  double friction_torque(double omega) const {
    return friction_ ? b_ * omega + tau_c_ * std::tanh(omega * inv_omega_c_) : 0.0;
  }

  /// The state derivative at voltage V (the bridge on).
  RobotState derivative(const RobotState& x, double V) const { return derivative(x, V, motor_); }

  /// One classical fourth-order Runge-Kutta step of length h at constant V (the bridge on).
  void rk4_step(RobotState& x, double V, double h) const { rk4(x, V, h, motor_); }

  /// One RK4 step of length h from time t with the driver's state. Under "shutdown" the bridge is
  /// turned on again when t >= retry_at, and off (until t + driver_retry_time) when |I| at the
  /// step's start exceeds the limit; the step runs with the motor open-circuit while it is off.
  /// Any other plant: rk4_step(x, V, h).
  void rk4_step(RobotState& x, double V, double h, DriverState& driver, double t) const {
    if (!shutdown_) {
      rk4(x, V, h, motor_);
      return;
    }
    if (driver.off && t >= driver.retry_at) driver.off = false;
    if (!driver.off && std::abs(motor_current(V, x.omega)) > i_drv_) {
      driver.off = true;
      driver.retry_at = t + retry_;
    }
    rk4(x, V, h, motor_ && !driver.off);
  }

  /// `steps` RK4 steps of length duration / steps at constant V (steps >= 1).
  void advance(RobotState& x, double V, double duration, int steps) const {
    const double h = duration / steps;
    for (int i = 0; i < steps; ++i) rk4_step(x, V, h);
  }

  /// This plant with a "limit" driver in place of a "shutdown" one (the same current limit; itself
  /// for any other plant).
  RobotPlant with_limiting_driver() const;
  /// True for a power chain whose driver shuts down at its limit.
  bool shuts_down() const { return shutdown_; }
  /// The largest power the boost converter delivers to the bridge, η (V_oc − R_c I_in) I_in (W;
  /// 0 without a power chain).
  double available_power() const { return p_avail_; }

  const plant::Motorcycle& motorcycle() const { return m_; }
  const PlantOptions& options() const { return options_; }

 private:
  RobotState derivative(const RobotState& x, double V, bool bridge_on) const {
    double T = bridge_on ? km_ * (motor_voltage(V, x.omega) - ke_ * x.omega) : 0.0;
    if (friction_) T -= b_ * x.omega + tau_c_ * std::tanh(x.omega * inv_omega_c_);
    // Held frame: the stand takes the reaction torque, so the wheel alone turns (θ̈ = 0).
    if (clamped_) return {0.0, 0.0, T * inv_iw_, x.omega};
    const double theta_dd = gb_over_j_ * std::sin(x.theta) - T * inv_j_;
    return {x.theta_dot, theta_dd, T * inv_iw_ - theta_dd, x.omega};
  }

  void rk4(RobotState& x, double V, double h, bool bridge_on) const {
    const RobotState k1 = derivative(x, V, bridge_on);
    const RobotState k2 = derivative(axpy(x, 0.5 * h, k1), V, bridge_on);
    const RobotState k3 = derivative(axpy(x, 0.5 * h, k2), V, bridge_on);
    const RobotState k4 = derivative(axpy(x, h, k3), V, bridge_on);
    const double w = h / 6.0;
    x.theta += w * (k1.theta + 2.0 * (k2.theta + k3.theta) + k4.theta);
    x.theta_dot += w * (k1.theta_dot + 2.0 * (k2.theta_dot + k3.theta_dot) + k4.theta_dot);
    x.omega += w * (k1.omega + 2.0 * (k2.omega + k3.omega) + k4.omega);
    x.phi += w * (k1.phi + 2.0 * (k2.phi + k3.phi) + k4.phi);
  }

  static RobotState axpy(const RobotState& x, double a, const RobotState& d) {
    return {x.theta + a * d.theta, x.theta_dot + a * d.theta_dot, x.omega + a * d.omega, x.phi + a * d.phi};
  }

  plant::Motorcycle m_;
  PlantOptions options_;
  bool motor_ = true, friction_ = false, clamped_ = false;
  double km_ = 0, ke_ = 0, gb_over_j_ = 0, inv_j_ = 0, inv_iw_ = 0, b_ = 0, tau_c_ = 0, inv_omega_c_ = 0;
  // The power chain (docs/robot-simulation.md, "Power chain").
  bool chain_ = false, clamp_current_ = false, shutdown_ = false;
  double rm_ = 1.0, i_drv_ = 0.0, p_avail_ = 0.0, retry_ = 0.0;
};

}  // namespace motobalance::robot
