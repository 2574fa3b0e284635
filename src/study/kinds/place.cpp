// Design kind "place": parse, run, redesign and summary (its loop and digital form are
// those of every state feedback, kinds/state_feedback.hpp).
#include "motobalance/study/kinds/place.hpp"

#include "kind_util.hpp"
#include "motobalance/design/redesign.hpp"

namespace motobalance::study {

std::vector<std::string> PlaceSpec::input_keys() { return {"poles"}; }
std::vector<std::string> PlaceSpec::response_names() {
  return {"impulse.theta", "impulse.theta_dot", "impulse.omega"};
}
std::vector<std::string> PlaceSpec::printed_keys() { return {"K"}; }

PlaceSpec PlaceSpec::parse(const toml::table& t, const ParseContext&) {
  return PlaceSpec{detail::complex_vector(detail::required(t, "poles", "the closed-loop poles"), "poles")};
}

std::string controller_of(const PlaceSpec&) { return ""; }

RunOutput<PlaceDesign> run(const PlaceSpec& s, const RunContext& c) {
  kinds::require_length("poles", s.poles.size(), c.model.sys.nx(), "one per state of the model");
  RunOutput<PlaceDesign> r;
  r.design.place = design::place(c.model.sys.A(), c.model.sys.B(), s.poles);  // §4.4
  const kinds::StateFeedbackLoop loop = kinds::state_feedback_run(r.design.place.K, c, r.responses);
  r.design.poles = loop.poles;
  r.design.stability = loop.stability;
  return r;
}

DesignSummary summary(const PlaceDesign& d) {
  DesignSummary s;
  s.K = d.place.K;
  s.design_error = d.place.max_relative_error;
  s.controller_poles = s.closed_loop_poles = d.poles;
  s.stability = d.stability;
  return s;
}

RedesignOutcome redesign(const PlaceSpec& s, const PlaceDesign&, const RedesignContext& c) {
  RedesignResult r;
  const design::PlaceResult p = design::redesign_place(c.model.sys, s.poles, c.Ts);  // z = e^{s Ts}
  r.K = p.K;
  r.design_error = p.max_relative_error;
  kinds::finish_state_feedback_redesign(r, c, "place_mapped_poles");
  return r;
}

}  // namespace motobalance::study
