// Robot files written by the program (an identified robot, docs/robot-files.md): the TOML text
// that plant::parse_robot_file reads back to the same numbers, bit for bit.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "motobalance/plant/robot.hpp"
#include "motobalance/plant/robot_hardware.hpp"
#include "motobalance/plant/robot_scenarios.hpp"

namespace motobalance::plant {

/// What a robot file holds, to be written.
/// - `robot`, `hardware`: the [robot] table and every key of [sensors], [actuator], [power] and
///   [timing] (all written, so that the file does not depend on the kit's defaults of the day).
/// - `sources`: the [sources] table, key (of [robot] or a hardware table) → "kind: note", kind
///   one of plant::provenance_kinds() ("measured: identified from wheel.log", "prior: kit.toml").
/// - `comments`: the header, one "# " line each (a text with newlines makes several lines).
/// - `scenarios`: the [scenarios] table when set (an empty one: a file without unknowns); nullopt
///   leaves it out (a reader then takes the kit's sets).
struct RobotFileContents {
  RobotParameters robot{};
  RobotHardware hardware{};
  std::map<std::string, std::string> sources;
  std::vector<std::string> comments;
  std::optional<std::vector<ScenarioSet>> scenarios;
};

/// The TOML text of a robot file. Numbers are written in the shortest form that reads back as the
/// same double (with a ".0" where that form is an integer, so every number is a TOML float and
/// none is an integer beyond 2^53); strings are TOML basic strings, escaped. Keys in the order of
/// plant::parameter_table() and plant::hardware_keys(), [sources] in key order.
/// Throws InvalidArgument when the contents are not a valid robot file: a parameter or hardware
/// value out of its rule (RobotParameters::validate, plant::validate), a scenario set that does
/// not expand (plant::expand_scenarios), a [sources] key that is no key of [robot] or the hardware
/// tables, or a source text that does not start with a provenance kind.
std::string robot_file_text(const RobotFileContents& contents);

}  // namespace motobalance::plant
