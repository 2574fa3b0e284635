// Chapter 2 (and §4.2) of the thesis recomputed and set beside the printed values.
#pragma once

#include <string>
#include <vector>

#include "motobalance/study/finding.hpp"
#include "motobalance/study/model_analysis.hpp"
#include "motobalance/study/printed.hpp"

namespace motobalance::study {

/// Computed values of one printed equation or table, entry by entry.
struct ComparisonGroup {
  std::string id;     ///< e.g. "eq_2_14"
  std::string title;  ///< e.g. "State matrices, eq. (2.14)"
  std::vector<Comparison> rows;
  std::string note;  ///< why the group is empty or not comparable, if so
};

struct Chapter2 {
  ModelAnalysis model;
  std::vector<ComparisonGroup> groups;
  std::vector<Finding> findings;
};

/// Compares the model analysis with the printed values of Table 2.1, eqs. (2.14)-(2.17), (2.20),
/// appendix .2, (4.2) and (4.4), and derives the findings (which parameters the printed matrices
/// were really computed with, internal inconsistencies, deviations beyond rounding). Printed values
/// are optional: a group whose values the study does not give is left out, and the findings on
/// appendix .2 need its 3x3 A and 3x1 B.
Chapter2 reproduce_chapter2(const ModelAnalysis& model, const PrintedValues& printed);

}  // namespace motobalance::study
