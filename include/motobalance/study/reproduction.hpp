// Running a study: the thesis reproduction for one robot, as plain result data.
#pragma once

#include <string>
#include <string_view>

#include "motobalance/study/chapter2.hpp"
#include "motobalance/study/printed.hpp"

namespace motobalance::study {

/// The text of the built-in thesis study (studies/thesis.toml, compiled in).
std::string_view builtin_thesis_study();

/// Everything `motobalance reproduce` computes.
struct Reproduction {
  std::string study_name;
  std::string study_origin;
  ModelAnalysis model;
  Chapter2 chapter2;
};

/// Runs the study in `study_text` (TOML; `origin` names it in messages) on `robot`.
/// Throws ParseError for a malformed study.
Reproduction reproduce(const plant::RobotSource& robot, std::string_view study_text,
                       const std::string& origin);

}  // namespace motobalance::study
