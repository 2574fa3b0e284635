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

/// "sha256:" and the 64 hex digits of the SHA-256 of `text` (plant::sha256_hex): tells whether a
/// log is the very one a robot file came from.
std::string log_checksum(std::string_view text);

/// The robot file of the identified robot (Identification::robot) as plant::robot_file_text
/// writes it: a header naming the logs (name and checksum), the date and the prior; every key of
/// [robot] and the hardware tables; the prior's [scenarios]; and [sources] marking each value of
/// Identification::parameters "measured: identified from <logs>, <date>" or "prior: <origin>"
/// (the prior's other [sources] entries kept).
std::string robot_file_text(const Identification& id, const plant::RobotSource& prior,
                            const std::vector<LogSource>& logs, const std::string& date);

}  // namespace motobalance::identify
