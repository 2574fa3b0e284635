// Robot parameters, their validation and the TOML robot-file format (docs/robot-files.md).
#include "motobalance/plant/robot.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "input_file.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/keys.hpp"
#include "motobalance/plant/toml_read.hpp"

namespace motobalance::plant {

const std::vector<ParameterInfo>& parameter_table() {
  static const std::vector<ParameterInfo> table{
      {"m_r", "kg", "rod (body) mass", &RobotParameters::m_r},
      {"m_w", "kg", "inertia-wheel mass", &RobotParameters::m_w},
      {"l_AB", "m", "pivot to rod centre of mass", &RobotParameters::l_AB},
      {"l_AC", "m", "pivot to wheel axis", &RobotParameters::l_AC},
      {"I_r_B", "kg m^2", "rod inertia about its centre of mass", &RobotParameters::I_r_B},
      {"I_w_C", "kg m^2", "wheel inertia about its axis", &RobotParameters::I_w_C},
      {"K_e", "V s/rad", "back-EMF constant", &RobotParameters::K_e},
      {"K_t", "N m/A", "torque constant", &RobotParameters::K_t},
      {"R_m", "ohm", "armature resistance", &RobotParameters::R_m},
      {"g", "m/s^2", "gravity", &RobotParameters::g},
      {"V_max", "V", "largest motor voltage", &RobotParameters::V_max},
  };
  return table;
}

void RobotParameters::validate() const {
  for (const auto& info : parameter_table()) {
    const double v = this->*info.member;
    if (!std::isfinite(v) || !(v > 0.0)) {
      throw InvalidArgument(fmt::format("robot parameter {} is {}: it must be finite and positive ({}, {})",
                                        info.key, v, info.description, info.unit));
    }
  }
}

RobotParameters kit_rev2() {
  // Thesis Table 2.1; V_max is the kit's 12 V motor supply.
  return RobotParameters{"Arduino Engineering Kit Rev2 motorcycle",
                         0.2948,
                         0.0695,
                         0.065,
                         0.13,
                         4.46e-4,
                         8.68e-5,
                         0.019,
                         0.019,
                         6.48,
                         9.81,
                         12.0};
}

RobotParameters appendix_geometry_robot() {
  RobotParameters p = kit_rev2();
  p.name = "thesis appendix .1 (geometry, g = 9.80665)";
  const double R = 0.05, r = 0.02, l = 0.13;
  p.g = 9.80665;
  p.l_AC = l;
  p.l_AB = l / 2;
  p.I_w_C = 0.5 * p.m_w * R * R;
  p.I_r_B = p.m_r * (3 * r * r + l * l) / 12.0;
  return p;
}

RobotSource builtin_robot() {
  RobotSource s;
  s.robot = kit_rev2();
  s.name = s.robot->name;
  s.origin = "built-in";
  s.V_max = s.robot->V_max;
  return s;
}

namespace {

namespace tr = toml_read;

// The messages below say what is wrong and name the table and key ("[robot] m_r ..."); the
// file is prefixed by parse_robot_file.

void require_size(const char* key, const Matrix& M, Eigen::Index r, Eigen::Index c, const char* why) {
  if (M.rows() != r || M.cols() != c) {
    throw ParseError(
        fmt::format("[model] {} is {}x{} but must be {}x{} ({})", key, M.rows(), M.cols(), r, c, why));
  }
}

RobotParameters parse_robot_table(const toml::table& t, const std::string& origin) {
  RobotParameters p{};
  std::vector<std::string> known{"name"};
  for (const auto& info : parameter_table()) known.emplace_back(info.key);
  keys::require_known("[robot]", t, known);
  for (const auto& info : parameter_table()) {
    const toml::node* node = t.get(info.key);
    if (node == nullptr) {
      throw ParseError(fmt::format("[robot] is missing the required key {} ({}, {})", info.key,
                                   info.description, info.unit));
    }
    const double v = tr::number(*node, std::string("[robot] ") + info.key);
    if (!(v > 0.0)) {
      throw ParseError(fmt::format("[robot] {} is {}: it must be finite and positive ({}, {})", info.key, v,
                                   info.description, info.unit));
    }
    p.*info.member = v;
  }
  const toml::node* n = t.get("name");
  p.name = n != nullptr ? tr::string(*n, "[robot] name") : origin;
  return p;
}

LinearMatrices parse_model_table(const toml::table& t, const std::string& origin, RobotSource& out) {
  keys::require_known("[model]", t, {"name", "A", "B", "C", "D", "F", "V_max"});
  LinearMatrices m;
  for (const char* key : {"A", "B", "C", "D"}) {
    if (t.get(key) == nullptr) throw ParseError(fmt::format("[model] is missing the required key {}", key));
  }
  m.A = tr::matrix(*t.get("A"), "[model] A");
  m.B = tr::matrix(*t.get("B"), "[model] B");
  m.C = tr::matrix(*t.get("C"), "[model] C");
  m.D = tr::matrix(*t.get("D"), "[model] D");
  const Eigen::Index n = m.A.rows();
  require_size("A", m.A, n, n, "A must be square");
  require_size("B", m.B, n, m.B.cols(), "B needs as many rows as A");
  require_size("C", m.C, m.C.rows(), n, "C needs as many columns as A");
  require_size("D", m.D, m.C.rows(), m.B.cols(), "D is outputs x inputs");
  if (const toml::node* f = t.get("F")) {
    m.F = tr::matrix(*f, "[model] F");
    require_size("F", m.F, n, m.F.cols(), "F needs as many rows as A");
  } else {
    m.F = Matrix::Zero(n, 0);
  }
  const toml::node* nm = t.get("name");
  out.name = nm != nullptr ? tr::string(*nm, "[model] name") : origin;
  if (const toml::node* v = t.get("V_max")) {
    out.V_max = tr::number(*v, "[model] V_max");
    if (!(out.V_max > 0)) {
      throw ParseError(fmt::format("[model] V_max is {}: it must be finite and positive", out.V_max));
    }
  }
  return m;
}

void parse_hardware_table(const toml::table& t, const std::string& table, RobotSource& out) {
  // A key that was replaced gets its own message, before the unknown-key check would call it unknown.
  for (const auto& k : removed_hardware_keys()) {
    if (table == k.table && t.get(k.key) != nullptr) {
      throw ParseError(fmt::format("[{}] {} is no longer a key: {}", k.table, k.key, k.why));
    }
  }
  std::vector<std::string> known;
  for (const auto& k : hardware_keys())
    if (table == k.table) known.emplace_back(k.key);
  for (const auto& k : hardware_choice_keys())
    if (table == k.table) known.emplace_back(k.key);
  keys::require_known(fmt::format("[{}]", table), t, known);
  for (const auto& k : hardware_keys()) {
    if (table != k.table) continue;
    if (const toml::node* node = t.get(k.key)) {
      *k.field(out.hardware) = tr::number(*node, fmt::format("[{}] {}", table, k.key));
      out.file_keys.emplace_back(k.key);
    }
  }
  for (const auto& k : hardware_choice_keys()) {
    if (table != k.table) continue;
    const toml::node* node = t.get(k.key);
    if (node == nullptr) continue;
    const std::string name = fmt::format("[{}] {}", table, k.key);
    const std::string v = tr::string(*node, name);
    const auto it = std::find(k.choices.begin(), k.choices.end(), v);
    if (it == k.choices.end()) {
      throw ParseError(fmt::format("{} is \"{}\": it must be one of \"{}\" ({})", name, v,
                                   fmt::join(k.choices, "\", \""), k.description));
    }
    k.set(out.hardware, static_cast<std::size_t>(it - k.choices.begin()));
  }
}

// [scenarios]: key = [values...] for hardware keys, checked against the file's nominal hardware.
void parse_scenarios(const toml::table& t, RobotSource& out) {
  out.scenarios.clear();
  for (const auto& [key, node] : t) {
    const std::string name(key.str());
    const toml::array* values = node.as_array();
    if (values == nullptr) {
      throw ParseError(
          fmt::format("[scenarios] {} must be an array of numbers (the values the robot may have)", name));
    }
    ScenarioSet set{name, {}};
    for (size_t i = 0; i < values->size(); ++i)
      set.values.push_back(tr::number(*values->get(i), fmt::format("[scenarios] {}[{}]", name, i)));
    out.scenarios.push_back(std::move(set));
  }
  // In the file's order (a toml::table iterates by key).
  const auto line = [&](const ScenarioSet& set) { return t.get(set.key)->source().begin.line; };
  std::stable_sort(out.scenarios.begin(), out.scenarios.end(),
                   [&](const ScenarioSet& a, const ScenarioSet& b) { return line(a) < line(b); });
  try {
    expand_scenarios(out.hardware, out.scenarios);
  } catch (const InvalidArgument& e) {
    throw ParseError(e.what());
  }
}

// [sources]: key = "kind: note" for the keys of [robot] and the hardware tables.
void parse_sources(const toml::table& t, RobotSource& out) {
  for (const auto& [key, node] : t) {
    const std::string name(key.str());
    const auto& params = parameter_table();
    const bool robot_key =
        std::any_of(params.begin(), params.end(), [&](const ParameterInfo& i) { return name == i.key; });
    if (find_hardware_key(name) == nullptr && !robot_key) {
      throw ParseError(fmt::format(
          "[sources] {}: not a key of [robot], [sensors], [actuator], [power] or [timing]", name));
    }
    const std::optional<std::string> text = node.value<std::string>();
    std::string kinds;
    for (const std::string& k : provenance_kinds()) kinds += (kinds.empty() ? "" : ", ") + k;
    const auto starts_with_kind = [&](const std::string& s) {
      for (const std::string& k : provenance_kinds())
        if (s.rfind(k, 0) == 0 && (s.size() == k.size() || s[k.size()] == ':')) return true;
      return false;
    };
    if (!text || !starts_with_kind(*text)) {
      throw ParseError(fmt::format(
          "[sources] {} must be a string that starts with one of {} (e.g. \"measured: how and when\")", name,
          kinds));
    }
    out.sources[name] = *text;
  }
}

}  // namespace

RobotSource parse_robot_file(std::string_view text, const std::string& origin) {
  const toml::table root = tr::parse(text, origin);
  return in_context(origin, [&] {
    RobotSource out;
    out.origin = origin;
    keys::require_known("", root,
                        {"robot", "model", "sensors", "actuator", "power", "timing", "scenarios", "sources"});
    for (const auto& [k, v] : root) {
      if (!v.is_table()) throw ParseError(fmt::format("{} must be a table ([{}])", k.str(), k.str()));
    }
    const toml::table* robot = root["robot"].as_table();
    const toml::table* model = root["model"].as_table();
    if ((robot == nullptr) == (model == nullptr)) {
      throw ParseError(
          "a robot file needs exactly one of the tables [robot] (parameters) or [model] (matrices)");
    }
    if (robot != nullptr) {
      out.robot = parse_robot_table(*robot, origin);
      out.name = out.robot->name;
      out.V_max = out.robot->V_max;
    } else {
      out.matrices = parse_model_table(*model, origin, out);
    }
    for (const char* table : {"sensors", "actuator", "power", "timing"}) {
      if (const toml::table* t = root[table].as_table()) parse_hardware_table(*t, table, out);
    }
    try {
      validate(out.hardware);
    } catch (const InvalidArgument& e) {
      throw ParseError(e.what());
    }
    if (const toml::table* t = root["scenarios"].as_table()) parse_scenarios(*t, out);
    if (const toml::table* t = root["sources"].as_table()) parse_sources(*t, out);
    return out;
  });
}

Provenance provenance(const RobotSource& robot, std::string_view key) {
  Provenance p = default_provenance(key);  // throws for an unknown key
  const std::string k(key);
  if (const auto it = robot.sources.find(k); it != robot.sources.end()) {
    const std::string& text = it->second;
    const size_t colon = text.find(':');
    p.kind = text.substr(0, colon);
    p.note = colon == std::string::npos
                 ? ""
                 : text.substr(text.find_first_not_of(' ', colon + 1) == std::string::npos
                                   ? text.size()
                                   : text.find_first_not_of(' ', colon + 1));
    return p;
  }
  if (std::find(robot.file_keys.begin(), robot.file_keys.end(), k) != robot.file_keys.end()) {
    return {"robot file", "set by the robot file, no [sources] entry"};
  }
  return p;
}

RobotSource load_robot_file(const std::filesystem::path& path) {
  std::ifstream in = detail::open_input(path, "robot file");
  return parse_robot_file(detail::rest_of(in), path.string());
}

}  // namespace motobalance::plant
