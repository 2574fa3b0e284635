// What several design kinds share: size checks, the controller reference, the state-feedback run,
// and the sampled loops of redesigns.
#include "kind_util.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/compensator.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/sim/response.hpp"
#include "motobalance/sim/response_summary.hpp"
#include "motobalance/study/designs.hpp"

namespace motobalance::study::kinds {

void require_size(const char* key, const Matrix& M, Eigen::Index rows, Eigen::Index cols, const char* what) {
  if (M.rows() != rows || M.cols() != cols) {
    throw DimensionError(
        fmt::format("{} is {}x{}: {}, so it must be {}x{}", key, M.rows(), M.cols(), what, rows, cols));
  }
}

void require_length(const char* key, Eigen::Index size, Eigen::Index n, const char* what) {
  if (size != n)
    throw DimensionError(fmt::format("{} has {} entries: {}, so it needs {}", key, size, what, n));
}

std::string parse_controller(const toml::table& t, const ParseContext& c) {
  std::string id =
      detail::string(detail::required(t, "controller", "the id of a place or lqr design"), "controller");
  if (!c.state_feedback.count(id))
    throw ParseError(fmt::format("controller '{}' is not an earlier place or lqr design", id));
  return id;
}

const char* state_name(Eigen::Index i) {
  static constexpr const char* kNames[] = {"theta", "theta_dot", "omega"};
  return kNames[i];
}

StateFeedbackLoop state_feedback_run(const Matrix& K, const RunContext& c, std::vector<ResponseResult>& out) {
  const lti::StateSpace cl = design::state_feedback_loop(c.model.sys, K);
  StateFeedbackLoop r{analysis::pole(cl), analysis::Stability::kUnstable};
  r.stability = analysis::classify(r.poles, cl.timebase());
  const sim::Response resp = sim::impulse(cl, c.window, c.dt);
  for (Eigen::Index i = 0; i < std::min<Eigen::Index>(c.model.sys.nx(), 3); ++i)
    out.push_back(response_result(fmt::format("impulse.{}", state_name(i)), resp.t, resp.output(i)));
  return r;
}

SampledResult to_result(const sim::SampledLoop& loop, double Ts, std::string method) {
  SampledResult r;
  r.Ts = Ts;
  r.method = std::move(method);
  r.poles = loop.poles;
  r.spectral_radius = loop.spectral_radius;
  r.stability = loop.stability;
  return r;
}

// Responses of the sampled loops are summarized as they are computed (sim::initial_summary): at
// Ts = 1e-6 a 5 s window has 5e6 samples per signal. The metrics cover every sample; the trace
// kept for figures has at most this many points.
constexpr Eigen::Index kMaxTracePoints = 2001;

// An unstable loop's response can overflow within the window (rho = 20 over 1500 samples): each
// signal is kept up to its last finite sample below sim::kOverflowLimit, so its metrics describe
// what was computed.
std::vector<ResponseResult> summarize(const Matrix& F, const Matrix& Cy, const Vector& z0, double window,
                                      double Ts, const std::vector<std::string>& names) {
  const std::vector<sim::ResponseSummary> s = sim::initial_summary(F, Cy, z0, window, Ts, kMaxTracePoints);
  std::vector<ResponseResult> out;
  for (size_t i = 0; i < names.size(); ++i)
    out.push_back(ResponseResult{names[i], s[i].t, s[i].y, s[i].metrics});
  return out;
}

// The continuous impulse puts the plant at x(0+) = B with the controller at rest, and the sampled
// loop starts there. Every plant state, named as the continuous responses.
std::vector<ResponseResult> impulse_responses(const sim::SampledLoop& loop, const ModelAnalysis& model,
                                              double window, double Ts, bool output_only) {
  const Eigen::Index n = model.sys.A().rows(), N = loop.closed_loop.A().rows();
  Vector z0 = Vector::Zero(N);
  z0.head(n) = model.sys.B().col(0);
  if (output_only)
    return summarize(loop.closed_loop.A(), loop.closed_loop.C().topRows(1), z0, window, Ts,
                     {"impulse.theta"});
  const Eigen::Index k = std::min<Eigen::Index>(n, 3);
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < k; ++i) names.push_back(fmt::format("impulse.{}", state_name(i)));
  return summarize(loop.closed_loop.A(), Matrix::Identity(k, N), z0, window, Ts, names);
}

sim::SampledLoop run_redesigned(RedesignResult& r, const lti::StateSpace& sys, design::DigitalController c,
                                double Ts) {
  sim::SampledLoop loop = sim::sampled_loop(sys, c);
  r.discrete = to_result(loop, Ts, c.method);
  r.discrete_delay1 =
      to_result(sim::sampled_loop(sys, c.with_delay(sim::ComputationDelay::kOneSample)), Ts, c.method);
  r.controller = std::move(c);
  return loop;
}

void finish_state_feedback_redesign(RedesignResult& r, const RedesignContext& c, const std::string& method) {
  const lti::StateSpace Pd = sim::zoh_model(c.model.sys, c.Ts);
  r.controller_poles = analysis::sort_desc_real(analysis::pole(design::state_feedback_loop(Pd, r.K)));
  const sim::SampledLoop loop =
      run_redesigned(r, c.model.sys, design::realize_state_feedback(r.K, c.Ts, method), c.Ts);
  r.discrete.responses = impulse_responses(loop, c.model, c.window, c.Ts, false);
}

sim::SampledLoop finish_compensator_redesign(RedesignResult& r, const RedesignContext& c,
                                             const RedesignResult& controller, const std::string& method) {
  const lti::StateSpace Pd = sim::zoh_model(c.model.sys, c.Ts);
  const Eigen::Index n = c.model.sys.nx();
  r.K = controller.K;
  r.controller_poles = controller.controller_poles;
  r.observer_poles = analysis::sort_desc_real(analysis::pole(lti::StateSpace(
      Pd.A() - r.L * Pd.C(), Pd.B(), Matrix::Identity(n, n), Matrix::Zero(n, 1), Pd.timebase())));
  return run_redesigned(r, c.model.sys, design::realize_observer_compensator(Pd, r.K, r.L, method), c.Ts);
}

}  // namespace motobalance::study::kinds
