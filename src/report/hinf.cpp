// H∞ synthesis results as text and JSON.
#include "motobalance/report/hinf.hpp"

#include <fmt/format.h>

#include "motobalance/core/eig.hpp"
#include "motobalance/report/format.hpp"
#include "motobalance/report/json.hpp"

namespace motobalance::report {
namespace {

nlohmann::json system_json(const lti::StateSpace& s) {
  return {{"A", to_json(s.A())},
          {"B", to_json(s.B())},
          {"C", to_json(s.C())},
          {"D", to_json(s.D())},
          {"ts", s.ts()}};
}

std::string poles_text(const CVector& p) {
  std::string out;
  for (Eigen::Index i = 0; i < p.size(); ++i) out += (i ? "  " : "") + complex(p(i), 6);
  return out.empty() ? "(none)" : out;
}

}  // namespace

std::string hinfsyn_text(const HinfProblem& problem, const design::HinfsynResult& r) {
  const lti::StateSpace& K = r.K;
  std::string out = fmt::format("{}: {} ({})\n", problem.kind, problem.source,
                                K.is_discrete() ? fmt::format("discrete, Ts = {} s", K.ts()) : "continuous");
  if (problem.tolerance > 0) {
    out += fmt::format(
        "gamma             {:.10g}   (the optimum lies in [{:.10g}, {:.10g}]; tolerance {:g}, {} levels)\n",
        r.gamma, r.gamma_lower, r.gamma_upper, problem.tolerance, r.iterations);
  } else {
    out += fmt::format(
        "gamma             {:.10g}   (the level given; no controller beats {:.10g}, the D11 bound)\n",
        r.gamma, r.gamma_lower);
  }
  out +=
      fmt::format("closed-loop norm  {:.10g}   (H-infinity norm of lft(P, K), w -> z)\n", r.closed_loop_norm);
  out += "closed-loop poles " + poles_text(eigenvalues(r.closed_loop.A())) + "\n";
  out += fmt::format("controller K: u = K y, {} states, {} measurements -> {} controls\n", K.nx(), K.nu(),
                     K.ny());
  out += "K poles           " + poles_text(eigenvalues(K.A())) + "\n";
  out += " A =" + matrix(K.A(), 6) + "\n B =" + matrix(K.B(), 6) + "\n C =" + matrix(K.C(), 6) +
         "\n D =" + matrix(K.D(), 6) + "\n";
  return out;
}

nlohmann::json hinfsyn_json(const HinfProblem& problem, const design::HinfsynResult& r) {
  nlohmann::json j = {{"schema", "motobalance.hinfsyn/1"},
                      {"kind", problem.kind},
                      {"source", problem.source},
                      {"nmeas", problem.nmeas},
                      {"ncon", problem.ncon},
                      {"tolerance", problem.tolerance},
                      {"gamma", r.gamma},
                      {"gamma_lower", r.gamma_lower},
                      {"gamma_upper", r.gamma_upper},
                      {"closed_loop_norm", r.closed_loop_norm},
                      {"levels", r.iterations},
                      {"closed_loop_poles", to_json(eigenvalues(r.closed_loop.A()))},
                      {"controller", system_json(r.K)}};
  if (!problem.weights.is_null()) j["weights"] = problem.weights;
  return j;
}

}  // namespace motobalance::report
