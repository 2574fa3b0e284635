// Nonlinear equations of motion of the motorcycle and their linearization (thesis chapter 2).
#include "motobalance/plant/motorcycle.hpp"

#include <cmath>

#include "motobalance/plant/parameter_box.hpp"

namespace motobalance::plant {

Motorcycle::Motorcycle(RobotParameters p) : p_(std::move(p)) { p_.validate(); }

double Motorcycle::A1() const {
  return p_.m_r * p_.l_AB * p_.l_AB + p_.m_w * p_.l_AC * p_.l_AC + p_.I_r_B + p_.I_w_C;
}

double Motorcycle::B1() const { return p_.m_r * p_.l_AB + p_.m_w * p_.l_AC; }

double Motorcycle::motor_torque(double V_m, double omega) const {
  return p_.K_t / p_.R_m * (V_m - p_.K_e * omega);  // eq. (2.11)
}

Eigen::Vector3d Motorcycle::dynamics(const Eigen::Vector3d& x, double V_m, double d) const {
  const double J = A1() - p_.I_w_C;  // inertia of the body alone about the pivot
  const double Tm = motor_torque(V_m, x(2));
  // eq. (2.6) with generalized force d (2.18) minus eq. (2.12): J θ̈ = g B1 sin θ − T_m + d.
  const double theta_dd = (p_.g * B1() * std::sin(x(0)) - Tm + d) / J;
  // eq. (2.12): I_w (ω̇ + θ̈) = T_m.
  const double omega_d = Tm / p_.I_w_C - theta_dd;
  return {x(1), theta_dd, omega_d};
}

LinearMatrices Motorcycle::linearize() const {
  // The entries of (2.14) come from the formulas the interval enclosure of a parameter box uses
  // (plant/parameter_box.hpp), so the two cannot diverge.
  const LinearEntries<double> e = linear_entries<double>(p_.m_r, p_.m_w, p_.l_AB, p_.l_AC, p_.I_r_B, p_.I_w_C,
                                                         p_.K_e, p_.K_t, p_.R_m, p_.g);
  const double J = A1() - p_.I_w_C;
  LinearMatrices m;
  m.A = Matrix::Zero(3, 3);  // eq. (2.14)
  m.A(0, 1) = 1.0;
  m.A(1, 0) = e.a10;
  m.A(1, 2) = e.a12;
  m.A(2, 0) = e.a20;
  m.A(2, 2) = e.a22;
  m.B = Matrix::Zero(3, 1);
  m.B(1, 0) = e.b1;
  m.B(2, 0) = e.b2;
  m.C = Matrix::Zero(1, 3);  // eq. (2.15)
  m.C(0, 0) = 1.0;
  m.D = Matrix::Zero(1, 1);
  m.F = Matrix::Zero(3, 1);  // eq. (2.19)
  m.F(1, 0) = 1.0 / J;
  m.F(2, 0) = -1.0 / J;
  return m;
}

const std::array<std::string_view, Motorcycle::kStates>& state_names() {
  static constexpr std::array<std::string_view, Motorcycle::kStates> names{"theta", "theta_dot", "omega"};
  return names;
}

const std::array<std::string_view, Motorcycle::kOutputs>& output_names() {
  static constexpr std::array<std::string_view, Motorcycle::kOutputs> names{"theta"};
  return names;
}

lti::StateSpace plant_model(const LinearMatrices& m) { return lti::StateSpace(m.A, m.B, m.C, m.D); }

lti::StateSpace full_state_model(const LinearMatrices& m) {
  const auto n = m.A.rows();
  return lti::StateSpace(m.A, m.B, Matrix::Identity(n, n), Matrix::Zero(n, m.B.cols()));
}

LinearMatrices linear_matrices(const RobotSource& source) {
  if (source.matrices) return *source.matrices;
  return Motorcycle(*source.robot).linearize();
}

}  // namespace motobalance::plant
