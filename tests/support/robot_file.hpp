// Robot files written in the plant tests.
#pragma once

#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/robot.hpp"

namespace motobalance::testing {

/// A complete [robot] table with the kit's parameters (thesis Table 2.1); V_max is written as an
/// integer, which must read as a number.
inline const std::string kKitRobotTable = R"([robot]
m_r = 0.2948
m_w = 0.0695
l_AB = 0.065
l_AC = 0.13
I_r_B = 4.46e-4
I_w_C = 8.68e-5
K_e = 0.019
K_t = 0.019
R_m = 6.48
g = 9.81
V_max = 12
)";

/// The message of the ParseError that parsing `text` as the robot file `name` raises ("" when the
/// file parses).
inline std::string robot_file_error(const std::string& text, const std::string& name) {
  try {
    plant::parse_robot_file(text, name);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace motobalance::testing
