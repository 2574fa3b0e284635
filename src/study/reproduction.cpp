// The study runner: chapter 2, Ziegler-Nichols and every design of the study, in order.
#include "motobalance/study/reproduction.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/error.hpp"
#include "toml_util.hpp"

namespace motobalance::data {
std::string_view thesis_study_toml();
}

namespace motobalance::study {

std::string_view builtin_thesis_study() { return data::thesis_study_toml(); }

Reproduction reproduce(const plant::RobotSource& robot, std::string_view study_text,
                       const std::string& origin) {
  const std::string text(study_text);
  const toml::table root = detail::parse_toml(text, origin);
  double grid = 0.01;
  if (const toml::node* g = root["study"]["grid"].node()) {
    grid = detail::number(*g, origin + ": study.grid");
    if (!(grid > 0) || !std::isfinite(grid))
      throw ParseError(origin + ": study.grid must be a positive time step");
  }
  const PrintedValues printed = PrintedValues::parse(text, origin);
  const std::vector<DesignSpec> specs = parse_designs(text, origin);
  ModelAnalysis model = analyze_model(robot);
  Chapter2 ch2 = reproduce_chapter2(model, printed);
  Reproduction r{root["study"]["name"].value<std::string>().value_or(origin),
                 origin,
                 grid,
                 model,
                 std::move(ch2),
                 ziegler_nichols_on(model),
                 {},
                 {}};
  std::map<std::string, DesignResult> done;
  for (const DesignSpec& spec : specs) {
    DesignResult d = run_design(spec, r.model, done, r.grid);
    done.emplace(spec.id, d);
    r.designs.push_back(std::move(d));
  }
  r.findings = design_findings(r);
  return r;
}

}  // namespace motobalance::study
