// The text and the JSON (schema motobalance.hinfsyn/1, docs/schemas/hinfsyn.schema.json) of an H∞
// synthesis: `motobalance design hinfsyn` and `design mixsyn`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "motobalance/design/hinfsyn.hpp"

namespace motobalance::report {

/// What was solved: `kind` "hinfsyn" or "mixsyn", `source` the plant file or the robot (with the
/// weights of mixsyn), the partition and the search's tolerance.
struct HinfProblem {
  std::string kind, source;
  Eigen::Index nmeas = 0, ncon = 0;
  double tolerance = 0;
  nlohmann::json weights;  ///< mixsyn: {"W1": ..., ...} as given; null for hinfsyn
};

std::string hinfsyn_text(const HinfProblem& problem, const design::HinfsynResult& r);
nlohmann::json hinfsyn_json(const HinfProblem& problem, const design::HinfsynResult& r);

}  // namespace motobalance::report
