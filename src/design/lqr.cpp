// LQR and discrete LQR as thin layers over the Riccati solvers.
#include "motobalance/design/lqr.hpp"

#include "motobalance/design/riccati.hpp"

namespace motobalance::design {
namespace {

LqrResult from_riccati(RiccatiResult r) {
  return LqrResult{std::move(r.K), std::move(r.S), std::move(r.closed_loop_poles), r.residual};
}

Matrix no_cross(const MatrixRef& B) { return Matrix::Zero(B.rows(), B.cols()); }

}  // namespace

LqrResult lqr(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R) {
  return from_riccati(care(A, B, Q, R, no_cross(B)));
}
LqrResult lqr(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
              const MatrixRef& N) {
  return from_riccati(care(A, B, Q, R, N));
}
LqrResult lqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R) {
  lti::require_continuous(sys.timebase(), "lqr");
  return lqr(sys.A(), sys.B(), Q, R);
}
LqrResult lqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R, const MatrixRef& N) {
  lti::require_continuous(sys.timebase(), "lqr");
  return lqr(sys.A(), sys.B(), Q, R, N);
}

LqrResult dlqr(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R) {
  return from_riccati(dare(A, B, Q, R, no_cross(B)));
}
LqrResult dlqr(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
               const MatrixRef& N) {
  return from_riccati(dare(A, B, Q, R, N));
}
LqrResult dlqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R) {
  lti::require_discrete(sys.timebase(), "dlqr");
  return dlqr(sys.A(), sys.B(), Q, R);
}
LqrResult dlqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R, const MatrixRef& N) {
  lti::require_discrete(sys.timebase(), "dlqr");
  return dlqr(sys.A(), sys.B(), Q, R, N);
}

}  // namespace motobalance::design
