// Design kind "state_feedback": a given gain, run as it is.
#include "motobalance/study/kinds/gain.hpp"

#include <fmt/format.h>

#include "kind_util.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/sim/response.hpp"
#include "motobalance/study/designs.hpp"

namespace motobalance::study {

std::vector<std::string> GainSpec::input_keys() { return {}; }
std::vector<std::string> GainSpec::response_names() {
  return {"impulse.theta", "impulse.theta_dot", "impulse.omega"};
}
std::vector<std::string> GainSpec::printed_keys() { return {"K"}; }

GainSpec GainSpec::parse(const toml::table&, const ParseContext&) {
  throw ParseError("kind 'state_feedback' is not a kind of study files");
}

std::string controller_of(const GainSpec&) { return ""; }

RunOutput<GivenGain> run(const GainSpec& s, const RunContext& c) {
  kinds::require_size("K", s.K, c.model.sys.nu(), c.model.sys.nx(),
                      "one row per input, one column per state");
  const Eigen::Index n = c.model.sys.nx();
  if (s.x0) kinds::require_length("x0", s.x0->size(), n, "one per state");
  RunOutput<GivenGain> r;
  r.design.K = s.K;
  const lti::StateSpace cl = design::state_feedback_loop(c.model.sys, s.K);
  r.design.poles = analysis::pole(cl);
  r.design.stability = analysis::classify(r.design.poles, cl.timebase());
  const sim::Response resp =
      s.x0 ? sim::initial(cl, *s.x0, c.window, c.dt) : sim::impulse(cl, c.window, c.dt);
  const char* prefix = s.x0 ? "initial" : "impulse";
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string state = i < 3 ? std::string(kinds::state_name(i)) : fmt::format("x{}", i + 1);
    r.responses.push_back(response_result(fmt::format("{}.{}", prefix, state), resp.t, resp.output(i)));
  }
  return r;
}

DesignSummary summary(const GivenGain& d) {
  DesignSummary s;
  s.K = d.K;
  s.controller_poles = s.closed_loop_poles = d.poles;
  s.stability = d.stability;
  return s;
}

RedesignOutcome redesign(const GainSpec&, const GivenGain&, const RedesignContext&) {
  return std::string(
      "a given gain K has no design poles to map; it runs as it is (see the sampled-data loop)");
}

}  // namespace motobalance::study
