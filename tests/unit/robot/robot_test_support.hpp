// What several robot-layer tests build on: the degree, the kit's motorcycle and a power chain
// limited by its driver or its boost converter alone.
#pragma once

#include <numbers>

#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/robot/robot_plant.hpp"

namespace motobalance::robot::robot_test {

inline constexpr double kDeg = std::numbers::pi / 180.0;

/// The kit Rev2's motorcycle (plant::kit_rev2), built once.
inline const plant::Motorcycle& kit() {
  static const plant::Motorcycle m(plant::kit_rev2());
  return m;
}

/// A chain whose boost converter never limits (only the driver does, at `limit` A, the way `mode`
/// says).
inline PlantOptions driver_only(double limit,
                                plant::DriverOvercurrent mode = plant::DriverOvercurrent::kLimit) {
  PlantOptions o;
  o.power_chain = true;
  o.power.boost_input_current_limit = 1e6;
  o.power.cell_max_current = 1e6;
  o.power.cell_resistance = 0.0;
  o.power.driver_current_limit = limit;
  o.power.driver_overcurrent = mode;
  return o;
}

/// A chain whose driver never limits (only the boost converter does): 1 A from a 3.6 V cell of
/// 0.1 Ω at 80 %: P_avail = 0.8 (3.6 − 0.1) 1 = 2.8 W.
inline PlantOptions boost_only() {
  PlantOptions o;
  o.power_chain = true;
  o.power.cell_voltage = 3.6;
  o.power.cell_resistance = 0.1;
  o.power.boost_efficiency = 0.8;
  o.power.boost_input_current_limit = 1.0;
  o.power.driver_current_limit = 1e6;
  return o;
}

}  // namespace motobalance::robot::robot_test
