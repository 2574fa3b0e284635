// Everything chapter 2 (and §4.2) says about the open-loop model of a robot.
#pragma once

#include "motobalance/analysis/root_locus.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"
#include "motobalance/lti/zpk.hpp"
#include "motobalance/plant/robot.hpp"

namespace motobalance::study {

/// The linear model of a robot and its analysis (pure data).
struct ModelAnalysis {
  plant::RobotSource source;
  plant::LinearMatrices matrices;  ///< A, B, C, D (2.14)-(2.15), F (2.19)
  lti::StateSpace sys;             ///< u -> θ
  lti::StateSpace full_state;      ///< (4.6): y = x
  lti::TransferFunction tf;        ///< (2.16)
  lti::Zpk zpk;                    ///< (2.17)
  CVector poles, zeros;
  Matrix dcgain;
  /// (4.2), (4.4); for a [model], empty (0 x 0) when not representable: an entry A^k B (C A^k)
  /// of a large or fast model overflows double although the model is finite. (A [robot]'s
  /// overflowing ctrb makes analyze_model throw, naming the parameters.)
  Matrix ctrb, obsv;
  /// rank(ctrb), rank(obsv); for a matrix left empty, the dimension of the controllable
  /// (observable) subspace by the staircase form (analysis::controllable_dimension).
  Eigen::Index ctrb_rank, obsv_rank;
  /// Of -G (the thesis's rlocus(-tfu)), gains k >= 0; empty (no gains) when not computed.
  analysis::RootLocus root_locus;
};

/// Whether analyze_model computes the root locus: one eigenvalue problem per gain (hundreds to
/// thousands of them), by far its costliest part for a large model; only figures draw it.
enum class RootLocusPolicy { kCompute, kSkip };

/// Linearizes (for a [robot] source) or takes the given matrices, and analyses the model.
ModelAnalysis analyze_model(const plant::RobotSource& source,
                            RootLocusPolicy root_locus = RootLocusPolicy::kCompute);

}  // namespace motobalance::study
