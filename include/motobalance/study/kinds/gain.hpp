// Design kind "state_feedback": a state-feedback gain K given as it is (the command line's
// `simulate --K` and `design observer --K`; no study file has it). Its responses are those of
// every state (x<i> beyond the motorcycle's three), to an impulse at the plant input or from x0.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "motobalance/study/design_kind.hpp"
#include "motobalance/study/kinds/state_feedback.hpp"

namespace motobalance::study {

struct GivenGain;

/// A state-feedback gain given as it is.
struct GainSpec {
  using Design = GivenGain;
  static constexpr const char* kName = "state_feedback";
  static constexpr bool kInStudyFiles = false;
  static constexpr bool kStateFeedback = true;
  static constexpr int kThesisChapter = 0;
  static std::vector<std::string> input_keys();
  static std::vector<std::string> response_names();
  static std::vector<std::string> printed_keys();
  /// Not in study files: the table never calls it (ParseError).
  static GainSpec parse(const toml::table& t, const ParseContext& c);

  Matrix K{};
  /// The free response from x(0) = x0 (u = 0) instead of the impulse at the plant input.
  std::optional<Vector> x0{};
};

/// A given gain's result (no design step, no poles to map).
struct GivenGain {
  Matrix K;
  CVector poles;  ///< eig(A - BK)
  analysis::Stability stability = analysis::Stability::kUnstable;
};
/// Its gain K: the loop, the digital controller and the sampled method are those of
/// kinds/state_feedback.hpp.
inline const Matrix& state_feedback_gain(const GivenGain& d) { return d.K; }

std::string controller_of(const GainSpec&);
RunOutput<GivenGain> run(const GainSpec& s, const RunContext& c);
DesignSummary summary(const GivenGain& d);
/// None: a given gain has no design poles to map.
RedesignOutcome redesign(const GainSpec&, const GivenGain&, const RedesignContext&);

}  // namespace motobalance::study
