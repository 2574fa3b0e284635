// The study runner.
#include "motobalance/study/reproduction.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include "motobalance/core/error.hpp"

namespace motobalance::data {
std::string_view thesis_study_toml();
}

namespace motobalance::study {

std::string_view builtin_thesis_study() { return data::thesis_study_toml(); }

Reproduction reproduce(const plant::RobotSource& robot, std::string_view study_text,
                       const std::string& origin) {
  const std::string text(study_text);
  std::string name = origin;
  try {
    const toml::table root = toml::parse(text, origin);
    if (auto n = root["study"]["name"].value<std::string>()) name = *n;
  } catch (const toml::parse_error& e) {
    throw ParseError(
        fmt::format("{}: TOML syntax error at line {}: {}", origin, e.source().begin.line, e.description()));
  }
  const PrintedValues printed = PrintedValues::parse(text, origin);
  ModelAnalysis model = analyze_model(robot);
  Chapter2 ch2 = reproduce_chapter2(model, printed);
  return Reproduction{name, origin, std::move(model), std::move(ch2)};
}

}  // namespace motobalance::study
