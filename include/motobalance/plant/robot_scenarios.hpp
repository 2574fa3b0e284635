// What the robot file does not know for sure: the scenario sets of the table [scenarios] (each a
// hardware key and the values it may take) and where every hardware number comes from (the
// table [sources] and the kit's defaults), docs/robot-files.md "Scenarios and sources".
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "motobalance/plant/robot_hardware.hpp"

namespace motobalance::plant {

/// One unknown: a hardware key (plant::hardware_keys()) and the values the robot may have.
struct ScenarioSet {
  std::string key;
  std::vector<double> values;
};

/// One scenario: the nominal hardware with one key set to one of its set's values.
/// `name` reads "key = value".
struct Scenario {
  std::string name;
  std::string key;
  double value = 0.0;
  RobotHardware hardware;
};

/// The kit's scenario sets, used when a robot file has no [scenarios] table (each range and why in
/// docs/robot-files.md): the driver's current limit, the wheel's Coulomb friction, the encoder's
/// counts per revolution, the IMU output's age, the computation delay and its jitter.
std::vector<ScenarioSet> kit_scenario_sets();

/// The hardware key named `key`, or nullptr.
const HardwareKey* find_hardware_key(std::string_view key);

/// Every scenario of `sets` around `nominal`, set by set and value by value, in order. A value
/// equal to the nominal one is kept (it names the nominal point of its set). Throws
/// InvalidArgument naming the key and the value when the key is unknown, the value breaks the
/// key's rule or the hardware it makes is not valid (plant::validate).
std::vector<Scenario> expand_scenarios(const RobotHardware& nominal, const std::vector<ScenarioSet>& sets);

/// Where a number comes from.
/// - "thesis", "datasheet", "specification" (the vendor's product specification): a source;
/// - "measured": measured on the robot (only a robot file's [sources] can say so);
/// - "assumption": no source gives it (the scenario sets carry its range);
/// - "prior": kept from the prior robot file an identified file was made from (the experiments do
///   not identify it; only a robot file's [sources] can say so);
/// - "robot file": set by the robot file without a [sources] entry.
struct Provenance {
  std::string kind;
  std::string note;  ///< the document and table, or why it is assumed
};

/// The source of the kit's default of `key` (every hardware key has one). Throws InvalidArgument
/// for an unknown key.
Provenance default_provenance(std::string_view key);

/// The kinds a [sources] entry may start with.
const std::vector<std::string>& provenance_kinds();

}  // namespace motobalance::plant
