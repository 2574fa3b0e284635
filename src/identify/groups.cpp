// The groups of a robot file and the robot file of given groups (docs/identification.md,
// "Mapping back to a robot file").
#include "motobalance/identify/groups.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/motorcycle.hpp"

namespace motobalance::identify {

const std::array<GroupInfo, kGroups>& group_table() {
  static const std::array<GroupInfo, kGroups> table{{
      {"a", "1/(V s^2)", "K_t / (R_m I_w): motor voltage to wheel acceleration"},
      {"K_e", "V s/rad", "back-EMF constant"},
      {"c", "rad/s^2", "tau_c / I_w: the Coulomb friction's deceleration of the wheel"},
      {"U", "V", "R_m I_lim: the voltage margin at which the driver limits the current"},
      {"alpha", "1/s^2", "g B_1 / J: the square of the unstable pole"},
      {"gamma", "1/(V s^2)", "K_t / (R_m J): motor voltage to lean acceleration"},
      {"delay", "s", "the command's mean delay within the tick"},
  }};
  return table;
}

namespace {

const plant::RobotParameters& parameters_of(const plant::RobotSource& robot) {
  if (!robot.robot) {
    throw InvalidArgument(
        fmt::format("{}: a [model] robot file has no motor constants to identify: the prior must "
                    "be a [robot] file",
                    robot.origin));
  }
  return *robot.robot;
}

}  // namespace

GroupValues groups_of(const plant::RobotSource& robot) {
  const plant::RobotParameters& p = parameters_of(robot);
  const plant::RobotHardware& hw = robot.hardware;
  if (hw.actuator.viscous_friction > 0) {
    throw InvalidArgument(fmt::format(
        "{}: [actuator] viscous_friction is {} N m s/rad: the identification assumes 0 (viscous friction and "
        "the back-EMF enter the wheel's pole together, only their sum is identifiable)",
        robot.origin, hw.actuator.viscous_friction));
  }
  const plant::Motorcycle m(p);
  const double J = m.A1() - p.I_w_C;
  const double km = p.K_t / p.R_m;
  GroupValues g{};
  g[static_cast<std::size_t>(Group::kA)] = km / p.I_w_C;
  g[static_cast<std::size_t>(Group::kKe)] = p.K_e;
  g[static_cast<std::size_t>(Group::kC)] = hw.actuator.coulomb_friction / p.I_w_C;
  g[static_cast<std::size_t>(Group::kU)] = p.R_m * hw.power.driver_current_limit;
  g[static_cast<std::size_t>(Group::kAlpha)] = p.g * m.B1() / J;
  g[static_cast<std::size_t>(Group::kGamma)] = km / J;
  g[static_cast<std::size_t>(Group::kDelay)] =
      hw.timing.computation_delay + 0.5 * hw.timing.computation_jitter;
  return g;
}

plant::RobotSource robot_with_groups(const plant::RobotSource& prior, const GroupValues& g) {
  const plant::RobotParameters& p0 = parameters_of(prior);
  for (std::size_t i = 0; i < kGroups; ++i) {
    const bool may_be_zero =
        i == static_cast<std::size_t>(Group::kC) || i == static_cast<std::size_t>(Group::kDelay);
    if (!std::isfinite(g[i]) || g[i] < 0 || (!may_be_zero && g[i] == 0)) {
      throw InvalidArgument(fmt::format("no robot has the group {} = {} {}: it must be finite and {}",
                                        group_table()[i].key, g[i], group_table()[i].unit,
                                        may_be_zero ? "non-negative" : "positive"));
    }
  }
  const double a = g[static_cast<std::size_t>(Group::kA)];
  const double alpha = g[static_cast<std::size_t>(Group::kAlpha)];
  const double gamma = g[static_cast<std::size_t>(Group::kGamma)];
  const double km = p0.K_t / p0.R_m;
  const double Iw = km / a;
  const double J = km / gamma;
  const double B1 = alpha * J / p0.g;
  const double M = B1 - p0.m_w * p0.l_AC;           // m_r l_AB
  const double Q = J - p0.m_w * p0.l_AC * p0.l_AC;  // m_r l_AB² + I_r^B
  if (!(M > 0) || !(Q > 0)) {
    throw InvalidArgument(fmt::format(
        "no robot has alpha = {} 1/s^2 and gamma = {} 1/(V s^2) with the prior's wheel (m_w = {} kg at l_AC "
        "= {} "
        "m): the body's mass moment B_1 - m_w l_AC = {} kg m and inertia J - m_w l_AC^2 = {} kg m^2 must be "
        "positive",
        alpha, gamma, p0.m_w, p0.l_AC, M, Q));
  }
  double l_AB = p0.l_AB;
  double I_r = Q - M * l_AB;
  if (I_r < 0.1 * Q) {  // the prior's l_AB would leave the rod almost no inertia of its own
    l_AB = 0.5 * Q / M;
    I_r = 0.5 * Q;
  }
  plant::RobotSource out = prior;
  plant::RobotParameters& p = *out.robot;
  p.K_e = g[static_cast<std::size_t>(Group::kKe)];
  p.I_w_C = Iw;
  p.l_AB = l_AB;
  p.m_r = M / l_AB;
  p.I_r_B = I_r;
  p.validate();
  plant::RobotHardware& hw = out.hardware;
  hw.actuator.coulomb_friction = g[static_cast<std::size_t>(Group::kC)] * Iw;
  hw.power.driver_current_limit = g[static_cast<std::size_t>(Group::kU)] / p0.R_m;
  const double delay = g[static_cast<std::size_t>(Group::kDelay)];
  if (delay > hw.timing.ts) {
    throw InvalidArgument(
        fmt::format("no robot has the delay {} s: it must be at most the period {} s", delay, hw.timing.ts));
  }
  hw.timing.computation_delay = std::max(0.0, delay - 0.5 * hw.timing.computation_jitter);
  return out;
}

}  // namespace motobalance::identify
