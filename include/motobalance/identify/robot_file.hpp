// The robot file of an identification: the identified robot as TOML, every value marked identified
// or prior, with the logs it came from (name and checksum) and the date.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motobalance/identify/identify.hpp"

namespace motobalance::identify {

/// A log an identification read: its name as given and the checksum of its bytes.
struct LogSource {
  std::string name;
  std::string checksum;  ///< log_checksum of the file's text
};

/// "fnv1a64:" and the 16 hex digits of the 64-bit FNV-1a hash of `text` (Fowler, Noll, Vo): a
/// checksum that tells whether a log is the one a robot file came from (not a cryptographic hash).
std::string log_checksum(std::string_view text);

/// The TOML text of the identified robot (Identification::robot): a comment block naming the logs
/// (name and checksum), the date and the prior; [robot] with every parameter, each followed by a
/// comment "identified" or "prior (<the prior's origin>)"; every key of [sensors], [actuator],
/// [power] and [timing]; the prior's [scenarios]; and [sources] for the hardware keys the
/// identification set ("measured: identified from <logs>, <date>") besides the prior's own.
/// plant::parse_robot_file reads it back to the same numbers (written with 17 significant digits).
std::string robot_file_text(const Identification& id, const plant::RobotSource& prior,
                            const std::vector<LogSource>& logs, const std::string& date);

}  // namespace motobalance::identify
