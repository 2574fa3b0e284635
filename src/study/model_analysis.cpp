// Analysis of the open-loop model: transfer function, zpk, poles, zeros, ranks, root locus.
#include "motobalance/study/model_analysis.hpp"

#include "motobalance/analysis/controllability.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/plant/motorcycle.hpp"

namespace motobalance::study {

ModelAnalysis analyze_model(const plant::RobotSource& source) {
  const plant::LinearMatrices m = plant::linear_matrices(source);
  const lti::StateSpace sys = plant::plant_model(m);
  const lti::StateSpace neg(sys.A(), sys.B(), -sys.C(), -sys.D());
  const Matrix co = analysis::ctrb(sys), ob = analysis::obsv(sys);
  return ModelAnalysis{source,
                       m,
                       sys,
                       plant::full_state_model(m),
                       lti::tf(sys),
                       lti::zpk(sys),
                       analysis::pole(sys),
                       analysis::zero(sys),
                       analysis::dcgain(sys),
                       co,
                       ob,
                       analysis::rank(co),
                       analysis::rank(ob),
                       analysis::rlocus(neg)};
}

}  // namespace motobalance::study
