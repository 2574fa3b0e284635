// Observer-based compensators and their closed loops, built in closed form so that the
// block-triangular structure (and so the separation of the poles) is exact.
#include "motobalance/design/compensator.hpp"

#include <fmt/format.h>

#include "detail.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"

namespace motobalance::design {
namespace {

void check_gains(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& L) {
  check::size("K", K, plant.nu(), plant.nx());
  check::size("L", L, plant.nx(), plant.ny());
  check::finite("K", K);
  check::finite("L", L);
}

// (I - M D K)^{-1}, the algebraic loop of the current estimate with a feedthrough plant.
Matrix current_loop_inverse(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& M) {
  const Eigen::Index n = plant.nx();
  const Matrix W = Matrix::Identity(n, n) - M * plant.D() * K;
  const Eigen::FullPivLU<Matrix> lu(W);
  if (!lu.isInvertible()) {
    throw NoSolution("compensator: I - M D K is singular, the current estimate has no solution");
  }
  return lu.inverse();
}

}  // namespace

lti::StateSpace compensator(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& L,
                            EstimatorForm form) {
  check_gains(plant, K, L);
  const Matrix& A = plant.A();
  const Matrix& B = plant.B();
  const Matrix& C = plant.C();
  const Matrix& D = plant.D();
  if (form == EstimatorForm::kPredictor) {
    return lti::StateSpace(A - B * K - L * (C - D * K), L, K, Matrix::Zero(plant.nu(), plant.ny()),
                           plant.timebase());
  }
  lti::require_discrete(plant.timebase(), "compensator (current estimator form)");
  const Eigen::Index n = plant.nx();
  const Matrix T = current_loop_inverse(plant, K, L);
  const Matrix ImMC = Matrix::Identity(n, n) - L * C;
  const Matrix Abk = A - B * K;
  return lti::StateSpace(Abk * T * ImMC, Abk * T * L, K * T * ImMC, K * T * L, plant.timebase());
}

lti::StateSpace compensator(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& K,
                            const MatrixRef& L) {
  const lti::StateSpace plant(A, B, C, Matrix::Zero(C.rows(), B.cols()));
  return compensator(plant, K, L, EstimatorForm::kPredictor);
}

CompensatorLoop compensator_closed_loop(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& L,
                                        EstimatorForm form, LoopCoordinates coordinates) {
  check_gains(plant, K, L);
  const Eigen::Index n = plant.nx(), m = plant.nu();
  const Matrix& A = plant.A();
  const Matrix& B = plant.B();
  const Matrix& C = plant.C();
  const Matrix& D = plant.D();
  const Matrix I = Matrix::Identity(n, n);
  Matrix Acl = Matrix::Zero(2 * n, 2 * n), Bcl(2 * n, m);
  Acl.topLeftCorner(n, n) = A - B * K;
  if (form == EstimatorForm::kPredictor) {
    Acl.topRightCorner(n, n) = B * K;
    Acl.bottomRightCorner(n, n) = A - L * C;
    Bcl << B, B - L * D;
  } else {
    lti::require_discrete(plant.timebase(), "compensator_closed_loop (current estimator form)");
    // With y = C x + D u the terms in u cancel from the innovation y - C x̄ - D u_c = C e + D r,
    // so the loop is explicit even when the stand-alone compensator has an algebraic loop.
    const Matrix ImMC = I - L * C;
    Acl.topRightCorner(n, n) = B * K * ImMC;
    Acl.bottomRightCorner(n, n) = A * ImMC;
    Bcl << B * (Matrix::Identity(m, m) - K * L * D), B - A * L * D;
  }
  CVector poles(2 * n);
  poles << detail::eigenvalues(Acl.topLeftCorner(n, n)), detail::eigenvalues(Acl.bottomRightCorner(n, n));
  poles = analysis::sort_desc_real(poles);
  if (coordinates == LoopCoordinates::kStateEstimate) {
    // [x; x_c] = T [x; e] with T = [I 0; I -I] = T^{-1}.
    Matrix T = Matrix::Zero(2 * n, 2 * n);
    T.topLeftCorner(n, n) = I;
    T.bottomLeftCorner(n, n) = I;
    T.bottomRightCorner(n, n) = -I;
    Acl = T * Acl * T;
    Bcl = T * Bcl;
  }
  return CompensatorLoop{
      lti::StateSpace(Acl, Bcl, Matrix::Identity(2 * n, 2 * n), Matrix::Zero(2 * n, m), plant.timebase()),
      std::move(poles)};
}

}  // namespace motobalance::design
