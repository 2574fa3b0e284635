// Design kind "lqr": parse (Bryson's rule included), run, redesign, summary (its loop
// and digital form are those of every state feedback, kinds/state_feedback.hpp).
#include "motobalance/study/kinds/lqr.hpp"

#include <fmt/format.h>

#include "kind_util.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/core/keys.hpp"
#include "motobalance/design/bryson.hpp"
#include "motobalance/design/redesign.hpp"

namespace motobalance::study {

std::vector<std::string> LqrSpec::input_keys() { return {"Q", "R", "bryson"}; }
std::vector<std::string> LqrSpec::response_names() {
  return {"impulse.theta", "impulse.theta_dot", "impulse.omega"};
}
std::vector<std::string> LqrSpec::printed_keys() { return {"K"}; }

LqrSpec LqrSpec::parse(const toml::table& t, const ParseContext&) {
  LqrSpec d;
  if (t.get("bryson")) {
    const toml::table& b = detail::table(t, "bryson", "x_max, u_max");
    keys::require_known("bryson", b, {"x_max", "u_max"});
    const auto limits = [&](const char* key, const char* what) {
      const std::string k = fmt::format("bryson.{}", key);
      Vector v = detail::vector(detail::required(b, key, what), k);
      for (Eigen::Index i = 0; i < v.size(); ++i) check::positive(fmt::format("{}[{}]", k, i + 1), v(i));
      return v;
    };
    d.bryson_x_max = limits("x_max", "the largest acceptable |x_i|");
    // u_max may be left out when R is given (a hand-chosen R beside Bryson's Q, §4.5 case 3).
    if (b.get("u_max") || !t.get("R")) d.bryson_u_max = limits("u_max", "the largest acceptable |u_j|");
  }
  if (const toml::node* q = t.get("Q")) {
    d.Q = detail::matrix(*q, "Q");
    check::symmetric_definite("Q", d.Q, false);
  } else if (d.bryson_x_max.size() == 0) {
    throw ParseError("missing the required key Q (or bryson)");
  }
  if (const toml::node* r = t.get("R")) {
    d.R = detail::matrix(*r, "R");
    check::symmetric_definite("R", d.R, true);
  } else if (d.bryson_u_max.size() == 0) {
    throw ParseError("missing the required key R (or bryson)");
  }
  return d;
}

std::pair<Matrix, Matrix> lqr_weights(const LqrSpec& s, Eigen::Index n, Eigen::Index m) {
  Matrix Q = s.Q, R = s.R;
  if (s.bryson_x_max.size() > 0)
    kinds::require_length("bryson.x_max", s.bryson_x_max.size(), n, "one per state");
  if (s.bryson_u_max.size() > 0)
    kinds::require_length("bryson.u_max", s.bryson_u_max.size(), m, "one per input");
  if (Q.size() > 0) kinds::require_size("Q", Q, n, n, "one row and column per state");
  if (R.size() > 0) kinds::require_size("R", R, m, m, "one row and column per input");
  if (s.bryson_x_max.size() > 0) {
    // Explicit Q and R win over Bryson's rule (§4.5), which fills in what is not given; without
    // u_max (R given by hand) the rule gives Q alone.
    const design::BrysonWeights w =
        design::bryson(s.bryson_x_max, s.bryson_u_max.size() > 0 ? s.bryson_u_max : Vector(Vector::Ones(m)));
    if (Q.size() == 0) Q = w.Q;
    if (R.size() == 0) R = w.R;
  }
  return {Q, R};
}

std::string controller_of(const LqrSpec&) { return ""; }

RunOutput<LqrDesign> run(const LqrSpec& s, const RunContext& c) {
  const auto [Q, R] = lqr_weights(s, c.model.sys.nx(), c.model.sys.nu());
  RunOutput<LqrDesign> r;
  r.design.Q = Q;
  r.design.R = R;
  r.design.lqr = design::lqr(c.model.sys.A(), c.model.sys.B(), Q, R);  // eqs. (4.18)-(4.19)
  const kinds::StateFeedbackLoop loop = kinds::state_feedback_run(r.design.lqr.K, c, r.responses);
  r.design.poles = loop.poles;
  r.design.stability = loop.stability;
  return r;
}

DesignSummary summary(const LqrDesign& d) {
  DesignSummary s;
  s.K = d.lqr.K;
  s.Q = d.Q;
  s.R = d.R;
  s.design_error = d.lqr.residual;
  s.controller_poles = s.closed_loop_poles = d.poles;
  s.stability = d.stability;
  return s;
}

RedesignOutcome redesign(const LqrSpec&, const LqrDesign& d, const RedesignContext& c) {
  const lti::StateSpace& sys = c.model.sys;
  RedesignResult r;
  const design::LqrResult l = design::redesign_lqr(sys, d.Q, d.R, c.Ts);  // dlqr, same Q and R
  r.K = l.K;
  r.design_error = l.residual;
  kinds::finish_state_feedback_redesign(r, c, "dlqr");
  try {
    const design::LqrResult la = design::redesign_lqr_delayed(sys, d.Q, d.R, c.Ts);  // knows its delay
    r.K_delay_aware = la.K;
    design::DigitalController dc = design::realize_delay_aware_state_feedback(la.K, sys.nx(), c.Ts);
    r.delay_aware = kinds::to_result(sim::sampled_loop(sys, dc), c.Ts, dc.method);
    r.delay_aware_controller = std::move(dc);
  } catch (const NoSolution& e) {
    r.delay_aware_note = e.what();
  }
  return r;
}

}  // namespace motobalance::study
