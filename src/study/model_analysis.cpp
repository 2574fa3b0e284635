// Analysis of the open-loop model: transfer function, zpk, poles, zeros, ranks, root locus.
#include "motobalance/study/model_analysis.hpp"

#include "motobalance/analysis/controllability.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/plant/motorcycle.hpp"

namespace motobalance::study {

ModelAnalysis analyze_model(const plant::RobotSource& source, RootLocusPolicy root_locus) {
  const plant::LinearMatrices m = plant::linear_matrices(source);
  const lti::StateSpace sys = plant::plant_model(m);
  const lti::StateSpace neg(sys.A(), sys.B(), -sys.C(), -sys.D());
  const Matrix co = analysis::ctrb(sys), ob = analysis::obsv(sys);
  // One eigenvalue problem and one zeros computation, shared: tf is zpk2tf of the same zpk (as
  // lti::tf(sys) computes it), and the poles and zeros are its own, sorted.
  const lti::Zpk zpk = lti::zpk(sys);
  return ModelAnalysis{
      source,
      m,
      sys,
      plant::full_state_model(m),
      lti::tf(zpk),
      zpk,
      analysis::pole(zpk),
      analysis::zero(zpk),
      analysis::dcgain(sys),
      co,
      ob,
      analysis::rank(co),
      analysis::rank(ob),
      root_locus == RootLocusPolicy::kCompute ? analysis::rlocus(neg) : analysis::RootLocus{}};
}

}  // namespace motobalance::study
