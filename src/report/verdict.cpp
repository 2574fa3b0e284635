#include "motobalance/report/verdict.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "motobalance/report/format.hpp"
#include "motobalance/report/identified.hpp"
#include "motobalance/report/json.hpp"
#include "motobalance/report/plot.hpp"
#include "motobalance/report/robot_run.hpp"

namespace motobalance::report {

namespace {

using nlohmann::json;

constexpr double kDeg = 0.017453292519943295;

json deg_or_null(const std::optional<double>& v) { return v ? json(*v / kDeg) : json(nullptr); }
json or_null(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

}  // namespace

json robot_summary_json(const robot::RobotSummary& s) {
  return {{"outcome", robot::to_string(s.outcome)},
          {"fell_at", or_null(s.fell_at)},
          {"max_abs_theta_deg", s.max_abs_theta / kDeg},
          {"peak_voltage", s.peak_voltage},
          {"rms_voltage", s.rms_voltage},
          {"saturated_fraction", s.saturated_fraction},
          {"peak_wheel_speed", s.peak_wheel_speed},
          {"window_max_theta_deg", s.window_max_theta / kDeg},
          {"window_max_theta_dot_deg_s", s.window_max_theta_dot / kDeg}};
}

namespace {

json margins_json(const study::VerdictDesign& d) {
  if (!d.margins) return json{{"note", d.margins_note}};
  const sim::SampledMargins& m = *d.margins;
  return {{"gain_margin", {or_null(m.gain_lower), or_null(m.gain_upper)}},
          {"phase_margin_deg", or_null(m.phase_margin_deg)},
          {"crossover", or_null(m.crossover)},
          {"delay_margin_s", or_null(m.delay_margin)}};
}

json roa_test_json(const robot::RegionOfAttraction& r) {
  json failures = json::array();
  for (const robot::RoaFailure& f : r.failures)
    failures.push_back({{"theta_deg", f.theta / kDeg}, {"stream", f.stream}});
  return {{"scan_end_deg", r.scan_end / kDeg},
          {"noisy", r.noisy},
          {"confirmed_streams", r.confirmed_streams},
          {"pooled_runs", r.pooled_runs},
          {"confidence", r.confidence},
          {"failure_bound", r.failure_bound},
          {"failures", failures},
          {"capped", r.capped},
          {"runs", r.runs}};
}

}  // namespace

namespace {

// The up fraction (robot::stays_up) of the robots whose initial |θ| lies in [lo, hi), with its
// Wilson interval, and how many of them balanced and started beyond their own limit.
struct LeanBin {
  double lo, hi;
  long robots = 0, up = 0, balanced = 0, beyond_limit = 0;
  robot::ProportionInterval interval{};
};

std::vector<LeanBin> lean_bins(const robot::MonteCarloResult& mc) {
  std::vector<LeanBin> bins{{0.0, 2.0 * kDeg}, {2.0 * kDeg, 90.0 * kDeg}};
  for (const robot::MonteCarloRun& r : mc.runs) {
    for (LeanBin& b : bins) {
      if (std::abs(r.theta0) >= b.lo && std::abs(r.theta0) < b.hi) {
        ++b.robots;
        if (robot::stays_up(r.outcome)) ++b.up;
        if (r.outcome == robot::RobotOutcome::kBalanced) ++b.balanced;
        if (r.beyond_limit) ++b.beyond_limit;
      }
    }
  }
  for (LeanBin& b : bins)
    if (b.robots > 0) b.interval = robot::wilson_interval(b.up, b.robots);
  return bins;
}

json monte_carlo_json(const robot::MonteCarloResult& mc) {
  json bins = json::array();
  for (const LeanBin& b : lean_bins(mc)) {
    bins.push_back({{"from_deg", b.lo / kDeg},
                    {"below_deg", b.hi / kDeg},
                    {"robots", b.robots},
                    {"up", b.up},
                    {"balanced", b.balanced},
                    {"beyond_limit", b.beyond_limit},
                    {"interval_95", b.robots > 0 ? json{b.interval.low, b.interval.high} : json(nullptr)}});
  }
  return {{"robots", mc.robots},
          {"spread", mc.spread},
          {"seed", mc.seed},
          {"profile", "kit"},
          {"theta0_max_deg", mc.theta0_max / kDeg},
          {"balanced", mc.balanced},
          {"fell", mc.fell},
          {"drifting", mc.drifting},
          {"limit_cycle", mc.limit_cycle},
          {"balanced_fraction", mc.balanced_fraction},
          {"interval_95", {mc.interval.low, mc.interval.high}},
          {"up", mc.up},
          {"up_fraction", mc.up_fraction},
          {"up_interval_95", {mc.up_interval.low, mc.up_interval.high}},
          {"by_initial_lean", bins},
          {"bound", monte_carlo_bound_json(mc.bound)}};
}

json limits_json(const study::VerdictLimits& l) {
  return {{"static_deg", l.static_limit / kDeg},
          {"from_rest_deg", deg_or_null(l.from_rest)},
          {"from_rest_dead_start_deg", deg_or_null(l.from_rest_dead_start)},
          {"from_rest_is_upper_bound", l.from_rest_is_upper_bound},
          {"fall_deg", l.fall / kDeg}};
}

}  // namespace

namespace {

json scenarios_json(const study::Verdict& v) {
  json out = json::array();
  for (const study::VerdictScenario& s : v.scenarios)
    out.push_back({{"name", s.name}, {"key", s.key}, {"value", s.value}, {"limits", limits_json(s.limits)}});
  return out;
}

json hardware_json(const study::Verdict& v) {
  json out = json::array();
  for (const study::HardwareNumber& h : v.hardware) {
    out.push_back({{"table", h.table},
                   {"key", h.key},
                   {"unit", h.unit},
                   {"value", h.value},
                   {"source", {{"kind", h.source.kind}, {"note", h.source.note}}},
                   {"scenario_values", h.scenario_values}});
  }
  return out;
}

}  // namespace

// A design's runs under the verdict's scenarios and its worst case, into its JSON object `j`.
void add_scenarios_json(const study::Verdict& v, const study::VerdictDesign& d, json& j) {
  json runs = json::array();
  for (const study::ScenarioRun& r : d.scenarios) {
    if (!r.run) {
      runs.push_back(nullptr);
      continue;
    }
    json x{{"roa_deg", r.roa.roa / kDeg},
           {"first_failure_deg", r.roa.first_failure / kDeg},
           {"from_2deg", robot_summary_json(r.from_2deg)}};
    if (r.monte_carlo) x["monte_carlo"] = monte_carlo_json(*r.monte_carlo);
    runs.push_back(std::move(x));
  }
  j["scenarios"] = runs;
  j["scenarios_note"] = d.scenarios_note;
  const bool run = !d.scenarios.empty();
  j["worst_roa_deg"] = run ? json(d.worst_roa / kDeg) : json(nullptr);
  j["worst_complete"] = run && d.scenarios_complete;
  j["worst_scenario"] =
      !run ? json(nullptr) : json(d.worst_scenario ? v.scenarios[*d.worst_scenario].name : "nominal");
}

json verdict_json(const study::Verdict& v) {
  json designs = json::array();
  for (const study::VerdictDesign& d : v.designs) {
    json islands = json::array();
    for (const auto& [a, b] : d.roa.islands) islands.push_back({a / kDeg, b / kDeg});
    json j{{"id", d.id},
           {"gains", study::to_string(d.gains)},
           {"method", d.controller.method},
           {"spectral_radius", d.spectral_radius},
           {"roa_deg", d.roa.roa / kDeg},
           {"first_failure_deg", d.roa.first_failure / kDeg},
           {"islands_deg", islands},
           {"roa_test", roa_test_json(d.roa)},
           {"from_2deg", robot_summary_json(d.from_2deg)},
           {"margins", margins_json(d)}};
    if (d.monte_carlo) j["monte_carlo"] = monte_carlo_json(*d.monte_carlo);
    if (!v.scenarios.empty()) add_scenarios_json(v, d, j);
    const design::StateGains gains = design::state_gains(d.controller);
    if (gains.K.size() > 0) j["K"] = to_json(gains.K);
    if (gains.L.size() > 0) j["L"] = to_json(gains.L);
    designs.push_back(std::move(j));
  }
  json skipped = json::array();
  for (const auto& [id, why] : v.skipped) skipped.push_back({{"id", id}, {"why", why}});
  json recommended = nullptr;
  if (v.recommended) {
    const study::VerdictDesign& b = v.designs[*v.recommended];
    recommended = {{"id", b.id}, {"gains", study::to_string(b.gains)}, {"why", v.why}};
  }
  json sensitivity = json::array();
  for (const study::Sensitivity& x : v.sensitivity) {
    json delays = json::array(), rates = json::array();
    for (size_t i = 0; i < x.delays.size(); ++i)
      delays.push_back({{"delay_s", x.delays[i]},
                        {"roa_deg", deg_or_null(x.roa_by_delay[i])},
                        {"push_dps", deg_or_null(x.push_by_delay[i])}});
    for (size_t i = 0; i < x.rates.size(); ++i)
      rates.push_back({{"rate_hz", x.rates[i]}, {"roa_deg", deg_or_null(x.roa_by_rate[i])}});
    sensitivity.push_back({{"id", x.id},
                           {"gains", study::to_string(x.gains)},
                           {"delay", delays},
                           {"rate", rates},
                           {"notes", x.notes}});
  }
  return {{"schema", "motobalance.verdict/1"},
          {"robot", robot_json(v.robot)},
          {"study", v.study_origin},
          {"ts", v.options.ts},
          {"profile", v.options.profile},
          {"horizon", v.options.horizon},
          {"substeps", v.options.substeps},
          {"seed", v.options.seed},
          {"seeds", v.options.profile == "ideal" ? 1 : v.options.seeds},
          {"roa_resolution_deg", v.options.roa.resolution / kDeg},
          {"limits", limits_json(v.limits)},
          {"designs", designs},
          {"scenarios", scenarios_json(v)},
          {"hardware", hardware_json(v)},
          {"skipped", skipped},
          {"sensitivity", sensitivity},
          {"recommended", recommended}};
}

std::string verdict_text(const study::Verdict& v) {
  std::string out = fmt::format("Verdict on {} ({} profile, Ts = {} s, {} s runs)\n", v.robot.name,
                                v.options.profile, v.options.ts, v.options.horizon);
  out += fmt::format(
      "Limits: static {:.3f}°, from rest {}{}, fall {:.1f}°\n\n", v.limits.static_limit / kDeg,
      v.limits.from_rest ? fmt::format("{:.3f}°", *v.limits.from_rest / kDeg) : std::string("n/a"),
      v.limits.from_rest_dead_start
          ? fmt::format(" ({:.3f}° when the first command acts at t = {} s)",
                        *v.limits.from_rest_dead_start / kDeg, v.robot.hardware.timing.computation_delay)
          : std::string(),
      v.limits.fall / kDeg);
  out += fmt::format(
      "ROA: every lean on a {:.3g}° grid up to {} under noise stream 0{}\n\n",
      v.options.roa.resolution / kDeg, v.limits.from_rest ? "the from-rest limit" : "the fall angle",
      v.options.profile == "ideal"
          ? std::string(" (no noise)")
          : fmt::format("; the edge confirmed under {0} more streams and {0} pooled runs below it "
                        "without a failure (failure rate < {1:.2f} % at 95 %)",
                        v.options.seeds,
                        100.0 * robot::zero_failure_bound(v.options.seeds, robot::kRoaConfidence)));
  std::vector<size_t> order(v.designs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return v.designs[a].roa.roa > v.designs[b].roa.roa; });
  out += fmt::format("{:<22} {:<10} {:>8} {:>9}  {:<11} {:>8} {:>7} {:>6} {:>7}\n", "design", "gains", "rho",
                     "ROA (°)", "from 2°", "max θ°", "Vpeak", "Vrms", "GM low");
  for (size_t k : order) {
    const study::VerdictDesign& d = v.designs[k];
    const auto& s = d.from_2deg;
    out +=
        fmt::format("{:<22} {:<10} {:>8.4f} {:>9.3f}  {:<11} {:>8.2f} {:>7.2f} {:>6.2f} {:>7}\n", d.id,
                    study::to_string(d.gains), d.spectral_radius, d.roa.roa / kDeg,
                    robot::to_string(s.outcome), s.max_abs_theta / kDeg, s.peak_voltage, s.rms_voltage,
                    d.margins && d.margins->gain_lower ? fmt::format("{:.3f}", *d.margins->gain_lower) : "-");
  }
  for (const auto& [id, why] : v.skipped) out += fmt::format("{}: not run ({})\n", id, why);
  out += fmt::format("\nRecommended: {}\n",
                     v.recommended ? fmt::format("{} ({})", v.designs[*v.recommended].id,
                                                 study::to_string(v.designs[*v.recommended].gains))
                                   : std::string("none"));
  out += fmt::format("Rule: {}\n", v.why);
  return out;
}

namespace {

// The variants shown in the time figure: the recommended one and the thesis's favourites (LQR
// case 1, placement case 4, the LQR case 3 compensator with the 5x observer), continuous gains.
std::vector<size_t> shown(const study::Verdict& v) {
  std::vector<size_t> out;
  if (v.recommended) out.push_back(*v.recommended);
  for (const char* id : {"lqr.case1", "place.case4", "compensator.lqr.case3.x5"}) {
    for (size_t k = 0; k < v.designs.size(); ++k) {
      if (v.designs[k].id == id && v.designs[k].gains == study::Gains::kContinuous &&
          (!v.recommended || k != *v.recommended))
        out.push_back(k);
    }
  }
  return out;
}

std::string label(const study::VerdictDesign& d) { return d.id + " (" + study::to_string(d.gains) + ")"; }

Plot time_figure(const study::Verdict& v) {
  TrajectoryPanels panels = trajectory_panels("V (V)");
  Plot &theta = panels.theta, &volts = panels.volts;
  theta.stem = "real_robot_from_2deg";
  theta.title = fmt::format("The simulated robot from a 2° lean ({} profile, Ts = {} s)", v.options.profile,
                            v.options.ts);
  double t_end = 0.0;
  for (size_t k : shown(v)) {
    const study::VerdictDesign& d = v.designs[k];
    const robot::RobotTrajectory& tr = d.trajectory_2deg;
    if (!tr.t.empty()) t_end = std::max(t_end, tr.t.back());
    add_trajectory(panels, tr, label(d), label(d));
  }
  // The first two seconds show the recovery; the rest is the hold.
  theta.xmin = volts.xmin = 0.0;
  theta.xmax = volts.xmax = std::min(2.0, std::max(t_end, v.options.ts));
  theta.below.push_back(volts);
  return theta;
}

Plot roa_figure(const study::Verdict& v) {
  Plot p;
  p.stem = "real_robot_roa";
  p.title = "Region of attraction of every variant against the robot's limits";
  p.xlabel = "variant (rank, widest first; names in the table)";
  p.ylabel = "largest lean recovered from rest (°)";
  p.key = "outside right top";
  std::vector<size_t> order(v.designs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return v.designs[a].roa.roa > v.designs[b].roa.roa; });
  const Eigen::Index n = static_cast<Eigen::Index>(order.size());
  Matrix bars(n, 2);
  std::vector<std::pair<double, double>> worst;  // rank, worst case over every scenario
  for (Eigen::Index i = 0; i < n; ++i) {
    const study::VerdictDesign& d = v.designs[order[size_t(i)]];
    bars(i, 0) = double(i + 1);
    bars(i, 1) = d.roa.roa / kDeg;
    if (!d.scenarios.empty() && d.scenarios_complete) worst.emplace_back(double(i + 1), d.worst_roa / kDeg);
  }
  p.series.push_back({"region of attraction (nominal)", bars, "boxes fs solid 0.6", {}});
  if (!worst.empty()) {
    Matrix w(static_cast<Eigen::Index>(worst.size()), 2);
    for (size_t i = 0; i < worst.size(); ++i) {
      w(Eigen::Index(i), 0) = worst[i].first;
      w(Eigen::Index(i), 1) = worst[i].second;
    }
    p.series.push_back({"worst case over the scenarios", w, "points pt 7 ps 1.2", {}});
  }
  const auto line = [&](double y, const std::string& title, const std::string& style) {
    Matrix m(2, 2);
    m << 0.5, y, double(n) + 0.5, y;
    p.series.push_back({title, m, style, {}});
  };
  line(v.limits.static_limit / kDeg, fmt::format("static limit {:.2f}°", v.limits.static_limit / kDeg),
       "lines lw 2 dt 2");
  if (v.limits.from_rest)
    line(*v.limits.from_rest / kDeg, fmt::format("from-rest limit {:.2f}°", *v.limits.from_rest / kDeg),
         "lines lw 2");
  if (v.limits.from_rest_dead_start)
    line(*v.limits.from_rest_dead_start / kDeg,
         fmt::format("from rest, dead start {:.2f}°", *v.limits.from_rest_dead_start / kDeg),
         "lines lw 2 dt 3");
  p.xmin = 0.5;
  p.xmax = double(n) + 0.5;
  p.ymin = 0.0;
  p.ymax = 1.1 * v.limits.static_limit / kDeg;
  return p;
}

// The Monte Carlo's largest lean per robot (a fall counts at the fall angle), as a histogram of
// 0.25° bins, for the recommended variant and the thesis's favourites.
Plot monte_carlo_figure(const study::Verdict& v) {
  Plot p;
  p.stem = "real_robot_monte_carlo";
  p.title = fmt::format("Monte Carlo: largest |θ| of each of {} kit-profile robots (parameters ±{:.0f} %)",
                        v.options.monte_carlo, 100.0 * v.options.spread);
  p.xlabel = "max |θ| over the run (°; falls end at the fall angle, the last bin)";
  p.ylabel = "robots";
  p.key = "inside right top";
  constexpr double kBin = 0.25;
  const int bins = static_cast<int>(std::ceil(v.limits.fall / kDeg / kBin));
  for (size_t k : shown(v)) {
    const study::VerdictDesign& d = v.designs[k];
    if (!d.monte_carlo) continue;
    std::vector<double> count(size_t(bins), 0.0);
    for (const robot::MonteCarloRun& run : d.monte_carlo->runs) {
      const int b = std::min(bins - 1, static_cast<int>(run.max_abs_theta / kDeg / kBin));
      count[size_t(std::max(0, b))] += 1.0;
    }
    Matrix m(bins, 2);
    for (int b = 0; b < bins; ++b) {
      m(b, 0) = (b + 0.5) * kBin;
      m(b, 1) = count[size_t(b)];
    }
    p.series.push_back({fmt::format("{}: {:.1f} % stayed up", label(d), 100.0 * d.monte_carlo->up_fraction),
                        m,
                        "steps lw 2",
                        {}});
  }
  p.xmin = 0.0;
  p.xmax = bins * kBin + 0.5;  // the falls, at the fall angle, stay visible
  return p;
}

}  // namespace

namespace {

std::string value_text(double x) { return fmt::format("{:g}", x); }

// "What the numbers rest on": every hardware number of the kit profile with its source.
std::string hardware_section(const study::Verdict& v) {
  if (v.hardware.empty()) return {};
  std::string md =
      "\n## What the numbers rest on\n\nThe kit profile's hardware numbers (robot file, or the kit's "
      "defaults: docs/robot-files.md), where each comes from, and the values its scenario set tries. A "
      "number marked *assumption* has no source; its set carries its range.\n\n| table | key | value | unit "
      "| source | scenario values |\n|---|---|---:|---|---|---|\n";
  for (const study::HardwareNumber& h : v.hardware) {
    std::string values;
    for (double x : h.scenario_values) values += (values.empty() ? "" : ", ") + value_text(x);
    md += fmt::format("| {} | `{}` | {} | {} | {}{}{} | {} |\n", h.table, h.key, value_text(h.value), h.unit,
                      h.source.kind == "assumption" ? "*assumption*" : h.source.kind,
                      h.source.note.empty() ? "" : ": ", h.source.note, values.empty() ? "-" : values);
  }
  return md;
}

std::string mc_cell(const std::optional<robot::MonteCarloResult>& mc) {
  if (!mc) return "-";
  return fmt::format("{:.1f} % [{:.1f}, {:.1f}]", 100.0 * mc->up_fraction, 100.0 * mc->up_interval.low,
                     100.0 * mc->up_interval.high);
}

// The scenarios: their limits, then every variant run under them.
// The Monte Carlo of the recommended variant by initial lean (the scenarios section's last table).
std::string lean_bins_table(const study::Verdict& v) {
  std::string md;
  md +=
      "\nThe Monte Carlo's robots start from rest at a lean uniform in ±max(2°, the variant's nominal "
      "ROA); by initial lean, for the recommended variant (nominal robot):\n\n";
  if (v.recommended && v.designs[*v.recommended].monte_carlo) {
    md += "| initial \\|θ\\| | robots | stayed up | 95 % interval |\n|---|---:|---:|---|\n";
    for (const LeanBin& b : lean_bins(*v.designs[*v.recommended].monte_carlo)) {
      if (b.robots == 0) continue;
      md += fmt::format("| [{:.0f}°, {}) | {} | {} | [{:.1f} %, {:.1f} %] |\n", b.lo / kDeg,
                        b.hi >= 89.0 * kDeg ? std::string("ROA") : fmt::format("{:.0f}°", b.hi / kDeg),
                        b.robots, b.up, 100.0 * b.interval.low, 100.0 * b.interval.high);
    }
  }
  return md;
}

std::string scenario_section(const study::Verdict& v) {
  if (v.scenarios.empty()) return {};
  std::string md =
      "\n## Scenarios\n\nEach scenario is the nominal robot with one hardware number changed (one at a "
      "time, not their combinations). The limits are those of the scenario's actuator, friction and start "
      "(docs/robot-simulation.md, \"Physical limits\"): from rest with the first command at t = 0, and with "
      "the runs' dead start (0 V until the first command acts, at the scenario's computation delay).\n\n| "
      "scenario | static limit (°) | from rest (°) | from rest, dead start (°) |\n|---|---:|---:|---:|\n";
  const auto limits_row = [](const std::string& name, const study::VerdictLimits& l) {
    const auto deg = [](const std::optional<double>& x) {
      return x ? fmt::format("{:.3f}", *x / kDeg) : std::string("-");
    };
    return fmt::format("| {} | {:.3f} | {} | {} |\n", name, l.static_limit / kDeg, deg(l.from_rest),
                       deg(l.from_rest_dead_start));
  };
  md += limits_row("nominal", v.limits);
  for (const study::VerdictScenario& s : v.scenarios) md += limits_row(s.name, s.limits);
  md += "\nRegion of attraction (°) of the variants run under the scenarios, and its worst case";
  const bool mc = v.options.monte_carlo > 0;
  if (mc) md += "; Monte Carlo: the fraction that stayed up (95 % interval), nominal and worst scenario";
  md += ":\n\n| design | gains | nominal | worst | worst scenario |";
  std::string rule = "|---|---|---:|---:|---|";
  if (mc) {
    md += " MC nominal | MC worst |";
    rule += "---|---|";
  }
  for (const study::VerdictScenario& s : v.scenarios) {
    md += fmt::format(" {} |", s.name);
    rule += "---:|";
  }
  md += "\n" + rule + "\n";
  std::vector<size_t> order;
  for (size_t k = 0; k < v.designs.size(); ++k)
    if (!v.designs[k].scenarios.empty()) order.push_back(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return v.designs[a].worst_roa > v.designs[b].worst_roa; });
  for (size_t k : order) {
    const study::VerdictDesign& d = v.designs[k];
    md += fmt::format("| {} | {} | {:.3f} | {}{:.3f} | {} |", d.id, study::to_string(d.gains),
                      d.roa.roa / kDeg, d.scenarios_complete ? "" : "≤ ", d.worst_roa / kDeg,
                      d.worst_scenario ? v.scenarios[*d.worst_scenario].name : "nominal");
    if (mc) {
      const robot::MonteCarloResult* worst = nullptr;
      for (const study::ScenarioRun& r : d.scenarios)
        if (r.run && r.monte_carlo && (!worst || r.monte_carlo->up_fraction < worst->up_fraction))
          worst = &*r.monte_carlo;
      md += fmt::format(" {} | {} |", mc_cell(d.monte_carlo), worst ? mc_cell(*worst) : std::string("-"));
    }
    for (const study::ScenarioRun& r : d.scenarios)
      md += r.run ? fmt::format(" {:.3f} |", r.roa.roa / kDeg) : std::string(" - |");
    md += "\n";
  }
  size_t pruned = 0, ineligible = 0;
  for (const study::VerdictDesign& d : v.designs) {
    if (!d.scenarios.empty()) continue;
    (d.scenarios_note.find("not eligible") != std::string::npos ? ineligible : pruned) += 1;
  }
  md += fmt::format(
      "\nA \"-\" is a scenario not run: the variant was stopped once one scenario put it below the best "
      "worst "
      "case (its worst is then marked ≤). {} variants were not eligible on the nominal robot and {} were not "
      "run under the scenarios because their nominal region of attraction, which bounds their worst case, "
      "was already below the best worst case (`--all-scenarios` runs them all).\n",
      ineligible, pruned);
  if (mc) md += lean_bins_table(v);
  return md;
}

}  // namespace

// The region of attraction's method and claim, and for a noisy profile its test per variant.
std::string roa_method(const study::Verdict& v) {
  const bool noisy = v.options.profile != "ideal";
  const double bound = 100.0 * robot::zero_failure_bound(v.options.seeds, robot::kRoaConfidence);
  std::string md = fmt::format(
      "- Region of attraction: every lean on a {:.3g}° grid tried upward under noise stream 0{} (a failing "
      "band "
      "wider than {:.3g}° holds a grid lean, so it cannot be stepped over), and on to the end for islands",
      v.options.roa.resolution / kDeg,
      v.limits.from_rest ? " up to the from-rest limit" : fmt::format(" up to {:.1f}°", v.limits.fall / kDeg),
      v.options.roa.resolution / kDeg);
  if (!noisy) return md + " (the ideal profile has no noise: one run decides a lean).\n\n";
  md += fmt::format(
      "; the last recovering lean c is confirmed under {0} more noise streams (a failure moves it one grid "
      "lean down), then {0} (lean, stream) runs with the leans drawn on the grid below c and fresh streams "
      "(a failure at θ_j moves c below θ_j and repeats both). The claim: every grid lean up to c recovered "
      "under stream 0, c under {0} streams, and the failure rate averaged over the leans below c is < "
      "{1:.2f} % at 95 % confidence (0 failures in {0} runs).\n",
      v.options.seeds, bound);
  for (const study::VerdictDesign& d : v.designs) {
    const robot::RegionOfAttraction& r = d.roa;
    if (r.roa <= 0.0 && r.failures.empty()) continue;
    std::string met;
    for (size_t i = 0; i < r.failures.size() && i < 4; ++i)
      met += fmt::format("{}{:.2f}° (stream {})", i == 0 ? "" : ", ", r.failures[i].theta / kDeg,
                         r.failures[i].stream);
    if (r.failures.size() > 4) met += ", ...";
    md += fmt::format(
        "  - {} ({}): {:.2f}°{}; first failure under stream 0 at {:.2f}°; {} failures met on the way{}; {} "
        "runs\n",
        d.id, study::to_string(d.gains), r.roa / kDeg,
        r.capped                  ? fmt::format(" **not confirmed** (stopped after {} failures)", r.restarts)
        : r.confirmed_streams > 0 ? fmt::format(", confirmed under {} streams, {} pooled runs below it",
                                                r.confirmed_streams, r.pooled_runs)
                                  : std::string(", nothing to confirm"),
        r.first_failure / kDeg, r.failures.size(), met.empty() ? "" : " (" + met + ")", r.runs);
  }
  return md + "\n";
}

// One design's row of the verdict's table (the Monte Carlo column when the verdict ran one).
std::string design_row(const study::VerdictDesign& d) {
  const auto& s = d.from_2deg;
  std::string islands;
  for (const auto& [a, b] : d.roa.islands)
    islands += fmt::format("{}{:.2f}-{:.2f}", islands.empty() ? "" : ", ", a / kDeg, b / kDeg);
  const auto opt = [](const std::optional<double>& x, double scale, int digits) {
    return x ? num(*x * scale, digits) : std::string("-");
  };
  const std::string mc =
      d.monte_carlo
          ? fmt::format(" {:.1f} % [{:.1f}, {:.1f}]{} |", 100.0 * d.monte_carlo->up_fraction,
                        100.0 * d.monte_carlo->up_interval.low, 100.0 * d.monte_carlo->up_interval.high,
                        d.monte_carlo->limit_cycle > 0
                            ? fmt::format(" ({} of them limit cycles)", d.monte_carlo->limit_cycle)
                            : std::string())
          : std::string();
  std::string gm = "-", pm = "-", dm = "-";
  if (d.margins) {
    gm = fmt::format("[{}, {}]", opt(d.margins->gain_lower, 1.0, 3),
                     d.margins->gain_upper ? num(*d.margins->gain_upper, 3) : "∞");
    pm = opt(d.margins->phase_margin_deg, 1.0, 3);
    dm = opt(d.margins->delay_margin, 1000.0, 3);
  }
  return fmt::format(
      "| {} | {} | {} | {} | {:.3f} | {} | {}{} | {:.2f} | {:.2f} | {:.2f} | {:.0f} % | {:.0f} | {} | {} | "
      "{} |{}\n",
      d.id, study::to_string(d.gains), d.controller.method, num(d.spectral_radius, 6), d.roa.roa / kDeg,
      islands.empty() ? "-" : islands, robot::to_string(s.outcome),
      s.fell_at ? fmt::format(" at {:.2f} s", *s.fell_at) : "", s.max_abs_theta / kDeg, s.peak_voltage,
      s.rms_voltage, 100.0 * s.saturated_fraction, s.peak_wheel_speed, gm, pm, dm, mc);
}

// The verdict's opening: what was run, what counts as recovering, and the robot's limits.
std::string verdict_intro(const study::Verdict& v) {
  const robot::RobotRunOptions run_options{};  // the verdict's runs use the default thresholds
  std::string md = "# The real robot\n\n";
  md += fmt::format(
      "Every design of the study ({}), its continuous gains run digitally and its discrete redesign, run by "
      "its embedded controller (float) on the nonlinear robot (eqs. (2.6)-(2.12), RK4 with {} steps per "
      "sample) at Ts = {} s under the **{}** profile, {} s per run. A run **recovers** (balanced) when |θ| "
      "stays below {:.0f}° and |θ| < {:.3g}° and |θ̇| < {:.3g}°/s at every sample of its last {:.3g} s; it is "
      "a **limit_cycle** when it stays within {:.3g}° of upright there without settling (the chatter of the "
      "encoder's quantum), **drifting** when it leaves that band (docs/contract.md, \"Verdict\"). The robot "
      "**stays up** when the run is balanced or a limit cycle: the region of attraction, the Monte Carlo's "
      "fraction and the push tolerance count that, the outcome column tells the two apart.\n\n",
      v.study_origin, v.options.substeps, v.options.ts, v.options.profile, v.options.horizon,
      v.limits.fall / kDeg, run_options.settled_angle / kDeg, run_options.settled_rate / kDeg,
      run_options.settle_window, run_options.upright_angle / kDeg);
  md += fmt::format(
      "- Static limit (the stall torque through the profile's actuator against g B_1 sin θ): **{:.3f}°**\n",
      v.limits.static_limit / kDeg);
  md +=
      v.limits.from_rest
          ? fmt::format(
                "- From-rest limit (the largest lean at rest that any |u| <= V_max brings upright, with the "
                "profile's friction and power chain): **{:.3f}°**{}\n",
                *v.limits.from_rest / kDeg,
                v.limits.from_rest_is_upper_bound
                    ? " (an upper bound: the driver shuts down at its current limit, so the full push is not "
                      "known to be the best input; this is the limit of a driver that limits instead)"
                    : "")
          : std::string("- From-rest limit: not computed\n");
  if (v.limits.from_rest_dead_start) {
    md += fmt::format(
        "- From-rest limit with the runs' dead start (0 V until the first command acts at t = {} s): "
        "**{:.3f}°**\n",
        v.robot.hardware.timing.computation_delay, *v.limits.from_rest_dead_start / kDeg);
  }
  return md;
}

std::string percent_cell(const std::optional<double>& f, const std::optional<robot::ProportionInterval>& i) {
  if (!f || !i) return "-";
  return fmt::format("{:.1f} % [{:.1f}, {:.1f}]", 100.0 * *f, 100.0 * i->low, 100.0 * i->high);
}

// The Monte Carlo's physical bound per variant: the robots started beyond their own from-rest limit
// (which no design balances), the bound that leaves on any design, and the variant's fractions among
// the robots started within their limit.
std::string bound_table(const study::Verdict& v, const std::vector<size_t>& order) {
  std::string md =
      "\n\nThe Monte Carlo's physical bound: each robot's own from-rest limit under the kit profile (its "
      "drawn parameters, the driver's current limit, friction, the power chain and the runs' dead start; "
      "docs/robust.md). A robot started beyond it is balanced by no design, so no design's balanced or "
      "stayed-up fraction on these robots exceeds the share started within it.\n\n| design | gains | leans "
      "(±°) | beyond own limit | bound on any design (95 % interval) | balanced, within limit | stayed "
      "up, within limit |\n|---|---|---:|---:|---|---|---|\n";
  for (size_t k : order) {
    const study::VerdictDesign& d = v.designs[k];
    if (!d.monte_carlo || !d.monte_carlo->bound) continue;
    const robot::MonteCarloBound& b = *d.monte_carlo->bound;
    md += fmt::format("| {} | {} | {:.2f} | {} of {} | {} | {} | {} |\n", d.id, to_string(d.gains),
                      d.monte_carlo->theta0_max / kDeg, b.beyond_limit, d.monte_carlo->robots,
                      percent_cell(b.fraction, b.interval),
                      percent_cell(b.balanced_fraction, b.balanced_interval),
                      percent_cell(b.up_fraction, b.up_interval));
  }
  return md;
}

// The table of designs, best region of attraction first, and the designs not run.
std::string design_table(const study::Verdict& v) {
  std::string md;
  const bool with_mc = !v.designs.empty() && v.designs.front().monte_carlo.has_value();
  md +=
      "| design | gains | method | ρ (linear loop) | ROA (°) | islands (°) | from 2° | max \\|θ\\| (°) | V "
      "peak | V rms | "
      "saturated | peak \\|ω\\| (rad/s) | gain margin | PM (°) | delay margin (ms) |";
  md += with_mc ? fmt::format(" stayed up, {} kit robots ±{:.0f} % (95 % interval) |\n",
                              v.options.monte_carlo, 100.0 * v.options.spread)
                : std::string("\n");
  md += "|---|---|---|---:|---:|---|---|---:|---:|---:|---:|---:|---|---:|---:|";
  md += with_mc ? "---:|\n" : "\n";
  std::vector<size_t> order(v.designs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return v.designs[a].roa.roa > v.designs[b].roa.roa; });
  for (size_t k : order) {
    md += design_row(v.designs[k]);
  }
  for (const auto& [id, why] : v.skipped) md += fmt::format("\n- {}: not run ({})", id, why);
  if (with_mc) md += bound_table(v, order);
  md +=
      "\n\nThe margins are those of the linear sampled-data loop broken at the plant input (no saturation): "
      "the gain interval that keeps it stable (the plant is open-loop unstable, so there is a lower gain "
      "margin), the critical phase margin and the delay margin. A loop with ρ > 1 is unstable in the linear "
      "analysis; on the saturated robot it may still hold the angle for a while (a limit cycle), which the "
      "outcome shows.\n";
  return md;
}

// "Delay and loop rate": the regions of attraction and push tolerances of the best variants.
std::string sensitivity_section(const study::Verdict& v) {
  if (v.sensitivity.empty()) return {};
  std::string md;
  const study::Sensitivity& h = v.sensitivity.front();
  md +=
      "\n## Delay and loop rate\n\nThe region of attraction (°; the grid scan under noise stream 0 alone, "
      "not confirmed) of the best variants when the command computed at t_k reaches the motor d later "
      "(this includes the start: the first command acts at t = "
      "d, "
      "the plant gets 0 V until then); on the running loop, apart from the start, the largest push (°/s, a "
      "step of θ̇ at t = 2 s while balancing upright, the wheel keeping its speed in space) that every one "
      "of 3 noise streams recovers from, to 0.5 °/s; and the region of attraction when the loop runs "
      "faster "
      "(the design realized again at that period):\n\n| design | gains |";
  std::string rule = "|---|---|";
  for (double d : h.delays) {
    md += fmt::format(" d = {} ms |", num(d * 1000.0, 3));
    rule += "---:|";
  }
  for (double d : h.delays) {
    md += fmt::format(" push, d = {} ms |", num(d * 1000.0, 3));
    rule += "---:|";
  }
  for (double r : h.rates) {
    md += fmt::format(" {} Hz |", num(r, 3));
    rule += "---:|";
  }
  md += "\n" + rule + "\n";
  const auto cell = [](const std::optional<double>& r) {
    return r ? fmt::format(" {:.3f} |", *r / kDeg) : std::string(" - |");
  };
  for (const study::Sensitivity& x : v.sensitivity) {
    md += fmt::format("| {} | {} |", x.id, study::to_string(x.gains));
    for (const auto& r : x.roa_by_delay) md += cell(r);
    for (const auto& r : x.push_by_delay) md += cell(r);
    for (const auto& r : x.roa_by_rate) md += cell(r);
    md += "\n";
  }
  for (const study::Sensitivity& x : v.sensitivity)
    for (const std::string& n : x.notes)
      md += fmt::format("\n- {} ({}): {}", x.id, study::to_string(x.gains), n);
  md += "\n";
  return md;
}

std::string verdict_markdown(const study::Verdict& v, bool with_figures) {
  std::string md = verdict_intro(v);
  md += roa_method(v);
  if (v.recommended)
    md += fmt::format("**Recommended: {}.** Rule: {}.\n\n", label(v.designs[*v.recommended]), v.why);
  md += design_table(v);
  md += hardware_section(v);
  md += scenario_section(v);
  md += sensitivity_section(v);
  if (with_figures) {
    md +=
        "\n![θ and V from 2°](figures/real_robot_from_2deg.png)\n\n![Regions of "
        "attraction](figures/real_robot_roa.png)\n";
    if (v.options.monte_carlo > 0) md += "\n![Monte Carlo](figures/real_robot_monte_carlo.png)\n";
  }
  return md;
}

namespace {

ReportFolder verdict_folder(const study::Verdict& v, std::string page) {
  return {"verdict.md", std::move(page), "verdict.json", dump(verdict_json(v)), [&v] {
            std::vector<Plot> plots{time_figure(v), roa_figure(v)};
            if (v.options.monte_carlo > 0) plots.push_back(monte_carlo_figure(v));
            return plots;
          }};
}

}  // namespace

StagedReport stage_verdict(const study::Verdict& v, const io::OutputFolder& out,
                           const WriteOptions& options) {
  return stage_report_folder(verdict_folder(v, verdict_markdown(v, options.figures)), out, options);
}

StagedReport stage_verdict(const study::Verdict& v, const io::OutputFolder& out, const WriteOptions& options,
                           const study::IdentifiedComparison& identified) {
  const std::string page = verdict_markdown(v, options.figures) +
                           "\nThis robot was identified from its logs; its estimates and this ranking beside "
                           "the nominal robot's: [The identified robot](identified.md).\n";
  StagedReport staged = stage_report_folder(verdict_folder(v, page), out, options);
  staged.folder.write("identified.md", identified_markdown(identified));
  staged.files.push_back("identified.md");
  staged.folder.write("identified.json", dump(identified_json(identified)));
  staged.files.push_back("identified.json");
  return staged;
}

}  // namespace motobalance::report
