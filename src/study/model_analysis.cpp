// Analysis of the open-loop model: transfer function, zpk, poles, zeros, ranks, root locus.
#include "motobalance/study/model_analysis.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <string>
#include <vector>

#include "motobalance/analysis/controllability.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/plant/motorcycle.hpp"

namespace motobalance::study {

namespace {

ModelAnalysis compute(const plant::RobotSource& source, RootLocusPolicy root_locus) {
  const plant::LinearMatrices m = plant::linear_matrices(source);
  const lti::StateSpace sys = plant::plant_model(m);
  const lti::StateSpace neg(sys.A(), sys.B(), -sys.C(), -sys.D());
  // A^k B of a [model] of many states or fast modes may overflow although the rest of its analysis
  // is finite: such a matrix is not representable, is kept empty, and its rank comes from the
  // staircase form instead. A [robot]'s model has 3 states, so its A^2 B overflows only for
  // entries near 1e150 or beyond, where the rest of the analysis has lost every digit already
  // (R_m = 1e-300: computed poles 0, 0, -4e300 for +-9.8 and G(s) = 0): there the overflow is
  // kept, and told as the model's non-finiteness with the parameters that cause it.
  Matrix co = analysis::ctrb(sys), ob = analysis::obsv(sys);
  const auto rank_of = [&](Matrix& krylov, const Matrix& A, const Matrix& B) -> Eigen::Index {
    if (krylov.allFinite()) return analysis::rank(krylov);
    if (source.robot) return 0;
    krylov.resize(0, 0);
    return analysis::controllable_dimension(A, B);
  };
  const Eigen::Index co_rank = rank_of(co, sys.A(), sys.B());
  const Eigen::Index ob_rank = rank_of(ob, sys.A().transpose(), sys.C().transpose());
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
      co_rank,
      ob_rank,
      root_locus == RootLocusPolicy::kCompute ? analysis::rlocus(neg) : analysis::RootLocus{}};
}

// "name(i, j) is not finite" for the first such entry of M (1-based), "" when all are finite.
template <class M>
std::string first_nonfinite(const char* name, const M& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const auto v = m(i, j);
      if (!std::isfinite(std::abs(v)))
        return m.cols() == 1 ? fmt::format("{}({}) is not finite", name, i + 1)
                             : fmt::format("{}({}, {}) is not finite", name, i + 1, j + 1);
    }
  }
  return "";
}

// What of the analysis is not finite ("" when everything is).
std::string nonfinite(const ModelAnalysis& a) {
  for (const std::string& s :
       {first_nonfinite("A", a.matrices.A), first_nonfinite("B", a.matrices.B),
        first_nonfinite("F", a.matrices.F), first_nonfinite("G(s) numerator", a.tf.num()),
        first_nonfinite("G(s) denominator", a.tf.den()), first_nonfinite("pole", a.poles),
        first_nonfinite("zero", a.zeros), first_nonfinite("ctrb", a.ctrb), first_nonfinite("obsv", a.obsv),
        first_nonfinite("root locus", a.root_locus.poles)}) {
    if (!s.empty()) return s;
  }
  return "";
}

// The same for the model of `source`, stage by stage (matrices, controllability and
// observability matrices, the rest of the analysis), or the error computing it.
std::string nonfinite(const plant::RobotSource& source, RootLocusPolicy root_locus) {
  try {
    const plant::LinearMatrices m = plant::linear_matrices(source);
    for (const std::string& s :
         {first_nonfinite("A", m.A), first_nonfinite("B", m.B), first_nonfinite("F", m.F)})
      if (!s.empty()) return s;
    return nonfinite(compute(source, root_locus));
  } catch (const Error& e) {
    return fmt::format("its analysis (G(s), poles, zeros, root locus) is not finite: {}", e.what());
  }
}

// Which parameters of a [robot] make its model non-finite: those that do so alone (the others at
// the kit's values), else those whose kit value makes it finite.
std::string culprits(const plant::RobotParameters& p, RootLocusPolicy root_locus) {
  const plant::RobotParameters kit = plant::kit_rev2();
  std::vector<std::string> alone, together;
  for (const auto& info : plant::parameter_table()) {
    plant::RobotParameters q = kit;
    q.*info.member = p.*info.member;
    plant::RobotSource s;
    s.robot = q;
    if (!nonfinite(s, root_locus).empty()) alone.push_back(fmt::format("{} = {}", info.key, p.*info.member));
  }
  if (!alone.empty()) {
    return fmt::format("{}{} makes it non-finite (even with the kit's values for all other parameters)",
                       alone.size() == 1 ? "" : "each of ", fmt::join(alone, ", "));
  }
  for (const auto& info : plant::parameter_table()) {
    plant::RobotParameters q = p;
    q.*info.member = kit.*info.member;
    plant::RobotSource s;
    s.robot = q;
    if (nonfinite(s, root_locus).empty())
      together.push_back(fmt::format("{} = {}", info.key, p.*info.member));
  }
  if (!together.empty()) {
    return fmt::format(
        "{} together make it non-finite (it is finite when any one of them has the kit's value)",
        fmt::join(together, ", "));
  }
  return "no single parameter is the cause: the values together make it non-finite";
}

}  // namespace

ModelAnalysis analyze_model(const plant::RobotSource& source, RootLocusPolicy root_locus) {
  if (source.robot) source.robot->validate();
  try {
    ModelAnalysis a = compute(source, root_locus);
    if (nonfinite(a).empty()) return a;
  } catch (const Error&) {  // told below, stage by stage
  }
  const std::string what = nonfinite(source, root_locus);
  if (source.robot) {
    throw InvalidArgument(fmt::format("{}: [robot]: the model is not finite ({}): {}", source.origin, what,
                                      culprits(*source.robot, root_locus)));
  }
  throw InvalidArgument(fmt::format("{}: [model]: the model is not finite ({})", source.origin, what));
}

}  // namespace motobalance::study
