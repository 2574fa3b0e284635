// Robot files written by the program: every number in its shortest round-trip form, every table
// in the reader's order, checked as the reader checks it before a byte is returned.
#include "motobalance/plant/robot_file_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motobalance/core/error.hpp"

namespace motobalance::plant {
namespace {

// The shortest text that reads back as `v` (fmt's "{}", Ryu-like shortest round trip), made a
// TOML float: a whole number gets ".0", so none is read as an integer (which would fail beyond 2^53).
std::string number(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// A TOML basic string: quotes, backslashes and control characters escaped.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7F) {
          out += fmt::format("\\u{:04X}", c);
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

bool robot_key(const std::string& key) {
  const auto& t = parameter_table();
  return std::any_of(t.begin(), t.end(), [&](const ParameterInfo& i) { return key == i.key; });
}

void check(const RobotFileContents& c) {
  c.robot.validate();
  validate(c.hardware);
  if (c.scenarios) expand_scenarios(c.hardware, *c.scenarios);
  for (const auto& [key, text] : c.sources) {
    if (!robot_key(key) && find_hardware_key(key) == nullptr) {
      throw InvalidArgument(fmt::format(
          "robot file: [sources] {}: not a key of [robot], [sensors], [actuator], [power] or [timing]", key));
    }
    const auto& kinds = provenance_kinds();
    const bool ok = std::any_of(kinds.begin(), kinds.end(), [&](const std::string& k) {
      return text.rfind(k, 0) == 0 && (text.size() == k.size() || text[k.size()] == ':');
    });
    if (!ok) {
      throw InvalidArgument(fmt::format(
          "robot file: [sources] {} is \"{}\": it must start with a provenance kind (measured, prior, ...)",
          key, text));
    }
  }
}

}  // namespace

std::string robot_file_text(const RobotFileContents& c) {
  check(c);
  std::string out;
  for (const std::string& comment : c.comments) {
    std::size_t start = 0;
    for (;;) {
      const std::size_t end = comment.find('\n', start);
      std::string line = comment.substr(start, end == std::string::npos ? std::string::npos : end - start);
      line.erase(std::remove(line.begin(), line.end(), '\r'), line.end());
      out += line.empty() ? "#\n" : "# " + line + "\n";
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  if (!out.empty()) out += "\n";
  out += "[robot]\nname = " + quoted(c.robot.name) + "\n";
  for (const ParameterInfo& info : parameter_table()) {
    out += fmt::format("{} = {}  # {}, {}\n", info.key, number(c.robot.*info.member), info.unit,
                       info.description);
  }
  RobotHardware hw = c.hardware;  // HardwareKey::field takes a mutable one
  for (const char* table : {"sensors", "actuator", "power", "timing"}) {
    out += fmt::format("\n[{}]\n", table);
    for (const HardwareKey& k : hardware_keys()) {
      if (std::string_view(k.table) != table) continue;
      out += fmt::format("{} = {}", k.key, number(*k.field(hw)));
      out += *k.unit != '\0' ? fmt::format("  # {}\n", k.unit) : "\n";
    }
    for (const HardwareChoiceKey& k : hardware_choice_keys()) {
      if (std::string_view(k.table) == table)
        out += fmt::format("{} = {}\n", k.key, quoted(k.choices[k.get(hw)]));
    }
  }
  if (c.scenarios) {
    out += "\n[scenarios]\n";
    for (const ScenarioSet& s : *c.scenarios) {
      std::string values;
      for (const double v : s.values) values += (values.empty() ? "" : ", ") + number(v);
      out += fmt::format("{} = [{}]\n", s.key, values);
    }
  }
  if (!c.sources.empty()) {
    out += "\n[sources]\n";
    for (const auto& [key, text] : c.sources) out += fmt::format("{} = {}\n", key, quoted(text));
  }
  return out;
}

}  // namespace motobalance::plant
