// The unit bilinear map z = (1 + s) / (1 − s) and its inverse on state-space models.
#include "motobalance/lti/bilinear.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "motobalance/core/error.hpp"

namespace motobalance::lti {
namespace {

// (I·shift + sign·A) factored, refused when singular to working precision.
Eigen::PartialPivLU<Matrix> factor(const Matrix& M, const char* what) {
  Eigen::PartialPivLU<Matrix> lu(M);
  if (M.rows() > 0 && !(lu.rcond() > std::numeric_limits<double>::epsilon())) {
    throw NoSolution(
        fmt::format("{}: the model has an eigenvalue at the map's pole (reciprocal condition "
                    "number {:.3g})",
                    what, lu.rcond()));
  }
  return lu;
}

}  // namespace

StateSpace unit_bilinear_to_continuous(const StateSpace& sys) {
  require_discrete(sys.timebase(), "unit_bilinear_to_continuous");
  const Eigen::Index n = sys.nx();
  const Matrix I = Matrix::Identity(n, n);
  const Eigen::PartialPivLU<Matrix> lu = factor(sys.A() + I, "unit_bilinear_to_continuous (z = -1)");
  const Matrix AiB = lu.solve(sys.B());
  // C (A + I)⁻¹ = ((A + I)⁻ᵀ Cᵀ)ᵀ; the same for (I − A) below.
  const Matrix CAi =
      Eigen::PartialPivLU<Matrix>((sys.A() + I).transpose()).solve(sys.C().transpose()).transpose();
  return StateSpace(lu.solve(sys.A() - I), std::sqrt(2.0) * AiB, std::sqrt(2.0) * CAi,
                    sys.D() - sys.C() * AiB);
}

StateSpace unit_bilinear_to_discrete(const StateSpace& sys, double ts) {
  require_continuous(sys.timebase(), "unit_bilinear_to_discrete");
  check_sampling_time("ts", ts);
  const Eigen::Index n = sys.nx();
  const Matrix I = Matrix::Identity(n, n);
  const Eigen::PartialPivLU<Matrix> lu = factor(I - sys.A(), "unit_bilinear_to_discrete (s = 1)");
  const Matrix MiB = lu.solve(sys.B());
  const Matrix CMi =
      Eigen::PartialPivLU<Matrix>((I - sys.A()).transpose()).solve(sys.C().transpose()).transpose();
  return StateSpace(lu.solve(I + sys.A()), std::sqrt(2.0) * MiB, std::sqrt(2.0) * CMi,
                    sys.D() + sys.C() * MiB, Timebase::discrete(ts));
}

}  // namespace motobalance::lti
