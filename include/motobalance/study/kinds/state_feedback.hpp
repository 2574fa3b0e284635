// What the state-feedback kinds (state_feedback, place, lqr) share, written once: a design whose
// result is a gain K has the continuous loop x' = (A - BK) x + B r and runs on the microcontroller
// as K sampled and held. A kind takes these by declaring `state_feedback_gain(result)` beside its
// result type; the design-kind mechanism finds them as it finds the kind's own functions.
#pragma once

#include <concepts>
#include <string>

#include "motobalance/design/digital_controller.hpp"
#include "motobalance/study/design_kind.hpp"

namespace motobalance::study {

/// A design result that is a state-feedback gain: state_feedback_gain(d) gives K (m x n, u = -K x).
template <class D>
concept StateFeedbackResult = requires(const D& d) {
  { state_feedback_gain(d) } -> std::convertible_to<const Matrix&>;
};

/// x' = (A - BK) x + B r, every state as output (design::state_feedback_loop).
template <StateFeedbackResult D>
lti::StateSpace continuous_loop(const D& d, const ModelAnalysis& model) {
  return design::state_feedback_loop(model.sys, state_feedback_gain(d));
}

/// K sampled and held (design::realize_state_feedback, method "state_feedback_zoh").
template <StateFeedbackResult D>
design::DigitalController digital_controller(const D& d, const ModelAnalysis&, double Ts,
                                             sim::ComputationDelay delay) {
  return design::realize_state_feedback(state_feedback_gain(d), Ts, "state_feedback_zoh", delay);
}

/// The spec of a kind whose result is a state-feedback gain.
template <class S>
concept StateFeedbackSpec = StateFeedbackResult<typename S::Design>;

/// "state_feedback_zoh".
template <StateFeedbackSpec S>
std::string sampled_method(const S&) {
  return "state_feedback_zoh";
}

/// Every plant state.
template <StateFeedbackSpec S>
SampledResponses sampled_responses(const S&) {
  return SampledResponses::kStates;
}

}  // namespace motobalance::study
