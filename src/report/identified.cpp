// The chapter "The identified robot": the identification's JSON read back, and the comparison of
// the identified robot with the nominal one rendered as JSON, Markdown and text (nothing computed).
#include "motobalance/report/identified.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/identify/groups.hpp"
#include "motobalance/report/format.hpp"

namespace motobalance::report {

namespace {

using nlohmann::json;

constexpr double kDeg = 0.017453292519943295;
constexpr const char* kIdentifySchema = "motobalance.identify/1";

// The reader's position in the document, for messages: "groups[2].sigma".
struct Reader {
  const std::string& origin;

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw ParseError(fmt::format("{}: key '{}': {}", origin, key, why));
  }
  const json& at(const json& j, const std::string& parent, const char* key) const {
    const std::string name = parent.empty() ? key : parent + "." + key;
    if (!j.is_object() || !j.contains(key)) fail(name, "missing");
    return j.at(key);
  }
  std::string text(const json& j, const std::string& parent, const char* key) const {
    const json& v = at(j, parent, key);
    if (!v.is_string()) fail(parent.empty() ? key : parent + "." + key, "expected a string");
    return v.get<std::string>();
  }
  double number(const json& j, const std::string& parent, const char* key) const {
    const json& v = at(j, parent, key);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      fail(parent.empty() ? key : parent + "." + key, "expected a finite number");
    return v.get<double>();
  }
  bool boolean(const json& j, const std::string& parent, const char* key) const {
    const json& v = at(j, parent, key);
    if (!v.is_boolean()) fail(parent.empty() ? key : parent + "." + key, "expected true or false");
    return v.get<bool>();
  }
  const json& array(const json& j, const char* key) const {
    const json& v = at(j, "", key);
    if (!v.is_array()) fail(key, "expected an array");
    return v;
  }
};

identify::GroupEstimate read_group(const Reader& r, const json& g, size_t k) {
  const std::string at = fmt::format("groups[{}]", k);
  identify::GroupEstimate e;
  e.key = r.text(g, at, "key");
  const char* want = identify::group_table()[k].key;
  if (e.key != want) r.fail(at + ".key", fmt::format("'{}', expected '{}' (the groups' order)", e.key, want));
  e.unit = r.text(g, at, "unit");
  e.value = r.number(g, at, "value");
  e.prior = r.number(g, at, "prior");
  e.identified = r.boolean(g, at, "identified");
  if (e.identified) {
    e.sigma = r.number(g, at, "sigma");
    if (e.sigma < 0.0) r.fail(at + ".sigma", "negative");
  } else {
    if (!r.at(g, at, "sigma").is_null()) r.fail(at + ".sigma", "expected null for a group not identified");
    e.reason = r.text(g, at, "reason");
  }
  const json& logs = r.at(g, at, "logs");
  if (!logs.is_array()) r.fail(at + ".logs", "expected an array");
  for (size_t i = 0; i < logs.size(); ++i) {
    if (!logs[i].is_string()) r.fail(fmt::format("{}.logs[{}]", at, i), "expected a string");
    e.logs.push_back(logs[i].get<std::string>());
  }
  return e;
}

}  // namespace

study::IdentificationRecord read_identification(std::string_view text, const std::string& origin) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ParseError(fmt::format("{}: not a JSON document ({})", origin, e.what()));
  }
  const Reader r{origin};
  if (!j.is_object()) throw ParseError(fmt::format("{}: not a JSON object", origin));
  const std::string schema = r.text(j, "", "schema");
  if (schema != kIdentifySchema) {
    r.fail("schema", fmt::format("'{}', expected '{}' (the JSON of motobalance identify --json)", schema,
                                 kIdentifySchema));
  }
  study::IdentificationRecord rec;
  rec.origin = origin;
  rec.date = r.text(j, "", "date");
  rec.robot_file = r.text(j, "", "robot_file");
  const json& logs = r.array(j, "logs");
  for (size_t i = 0; i < logs.size(); ++i) {
    const std::string at = fmt::format("logs[{}]", i);
    rec.logs.push_back({r.text(logs[i], at, "name"), r.text(logs[i], at, "checksum")});
  }
  const json& groups = r.array(j, "groups");
  if (groups.size() != identify::kGroups)
    r.fail("groups", fmt::format("{} entries, expected {}", groups.size(), identify::kGroups));
  for (size_t k = 0; k < groups.size(); ++k) rec.groups.push_back(read_group(r, groups[k], k));
  const json& parameters = r.array(j, "parameters");
  for (size_t i = 0; i < parameters.size(); ++i) {
    const std::string at = fmt::format("parameters[{}]", i);
    identify::ParameterValue p;
    p.key = r.text(parameters[i], at, "key");
    p.unit = r.text(parameters[i], at, "unit");
    p.value = r.number(parameters[i], at, "value");
    p.prior = r.number(parameters[i], at, "prior");
    const std::string status = r.text(parameters[i], at, "status");
    if (status != "identified" && status != "prior")
      r.fail(at + ".status", fmt::format("'{}', expected 'identified' or 'prior'", status));
    p.identified = status == "identified";
    rec.parameters.push_back(std::move(p));
  }
  return rec;
}

namespace {

json deg_or_null(const std::optional<double>& v) { return v ? json(*v / kDeg) : json(nullptr); }
json or_null(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json index_or_null(const std::optional<size_t>& v) { return v ? json(*v) : json(nullptr); }

json recommended_json(const study::IdentifiedComparison& c, const std::optional<size_t>& k) {
  if (!k) return nullptr;
  const study::RankComparison& r = c.ranking[*k];
  return {{"id", r.id}, {"gains", study::to_string(r.gains)}};
}

}  // namespace

json identified_json(const study::IdentifiedComparison& c) {
  const study::IdentificationRecord& id = c.identification;
  json logs = json::array();
  for (const identify::LogSource& l : id.logs) logs.push_back({{"name", l.name}, {"checksum", l.checksum}});
  json groups = json::array();
  for (const study::GroupComparison& g : c.groups) {
    const identify::GroupEstimate& e = g.estimate;
    groups.push_back({{"key", e.key},
                      {"unit", e.unit},
                      {"nominal", g.nominal},
                      {"value", e.value},
                      {"sigma", e.identified ? json(e.sigma) : json(nullptr)},
                      {"status", e.identified ? "identified" : "prior"}});
  }
  json parameters = json::array();
  for (const study::ParameterComparison& p : c.parameters) {
    parameters.push_back({{"key", p.key},
                          {"unit", p.unit},
                          {"nominal", p.nominal},
                          {"value", p.value},
                          {"sigma", or_null(p.sigma)},
                          {"sigma_from", p.sigma ? json(p.from_group) : json(nullptr)},
                          {"status", p.identified ? "identified" : "prior"}});
  }
  json ranking = json::array();
  for (const study::RankComparison& r : c.ranking) {
    ranking.push_back({{"id", r.id},
                       {"gains", study::to_string(r.gains)},
                       {"identified",
                        {{"rank", index_or_null(r.rank_identified)},
                         {"roa_deg", deg_or_null(r.roa_identified)},
                         {"worst_roa_deg", deg_or_null(r.worst_identified)}}},
                       {"nominal",
                        {{"rank", index_or_null(r.rank_nominal)},
                         {"roa_deg", deg_or_null(r.roa_nominal)},
                         {"worst_roa_deg", deg_or_null(r.worst_nominal)}}}});
  }
  return {{"schema", "motobalance.identified/1"},
          {"identification",
           {{"file", id.origin}, {"date", id.date}, {"robot_file", id.robot_file}, {"logs", logs}}},
          {"identified_robot", {{"name", c.identified_robot}, {"origin", c.identified_origin}}},
          {"nominal_robot", {{"name", c.nominal_robot}, {"origin", c.nominal_origin}}},
          {"groups", groups},
          {"parameters", parameters},
          {"ranking", ranking},
          {"recommended_identified", recommended_json(c, c.recommended_identified)},
          {"recommended_nominal", recommended_json(c, c.recommended_nominal)},
          {"roa_ratio_on_nominal", or_null(c.roa_ratio_on_nominal)}};
}

namespace {

std::string sig(double v) { return num(v, 6); }

std::string variant(const study::RankComparison& r) { return r.id + " (" + study::to_string(r.gains) + ")"; }

// The nominal robot's column: "Table 2.1" for the built-in kit robot.
std::string nominal_column(const study::IdentifiedComparison& c) {
  return c.nominal_origin == "built-in" ? "Table 2.1 (kit)" : "nominal";
}

std::string groups_table(const study::IdentifiedComparison& c) {
  std::string md = fmt::format(
      "| group | unit | {} | estimate | 1σ | 1σ interval | estimate / {} | status |\n"
      "|---|---|---:|---:|---:|---|---:|---|\n",
      nominal_column(c), nominal_column(c));
  for (const study::GroupComparison& g : c.groups) {
    const identify::GroupEstimate& e = g.estimate;
    const std::string ratio =
        g.nominal != 0.0 ? fmt::format("{:.4f}", e.value / g.nominal) : std::string("-");
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", e.key, e.unit, sig(g.nominal),
                      sig(e.value), e.identified ? num(e.sigma, 3) : "-",
                      e.identified ? fmt::format("[{}, {}]", sig(e.value - e.sigma), sig(e.value + e.sigma))
                                   : std::string("-"),
                      ratio, e.identified ? std::string("identified") : fmt::format("prior: {}", e.reason));
  }
  return md;
}

std::string parameters_table(const study::IdentifiedComparison& c) {
  std::string md = fmt::format(
      "| key | unit | {} | identified file | change | 1σ | status |\n|---|---|---:|---:|---:|---:|---|\n",
      nominal_column(c));
  for (const study::ParameterComparison& p : c.parameters) {
    const std::string change =
        p.nominal != 0.0 ? fmt::format("{:+.2f} %", 100.0 * (p.value / p.nominal - 1.0)) : std::string("-");
    const std::string sigma = p.sigma        ? fmt::format("{} (from {})", num(*p.sigma, 3), p.from_group)
                              : p.identified ? std::string("several groups")
                                             : std::string("-");
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", p.key, p.unit, sig(p.nominal), sig(p.value),
                      change, sigma, p.identified ? "identified" : "prior");
  }
  return md;
}

std::string rank_cell(const std::optional<size_t>& rank, const std::optional<double>& roa,
                      const std::optional<double>& worst) {
  if (!rank || !roa) return "- | - |";
  return fmt::format("{} | {:.3f}{} |", *rank, *roa / kDeg,
                     worst ? fmt::format(" (worst {:.3f})", *worst / kDeg) : "");
}

std::string ranking_table(const study::IdentifiedComparison& c) {
  std::string md =
      "| design | gains | rank, identified | ROA (°), identified | rank, nominal | ROA (°), nominal | "
      "recommended "
      "on |\n|---|---|---:|---:|---:|---:|---|\n";
  for (size_t i = 0; i < c.ranking.size(); ++i) {
    const study::RankComparison& r = c.ranking[i];
    const bool on_identified = c.recommended_identified == i, on_nominal = c.recommended_nominal == i;
    const char* mark = on_identified && on_nominal ? "**both**"
                       : on_identified             ? "**identified**"
                       : on_nominal                ? "**nominal**"
                                                   : "";
    md += fmt::format("| {} | {} | {} {} {} |\n", r.id, study::to_string(r.gains),
                      rank_cell(r.rank_identified, r.roa_identified, r.worst_identified),
                      rank_cell(r.rank_nominal, r.roa_nominal, r.worst_nominal), mark);
  }
  return md;
}

// What a group kept from the prior means for the verdict: gamma sets the robot's limits.
std::string prior_gamma_note(const study::IdentifiedComparison& c) {
  const identify::GroupEstimate& gamma = c.groups[static_cast<size_t>(identify::Group::kGamma)].estimate;
  if (gamma.identified) return {};
  return "\n**gamma is the prior's.** gamma = K_t / (R_m J), the lean acceleration per volt, sets the "
         "robot's "
         "limits (the sine of the static limit is gamma U / alpha: the stall torque against gravity) and so "
         "every "
         "region of attraction above: the identified robot's are those of the prior's gamma. A robot within "
         "±20 % of the kit per parameter has gamma within about ±35 % of the kit's; a balance log determines "
         "it "
         "(docs/identification.md).\n";
}

std::string recommendation_sentence(const study::IdentifiedComparison& c) {
  const auto name = [&](const std::optional<size_t>& k) {
    return k ? variant(c.ranking[*k]) : std::string("none (no variant meets the rule)");
  };
  std::string md = fmt::format("Recommended on the identified robot: **{}**; on the nominal robot: **{}**.",
                               name(c.recommended_identified), name(c.recommended_nominal));
  if (c.recommended_identified && c.recommended_identified == c.recommended_nominal)
    md += " The identification does not change the recommendation.";
  if (c.roa_ratio_on_nominal && c.recommended_identified != c.recommended_nominal) {
    md += fmt::format(
        " On the nominal robot, the identified robot's recommendation keeps {:.1f} % of the region of "
        "attraction of the nominal robot's own.",
        100.0 * *c.roa_ratio_on_nominal);
  }
  return md + "\n";
}

}  // namespace

std::string identified_markdown(const study::IdentifiedComparison& c) {
  const study::IdentificationRecord& id = c.identification;
  std::string md = "# The identified robot\n\n";
  md += fmt::format("The robot file {} (\"{}\") was identified on {} from", c.identified_origin,
                    c.identified_robot, id.date);
  for (size_t i = 0; i < id.logs.size(); ++i)
    md += fmt::format("{} `{}` ({})", i == 0 ? "" : (i + 1 == id.logs.size() ? " and" : ","), id.logs[i].name,
                      id.logs[i].checksum);
  md += fmt::format(
      " (the identification: {}; docs/identification.md). Beside it the nominal robot {} (\"{}\"){}.\n\n",
      id.origin, c.nominal_origin, c.nominal_robot,
      c.nominal_origin == "built-in" ? ", the kit of the thesis's Table 2.1" : "");
  md +=
      "## The parameter groups\n\nThe combinations of the robot's numbers that the logs determine, the "
      "estimate with its standard deviation where the logs identify it, the nominal robot's value of "
      "the same group; a group the logs do not determine is kept from the prior, with the reason.\n\n";
  md += groups_table(c);
  md +=
      "\n## The robot file beside the nominal robot\n\nEvery value of the identified robot file, "
      "identified (computed from identified groups) or kept from the prior. A value that follows from "
      "one identified group alone (the others kept from the prior) has that group's relative standard "
      "deviation; one computed from several groups has none here (the identification does not report "
      "the groups' covariance).\n\n";
  md += parameters_table(c);
  md += std::string(
      "\n## The verdict on both robots\n\nThe same study and options on the identified robot and on the "
      "nominal one (chapter \"The real robot\", verdict.md, is the identified robot's); rank 1 is the "
      "widest region of attraction, as in that chapter's table, and the recommendation follows its "
      "rule.\n\n");
  md += ranking_table(c);
  md += prior_gamma_note(c);
  md += "\n";
  md += recommendation_sentence(c);
  return md;
}

std::string identified_text(const study::IdentifiedComparison& c) {
  std::string out = fmt::format("\nThe identified robot ({}) beside the nominal robot ({})\n\n",
                                c.identified_origin, c.nominal_origin);
  out += fmt::format("{:<7} {:>14} {:>14} {:>12}  {}\n", "group", "nominal", "estimate", "1 sigma", "status");
  for (const study::GroupComparison& g : c.groups) {
    const identify::GroupEstimate& e = g.estimate;
    out += fmt::format("{:<7} {:>14.6g} {:>14.6g} {:>12}  {}\n", e.key, g.nominal, e.value,
                       e.identified ? fmt::format("{:.3g}", e.sigma) : "-",
                       e.identified ? "identified" : "prior");
  }
  out += fmt::format("\n{:<32} {:>6} {:>10} {:>6} {:>10}\n", "variant", "rank", "ROA (°)", "rank", "ROA (°)");
  out += fmt::format("{:<32} {:>17} {:>17}\n", "", "identified", "nominal");
  for (const study::RankComparison& r : c.ranking) {
    const auto cell = [](const std::optional<size_t>& k, const std::optional<double>& roa) {
      return k && roa ? fmt::format("{:>6} {:>10.3f}", *k, *roa / kDeg)
                      : fmt::format("{:>6} {:>10}", "-", "-");
    };
    out += fmt::format("{:<32} {} {}\n", variant(r), cell(r.rank_identified, r.roa_identified),
                       cell(r.rank_nominal, r.roa_nominal));
  }
  const auto name = [&](const std::optional<size_t>& k) {
    return k ? variant(c.ranking[*k]) : std::string("none");
  };
  out += fmt::format("\nRecommended: {} on the identified robot, {} on the nominal robot\n",
                     name(c.recommended_identified), name(c.recommended_nominal));
  return out;
}

}  // namespace motobalance::report
