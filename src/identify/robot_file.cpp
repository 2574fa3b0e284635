// The identified robot written as a robot file (docs/robot-files.md), with its provenance.
#include "motobalance/identify/robot_file.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <map>

namespace motobalance::identify {

std::string log_checksum(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  return fmt::format("fnv1a64:{:016x}", h);
}

namespace {

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number(double v) { return fmt::format("{:.17g}", v); }

}  // namespace

std::string robot_file_text(const Identification& id, const plant::RobotSource& prior,
                            const std::vector<LogSource>& logs, const std::string& date) {
  std::string out = fmt::format("# Identified by motobalance identify, {}, from:\n", date);
  std::string from;
  for (const LogSource& l : logs) {
    out += fmt::format("#   {} ({})\n", l.name, l.checksum);
    from += (from.empty() ? "" : ", ") + fmt::format("{} ({})", l.name, l.checksum);
  }
  out += fmt::format(
      "# with the prior robot {} ({}); each value is marked identified (from the logs) or prior.\n",
      toml_string(prior.name), prior.origin);
  const plant::RobotParameters& p = *id.robot.robot;
  std::map<std::string, const ParameterValue*> marks;
  for (const ParameterValue& v : id.parameters) marks[v.key] = &v;
  const auto mark = [&](const std::string& key) {
    const auto it = marks.find(key);
    return it != marks.end() && it->second->identified ? std::string("identified")
                                                       : fmt::format("prior ({})", prior.origin);
  };
  out += "\n[robot]\n";
  out += fmt::format("name = {}\n", toml_string(prior.name + " (identified)"));
  for (const plant::ParameterInfo& info : plant::parameter_table()) {
    out += fmt::format("{} = {}  # {}, {}\n", info.key, number(p.*info.member), info.unit, mark(info.key));
  }
  plant::RobotHardware hw = id.robot.hardware;
  std::string table;
  for (const plant::HardwareKey& k : plant::hardware_keys()) {
    if (table != k.table) {
      table = k.table;
      out += fmt::format("\n[{}]\n", table);
      for (const plant::HardwareChoiceKey& c : plant::hardware_choice_keys()) {
        if (table == c.table)
          out += fmt::format("{} = {}  # {}\n", c.key, toml_string(c.choices[c.get(hw)]), mark(c.key));
      }
    }
    out += fmt::format("{} = {}  # {}, {}\n", k.key, number(*k.field(hw)), k.unit, mark(k.key));
  }
  out += "\n[scenarios]\n";
  for (const plant::ScenarioSet& s : prior.scenarios) {
    std::string values;
    for (double v : s.values) values += (values.empty() ? "" : ", ") + number(v);
    out += fmt::format("{} = [{}]\n", s.key, values);
  }
  out += "\n[sources]\n";
  std::map<std::string, std::string> sources = prior.sources;
  for (const ParameterValue& v : id.parameters) {
    if (!v.identified) continue;
    for (const plant::HardwareKey& k : plant::hardware_keys()) {
      if (v.key == k.key) sources[v.key] = fmt::format("measured: identified from {}, {}", from, date);
    }
  }
  for (const auto& [key, text] : sources) out += fmt::format("{} = {}\n", key, toml_string(text));
  return out;
}

}  // namespace motobalance::identify
