// Design kind "lqr" (thesis §4.5): the linear-quadratic regulator u = -K x.
#pragma once

#include <string>
#include <vector>

#include "motobalance/design/lqr.hpp"
#include "motobalance/study/design_kind.hpp"
#include "motobalance/study/kinds/state_feedback.hpp"

namespace motobalance::study {

struct LqrDesign;

/// Q and R, or Bryson's rule from x_max/u_max (an explicit Q or R overrides Bryson's; without
/// u_max, R must be given and the rule gives Q alone).
struct LqrSpec {
  using Design = LqrDesign;
  static constexpr const char* kName = "lqr";
  static constexpr bool kInStudyFiles = true;
  static constexpr bool kStateFeedback = true;
  static constexpr int kThesisChapter = 4;
  static std::vector<std::string> input_keys();
  static std::vector<std::string> response_names();
  static std::vector<std::string> printed_keys();
  static LqrSpec parse(const toml::table& t, const ParseContext& c);

  Matrix Q{}, R{};
  Vector bryson_x_max{}, bryson_u_max{};
};

/// An LQR design's result.
struct LqrDesign {
  Matrix Q, R;  ///< the weights used (explicit, or Bryson's rule)
  design::LqrResult lqr;
  CVector poles;  ///< eig(A - BK) as computed
  analysis::Stability stability = analysis::Stability::kUnstable;
};
/// Its gain K: the loop, the digital controller and the sampled method are those of
/// kinds/state_feedback.hpp.
inline const Matrix& state_feedback_gain(const LqrDesign& d) { return d.lqr.K; }

/// The weights an LqrSpec stands for on a model with n states and m inputs: the explicit ones,
/// Bryson's rule for what is not given. Throws DimensionError naming the key for a wrong size.
std::pair<Matrix, Matrix> lqr_weights(const LqrSpec& s, Eigen::Index n, Eigen::Index m);

std::string controller_of(const LqrSpec&);
RunOutput<LqrDesign> run(const LqrSpec& s, const RunContext& c);
DesignSummary summary(const LqrDesign& d);
/// dlqr with the same Q and R on the ZOH model ("dlqr"), and the delay-aware dlqr beside it.
RedesignOutcome redesign(const LqrSpec&, const LqrDesign& d, const RedesignContext& c);

}  // namespace motobalance::study
