// The parameter groups the identification experiments can estimate (docs/identification.md): the
// combinations of the robot file's numbers on which the sampled outputs depend, and the mapping
// from groups back to a robot file.
#pragma once

#include <array>
#include <cstddef>

#include "motobalance/plant/robot.hpp"

namespace motobalance::identify {

/// The groups, in the order of GroupValues:
/// - kA     a = K_t / (R_m I_w)   1/(V s²), voltage to wheel acceleration (frame held);
/// - kKe    K_e                   V s/rad, back-EMF constant (the wheel's pole is a K_e);
/// - kC     c = τ_c / I_w         rad/s², the Coulomb friction's deceleration of the wheel;
/// - kU     U = R_m I_lim         V, the voltage margin beyond which the driver limits the current;
/// - kAlpha α = g B_1 / J         1/s², the square of the unstable pole (J = A_1 − I_w);
/// - kGamma γ = K_t / (R_m J)     1/(V s²), voltage to lean acceleration;
/// - kDelay τ                     s, the mean delay of the command within the tick
///                                (computation_delay + computation_jitter / 2).
enum class Group : std::size_t { kA, kKe, kC, kU, kAlpha, kGamma, kDelay };
inline constexpr std::size_t kGroups = 7;

/// One value per Group.
using GroupValues = std::array<double, kGroups>;

/// A group's key (as in JSON and messages), unit and description.
struct GroupInfo {
  const char* key;
  const char* unit;
  const char* description;
};
/// The seven groups in Group order: "a", "K_e", "c", "U", "alpha", "gamma", "delay".
const std::array<GroupInfo, kGroups>& group_table();

/// The groups of a [robot] file (its parameters, [actuator] coulomb_friction, [power]
/// driver_current_limit and [timing]). Throws InvalidArgument for a [model] file (its matrices
/// do not give the motor's constants) and for viscous friction b > 0 (b and K_e enter the wheel's
/// pole together: the groups assume b = 0).
GroupValues groups_of(const plant::RobotSource& robot);

/// A robot file with the groups `g` (the mapping of docs/identification.md): K_t, R_m, m_w, l_AC,
/// g and V_max kept from `prior`, K_e = g[kKe], I_w^C = K_t / (R_m a), J = K_t / (R_m γ),
/// B_1 = α J / g; then m_r l_AB = B_1 − m_w l_AC and m_r l_AB² + I_r^B = J − m_w l_AC² with l_AB kept
/// from the prior (m_r and I_r^B follow) unless that leaves I_r^B below a tenth of J − m_w l_AC²,
/// when l_AB is chosen so that I_r^B is half of it; τ_c = c I_w, I_lim = U / R_m, computation_delay
/// = max(0, τ − computation_jitter / 2). Every other hardware number is the prior's. Any such file
/// has the groups `g` (groups_of gives them back to rounding) and so the same sampled outputs.
/// Throws InvalidArgument when no robot has them: a group not finite and positive (c and τ may be
/// 0), B_1 <= m_w l_AC or J <= m_w l_AC² (the wheel's own moments exceed the body's), or the delay
/// beyond the period.
plant::RobotSource robot_with_groups(const plant::RobotSource& prior, const GroupValues& g);

}  // namespace motobalance::identify
