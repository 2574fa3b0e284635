// Infinite-horizon linear-quadratic regulators, continuous (thesis §4.5, eqs. (4.18)-(4.20)) and
// discrete time.
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::design {

/// An LQ state-feedback design: the control law u = -K x.
///
/// - `K`: m x n gain.
/// - `S`: n x n stabilizing solution of the Riccati equation (symmetric positive semidefinite).
/// - `closed_loop_poles`: eig(A - B K), sorted by descending real part, then imaginary part.
/// - `residual`: relative residual of the Riccati equation (see RiccatiResult::residual).
struct LqrResult {
  Matrix K;
  Matrix S;
  CVector closed_loop_poles;
  double residual = 0.0;
};

/// Continuous-time LQR: minimizes J = ∫ x'Qx + u'Ru + 2x'Nu dt subject to x' = Ax + Bu, with
/// K = R^{-1}(B'S + N') (eq. (4.19) for N = 0) and S from care (eq. (4.18)). The MATLAB/Octave
/// `lqr(A, B, Q, R[, N])`.
///
/// Sizes: A n x n, B n x m, Q n x n, R m x m, N n x m (0 when omitted).
/// Throws as care: DimensionError / InvalidArgument for bad sizes, non-finite entries, R not
/// symmetric positive definite, [Q N; N' R] not symmetric positive semidefinite; NoSolution
/// when no stabilizing solution exists ((A, B) not stabilizable, (A, Q) not detectable on the
/// imaginary axis).
LqrResult lqr(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R);
/// lqr with the cross weight N.
LqrResult lqr(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
              const MatrixRef& N);
/// lqr on the A and B of a continuous-time model; throws TimebaseError for a discrete one.
LqrResult lqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R);
/// lqr on a continuous-time model with the cross weight N.
LqrResult lqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R, const MatrixRef& N);

/// Discrete-time LQR: minimizes J = Σ x'Qx + u'Ru + 2x'Nu subject to x[k+1] = Ax[k] + Bu[k],
/// with K = (R + B'SB)^{-1}(B'SA + N') and S from dare. The MATLAB/Octave `dlqr`.
///
/// Sizes and throws as lqr, with the unit circle in place of the imaginary axis.
LqrResult dlqr(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R);
/// dlqr with the cross weight N.
LqrResult dlqr(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
               const MatrixRef& N);
/// dlqr on the A and B of a discrete-time model; throws TimebaseError for a continuous one.
LqrResult dlqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R);
/// dlqr on a discrete-time model with the cross weight N.
LqrResult dlqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R, const MatrixRef& N);

}  // namespace motobalance::design
