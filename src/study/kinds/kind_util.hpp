// What several design kinds share (private to the study layer): size checks, the controller
// reference of compensators and LQG, the state-feedback run, and the sampled loops of redesigns.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <vector>

#include "../toml_util.hpp"
#include "motobalance/design/digital_controller.hpp"
#include "motobalance/sim/sampled_data.hpp"
#include "motobalance/study/design_kind.hpp"

namespace motobalance::study::kinds {

/// "Q is 2x2: one row and column per state, so it must be 3x3" (`what` says why that size).
void require_size(const char* key, const Matrix& M, Eigen::Index rows, Eigen::Index cols, const char* what);
/// "poles has 2 entries: one per state of the model, so it needs 3".
void require_length(const char* key, Eigen::Index size, Eigen::Index n, const char* what);

/// The required `controller` key of a compensator or LQG: an earlier state-feedback design.
std::string parse_controller(const toml::table& t, const ParseContext& c);

/// The state-feedback loop x' = (A - BK) x + B u, y = x: its poles, its stability.
struct StateFeedbackLoop {
  CVector poles;  ///< eig(A - BK)
  analysis::Stability stability = analysis::Stability::kUnstable;
};
/// The loop of K on the model and the impulse responses of its states (at most three, named
/// impulse.theta, impulse.theta_dot, impulse.omega).
StateFeedbackLoop state_feedback_run(const Matrix& K, const RunContext& c, std::vector<ResponseResult>& out);

/// The state names of the responses ("theta", "theta_dot", "omega").
const char* state_name(Eigen::Index i);

/// A sampled loop's poles, spectral radius and stability as a SampledResult (no responses).
SampledResult to_result(const sim::SampledLoop& loop, double Ts, std::string method);

/// The free responses of z[k+1] = F z[k], y = Cy z, summarized (sim::initial_summary, at most
/// 2001 trace points), one per name.
std::vector<ResponseResult> summarize(const Matrix& F, const Matrix& Cy, const Vector& z0, double window,
                                      double Ts, const std::vector<std::string>& names);

/// The discrete loop's response to the thesis's impulse at the plant input (x(0+) = B, the
/// controller at rest): every plant state, or the measured output alone (`output_only`, PIDs).
std::vector<ResponseResult> impulse_responses(const sim::SampledLoop& loop, const ModelAnalysis& model,
                                              double window, double Ts, bool output_only);

/// The redesigned controller `c` run without and with one sample of the delay it ignores: sets
/// r.discrete, r.discrete_delay1 and r.controller; returns the loop without delay.
sim::SampledLoop run_redesigned(RedesignResult& r, const lti::StateSpace& sys, design::DigitalController c,
                                double Ts);

/// A redesigned state feedback r.K: its poles on the ZOH model, its loops and impulse responses.
void finish_state_feedback_redesign(RedesignResult& r, const RedesignContext& c, const std::string& method);

/// A redesigned observer compensator (r.K from the controller's redesign, r.L its own): its
/// poles, its loops; returns the loop without delay.
sim::SampledLoop finish_compensator_redesign(RedesignResult& r, const RedesignContext& c,
                                             const RedesignResult& controller, const std::string& method);

}  // namespace motobalance::study::kinds
