// The reaction-wheel motorcycle as an inverted pendulum: nonlinear dynamics and linearization.
#pragma once

#include <array>
#include <string_view>

#include "motobalance/lti/state_space.hpp"
#include "motobalance/plant/robot.hpp"

namespace motobalance::plant {

/// State x = [θ, θ̇, ω] (ω: wheel speed relative to the body), input V_m, disturbance d.
class Motorcycle {
 public:
  /// The number of states of the model, x = [θ, θ̇, ω] (a compile-time size: the embedded
  /// controllers the robot runs take it as a template argument).
  static constexpr int kStates = 3;
  /// The number of measured outputs of the SISO plant, y = θ.
  static constexpr int kOutputs = 1;

  /// Throws InvalidArgument for invalid parameters.
  explicit Motorcycle(RobotParameters p);

  const RobotParameters& parameters() const { return p_; }
  /// A_1 = m_r l_AB^2 + m_w l_AC^2 + I_r^B + I_w^C, the body-and-wheel inertia about the pivot (§2.4).
  double A1() const;
  /// B_1 = m_r l_AB + m_w l_AC, the mass moment that gravity acts on (§2.4).
  double B1() const;
  /// Motor torque T_m = K_t / R_m (V_m - K_e ω), eq. (2.11) (inductance neglected, L_m = 0).
  double motor_torque(double V_m, double omega) const;

  /// x' = f(x, u, d) from eqs. (2.6)/(2.18) (with sin θ) and (2.12), solved for θ̈ and ω̇:
  ///   (A_1 - I_w) θ̈ = g B_1 sin θ - T_m + d,   I_w (ω̇ + θ̈) = T_m.
  Eigen::Vector3d dynamics(const Eigen::Vector3d& x, double V_m, double d = 0.0) const;

  /// Analytic Jacobians at the upright equilibrium x = 0, u = 0: A, B of (2.14), C, D of (2.15)
  /// (output θ) and F of (2.19).
  LinearMatrices linearize() const;

 private:
  RobotParameters p_;
};

/// The names of the states in code, files and the firmware ("theta", "theta_dot", "omega"), in
/// the order of x.
const std::array<std::string_view, Motorcycle::kStates>& state_names();
/// The names of the measured outputs of the SISO plant ("theta").
const std::array<std::string_view, Motorcycle::kOutputs>& output_names();

/// The SISO plant u -> θ of (2.14)-(2.15).
lti::StateSpace plant_model(const LinearMatrices& m);
/// The full-state output variant (4.6): C = I, D = 0.
lti::StateSpace full_state_model(const LinearMatrices& m);
/// The linear matrices of a robot source: linearized from its parameters or as given.
LinearMatrices linear_matrices(const RobotSource& source);

}  // namespace motobalance::plant
