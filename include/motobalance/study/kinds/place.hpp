// Design kind "place" (thesis §4.4): pole placement u = -K x.
#pragma once

#include <string>
#include <vector>

#include "motobalance/design/place.hpp"
#include "motobalance/study/design_kind.hpp"

namespace motobalance::study {

struct PlaceDesign;

/// The inputs of a pole placement: the closed-loop poles asked for.
struct PlaceSpec {
  using Design = PlaceDesign;
  static constexpr const char* kName = "place";
  static constexpr bool kInStudyFiles = true;
  static constexpr bool kStateFeedback = true;
  static constexpr int kThesisChapter = 4;
  static std::vector<std::string> input_keys();
  static std::vector<std::string> response_names();
  static std::vector<std::string> printed_keys();
  static PlaceSpec parse(const toml::table& t, const ParseContext& c);

  CVector poles{};
};

/// A pole placement's result.
struct PlaceDesign {
  design::PlaceResult place;
  CVector poles;  ///< eig(A - BK) as computed
  analysis::Stability stability = analysis::Stability::kUnstable;
};

std::string controller_of(const PlaceSpec&);
RunOutput<PlaceDesign> run(const PlaceSpec& s, const RunContext& c);
DesignSummary summary(const PlaceDesign& d);
/// x' = (A - BK) x + B r, every state as output.
lti::StateSpace continuous_loop(const PlaceDesign& d, const ModelAnalysis& model);
/// K sampled and held (design::realize_state_feedback).
design::DigitalController digital_controller(const PlaceDesign& d, const ModelAnalysis& model, double Ts,
                                             sim::ComputationDelay delay);
std::string sampled_method(const PlaceSpec&);  ///< "state_feedback_zoh"
SampledResponses sampled_responses(const PlaceSpec&);
/// The same poles mapped by z = e^{s Ts}, placed on the ZOH model ("place_mapped_poles").
RedesignOutcome redesign(const PlaceSpec& s, const PlaceDesign&, const RedesignContext& c);

}  // namespace motobalance::study
