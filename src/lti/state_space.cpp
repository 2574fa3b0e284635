// StateSpace construction with size and finiteness checks.
#include "motobalance/lti/state_space.hpp"

#include <fmt/format.h>

#include "motobalance/core/check.hpp"

namespace motobalance::lti {

StateSpace::StateSpace(Matrix A, Matrix B, Matrix C, Matrix D, Timebase timebase)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), D_(std::move(D)), timebase_(timebase) {
  check::square("A", A_);
  const auto n = A_.rows();
  if (B_.rows() != n) throw DimensionError(fmt::format("B must have {} rows (as A), got {}", n, B_.rows()));
  if (C_.cols() != n)
    throw DimensionError(fmt::format("C must have {} columns (as A), got {}", n, C_.cols()));
  check::size("D", D_, C_.rows(), B_.cols());
  check::finite("A", A_);
  check::finite("B", B_);
  check::finite("C", C_);
  check::finite("D", D_);
}

StateSpace ss(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D, double Ts) {
  return StateSpace(A, B, C, D, Timebase(Ts));
}

StateSpace ss(const MatrixRef& D, double Ts) {
  return StateSpace(Matrix(0, 0), Matrix(0, D.cols()), Matrix(D.rows(), 0), D, Timebase(Ts));
}

void require_siso(const StateSpace& sys, const char* what) {
  if (!sys.is_siso()) {
    throw DimensionError(fmt::format(
        "{} needs a single-input single-output model, got {} outputs x {} inputs", what, sys.ny(), sys.nu()));
  }
}

}  // namespace motobalance::lti
