// The study's findings in words: each kind of study::Finding phrased from its typed values (one
// overload of finding_text per kind), and their JSON (where, text, and the data: kind, refs, values,
// items), written from each kind's own field list.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "motobalance/study/finding.hpp"

namespace motobalance::report {

/// The sentence(s) of a finding: its kind's phrasing of its values and items (Text: the sentence
/// as it is).
std::string finding_text(const study::Finding& f);

/// The phrasing of each kind (what finding_text(const study::Finding&) picks).
std::string finding_text(const study::finding::Text& v);
std::string finding_text(const study::finding::PrintedProvenance& v);
std::string finding_text(const study::finding::A33Inconsistent& v);
std::string finding_text(const study::finding::ZeroAtOrigin& v);
std::string finding_text(const study::finding::PrintedDeviations& v);
std::string finding_text(const study::finding::KineticEnergyPairing& v);
std::string finding_text(const study::finding::ThesisC2d& v);
std::string finding_text(const study::finding::DigitalSummary& v);
std::string finding_text(const study::finding::LostBySampling& v);
std::string finding_text(const study::finding::LostByDelay& v);
std::string finding_text(const study::finding::BeyondNyquist& v);
std::string finding_text(const study::finding::Redesigns& v);
std::string finding_text(const study::finding::DelayAwareRedesigns& v);
std::string finding_text(const study::finding::ZieglerNichols& v);
std::string finding_text(const study::finding::NotStable& v);
std::string finding_text(const study::finding::SlowPole& v);
std::string finding_text(const study::finding::FactorOfTen& v);
std::string finding_text(const study::finding::NotReproduced& v);
std::string finding_text(const study::finding::DegreeCell& v);
std::string finding_text(const study::finding::FinalValueHidesLoop& v);
std::string finding_text(const study::finding::RiseTimeIsPeakTime& v);
std::string finding_text(const study::finding::BrysonHandR& v);
std::string finding_text(const study::finding::BrysonRounded& v);
std::string finding_text(const study::finding::PrintedPolesObserver& v);
std::string finding_text(const study::finding::PrintedPolesNotNTimes& v);

/// {where, text (finding_text), kind (its id), refs, values {name: number, [re, im], text, bool, or
/// a loop verdict object}, items [{id, values}]}: the values and items as the kind's `fields` and
/// `items` give them.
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
