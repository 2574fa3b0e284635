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
  Matrix ctrb, obsv;  ///< (4.2), (4.4)
  Eigen::Index ctrb_rank, obsv_rank;
  analysis::RootLocus root_locus;  ///< of -G (the thesis's rlocus(-tfu)), gains k >= 0
};

/// Linearizes (for a [robot] source) or takes the given matrices, and analyses the model.
ModelAnalysis analyze_model(const plant::RobotSource& source);

}  // namespace motobalance::study
