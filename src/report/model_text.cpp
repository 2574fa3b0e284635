// Readable model summary.
#include "motobalance/report/model_text.hpp"

#include <fmt/format.h>

#include "motobalance/report/format.hpp"

namespace motobalance::report {

namespace {

std::string block(const std::string& name, const Matrix& m) {
  std::string out;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out += fmt::format("{:>4} ", i == 0 ? name + " =" : "");
    for (Eigen::Index j = 0; j < m.cols(); ++j) out += fmt::format("{:>13}", num(m(i, j), 6));
    out += "\n";
  }
  return out;
}

}  // namespace

std::string model_text(const study::ModelAnalysis& m) {
  std::string out = fmt::format("Robot: {} ({})\n", m.source.name, m.source.origin);
  out +=
      "State x = [theta, theta_dot, omega] (rad, rad/s, rad/s), input u = V_m (V), output y = theta "
      "(rad)\n\n";
  out += block("A", m.matrices.A) + block("B", m.matrices.B) + block("C", m.matrices.C) +
         block("D", m.matrices.D);
  if (m.matrices.F.cols() > 0) out += block("F", m.matrices.F);
  out += fmt::format("\nG(s) = {}\n     = {}\n\n", transfer_function(m.tf, 5), zpk(m.zpk, 5));
  const double scale = m.poles.size() ? m.poles.cwiseAbs().maxCoeff() : 1.0;
  out += "poles:";
  for (auto p : chop(m.poles, scale)) out += "  " + complex(p, 6);
  out += "\nzeros:";
  for (auto z : chop(m.zeros, scale)) out += "  " + complex(z, 6);
  if (m.zeros.size() == 0) out += "  none";
  out += fmt::format("\nDC gain: {}\n", num(chop(m.dcgain(0, 0), 1.0), 6));
  out += fmt::format("controllability matrix rank {} of {} ({}), observability matrix rank {} of {} ({})\n",
                     m.ctrb_rank, m.sys.nx(), m.ctrb_rank == m.sys.nx() ? "controllable" : "NOT controllable",
                     m.obsv_rank, m.sys.nx(), m.obsv_rank == m.sys.nx() ? "observable" : "NOT observable");
  if (m.ctrb.size() == 0 || m.obsv.size() == 0) {
    out += fmt::format(
        "({} not representable in double (entries overflow); rank = the dimension of the subspace, by "
        "the staircase form)\n",
        m.ctrb.size() == 0 && m.obsv.size() == 0 ? "ctrb and obsv are"
        : m.ctrb.size() == 0                     ? "ctrb is"
                                                 : "obsv is");
  }
  return out;
}

}  // namespace motobalance::report
