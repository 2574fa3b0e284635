// Design kind "lqg" (thesis chapter 5): a steady-state Kalman filter with a state-feedback design,
// u = -K x̂, run from an initial state and estimation error.
#pragma once

#include <string>
#include <vector>

#include "motobalance/design/kalman.hpp"
#include "motobalance/study/design_kind.hpp"

namespace motobalance::study {

struct LqgDesign;

/// The inputs of an LQG regulator: the controller design, the noise intensities, the initial
/// state and estimation error of its response (eq. (5.19)).
struct LqgSpec {
  using Design = LqgDesign;
  static constexpr const char* kName = "lqg";
  static constexpr bool kInStudyFiles = true;
  static constexpr bool kStateFeedback = false;
  static constexpr int kThesisChapter = 5;
  static std::vector<std::string> input_keys();
  static std::vector<std::string> response_names();
  static std::vector<std::string> printed_keys();
  static LqgSpec parse(const toml::table& t, const ParseContext& c);

  std::string controller{};  ///< id of the state-feedback design whose K is used
  Matrix Qn{}, Rn{};
  Vector x0{}, e0{};
};

/// An LQG regulator's result.
struct LqgDesign {
  Matrix K;                  ///< the controller design's gain
  CVector controller_poles;  ///< the controller design's eig(A - BK)
  design::LqeResult filter;
  CVector closed_loop_poles;  ///< of the loop in [x; e], eq. (5.16)
  analysis::Stability stability = analysis::Stability::kUnstable;
};

/// The steady-state Kalman filter with noise on every state (thesis §5.2, Table 5.1): lqe(A, I, C,
/// Qn, Rn). Throws DimensionError naming Qn or Rn for a wrong size, and as design::lqe.
design::LqeResult kalman_filter(const lti::StateSpace& sys, const Matrix& Qn, const Matrix& Rn);

std::string controller_of(const LqgSpec& s);
RunOutput<LqgDesign> run(const LqgSpec& s, const RunContext& c);
DesignSummary summary(const LqgDesign& d);
/// The loop in [x; e] (eq. (5.16)).
lti::StateSpace continuous_loop(const LqgDesign& d, const ModelAnalysis& model);
/// The regulator emulated by Tustin (design::realize_emulated_compensator).
design::DigitalController digital_controller(const LqgDesign& d, const ModelAnalysis& model, double Ts,
                                             sim::ComputationDelay delay);
std::string sampled_method(const LqgSpec&);  ///< "compensator_tustin"
SampledResponses sampled_responses(const LqgSpec&);
/// The controller's redesigned K with kalmd from the same intensities ("lqg_kalmd"); none when
/// the controller has no redesign.
RedesignOutcome redesign(const LqgSpec& s, const LqgDesign& d, const RedesignContext& c);

}  // namespace motobalance::study
