// The identified robot beside the nominal one: the robot file checked against its identification,
// the estimates beside the nominal robot's values and the two verdicts' rankings side by side.
#include "motobalance/study/identified.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "motobalance/core/error.hpp"
#include "motobalance/identify/groups.hpp"

namespace motobalance::study {

std::optional<double> robot_value(const plant::RobotSource& robot, const std::string& key) {
  if (key == "coulomb_friction") return robot.hardware.actuator.coulomb_friction;
  if (key == "driver_current_limit") return robot.hardware.power.driver_current_limit;
  if (key == "computation_delay") return robot.hardware.timing.computation_delay;
  if (!robot.robot) return std::nullopt;
  for (const plant::ParameterInfo& p : plant::parameter_table())
    if (key == p.key) return (*robot.robot).*p.member;
  return std::nullopt;
}

void check_identified_robot(const IdentificationRecord& record, const plant::RobotSource& robot) {
  if (record.parameters.empty()) {
    throw InvalidArgument(fmt::format("{}: key 'parameters': empty, so it cannot be checked against {}",
                                      record.origin, robot.origin));
  }
  for (const identify::ParameterValue& p : record.parameters) {
    const std::optional<double> have = robot_value(robot, p.key);
    if (!have) {
      throw InvalidArgument(
          fmt::format("{}: key 'parameters', '{}': {} has no such value: it is not the robot "
                      "file this identification wrote ({})",
                      record.origin, p.key, robot.origin, record.robot_file));
    }
    if (std::abs(*have - p.value) > 1e-12 * std::max(std::abs(p.value), std::abs(*have))) {
      throw InvalidArgument(fmt::format(
          "{}: key 'parameters', '{}' = {}, but {} has {} = {}: it is not the robot file this identification "
          "wrote ({})",
          record.origin, p.key, p.value, robot.origin, p.key, *have, record.robot_file));
    }
  }
}

namespace {

// The group a parameter follows from alone, every other number kept from the prior, and how:
// proportionally with exponent `power` (I_w_C = K_t / (R_m a): -1), or, for the delay
// (computation_delay = delay - computation_jitter / 2), by an offset.
struct SingleGroup {
  identify::Group group;
  double power;
  bool offset;
};
std::optional<SingleGroup> single_group(const std::string& key) {
  if (key == "K_e") return SingleGroup{identify::Group::kKe, 1.0, false};
  if (key == "I_w_C") return SingleGroup{identify::Group::kA, -1.0, false};
  if (key == "driver_current_limit") return SingleGroup{identify::Group::kU, 1.0, false};
  if (key == "computation_delay") return SingleGroup{identify::Group::kDelay, 1.0, true};
  return std::nullopt;
}

std::vector<size_t> rank_order(const Verdict& v) {
  std::vector<size_t> order(v.designs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return v.designs[a].roa.roa > v.designs[b].roa.roa; });
  return order;
}

std::optional<double> worst_of(const VerdictDesign& d) {
  if (d.scenarios.empty()) return std::nullopt;
  return d.worst_roa;
}

std::vector<ParameterComparison> parameter_rows(const IdentificationRecord& record,
                                                const plant::RobotSource& nominal) {
  std::vector<ParameterComparison> out;
  for (const identify::ParameterValue& p : record.parameters) {
    ParameterComparison row{p.key, p.unit, 0.0, p.value, p.identified, std::nullopt, {}};
    const std::optional<double> n = robot_value(nominal, p.key);
    if (!n) {
      throw InvalidArgument(fmt::format("{}: key 'parameters', '{}': the nominal robot {} has no such value",
                                        record.origin, p.key, nominal.origin));
    }
    row.nominal = *n;
    const std::optional<SingleGroup> s = single_group(p.key);
    if (p.identified && s) {
      const identify::GroupEstimate& g = record.groups[static_cast<size_t>(s->group)];
      if (g.identified && g.value != 0.0) {
        // First order: d value = power value d g / g (the groups' sigmas are a few per mille).
        row.sigma = s->offset ? g.sigma : std::abs(s->power * p.value * g.sigma / g.value);
        row.from_group = g.key;
      }
    }
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace

std::optional<double> variant_roa(const Verdict& v, const std::string& id, Gains gains) {
  for (const VerdictDesign& d : v.designs)
    if (d.id == id && d.gains == gains) return d.roa.roa;
  return std::nullopt;
}

IdentifiedComparison compare_identified(const IdentificationRecord& record, const Verdict& identified,
                                        const Verdict& nominal) {
  check_identified_robot(record, identified.robot);
  if (record.groups.size() != identify::kGroups) {
    throw InvalidArgument(fmt::format("{}: key 'groups': {} groups, expected the {} of identify::Group",
                                      record.origin, record.groups.size(), identify::kGroups));
  }
  IdentifiedComparison out;
  out.identification = record;
  out.identified_robot = identified.robot.name;
  out.identified_origin = identified.robot.origin;
  out.nominal_robot = nominal.robot.name;
  out.nominal_origin = nominal.robot.origin;
  const identify::GroupValues kit = identify::groups_of(nominal.robot);
  for (size_t k = 0; k < identify::kGroups; ++k) out.groups.push_back({record.groups[k], kit[k]});
  out.parameters = parameter_rows(record, nominal.robot);

  const std::vector<size_t> order_i = rank_order(identified), order_n = rank_order(nominal);
  const auto rank_in = [](const Verdict& v, const std::vector<size_t>& order, const std::string& id,
                          Gains gains) -> std::optional<size_t> {
    for (size_t r = 0; r < order.size(); ++r)
      if (v.designs[order[r]].id == id && v.designs[order[r]].gains == gains) return r + 1;
    return std::nullopt;
  };
  const auto add = [&](const VerdictDesign& d) {
    RankComparison row{d.id, d.gains};
    row.rank_identified = rank_in(identified, order_i, d.id, d.gains);
    row.rank_nominal = rank_in(nominal, order_n, d.id, d.gains);
    row.roa_identified = variant_roa(identified, d.id, d.gains);
    row.roa_nominal = variant_roa(nominal, d.id, d.gains);
    for (const VerdictDesign& x : identified.designs)
      if (x.id == d.id && x.gains == d.gains) row.worst_identified = worst_of(x);
    for (const VerdictDesign& x : nominal.designs)
      if (x.id == d.id && x.gains == d.gains) row.worst_nominal = worst_of(x);
    out.ranking.push_back(std::move(row));
  };
  for (size_t k : order_i) add(identified.designs[k]);
  for (size_t k : order_n)
    if (!rank_in(identified, order_i, nominal.designs[k].id, nominal.designs[k].gains))
      add(nominal.designs[k]);
  const auto index_of = [&](const Verdict& v) -> std::optional<size_t> {
    if (!v.recommended) return std::nullopt;
    const VerdictDesign& b = v.designs[*v.recommended];
    for (size_t i = 0; i < out.ranking.size(); ++i)
      if (out.ranking[i].id == b.id && out.ranking[i].gains == b.gains) return i;
    return std::nullopt;
  };
  out.recommended_identified = index_of(identified);
  out.recommended_nominal = index_of(nominal);
  if (out.recommended_identified && out.recommended_nominal) {
    const RankComparison& a = out.ranking[*out.recommended_identified];
    const RankComparison& b = out.ranking[*out.recommended_nominal];
    if (a.roa_nominal && b.roa_nominal && *b.roa_nominal > 0.0)
      out.roa_ratio_on_nominal = *a.roa_nominal / *b.roa_nominal;
  }
  return out;
}

}  // namespace motobalance::study
