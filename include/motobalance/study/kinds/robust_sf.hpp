// Design kind "robust_sf" (beyond the thesis, §6.2's "robust control"): a state feedback
// u = -K x on [θ, θ̇, ω], the structure of lqr and place, with K tuned for the worst case over
// scenario robots: every corner of the ±spread box of the physical parameters and the nominal
// robot, each at both ends of the robot's computation-delay interval, as the sampled loop with
// that delay at ts (sim::delayed_zoh, the loop the guaranteed margin certifies). The objective is
// the worst quadratic cost max_i trace(X0 P_i) with Bryson's weights, every scenario's loop
// required stable (design::minimax_gain); docs/robust.md states and justifies it.
#pragma once

#include <string>
#include <vector>

#include "motobalance/design/minimax_gain.hpp"
#include "motobalance/study/design_kind.hpp"
#include "motobalance/study/kinds/lqr.hpp"
#include "motobalance/study/kinds/state_feedback.hpp"

namespace motobalance::study {

struct RobustSfDesign;

/// The specification: the period, the spread, the weights (Bryson's rule as the lqr kind reads
/// it: `bryson` is required here, an explicit Q or R overrides its part) and the optimizer's
/// settings, and optionally the slowest time constant every scenario's loop may have.
struct RobustSfSpec {
  using Design = RobustSfDesign;
  static constexpr const char* kName = "robust_sf";
  static constexpr bool kInStudyFiles = true;
  static constexpr bool kStateFeedback = true;
  static constexpr int kThesisChapter = 0;
  static std::vector<std::string> input_keys();
  static std::vector<std::string> response_names();
  static std::vector<std::string> printed_keys();
  static RobustSfSpec parse(const toml::table& t, const ParseContext& c);

  double ts = 0;      ///< the sampling period of the scenario loops, s
  double spread = 0;  ///< the box: every physical parameter within nominal (1 ± spread)
  LqrSpec weights;    ///< Q, R and Bryson's x_max, u_max
  /// The slowest time constant allowed of every scenario's loop, s (0: none): options.decay =
  /// e^(-ts / time_constant), the cost that of the loop F / decay.
  double time_constant = 0;
  design::MinimaxGainOptions options{};
};

/// One scenario robot: the relative deviations q of plant::kSpreadParameters and the delay.
struct RobustSfScenario {
  Vector q;
  double delay = 0;
};

/// A robust state feedback's result.
struct RobustSfDesign {
  Matrix Q, R;                        ///< the stage weights (Bryson's rule, or explicit)
  Matrix X0;                          ///< the initial-state covariance the cost averages over: diag(x_max²)
  double delay_lo = 0, delay_hi = 0;  ///< the robot's [computation_delay, + computation_jitter], s
  Matrix K_start;                     ///< the start: dlqr of Q, R on the nominal ZOH model at ts
  design::MinimaxGainResult tuning;   ///< K, the objective before and after, the worst scenario
  std::vector<RobustSfScenario> scenarios;
  std::string note;  ///< why the scenarios are fewer than the box's (a [model] file), or empty
  CVector poles;     ///< eig(A - BK) of the nominal continuous model
  analysis::Stability stability = analysis::Stability::kUnstable;
};
/// Its gain K: the loop, the digital controller and the sampled method are those of
/// kinds/state_feedback.hpp.
inline const Matrix& state_feedback_gain(const RobustSfDesign& d) { return d.tuning.K; }

/// The scenarios of `s` for a robot: the 2^8 corners of the box, then the nominal robot, each at
/// delay_lo and (when it differs) delay_hi.
std::vector<RobustSfScenario> robust_sf_scenarios(double spread, double delay_lo, double delay_hi);

std::string controller_of(const RobustSfSpec&);
/// A model without physical parameters (a [model] file) has the nominal scenarios alone (`note`
/// says so). Throws InvalidArgument for a delay interval beyond ts or a box with an invalid robot,
/// NoSolution when no gain stabilizes every scenario; each message names the key.
RunOutput<RobustSfDesign> run(const RobustSfSpec& s, const RunContext& c);
DesignSummary summary(const RobustSfDesign& d);
/// None: the gain is already tuned on the sampled loop at ts.
RedesignOutcome redesign(const RobustSfSpec&, const RobustSfDesign& d, const RedesignContext& c);

}  // namespace motobalance::study
