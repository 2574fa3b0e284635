// Design kind "pid" (thesis chapter 3): a PID (or PD, PI) controller in the loop feedback(G, C).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "motobalance/design/pid.hpp"
#include "motobalance/lti/transfer_function.hpp"
#include "motobalance/study/design_kind.hpp"

namespace motobalance::study {

/// Thesis §3.2: a PID design's `[design.thesis_c2d]`, the closed loop feedback(G, C) converted by
/// c2d(., Ts, 'zoh') as the thesis does, with the printed coefficients of H(z).
struct ThesisC2dSpec {
  std::string equation;    ///< e.g. "(3.6)"
  double Ts = 0.01;        ///< the thesis's sampling period, s
  PrintedMatrix num, den;  ///< descending powers of z (den monic)
  /// What the thesis concluded from H(z)'s poles: "stable", "marginal" or "unstable".
  std::string thesis_verdict;
};

struct PidDesign;

/// The inputs of a PID design: its gains, the pidtune targets, §3.2's c2d.
struct PidSpec {
  using Design = PidDesign;
  static constexpr const char* kName = "pid";
  static constexpr bool kInStudyFiles = true;
  static constexpr bool kStateFeedback = false;
  static constexpr int kThesisChapter = 3;
  static std::vector<std::string> input_keys();
  static std::vector<std::string> response_names();
  static std::vector<std::string> printed_keys();
  static PidSpec parse(const toml::table& t, const ParseContext& c);

  design::Pid pid{};
  std::optional<std::pair<double, double>> pidtune{};  ///< (wc rad/s, PM deg) the gains were tuned for
  std::optional<ThesisC2dSpec> thesis_c2d{};           ///< §3.2's c2d of the closed loop
};

/// A PID design's result.
struct PidDesign {
  design::Pid pid;
  design::ClosedLoop loop;  ///< feedback(G, C), every pole kept
  std::optional<analysis::Margins> margins;
  std::optional<design::Pid> pidtune_gains;  ///< motobalance's own tuning for the same targets
  std::optional<analysis::Margins> pidtune_margins;
};

std::string controller_of(const PidSpec&);
RunOutput<PidDesign> run(const PidSpec& s, const RunContext& c);
DesignSummary summary(const PidDesign& d);
/// feedback(G, C) as a state-space system.
lti::StateSpace continuous_loop(const PidDesign& d, const ModelAnalysis& model);
/// The PID in backward-Euler form (design::realize_pid).
design::DigitalController digital_controller(const PidDesign& d, const ModelAnalysis& model, double Ts,
                                             sim::ComputationDelay delay);
std::string sampled_method(const PidSpec&);  ///< "pid_backward_euler"
SampledResponses sampled_responses(const PidSpec&);
/// None: a PID has no discrete redesign rule here.
RedesignOutcome redesign(const PidSpec&, const PidDesign&, const RedesignContext&);

/// Thesis §3.2: H(z) = c2d(feedback(G, C), Ts, 'zoh') of a PID design, as printed.
struct ThesisC2dResult {
  ThesisC2dSpec spec;
  lti::TransferFunction H{Vector::Ones(1), Vector::Ones(1)};  ///< the discrete closed loop, on spec.Ts
  CVector poles, zeros;                                       ///< of H(z)
  Vector pole_magnitudes;                                     ///< |poles|, in the order of `poles`
  CVector continuous_poles;             ///< of feedback(G, C): poles = e^{continuous_poles Ts}
  std::vector<Comparison> comparisons;  ///< num and den beside the printed coefficients
  /// impulse(H) (MATLAB: unit-area pulse 1/Ts), for Figures 3.9 / 3.11; metrics and trace as
  /// SampledResult::responses.
  ResponseResult impulse;
  std::string note;  ///< why printed coefficients were not compared ("" if they were)
  /// The same PID run as the robot would run it at the thesis's Ts (backward Euler, ZOH plant, no
  /// delay), the correct analysis of the thesis's claim.
  SampledResult sampled;
};

/// The thesis's c2d computation of a PID design when its spec asks for it (nullopt otherwise).
std::optional<ThesisC2dResult> thesis_c2d(const PidSpec& s, const PidDesign& d, const ModelAnalysis& model,
                                          double window);

}  // namespace motobalance::study
