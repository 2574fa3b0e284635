// The identified robot as a robot file (plant::robot_file_text), with its provenance: every value
// marked identified or prior in [sources], the logs and the date in the header.
#include "motobalance/identify/robot_file.hpp"

#include <fmt/format.h>

#include "motobalance/plant/log_checksum.hpp"
#include "motobalance/plant/robot_file_writer.hpp"

namespace motobalance::identify {

std::string log_checksum(std::string_view text) { return "sha256:" + plant::sha256_hex(text); }

std::string robot_file_text(const Identification& id, const plant::RobotSource& prior,
                            const std::vector<LogSource>& logs, const std::string& date) {
  plant::RobotFileContents c;
  c.robot = *id.robot.robot;
  c.robot.name = prior.name + " (identified)";
  c.hardware = id.robot.hardware;
  c.scenarios = prior.scenarios;
  c.comments.push_back(fmt::format("Identified by motobalance identify, {}, from:", date));
  std::string from;
  for (const LogSource& l : logs) {
    c.comments.push_back(fmt::format("  {} ({})", l.name, l.checksum));
    from += (from.empty() ? "" : ", ") + fmt::format("{} ({})", l.name, l.checksum);
  }
  c.comments.push_back(
      fmt::format("with the prior robot \"{}\" ({}); [sources] marks each value measured "
                  "(identified from the logs) or prior.",
                  prior.name, prior.origin));
  c.sources = prior.sources;
  for (const ParameterValue& v : id.parameters) {
    c.sources[v.key] = v.identified ? fmt::format("measured: identified from {}, {}", from, date)
                                    : fmt::format("prior: {}", prior.origin);
  }
  return plant::robot_file_text(c);
}

}  // namespace motobalance::identify
