// The study runner: chapter 2, Ziegler-Nichols and every design of the study, in order.
#include "motobalance/study/reproduction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motobalance/core/error.hpp"
#include "toml_util.hpp"

namespace motobalance::data {
std::string_view thesis_study_toml();
}

namespace motobalance::study {

std::string_view builtin_thesis_study() { return data::thesis_study_toml(); }

Reproduction reproduce(const plant::RobotSource& robot, std::string_view study_text,
                       const std::string& origin, const ReproduceOptions& options) {
  const std::string text(study_text);
  const toml::table root = detail::parse_toml(text, origin);
  double grid = 0.01;
  if (const toml::node* g = root["study"]["grid"].node()) {
    grid = detail::number(*g, origin + ": study.grid");
    if (!(grid > 0) || !std::isfinite(grid))
      throw ParseError(origin + ": study.grid must be a positive time step");
  }
  double ts = 0.01;
  if (const toml::node* t = root["study"]["ts"].node()) {
    ts = detail::number(*t, origin + ": study.ts");
    try {
      check_sampling_period("study.ts", ts);
    } catch (const InvalidArgument& e) {
      throw ParseError(fmt::format("{}: {}", origin, e.what()));
    }
  }
  if (options.ts) {
    check_sampling_period("--ts", *options.ts);
    ts = *options.ts;
  }
  const PrintedValues printed = PrintedValues::parse(text, origin);
  const std::vector<DesignSpec> specs = parse_designs(text, origin);
  ModelAnalysis model = analyze_model(robot);
  Chapter2 ch2 = reproduce_chapter2(model, printed);
  Reproduction r{.study_name = root["study"]["name"].value<std::string>().value_or(origin),
                 .study_origin = origin,
                 .grid = grid,
                 .model = model,
                 .chapter2 = std::move(ch2),
                 .ziegler_nichols = ziegler_nichols_on(model)};
  // §3.1.2 and Table 3.2: the thesis's Ku is the gain at the s = 0 crossing and its Pu the period
  // of the lightly damped pair there, so those are what the printed values are set beside.
  const auto& zn = r.ziegler_nichols;
  if (zn.Ku && zn.boundary_oscillation_period && printed.contains("zn.Ku")) {
    const double Ku = *zn.Ku, Pu = *zn.boundary_oscillation_period;
    auto& z = r.zn_comparisons;
    z.push_back(compare("Ku", printed.at("zn.Ku")[0][0], Ku));
    z.push_back(compare("Pu (s)", printed.at("zn.Pu")[0][0], Pu));
    const auto pid = design::ziegler_nichols_gains(design::ZieglerNicholsRule::kPID, Ku, Pu);
    const auto pd = design::ziegler_nichols_gains(design::ZieglerNicholsRule::kPD, Ku, Pu);
    z.push_back(compare("PID Kp = 0.6 Ku", printed.at("zn.pid_Kp")[0][0], pid.Kp));
    z.push_back(compare("PID Ki = 2 Kp / Pu", printed.at("zn.pid_Ki")[0][0], pid.Ki));
    z.push_back(compare("PID Kd = Kp Pu / 8", printed.at("zn.pid_Kd")[0][0], pid.Kd));
    z.push_back(compare("PD Kp = 0.8 Ku", printed.at("zn.pd_Kp")[0][0], pd.Kp));
    z.push_back(compare("PD Kd = Kp Pu / 8", printed.at("zn.pd_Kd")[0][0], pd.Kd));
  }
  std::map<std::string, DesignResult> done;
  for (const DesignSpec& spec : specs) {
    DesignResult d = run_design(spec, r.model, done, r.grid);
    done.emplace(spec.id, d);
    r.designs.push_back(std::move(d));
  }
  r.findings = design_findings(r);
  r.ts = ts;
  // Ts_max is searched over [1e-6, 0.1] s, and beyond the study's Ts when that is larger.
  r.ts_max_options.ts_hi = std::max(r.ts_max_options.ts_hi, 2.0 * ts);
  std::map<std::string, DigitalResult> digital;
  for (const DesignResult& d : r.designs) {
    DigitalResult g = digital_implementation(d, r.model, digital, ts, r.ts_max_options);
    digital.emplace(d.spec.id, g);
    r.digital.push_back(std::move(g));
  }
  r.digital_findings = digital_findings(r);
  return r;
}

}  // namespace motobalance::study
