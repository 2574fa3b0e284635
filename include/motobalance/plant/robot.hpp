// Physical parameters of the reaction-wheel motorcycle (thesis Table 2.1) and robot files.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motobalance/core/types.hpp"
#include "motobalance/plant/robot_hardware.hpp"
#include "motobalance/plant/robot_scenarios.hpp"

namespace motobalance::plant {

/// The thesis's symbols (Table 2.1), SI units. Every value must be finite and positive.
struct RobotParameters {
  std::string name;
  double m_r;    ///< kg, rod (body) mass
  double m_w;    ///< kg, inertia-wheel mass
  double l_AB;   ///< m, pivot to rod centre of mass
  double l_AC;   ///< m, pivot to wheel axis
  double I_r_B;  ///< kg m^2, rod inertia about its centre of mass
  double I_w_C;  ///< kg m^2, wheel inertia about its axis
  double K_e;    ///< V s/rad, back-EMF constant
  double K_t;    ///< N m/A, torque constant
  double R_m;    ///< ohm, armature resistance
  double g;      ///< m/s^2, gravity
  double V_max;  ///< V, largest motor voltage the driver can apply

  /// Throws InvalidArgument naming the first parameter that is not finite and positive.
  void validate() const;
};

/// A parameter's key, unit and description, in file order (for files, reports and messages).
struct ParameterInfo {
  const char* key;
  const char* unit;
  const char* description;
  double RobotParameters::*member;
};
/// The eleven parameters of the [robot] table, in the order of docs/robot-files.md.
const std::vector<ParameterInfo>& parameter_table();

/// The kit's robot, Table 2.1 of the thesis (the built-in default).
RobotParameters kit_rev2();

/// The robot of the thesis's MATLAB appendix .1: Table 2.1's masses, lengths and motor constants,
/// standard gravity g = 9.80665 and the inertias computed from the geometry (wheel: solid disc of
/// radius R = 0.05 m, I_w^C = m_w R^2 / 2; rod: solid cylinder of radius r = 0.02 m and length
/// l = 0.13 m, I_r^B = m_r (3 r^2 + l^2) / 12; l_AC = l, l_AB = l / 2).
RobotParameters appendix_geometry_robot();

/// Matrices of the linear model x' = A x + B u + F d, y = C x + D u.
struct LinearMatrices {
  Matrix A, B, C, D, F;
};

/// What a robot file describes: physical parameters (a [robot] table, linearized by the
/// Motorcycle model) or matrices given directly (a [model] table, e.g. the thesis's rounded ones).
struct RobotSource {
  std::string name;
  std::string origin;                      ///< "built-in" or the file path
  std::optional<RobotParameters> robot;    ///< set for a [robot] file
  std::optional<LinearMatrices> matrices;  ///< set for a [model] file
  double V_max = 12.0;                     ///< the actuator limit ([robot] V_max or [model] V_max)
  /// Sensors, actuator and timing of the simulated robot: the optional tables [sensors],
  /// [actuator] and [timing] (any key left out keeps the kit's default, plant::kit_hardware()).
  RobotHardware hardware{};
  /// The unknowns as ranges: the table [scenarios] (each key a hardware key, its value an array of
  /// the values the robot may have), or the kit's sets (plant::kit_scenario_sets()) when the file
  /// has no such table; an empty [scenarios] table gives none.
  std::vector<ScenarioSet> scenarios = kit_scenario_sets();
  /// The table [sources]: for a key of [robot] or a hardware key, where the file's value comes from, a text
  /// that starts with one of plant::provenance_kinds() ("measured: scale and stopwatch, 2026-12-01").
  std::map<std::string, std::string> sources{};
  /// The hardware keys the file set (the others keep the kit's defaults).
  std::vector<std::string> file_keys{};
};

/// Where the hardware number of `key` in `robot` comes from: the file's [sources] entry, else
/// "robot file" when the file set the key (RobotSource::file_keys), else the kit default's
/// (plant::default_provenance). Throws InvalidArgument for an unknown key.
Provenance provenance(const RobotSource& robot, std::string_view key);

/// Parses the TOML text of a robot file (see docs/robot-files.md): one of [robot]
/// or [model], then optionally [sensors], [actuator] and [timing] (plant::hardware_keys()),
/// [scenarios] and [sources].
/// `origin` names the file in messages. Throws ParseError for TOML syntax errors, missing,
/// unknown or mistyped keys and for values outside their rule (naming the file, table and key).
RobotSource parse_robot_file(std::string_view text, const std::string& origin);
/// Reads and parses a robot file; ParseError when it cannot be read.
RobotSource load_robot_file(const std::filesystem::path& path);
/// The built-in default: the kit's robot.
RobotSource builtin_robot();

}  // namespace motobalance::plant
