// Design kind "lqg": parse, run, loop, digital form, redesign and summary.
#include "motobalance/study/kinds/lqg.hpp"

#include <fmt/format.h>

#include "kind_util.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/design/lqg.hpp"
#include "motobalance/design/redesign.hpp"
#include "motobalance/sim/response.hpp"
#include "motobalance/study/designs.hpp"

namespace motobalance::study {

std::vector<std::string> LqgSpec::input_keys() { return {"controller", "Qn", "Rn", "x0", "e0"}; }
std::vector<std::string> LqgSpec::response_names() {
  return {"initial.theta",   "initial.theta_dot",   "initial.omega",
          "initial.e_theta", "initial.e_theta_dot", "initial.e_omega"};
}
std::vector<std::string> LqgSpec::printed_keys() { return {"K", "L", "observer_poles", "controller_poles"}; }

LqgSpec LqgSpec::parse(const toml::table& t, const ParseContext& c) {
  LqgSpec l{kinds::parse_controller(t, c)};
  l.Qn = detail::matrix(detail::required(t, "Qn", "process noise intensity"), "Qn");
  check::symmetric_definite("Qn", l.Qn, false);
  l.Rn = detail::matrix(detail::required(t, "Rn", "measurement noise intensity"), "Rn");
  check::symmetric_definite("Rn", l.Rn, true);
  l.x0 = detail::vector(detail::required(t, "x0", "initial state"), "x0");
  l.e0 = detail::vector(detail::required(t, "e0", "initial estimation error"), "e0");
  return l;
}

std::string controller_of(const LqgSpec& s) { return s.controller; }

design::LqeResult kalman_filter(const lti::StateSpace& sys, const Matrix& Qn, const Matrix& Rn) {
  const Eigen::Index n = sys.nx();
  kinds::require_size("Qn", Qn, n, n, "noise on every state");
  kinds::require_size("Rn", Rn, sys.ny(), sys.ny(), "one row and column per output");
  return design::lqe(sys.A(), Matrix::Identity(n, n), sys.C(), Qn, Rn);  // Table 5.1
}

RunOutput<LqgDesign> run(const LqgSpec& s, const RunContext& c) {
  const lti::StateSpace& sys = c.model.sys;
  const Eigen::Index n = sys.nx();
  const DesignSummary& ctrl = c.earlier(s.controller);
  RunOutput<LqgDesign> r;
  LqgDesign& d = r.design;
  d.K = ctrl.K;
  d.controller_poles = ctrl.controller_poles;
  kinds::require_length("x0", s.x0.size(), n, "one per state");
  kinds::require_length("e0", s.e0.size(), n, "one per state");
  d.filter = kalman_filter(sys, s.Qn, s.Rn);
  const lti::StateSpace cl = design::lqg_closed_loop(sys, d.K, d.filter.L);  // eq. (5.16)
  d.closed_loop_poles = analysis::pole(cl);
  d.stability = analysis::classify(d.closed_loop_poles, cl.timebase());
  Vector z0(2 * n);
  z0 << s.x0, s.e0;  // eq. (5.19)
  const sim::Response resp = sim::initial(cl, z0, c.window, c.dt);
  const std::vector<std::string> names = LqgSpec::response_names();
  for (Eigen::Index i = 0; i < std::min<Eigen::Index>(2 * n, 6); ++i)
    r.responses.push_back(response_result(names[static_cast<size_t>(i)], resp.t, resp.output(i)));
  return r;
}

DesignSummary summary(const LqgDesign& d) {
  DesignSummary s;
  s.K = d.K;
  s.L = d.filter.L;
  s.controller_poles = d.controller_poles;
  s.observer_poles = d.filter.estimator_poles;
  s.closed_loop_poles = d.closed_loop_poles;
  s.stability = d.stability;
  s.design_error = d.filter.residual;
  return s;
}

lti::StateSpace continuous_loop(const LqgDesign& d, const ModelAnalysis& model) {
  return design::lqg_closed_loop(model.sys, d.K, d.filter.L);
}

design::DigitalController digital_controller(const LqgDesign& d, const ModelAnalysis& model, double Ts,
                                             sim::ComputationDelay delay) {
  return design::realize_emulated_compensator(model.sys, d.K, d.filter.L, Ts, lti::C2dMethod::kTustin, delay);
}

std::string sampled_method(const LqgSpec&) { return "compensator_tustin"; }
SampledResponses sampled_responses(const LqgSpec&) { return SampledResponses::kNone; }

namespace {

// LQG, eq. (5.19) in discrete time: x(0) = x0, the predictor's estimate x̂(0) = x0 - e0; the
// responses of x and of e = x - x̂.
std::vector<ResponseResult> lqg_responses(const sim::SampledLoop& loop, const LqgSpec& spec, double window,
                                          double Ts) {
  const Eigen::Index n = spec.x0.size(), N = loop.closed_loop.A().rows();
  Vector z0 = Vector::Zero(N);
  z0.head(n) = spec.x0;
  z0.segment(n, n) = spec.x0 - spec.e0;
  const Eigen::Index k = std::min<Eigen::Index>(n, 3);
  Matrix Cy = Matrix::Zero(2 * k, N);
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < k; ++i) {
    Cy(i, i) = 1.0;
    names.push_back(fmt::format("initial.{}", kinds::state_name(i)));
  }
  for (Eigen::Index i = 0; i < k; ++i) {
    Cy(k + i, i) = 1.0;
    Cy(k + i, n + i) = -1.0;
    names.push_back(fmt::format("initial.e_{}", kinds::state_name(i)));
  }
  return kinds::summarize(loop.closed_loop.A(), Cy, z0, window, Ts, names);
}

}  // namespace

RedesignOutcome redesign(const LqgSpec& s, const LqgDesign&, const RedesignContext& c) {
  std::string why;
  const RedesignResult* controller = c.earlier(s.controller, why);
  if (controller == nullptr) return why;
  RedesignResult r;
  const design::KalmdResult k = design::kalmd(c.model.sys, s.Qn, s.Rn, c.Ts);  // same intensities
  r.L = k.filter.L;
  r.design_error = k.filter.residual;
  const sim::SampledLoop loop = kinds::finish_compensator_redesign(r, c, *controller, "lqg_kalmd");
  r.discrete.responses = lqg_responses(loop, s, c.window, c.Ts);
  return r;
}

}  // namespace motobalance::study
