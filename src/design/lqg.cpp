// LQG: separation of an LQR and a Kalman filter, and the augmented closed loop of eq. (5.16).
#include "motobalance/design/lqg.hpp"

#include "detail.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/design/compensator.hpp"
#include "motobalance/design/kalman.hpp"
#include "motobalance/design/lqr.hpp"

namespace motobalance::design {

lti::StateSpace lqg_closed_loop(const lti::StateSpace& sys, const MatrixRef& K, const MatrixRef& L) {
  const Eigen::Index n = sys.nx(), m = sys.nu(), p = sys.ny();
  check::size("K", K, m, n);
  check::size("L", L, n, p);
  check::finite("K", K);
  check::finite("L", L);
  const Matrix& A = sys.A();
  const Matrix& B = sys.B();
  const Matrix I = Matrix::Identity(n, n);
  Matrix Acl = Matrix::Zero(2 * n, 2 * n);
  Acl.topLeftCorner(n, n) = A - B * K;
  Acl.topRightCorner(n, n) = B * K;
  Acl.bottomRightCorner(n, n) = A - L * sys.C();
  Matrix Bcl = Matrix::Zero(2 * n, n + p);
  Bcl.topLeftCorner(n, n) = I;
  Bcl.bottomLeftCorner(n, n) = I;
  Bcl.bottomRightCorner(n, p) = -L;
  return lti::StateSpace(Acl, Bcl, Matrix::Identity(2 * n, 2 * n), Matrix::Zero(2 * n, n + p),
                         sys.timebase());
}

LqgResult lqg(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R, const MatrixRef& Qn,
              const MatrixRef& Rn) {
  LqrResult reg = sys.is_discrete() ? dlqr(sys, Q, R) : lqr(sys, Q, R);
  KalmanResult est = kalman(sys, Qn, Rn);
  lti::StateSpace regulator = compensator(sys, reg.K, est.L, EstimatorForm::kPredictor);
  lti::StateSpace loop = lqg_closed_loop(sys, reg.K, est.L);
  // Block by block: exact for the block-triangular (5.16), accurate for large gains.
  const Eigen::Index n = sys.nx();
  CVector poles(2 * n);
  poles << detail::eigenvalues(loop.A().topLeftCorner(n, n)),
      detail::eigenvalues(loop.A().bottomRightCorner(n, n));
  poles = analysis::sort_desc_real(poles);
  return LqgResult{std::move(reg.K),     std::move(reg.S), std::move(est.L), std::move(est.P),
                   std::move(regulator), std::move(loop),  std::move(poles)};
}

}  // namespace motobalance::design
