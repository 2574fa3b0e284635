// The guaranteed margins of a study's designs as text and JSON.
#include "motobalance/report/robust.hpp"

#include <fmt/format.h>

#include "motobalance/report/json.hpp"

namespace motobalance::report {
namespace {

using nlohmann::json;

std::string percent(double x) { return fmt::format("{:.2f} %", 100.0 * x); }

std::string fraction_text(const robot::MonteCarloResult& m) {
  return fmt::format("{:.1f} % [{:.1f}, {:.1f}] up {:.1f} %", 100.0 * m.balanced_fraction,
                     100.0 * m.interval.low, 100.0 * m.interval.high, 100.0 * m.up_fraction);
}

std::string within_text(const std::optional<double>& f, const std::optional<robot::ProportionInterval>& i) {
  if (!f || !i) return "-";
  return fmt::format("{:.1f} % [{:.1f}, {:.1f}]", 100.0 * *f, 100.0 * i->low, 100.0 * i->high);
}

// The Monte Carlo's physical bound per row: the robots started beyond their own from-rest limit
// under the profile, the bound that leaves on any design, and the design's fractions among the rest.
std::string bound_text(const study::RobustReport& r) {
  std::string out =
      "Physical bound: each robot's own from-rest limit under the profile (docs/robust.md); a robot started "
      "beyond it is balanced by no design, so no design's fraction exceeds the share started within it.\n";
  out += fmt::format("  {:<28} {:<10} {:<14} {:>14}  {:<24}  {:<24}  {:<24}\n", "design", "gains", "MC at",
                     "beyond limit", "bound (any design)", "balanced, within limit", "up, within limit");
  for (const study::RobustDesign& d : r.designs) {
    for (const study::RobustMonteCarlo& m : d.monte_carlo) {
      if (!m.result.bound) continue;
      const robot::MonteCarloBound& b = *m.result.bound;
      const std::string at = m.at == "guaranteed" ? fmt::format("x_guar. {:.1f} %", 100.0 * m.spread)
                                                  : fmt::format("±{:.0f} %", 100.0 * m.spread);
      out += fmt::format(
          "  {:<28} {:<10} {:<14} {:>14}  {:<24}  {:<24}  {:<24}\n", d.id, study::to_string(d.gains), at,
          fmt::format("{} of {}", b.beyond_limit, m.result.robots), within_text(b.fraction, b.interval),
          within_text(b.balanced_fraction, b.balanced_interval), within_text(b.up_fraction, b.up_interval));
    }
  }
  return out;
}

json counterexample_json(const sim::Counterexample& c, const study::RobustReport& r, size_t scenario) {
  json q = json::object();
  for (size_t i = 0; i < r.parameters.size(); ++i) q[r.parameters[i]] = c.q(static_cast<Eigen::Index>(i));
  return {{"spread", c.spread},
          {"spectral_radius", c.spectral_radius},
          {"delay", c.delay},
          {"scenario", r.scenarios[scenario].name},
          {"q", q}};
}

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json design_json(const study::RobustDesign& d, const study::RobustReport& r) {
  json scenarios = json::array();
  for (const study::RobustScenarioResult& s : d.scenarios) {
    const sim::RobustMargin& m = s.margin;
    scenarios.push_back(
        {{"name", s.scenario.name},
         {"guaranteed", m.guaranteed},
         {"counterexample_spread", m.counterexample ? json(m.counterexample->spread) : json(nullptr)},
         {"undecided", optional_json(m.undecided)},
         {"nominal_stable", m.nominal_stable},
         {"nominal_spectral_radius", m.nominal_spectral_radius},
         {"boxes", m.boxes},
         {"zero_exclusion_boxes", m.zero_exclusion_boxes},
         {"levels", m.levels},
         {"evaluations", m.evaluations},
         {"seconds", s.seconds}});
  }
  json mc = json::array();
  for (const study::RobustMonteCarlo& m : d.monte_carlo) {
    mc.push_back({{"at", m.at},
                  {"spread", m.spread},
                  {"robots", m.result.robots},
                  {"balanced", m.result.balanced},
                  {"balanced_fraction", m.result.balanced_fraction},
                  {"interval", {m.result.interval.low, m.result.interval.high}},
                  {"up_fraction", m.result.up_fraction},
                  {"up_interval", {m.result.up_interval.low, m.result.up_interval.high}},
                  {"bound", monte_carlo_bound_json(m.result.bound)}});
  }
  return {{"id", d.id},
          {"gains", study::to_string(d.gains)},
          {"method", d.method},
          {"guaranteed", d.guaranteed},
          {"worst_scenario", d.scenarios.empty() ? json(nullptr) : json(d.scenarios[d.worst].scenario.name)},
          {"counterexample", d.counterexample
                                 ? counterexample_json(*d.counterexample, r, *d.counterexample_scenario)
                                 : json(nullptr)},
          {"boxes", d.boxes},
          {"seconds", d.seconds},
          {"scenarios", scenarios},
          {"monte_carlo", mc}};
}

}  // namespace

json robust_json(const study::RobustReport& r) {
  const study::RobustOptions& o = r.options;
  json scenarios = json::array(), nonlinear = json::array(), designs = json::array(), skipped = json::array();
  for (const study::LinearScenario& s : r.scenarios)
    scenarios.push_back({{"name", s.name}, {"delay", {s.delay.lo, s.delay.hi}}});
  for (const auto& [key, why] : r.nonlinear) nonlinear.push_back({{"key", key}, {"why", why}});
  for (const study::RobustDesign& d : r.designs) designs.push_back(design_json(d, r));
  for (const auto& [id, why] : r.skipped) skipped.push_back({{"id", id}, {"why", why}});
  return {
      {"schema", "motobalance.robust/1"},
      {"robot", robot_json(r.robot)},
      {"study", r.study_origin},
      {"ts", o.ts},
      {"profile", o.profile},
      {"parameters", r.parameters},
      {"options",
       {{"boxes", o.margin.box_budget},
        {"tolerance", o.margin.tolerance},
        {"x_max", o.margin.x_max},
        {"mc", o.monte_carlo},
        {"spreads", o.spreads},
        {"seed", o.seed},
        {"horizon", o.horizon}}},
      {"delay_variation", o.margin.variation == sim::DelayVariation::kConstant ? "constant" : "time_varying"},
      {"scenarios", scenarios},
      {"scenario_notes", r.scenario_notes},
      {"nonlinear_scenarios", nonlinear},
      {"designs", designs},
      {"skipped", skipped}};
}

std::string robust_text(const study::RobustReport& r) {
  const study::RobustOptions& o = r.options;
  std::string out = fmt::format(
      "Guaranteed robust margin at Ts = {} s, profile {}: the largest spread x such that the linear sampled "
      "loop "
      "is Schur stable for every robot with each of {} within nominal (1 ± x) (certified; docs/robust.md), "
      "and the smallest spread with a known unstable robot.\n{}\n",
      o.ts, o.profile, fmt::join(r.parameters, ", "),
      o.margin.variation == sim::DelayVariation::kConstant
          ? "The guarantee holds for every constant command delay of a scenario's interval; the tick-to-tick "
            "jitter's time variation is left to the Monte Carlo."
          : "The guarantee holds with the command delay changing from tick to tick within a scenario's "
            "interval.");
  out += "Linear scenarios (command delay applied from t_k + d):";
  for (const study::LinearScenario& s : r.scenarios)
    out += fmt::format(" {} d in [{:g}, {:g}] s;", s.name, s.delay.lo, s.delay.hi);
  out += "\n";
  for (const std::string& n : r.scenario_notes) out += "  " + n + "\n";
  if (!r.nonlinear.empty()) {
    out += "Left to the Monte Carlo (not in the linear loop):";
    for (const auto& [key, why] : r.nonlinear) out += fmt::format(" {} ({});", key, why);
    out += "\n";
  }
  out += "\n";
  std::string header = fmt::format("{:<28} {:<10} {:>9} {:>9}  {:<28} {:>6} {:>7}", "design", "gains",
                                   "x_guar.", "x_unst.", "worst scenario", "boxes", "s");
  if (o.monte_carlo > 0) {
    header += fmt::format("  {:<34}", "MC at x_guar.");
    for (const double s : o.spreads)
      header += fmt::format("  {:<34}", fmt::format("MC at ±{:.0f} %", 100 * s));
  }
  out += header + "\n";
  for (const study::RobustDesign& d : r.designs) {
    std::string line = fmt::format(
        "{:<28} {:<10} {:>9} {:>9}  {:<28} {:>6} {:>7.2f}", d.id, study::to_string(d.gains),
        percent(d.guaranteed), d.counterexample ? percent(d.counterexample->spread) : std::string("none"),
        d.scenarios.empty() ? std::string() : d.scenarios[d.worst].scenario.name, d.boxes, d.seconds);
    for (const study::RobustMonteCarlo& m : d.monte_carlo)
      line += fmt::format("  {:<34}", fraction_text(m.result));
    out += line + "\n";
  }
  for (const auto& [id, why] : r.skipped) out += fmt::format("{}: not analysed: {}\n", id, why);
  out += "\nCounterexamples (an unstable linear loop, q = relative deviation of each parameter):\n";
  for (const study::RobustDesign& d : r.designs) {
    if (!d.counterexample) continue;
    const sim::Counterexample& c = *d.counterexample;
    std::string q;
    for (size_t i = 0; i < r.parameters.size(); ++i)
      q += fmt::format(" {} {:+.4f}", r.parameters[i], c.q(static_cast<Eigen::Index>(i)));
    out += fmt::format("  {}: spectral radius {:.9f} at d = {:g} s ({}):{}\n", d.id, c.spectral_radius,
                       c.delay, r.scenarios[*d.counterexample_scenario].name, q);
  }
  if (o.monte_carlo > 0) {
    out += fmt::format(
        "\nMonte Carlo: {} robots per spread on the nonlinear robot ({} profile), each parameter uniform in "
        "nominal (1 ± spread), lean uniform in ±2°; balanced fraction with its 95 % Wilson interval, and the "
        "fraction that stays up (balanced or in a limit cycle).\n",
        o.monte_carlo, o.profile);
    out += bound_text(r);
  }
  return out;
}

}  // namespace motobalance::report
