// The study's findings in words: each kind of study::Finding phrased from its values, and their
// JSON (where, text, and the data: kind, refs, values, items).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "motobalance/study/finding.hpp"

namespace motobalance::report {

/// The sentence(s) of a finding: Finding::text for FindingKind::kText, otherwise the kind's
/// phrasing of its values and items (InvalidArgument when one it needs is missing).
std::string finding_text(const study::Finding& f);

/// {where, text (finding_text), kind (study::to_string), refs, values {name: number, [re, im],
/// text, bool, or a loop verdict object}, items [{id, values}]}.
nlohmann::json finding_json(const study::Finding& f);

/// A loop verdict as JSON: {realizable, note, spectral_radius (null when not realizable),
/// stability, Ts_max_searched, Ts_max (null when none), ts_lo, ts_hi}.
nlohmann::json loop_verdict_json(const study::LoopVerdict& v);

/// A sampled-data loop's verdict in words: "spectral radius 0.981234, stable", or "not
/// realizable (why)".
std::string sampled_verdict_text(const study::LoopVerdict& v);
/// Ts_max in words: "0.0123 s", ">= 0.1 s (stable over the whole range searched)",
/// "none (not stable at the smallest period searched, 1e-06 s)" or "not searched".
std::string ts_max_text(const study::LoopVerdict& v);

}  // namespace motobalance::report
