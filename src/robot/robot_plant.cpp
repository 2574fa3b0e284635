// The simulated robot's plant: the coefficients of eqs. (2.6)-(2.12) and of the power chain,
// computed once.
#include "motobalance/robot/robot_plant.hpp"

#include <fmt/format.h>

#include <limits>

#include "motobalance/core/error.hpp"

namespace motobalance::robot {

RobotPlant::RobotPlant(const plant::Motorcycle& m, const PlantOptions& options) : m_(m), options_(options) {
  const auto check = [](double v, const char* name, bool positive) {
    if (!std::isfinite(v) || (positive ? !(v > 0) : !(v >= 0))) {
      throw InvalidArgument(fmt::format("plant option {} is {}: it must be finite and {}", name, v,
                                        positive ? "positive" : "not negative"));
    }
  };
  check(options.viscous_friction, "viscous_friction", false);
  check(options.coulomb_friction, "coulomb_friction", false);
  check(options.coulomb_smoothing, "coulomb_smoothing", true);
  const plant::RobotParameters& p = m.parameters();
  const double J = m.A1() - p.I_w_C;  // the body's inertia about the pivot
  motor_ = options.motor_connected;
  clamped_ = options.clamped_frame;
  friction_ = options.viscous_friction > 0 || options.coulomb_friction > 0;
  km_ = p.K_t / p.R_m;  // eq. (2.11): T_m = K_t / R_m (V - K_e ω)
  ke_ = p.K_e;
  gb_over_j_ = p.g * m.B1() / J;
  inv_j_ = 1.0 / J;
  inv_iw_ = 1.0 / p.I_w_C;
  b_ = options.viscous_friction;
  tau_c_ = options.coulomb_friction;
  inv_omega_c_ = 1.0 / options.coulomb_smoothing;
  rm_ = p.R_m;
  if (options.power_chain) {
    plant::RobotHardware hw;
    hw.power = options.power;
    try {
      plant::validate(hw);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(fmt::format("plant option power: {}", e.what()));
    }
    const plant::PowerParameters& pw = options.power;
    chain_ = true;
    clamp_current_ = pw.driver_overcurrent == plant::DriverOvercurrent::kLimit;
    shutdown_ = pw.driver_overcurrent == plant::DriverOvercurrent::kShutdown;
    i_drv_ = pw.driver_current_limit;
    retry_ = pw.driver_retry_time;
    // The cell's power (V_oc − R_c I) I grows with I up to I = V_oc / (2 R_c): the boost converter
    // draws the most power at the smallest of that, its own limit and the cell's rating.
    const double peak = pw.cell_resistance > 0 ? pw.cell_voltage / (2.0 * pw.cell_resistance)
                                               : std::numeric_limits<double>::infinity();
    const double i_in = std::min({pw.boost_input_current_limit, pw.cell_max_current, peak});
    p_avail_ = pw.boost_efficiency * (pw.cell_voltage - pw.cell_resistance * i_in) * i_in;
  }
}

RobotPlant RobotPlant::with_limiting_driver() const {
  PlantOptions o = options_;
  if (o.power_chain) o.power.driver_overcurrent = plant::DriverOvercurrent::kLimit;
  return RobotPlant(m_, o);
}

}  // namespace motobalance::robot
