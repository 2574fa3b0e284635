// Design kind "compensator": parse, run, loop, digital form, redesign and summary.
#include "motobalance/study/kinds/compensator.hpp"

#include <fmt/format.h>

#include "kind_util.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/design/compensator.hpp"
#include "motobalance/design/redesign.hpp"
#include "motobalance/sim/response.hpp"
#include "motobalance/study/designs.hpp"

namespace motobalance::study {

std::vector<std::string> CompensatorSpec::input_keys() {
  return {"controller", "observer_factor", "printed_poles_variant"};
}
std::vector<std::string> CompensatorSpec::response_names() {
  return {"impulse.theta", "impulse.theta_dot", "impulse.omega"};
}
std::vector<std::string> CompensatorSpec::printed_keys() {
  return {"K", "L", "observer_poles", "controller_poles"};
}

CompensatorSpec CompensatorSpec::parse(const toml::table& t, const ParseContext& c) {
  CompensatorSpec s{kinds::parse_controller(t, c)};
  s.observer_factor = detail::number(
      detail::required(t, "observer_factor", "observer poles / controller poles"), "observer_factor");
  check::positive("observer_factor", s.observer_factor);
  if (const toml::node* f = t.get("printed_poles_variant")) {
    if (!f->is_boolean()) throw ParseError("printed_poles_variant must be true or false");
    s.printed_poles_variant = f->value<bool>().value();
  }
  return s;
}

std::string controller_of(const CompensatorSpec& s) { return s.controller; }

namespace {

// Printed roots (Tables 4.12, 4.14: observer poles) as complex numbers, rows [re] or [re, im].
CVector printed_roots(const PrintedMatrix& printed) {
  CVector v(static_cast<Eigen::Index>(printed.size()));
  for (size_t i = 0; i < printed.size(); ++i)
    v(static_cast<Eigen::Index>(i)) =
        Complex(printed[i][0].value, printed[i].size() == 2 ? printed[i][1].value : 0.0);
  return v;
}

// Tables 4.12, 4.14: the thesis placed its observer at N x its printed, rounded controller poles;
// that computation, and its closed loop's impulse θ, beside the design.
PrintedPolesObserver printed_poles_observer(const Matrix& K, const RunContext& c) {
  const lti::StateSpace& sys = c.model.sys;
  const CVector printed = printed_roots(c.printed.at("observer_poles"));
  kinds::require_length("printed.observer_poles", printed.size(), sys.nx(), "one per state");
  PrintedPolesObserver v{printed, design::observer_gain(sys.A(), sys.C(), printed), {}};
  const lti::StateSpace loop = design::compensator_closed_loop(sys, K, v.observer.L).system;
  const sim::Response vr = sim::impulse(loop, c.window, c.dt);
  v.theta = response_result("impulse.theta", vr.t, vr.output(0));
  return v;
}

}  // namespace

RunOutput<CompensatorDesign> run(const CompensatorSpec& s, const RunContext& c) {
  const lti::StateSpace& sys = c.model.sys;
  const DesignSummary& ctrl = c.earlier(s.controller);
  RunOutput<CompensatorDesign> r;
  CompensatorDesign& d = r.design;
  d.K = ctrl.K;
  d.controller_poles = ctrl.controller_poles;
  d.observer_poles = design::faster_poles(ctrl.controller_poles, s.observer_factor);  // §4.7
  d.observer = design::observer_gain(sys.A(), sys.C(), d.observer_poles);             // §4.6
  if (s.printed_poles_variant && c.printed.count("observer_poles"))
    d.printed_poles = printed_poles_observer(d.K, c);
  // The closed loop of appendix .5 in [x; e] coordinates, eq. (4.39); impulse at the plant input.
  const design::CompensatorLoop loop = design::compensator_closed_loop(sys, d.K, d.observer.L);
  d.closed_loop_poles = analysis::sort_desc_real(loop.poles);  // eig(A - BK) and eig(A - LC), block-wise
  d.stability = analysis::classify(d.closed_loop_poles, loop.system.timebase());
  const sim::Response resp = sim::impulse(loop.system, c.window, c.dt);
  for (Eigen::Index i = 0; i < 3; ++i)
    r.responses.push_back(
        response_result(fmt::format("impulse.{}", kinds::state_name(i)), resp.t, resp.output(i)));
  return r;
}

DesignSummary summary(const CompensatorDesign& d) {
  DesignSummary s;
  s.K = d.K;
  s.L = d.observer.L;
  s.controller_poles = d.controller_poles;
  s.observer_poles = d.observer_poles;
  s.closed_loop_poles = d.closed_loop_poles;
  s.stability = d.stability;
  s.design_error = d.observer.max_relative_error;
  return s;
}

lti::StateSpace continuous_loop(const CompensatorDesign& d, const ModelAnalysis& model) {
  return design::compensator_closed_loop(model.sys, d.K, d.observer.L).system;
}

design::DigitalController digital_controller(const CompensatorDesign& d, const ModelAnalysis& model,
                                             double Ts, sim::ComputationDelay delay) {
  return design::realize_emulated_compensator(model.sys, d.K, d.observer.L, Ts, lti::C2dMethod::kTustin,
                                              delay);
}

std::string sampled_method(const CompensatorSpec&) { return "compensator_tustin"; }
SampledResponses sampled_responses(const CompensatorSpec&) { return SampledResponses::kStates; }

RedesignOutcome redesign(const CompensatorSpec& s, const CompensatorDesign& d, const RedesignContext& c) {
  std::string why;
  const RedesignResult* controller = c.earlier(s.controller, why);
  if (controller == nullptr) return why;
  RedesignResult r;
  const design::ObserverResult o = design::redesign_observer(c.model.sys, d.observer_poles, c.Ts);
  r.L = o.L;
  r.design_error = o.max_relative_error;
  const sim::SampledLoop loop =
      kinds::finish_compensator_redesign(r, c, *controller, "compensator_mapped_poles");
  r.discrete.responses = kinds::impulse_responses(loop, c.model, c.window, c.Ts, false);
  return r;
}

}  // namespace motobalance::study
