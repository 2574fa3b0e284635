// Findings as data: kind ids and named values.
#include "motobalance/study/finding.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "motobalance/core/error.hpp"

namespace motobalance::study {

std::string_view to_string(FindingKind kind) {
  switch (kind) {
    case FindingKind::kText:
      return "text";
    case FindingKind::kPrintedProvenance:
      return "chapter2.provenance";
    case FindingKind::kA33Inconsistent:
      return "chapter2.a33_inconsistent";
    case FindingKind::kZeroAtOrigin:
      return "chapter2.zero_at_origin";
    case FindingKind::kPrintedDeviations:
      return "chapter2.printed_deviations";
    case FindingKind::kKineticEnergyPairing:
      return "chapter2.kinetic_energy_pairing";
    case FindingKind::kThesisC2d:
      return "digital.thesis_c2d";
    case FindingKind::kDigitalSummary:
      return "digital.summary";
    case FindingKind::kLostBySampling:
      return "digital.lost_by_sampling";
    case FindingKind::kLostByDelay:
      return "digital.lost_by_delay";
    case FindingKind::kBeyondNyquist:
      return "digital.beyond_nyquist";
    case FindingKind::kRedesigns:
      return "digital.redesigns";
    case FindingKind::kDelayAwareRedesigns:
      return "digital.delay_aware_redesigns";
    case FindingKind::kZieglerNichols:
      return "design.ziegler_nichols";
    case FindingKind::kNotStable:
      return "design.not_stable";
    case FindingKind::kSlowPole:
      return "design.slow_pole";
    case FindingKind::kFactorOfTen:
      return "design.factor_of_ten";
    case FindingKind::kNotReproduced:
      return "design.not_reproduced";
    case FindingKind::kDegreeCell:
      return "design.degree_cell";
    case FindingKind::kFinalValueHidesLoop:
      return "design.final_value_hides_loop";
    case FindingKind::kRiseTimeIsPeakTime:
      return "design.rise_time_is_peak_time";
    case FindingKind::kBrysonHandR:
      return "design.bryson_hand_r";
    case FindingKind::kBrysonRounded:
      return "design.bryson_rounded";
    case FindingKind::kPrintedPolesObserver:
      return "design.printed_poles_observer";
    case FindingKind::kPrintedPolesNotNTimes:
      return "design.printed_poles_not_n_times";
  }
  return "unknown";
}

FindingValues& FindingValues::add(std::string name, FindingValue value) {
  if (has(name)) throw InvalidArgument(fmt::format("finding value '{}' is given twice", name));
  entries_.push_back(Entry{std::move(name), std::move(value)});
  return *this;
}

bool FindingValues::has(std::string_view name) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.name == name; });
}

const FindingValue& FindingValues::at(std::string_view name) const {
  for (const auto& e : entries_)
    if (e.name == name) return e.value;
  throw InvalidArgument(fmt::format("finding value '{}' is missing", name));
}

namespace {

template <class T>
const T& get(const FindingValue& v, std::string_view name, const char* type) {
  if (const T* p = std::get_if<T>(&v)) return *p;
  throw InvalidArgument(fmt::format("finding value '{}' is not {}", name, type));
}

}  // namespace

std::int64_t FindingValues::count(std::string_view name) const {
  return get<std::int64_t>(at(name), name, "a count");
}
double FindingValues::number(std::string_view name) const { return get<double>(at(name), name, "a number"); }
Complex FindingValues::complex(std::string_view name) const {
  return get<Complex>(at(name), name, "a complex number");
}
const std::string& FindingValues::text(std::string_view name) const {
  return get<std::string>(at(name), name, "a text");
}
bool FindingValues::flag(std::string_view name) const { return get<bool>(at(name), name, "a yes/no"); }
const LoopVerdict& FindingValues::loop(std::string_view name) const {
  return get<LoopVerdict>(at(name), name, "a loop verdict");
}

}  // namespace motobalance::study
