// The text and the JSON (schema motobalance.robust/1, docs/schemas/robust.schema.json) of
// `motobalance robust`: per design the guaranteed spread, the smallest known unstable spread and
// the Monte Carlo's balanced fractions.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "motobalance/study/robust.hpp"

namespace motobalance::report {

/// The table of designs × [x_guaranteed, x_counterexample, worst scenario, cost, Monte Carlo
/// fractions], the scenarios analysed and those left to the Monte Carlo, and each counterexample.
std::string robust_text(const study::RobustReport& r);
/// The same as a JSON document (docs/contract.md, "Robust").
nlohmann::json robust_json(const study::RobustReport& r);

}  // namespace motobalance::report
