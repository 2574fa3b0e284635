// Design kind "compensator" (thesis §4.6-4.7): a Luenberger observer N times faster than a
// state-feedback design, and the observer-based compensator u = -K x̂.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "motobalance/design/observer.hpp"
#include "motobalance/study/design_kind.hpp"

namespace motobalance::study {

struct CompensatorDesign;

/// The inputs of a compensator: the controller design and the observer factor.
struct CompensatorSpec {
  using Design = CompensatorDesign;
  static constexpr const char* kName = "compensator";
  static constexpr bool kInStudyFiles = true;
  static constexpr bool kStateFeedback = false;
  static constexpr int kThesisChapter = 4;
  static std::vector<std::string> input_keys();
  static std::vector<std::string> response_names();
  static std::vector<std::string> printed_keys();
  static CompensatorSpec parse(const toml::table& t, const ParseContext& c);

  std::string controller{};  ///< id of the state-feedback design whose K is used
  double observer_factor = 0;
  /// The thesis computed this observer's L at its printed `observer_poles` (observer_factor x its
  /// printed, rounded controller poles, Tables 4.12 and 4.14): compute that variant beside the
  /// design (which places the observer at observer_factor x the computed controller poles) and
  /// set the printed L beside it. Without printed observer poles there is no variant.
  bool printed_poles_variant = false;
};

/// The thesis's computation of a compensator's observer (CompensatorSpec::printed_poles_variant):
/// the observer at the printed observer poles, beside the design's own at N x the computed ones.
struct PrintedPolesObserver {
  CVector poles;                    ///< the printed observer poles
  design::ObserverResult observer;  ///< L = place(A', C', poles)'
  ResponseResult theta;             ///< impulse.theta of the closed loop (4.39) with this L
};

/// A compensator's result.
struct CompensatorDesign {
  Matrix K;                  ///< the controller design's gain
  CVector controller_poles;  ///< the controller design's eig(A - BK)
  CVector observer_poles;    ///< asked of the observer: observer_factor x the controller poles
  design::ObserverResult observer;
  std::optional<PrintedPolesObserver> printed_poles{};  ///< the thesis's variant, when asked for
  CVector closed_loop_poles;                            ///< eig(A - BK) and eig(A - LC), block-wise
  analysis::Stability stability = analysis::Stability::kUnstable;
};

std::string controller_of(const CompensatorSpec& s);
RunOutput<CompensatorDesign> run(const CompensatorSpec& s, const RunContext& c);
DesignSummary summary(const CompensatorDesign& d);
/// The observer-based loop in [x; e] (eq. (4.39)).
lti::StateSpace continuous_loop(const CompensatorDesign& d, const ModelAnalysis& model);
/// The compensator emulated by Tustin (design::realize_emulated_compensator).
design::DigitalController digital_controller(const CompensatorDesign& d, const ModelAnalysis& model,
                                             double Ts, sim::ComputationDelay delay);
std::string sampled_method(const CompensatorSpec&);  ///< "compensator_tustin"
SampledResponses sampled_responses(const CompensatorSpec&);
/// The controller's redesigned K with the observer poles mapped by z = e^{s Ts}
/// ("compensator_mapped_poles"); none when the controller has no redesign.
RedesignOutcome redesign(const CompensatorSpec& s, const CompensatorDesign& d, const RedesignContext& c);

}  // namespace motobalance::study
