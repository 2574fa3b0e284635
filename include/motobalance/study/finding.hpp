// What the study found where the thesis does not hold, as data: a kind, the numbers it rests on
// (named values) and the thesis's equations and tables it concerns. The study computes them;
// report::finding_text phrases each kind.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "motobalance/analysis/stability.hpp"
#include "motobalance/core/types.hpp"

namespace motobalance::study {

/// The kinds of finding. Each has a stable id (to_string) and a fixed set of values and items,
/// listed with the function that makes it (src/study/chapter2.cpp, src/study/digital_findings.cpp,
/// src/study/design_findings.cpp).
enum class FindingKind {
  kText,                   ///< a sentence written by the study, carried as it is (Finding::text)
  kPrintedProvenance,      ///< which parameters the printed appendix .2 matrices come from
  kA33Inconsistent,        ///< the printed A(3,3) against the printed B and A(2,3)
  kZeroAtOrigin,           ///< the printed zero -0.0078 against the structural zero at s = 0
  kPrintedDeviations,      ///< a printed group with values beyond rounding
  kKineticEnergyPairing,   ///< the mass pairing of (2.1) against (2.2)
  kThesisC2d,              ///< §3.2's c2d(feedback(G, C)) against the sampled-data loop
  kDigitalSummary,         ///< how many designs are stable continuous, sampled, with delay
  kLostBySampling,         ///< stable continuous designs unstable as digital controllers
  kLostByDelay,            ///< stable at Ts without delay, unstable with one sample
  kBeyondNyquist,          ///< designs with poles beyond pi / Ts
  kRedesigns,              ///< the discrete redesigns at Ts
  kDelayAwareRedesigns,    ///< LQR redesigns ignoring and knowing one sample of delay
  kZieglerNichols,         ///< §3.1.2's Ku and Pu against the exact crossings of the proportional loop
  kNotStable,              ///< a design the thesis calls stable whose closed loop is not
  kSlowPole,               ///< a stable design with a pole slower than its response window shows
  kFactorOfTen,            ///< a printed value ten times (or a tenth of) the computed one
  kNotReproduced,          ///< how many printed values of a design are beyond rounding, the worst
  kDegreeCell,             ///< a degree cell that contradicts the radian cell of the same metric
  kFinalValueHidesLoop,    ///< responses ending near 0 in the window of a loop that is not stable
  kRiseTimeIsPeakTime,     ///< a printed rise time that is the response's peak time
  kBrysonHandR,            ///< Bryson's Q with an R chosen by hand (§4.5)
  kBrysonRounded,          ///< Bryson's Q and R against the rounded weights the thesis uses
  kPrintedPolesObserver,   ///< the design's observer beside the thesis's, at its printed poles
  kPrintedPolesNotNTimes,  ///< printed observer poles that are not N x the printed controller poles
};

/// The stable id of a kind ("text", "chapter2.provenance", "digital.summary"...), as JSON writes it.
std::string_view to_string(FindingKind kind);

/// A sampled-data loop as a finding records it: its verdict and its Ts_max search (the numbers of
/// a study::SampledResult without its poles and responses; study::loop_verdict makes it).
struct LoopVerdict {
  bool realizable = true;
  std::string note;  ///< why it is not realizable
  double spectral_radius = 0;
  analysis::Stability stability = analysis::Stability::kUnstable;
  bool Ts_max_searched = false;
  std::optional<double> Ts_max;  ///< the largest stable period found (ts_hi: the whole range)
  double ts_lo = 0, ts_hi = 0;   ///< the range searched
};

/// A value of a finding: a count, a number (SI units where it has one), a complex number (a pole or zero), a
/// text (a design id, a printed value as printed, a verdict word), a yes/no, or a loop's verdict.
using FindingValue = std::variant<std::int64_t, double, Complex, std::string, bool, LoopVerdict>;

/// Named values in the order they were added; a name is given once.
class FindingValues {
 public:
  struct Entry {
    std::string name;
    FindingValue value;
  };
  /// Adds `name` (InvalidArgument when it is there already); returns *this to chain.
  FindingValues& add(std::string name, FindingValue value);
  bool has(std::string_view name) const;
  /// The value `name` as that type; InvalidArgument naming it when it is absent or another type.
  std::int64_t count(std::string_view name) const;
  double number(std::string_view name) const;
  Complex complex(std::string_view name) const;
  const std::string& text(std::string_view name) const;
  bool flag(std::string_view name) const;
  const LoopVerdict& loop(std::string_view name) const;
  const std::vector<Entry>& entries() const { return entries_; }
  bool empty() const { return entries_.empty(); }

 private:
  const FindingValue& at(std::string_view name) const;
  std::vector<Entry> entries_;
};

/// One entry of a finding that lists several (a design and its numbers, a pole).
struct FindingItem {
  std::string id;
  FindingValues values{};
};

/// A place where the thesis's printed values or claims do not hold, with the numbers. `where` and
/// `text` first, so that a finding still written as a sentence is Finding{where, text}.
struct Finding {
  std::string where;
  std::string text{};  ///< kText only: the sentence; the other kinds are phrased by report
  FindingKind kind = FindingKind::kText;
  std::vector<std::string> refs{};  ///< the thesis's equations and tables ("eq. (2.14)", "Table 2.1")
  FindingValues values{};
  std::vector<FindingItem> items{};
};

}  // namespace motobalance::study
