// JSON renderings of results (the shapes of docs/contract.md). Pure conversion: nothing is computed here.
#pragma once

#include <nlohmann/json.hpp>

#include "motobalance/design/ziegler_nichols.hpp"
#include "motobalance/robot/monte_carlo.hpp"
#include "motobalance/study/chapter2.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/model_analysis.hpp"

namespace motobalance::report {

/// Matrix as an array of rows.
nlohmann::json to_json(const Matrix& m);
/// Complex vector as an array of [re, im].
nlohmann::json to_json(const CVector& v);
/// The robot: name, origin and the parameters of the [robot] table, or name, origin and V_max for
/// a [model] source.
nlohmann::json robot_json(const plant::RobotSource& source);
/// The keys of `motobalance model --json` without `schema`/`robot` (A, B, C, D, F, tf, zpk, ctrb...).
nlohmann::json model_body_json(const study::ModelAnalysis& model);
/// `motobalance model --json`: schema "motobalance.model/1".
nlohmann::json model_json(const study::ModelAnalysis& model);
/// Comparisons and findings of chapter 2.
nlohmann::json chapter2_json(const study::Chapter2& ch2);
/// A closed loop's facts: id, kind ("state_feedback" for a given gain), window, inputs, K/L,
/// poles, stability, responses (what `simulate --json` shows).
nlohmann::json loop_json(const study::DesignResult& d);
/// One design object of docs/contract.md: loop_json plus thesis, design_error and comparisons.
nlohmann::json design_json(const study::DesignResult& d);
/// The responses of docs/contract.md: {name: {min, max, peak_time, settling_time (null: not settled)}}.
nlohmann::json responses_json(const std::vector<study::ResponseResult>& responses);
/// `ziegler_nichols`: {Ku, Pu (or null), reason, crossings, stabilizing gain intervals}.
nlohmann::json ziegler_nichols_json(const design::ZieglerNicholsResult& zn);
/// A printed/computed comparison row.
nlohmann::json comparison_json(const study::Comparison& c);
/// A Monte Carlo's physical bound (docs/contract.md, "Verdict", `monte_carlo.bound`): `beyond_limit`,
/// `fraction` and its `interval_95`, `within_limit`, and among those `balanced`, `up`, their
/// fractions and `*_interval_95` (null when no robot started within its limit); null without one.
nlohmann::json monte_carlo_bound_json(const std::optional<robot::MonteCarloBound>& bound);
/// Text with fixed formatting (2-space indent, shortest round-trip numbers): deterministic.
std::string dump(const nlohmann::json& j);

}  // namespace motobalance::report
