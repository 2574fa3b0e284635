// Design kind "hinf" (beyond the thesis, §6.2's "robust control"): the mixed-sensitivity H∞
// controller u = K (r − θ) of the model, its weights made from the specification (the unstable
// pole, the sampling period and the computation delay, V_max, the parameter spread), reduced by
// balanced truncation to the order the robot runs, and emulated by Tustin at Ts.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "motobalance/analysis/margins.hpp"
#include "motobalance/design/balred.hpp"
#include "motobalance/design/hinfsyn.hpp"
#include "motobalance/study/design_kind.hpp"

namespace motobalance::study {

struct HinfDesign;

/// The specification of a mixed-sensitivity design (docs/robust.md, "The hinf design kind"):
/// min ‖[W1 S; W2 K S; W3 T]‖∞ with
/// - W1 = 1 / sensitivity_peak: |S| ≤ γ · sensitivity_peak (a modulus margin of 1 / (γ Ms));
/// - W2 = lean / V_max: a lean error of `lean_deg` asks at most γ · V_max of the motor;
/// - W3 = makeweight(spread, 1/τ, 2), τ = ts/2 + the robot's computation delay: the relative
///   model error the loop must tolerate (|T| ≤ γ / |W3|): the parameter spread at low
///   frequency, 100 % where the delay's phase e^{−jωτ} is one radian off, 2 (the delay's largest
///   relative error) beyond;
/// at the level gamma_factor × the optimum, the controller reduced to `order` states.
struct HinfSpec {
  using Design = HinfDesign;
  static constexpr const char* kName = "hinf";
  static constexpr bool kInStudyFiles = true;
  static constexpr bool kStateFeedback = false;
  static constexpr int kThesisChapter = 0;
  static std::vector<std::string> input_keys();
  static std::vector<std::string> response_names();
  static std::vector<std::string> printed_keys();
  static HinfSpec parse(const toml::table& t, const ParseContext& c);

  double ts = 0;                ///< the sampling period the delay weight allows for, s
  double lean_deg = 0;          ///< the lean error answered with the full V_max, degrees
  double sensitivity_peak = 2;  ///< Ms of W1 = 1/Ms
  double spread = 0.2;          ///< W3's low-frequency relative model error
  double gamma_factor =
      1.05;  ///< the level over the optimum (≥ 1; a few percent keeps K's poles near the loop's)
  std::optional<Eigen::Index> order{};  ///< states of the controller run (balred); none: as synthesized
};

/// The numbers the weights are made of, each from the model, the robot or the spec.
struct HinfWeights {
  double unstable_pole = 0;  ///< the model's largest real pole, rad/s (√(g B1 / (A1 − Iw)) for the robot)
  double nyquist = 0;        ///< π / ts, rad/s
  double delay = 0;          ///< τ = ts/2 (the ZOH's half sample) + the robot's computation delay, s
  double v_max = 0;          ///< V (the robot's V_max)
  double lean = 0;           ///< rad
  double w1 = 0, w2 = 0;     ///< the static weights on S and K S
  double w3_dc = 0, w3_wc = 0, w3_hf = 0;  ///< W3 = makeweight(w3_dc, w3_wc, w3_hf)
};

/// A mixed-sensitivity design's result.
struct HinfDesign {
  HinfWeights weights;
  design::HinfsynResult optimum;    ///< mixsyn to 1e-6: the optimum's bracket
  design::HinfsynResult synthesis;  ///< the central controller at gamma_factor × optimum.gamma_upper
  /// The controller run, u = K (r − θ): synthesis.K, or its balanced truncation.
  lti::StateSpace controller{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0)};
  std::optional<design::BalredResult> reduction{};
  /// ‖[W1 S; W2 K S; W3 T]‖∞ of the controller run (the reduction's cost: beside synthesis.gamma).
  double weighted_norm = 0;
  CVector closed_loop_poles;  ///< of feedback(G, K), every pole kept
  analysis::Stability stability = analysis::Stability::kUnstable;
  analysis::Margins margins;  ///< of the loop G K
};

/// The weights of `s` for `model` (HinfWeights). Throws InvalidArgument naming `ts` when 1/τ is
/// not above twice the unstable pole (no bandwidth between the pole and the delay), or when the
/// model has no unstable pole to take the bandwidth from.
HinfWeights hinf_weights(const HinfSpec& s, const ModelAnalysis& model);

std::string controller_of(const HinfSpec& s);
RunOutput<HinfDesign> run(const HinfSpec& s, const RunContext& c);
DesignSummary summary(const HinfDesign& d);
/// feedback(G, K): the plant input r, u = r − K θ.
lti::StateSpace continuous_loop(const HinfDesign& d, const ModelAnalysis& model);
/// The controller emulated by Tustin (design::realize_emulation, "hinf_tustin").
design::DigitalController digital_controller(const HinfDesign& d, const ModelAnalysis& model, double Ts,
                                             sim::ComputationDelay delay);
std::string sampled_method(const HinfSpec&);  ///< "hinf_tustin"
SampledResponses sampled_responses(const HinfSpec&);
/// None (the reason): the discrete synthesis on the ZOH plant is not part of the kind yet.
RedesignOutcome redesign(const HinfSpec& s, const HinfDesign& d, const RedesignContext& c);

}  // namespace motobalance::study
