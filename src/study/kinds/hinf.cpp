// Design kind "hinf": the weights from the specification, mixsyn at a level over the optimum, the
// balanced truncation of the controller, its loop, its Tustin emulation and its summary.
#include "motobalance/study/kinds/hinf.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "kind_util.hpp"
#include "motobalance/analysis/norms.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "motobalance/sim/response.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/digital.hpp"

namespace motobalance::study {

std::vector<std::string> HinfSpec::input_keys() {
  return {"ts", "lean_deg", "sensitivity_peak", "spread", "gamma_factor", "order"};
}
std::vector<std::string> HinfSpec::response_names() { return {"impulse.theta"}; }
std::vector<std::string> HinfSpec::printed_keys() { return {}; }

namespace {

double optional_number(const toml::table& t, const char* key, double fallback) {
  const toml::node* n = t.get(key);
  return n ? detail::number(*n, key) : fallback;
}

lti::StateSpace gain(double k) {
  return lti::StateSpace(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, k));
}

}  // namespace

HinfSpec HinfSpec::parse(const toml::table& t, const ParseContext&) {
  HinfSpec s;
  s.ts =
      detail::number(detail::required(t, "ts", "the sampling period the delay weight allows for, s"), "ts");
  check_sampling_period("ts", s.ts);
  s.lean_deg = detail::number(
      detail::required(t, "lean_deg", "the lean error answered with the full V_max, degrees"), "lean_deg");
  check::positive("lean_deg", s.lean_deg);
  s.sensitivity_peak = optional_number(t, "sensitivity_peak", s.sensitivity_peak);
  if (!(s.sensitivity_peak > 1.0 && std::isfinite(s.sensitivity_peak))) {
    throw ParseError(
        fmt::format("sensitivity_peak is {}: it must be a finite number > 1 (|S| ≥ 1 somewhere "
                    "for any loop)",
                    s.sensitivity_peak));
  }
  s.spread = optional_number(t, "spread", s.spread);
  if (!(s.spread > 0.0 && s.spread < 1.0)) {
    throw ParseError(
        fmt::format("spread is {}: it must lie in (0, 1) (the relative model error at low "
                    "frequency, below the delay's 100 %)",
                    s.spread));
  }
  s.gamma_factor = optional_number(t, "gamma_factor", s.gamma_factor);
  if (!(s.gamma_factor >= 1.0 && s.gamma_factor <= 10.0)) {
    throw ParseError(fmt::format("gamma_factor is {}: it must lie in [1, 10] (the level over the optimum)",
                                 s.gamma_factor));
  }
  if (const toml::node* n = t.get("order")) {
    const std::optional<int64_t> v = n->value<int64_t>();
    if (!n->is_integer() || !v || *v < 1 || *v > 50) {
      throw ParseError("order must be a whole number in [1, 50] (the states of the controller run)");
    }
    s.order = static_cast<Eigen::Index>(*v);
  }
  return s;
}

std::string controller_of(const HinfSpec&) { return ""; }

HinfWeights hinf_weights(const HinfSpec& s, const ModelAnalysis& model) {
  HinfWeights w;
  for (Eigen::Index i = 0; i < model.poles.size(); ++i)
    w.unstable_pole = std::max(w.unstable_pole, model.poles(i).real());
  if (!(w.unstable_pole > 0.0)) {
    throw InvalidArgument("the model has no unstable pole: the hinf kind takes its bandwidth from one");
  }
  w.nyquist = std::numbers::pi / s.ts;
  w.delay = 0.5 * s.ts + model.source.hardware.timing.computation_delay;
  w.v_max = model.source.V_max;
  w.lean = s.lean_deg * std::numbers::pi / 180.0;
  w.w1 = 1.0 / s.sensitivity_peak;
  w.w2 = w.lean / w.v_max;
  // |e^{-jωτ} - 1| = 2 |sin(ωτ/2)| reaches 1 (a 100 % model error) at ωτ = π/3 and 2 at ωτ = π.
  w.w3_dc = s.spread;
  w.w3_wc = std::numbers::pi / (3.0 * w.delay);
  w.w3_hf = 2.0;
  if (!(w.w3_wc > 2.0 * w.unstable_pole)) {
    throw InvalidArgument(fmt::format(
        "ts is {} s: the delay τ = ts/2 + computation delay = {:.4g} s leaves a 100 % model error at "
        "π/(3τ) = {:.4g} rad/s, not above twice the unstable pole {:.4g} rad/s: no loop bandwidth fits",
        s.ts, w.delay, w.w3_wc, w.unstable_pole));
  }
  return w;
}

RunOutput<HinfDesign> run(const HinfSpec& s, const RunContext& c) {
  const lti::StateSpace& G = c.model.sys;
  RunOutput<HinfDesign> r;
  HinfDesign& d = r.design;
  d.weights = hinf_weights(s, c.model);
  const HinfWeights& w = d.weights;
  const lti::StateSpace W1 = gain(w.w1), W2 = gain(w.w2), W3 = design::makeweight(w.w3_dc, w.w3_wc, w.w3_hf);
  const lti::StateSpace P = design::augw(G, W1, W2, W3);
  d.optimum = design::mixsyn(G, W1, W2, W3);
  d.synthesis = design::hinfsyn_at(P, G.ny(), G.nu(), s.gamma_factor * d.optimum.gamma_upper);
  d.controller = d.synthesis.K;
  if (s.order && *s.order < d.controller.nx()) {
    try {
      d.reduction = design::balred(d.controller, *s.order);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(fmt::format("order is {}: {}", *s.order, e.what()));
    }
    d.controller = d.reduction->reduced;
  }
  d.weighted_norm = analysis::hinfnorm(lti::lft(P, d.controller, G.ny(), G.nu())).value;
  const lti::StateSpace cl = lti::feedback(G, d.controller);
  d.closed_loop_poles = analysis::pole(cl);
  d.stability = analysis::classify(d.closed_loop_poles, cl.timebase());
  d.margins = analysis::margin(G * d.controller);
  const sim::Response resp = sim::impulse(cl, c.window, c.dt);
  r.responses.push_back(response_result("impulse.theta", resp.t, resp.output(0)));
  return r;
}

DesignSummary summary(const HinfDesign& d) {
  DesignSummary s;
  s.closed_loop_poles = d.closed_loop_poles;
  s.stability = d.stability;
  s.margins = d.margins;
  return s;
}

lti::StateSpace continuous_loop(const HinfDesign& d, const ModelAnalysis& model) {
  return lti::feedback(model.sys, d.controller);
}

design::DigitalController digital_controller(const HinfDesign& d, const ModelAnalysis&, double Ts,
                                             sim::ComputationDelay delay) {
  // v = K θ closes u = r - v = K (r - θ) (design::DigitalCommon's sign).
  return design::realize_emulation(d.controller, Ts, lti::C2dMethod::kTustin, "hinf_tustin", delay);
}

std::string sampled_method(const HinfSpec&) { return "hinf_tustin"; }
SampledResponses sampled_responses(const HinfSpec&) { return SampledResponses::kOutput; }

RedesignOutcome redesign(const HinfSpec&, const HinfDesign&, const RedesignContext&) {
  return std::string(
      "the hinf kind has no discrete redesign yet (hinfsyn on the ZOH plant); its digital form is the "
      "Tustin emulation of the continuous controller");
}

}  // namespace motobalance::study
