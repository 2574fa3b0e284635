// Design kind "place" (thesis §4.4): pole placement u = -K x.
#pragma once

#include <string>
#include <vector>

#include "motobalance/design/place.hpp"
#include "motobalance/study/design_kind.hpp"
#include "motobalance/study/kinds/state_feedback.hpp"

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
/// Its gain K: the loop, the digital controller and the sampled method are those of
/// kinds/state_feedback.hpp.
inline const Matrix& state_feedback_gain(const PlaceDesign& d) { return d.place.K; }

std::string controller_of(const PlaceSpec&);
RunOutput<PlaceDesign> run(const PlaceSpec& s, const RunContext& c);
DesignSummary summary(const PlaceDesign& d);
/// The same poles mapped by z = e^{s Ts}, placed on the ZOH model ("place_mapped_poles").
RedesignOutcome redesign(const PlaceSpec& s, const PlaceDesign&, const RedesignContext& c);

}  // namespace motobalance::study
