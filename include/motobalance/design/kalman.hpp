// Steady-state Kalman filters (linear-quadratic estimators), thesis §5.2: the estimator Riccati
// equation (5.9) solved as the dual of the regulator's (Table 5.1).
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::design {

/// A continuous-time steady-state Kalman filter x̂' = A x̂ + B u + L (y - C x̂), eq. (5.11).
///
/// - `L`: n x p gain, L = (P C' + G Nn) Rn^{-1} (eq. (5.10) for Nn = 0).
/// - `P`: n x n steady-state error covariance, the stabilizing solution of
///   A P + P A' - (P C' + G Nn) Rn^{-1} (C P + Nn' G') + G Qn G' = 0 (eq. (5.9)).
/// - `estimator_poles`: eig(A - L C), sorted by descending real part, then imaginary part.
/// - `residual`: relative residual of the Riccati equation (RiccatiResult::residual on the dual).
struct LqeResult {
  Matrix L;
  Matrix P;
  CVector estimator_poles;
  double residual = 0.0;
};

/// Continuous LQE for x' = A x + B u + G w, y = C x + D u + v with E{w w'} = Qn δ, E{v v'} = Rn δ,
/// E{w v'} = Nn δ (MATLAB/Octave `lqe(A, G, C, Qn, Rn[, Nn])`). By duality (Table 5.1) the
/// filter Riccati equation is care(A', C', G Qn G', Rn, G Nn) and L = K'; for G = I this is the
/// thesis's `lqr(A', C', Qn, Rn)'`.
///
/// Sizes: A n x n, G n x q, C p x n, Qn q x q, Rn p x p, Nn q x p (0 when omitted).
/// Throws DimensionError for sizes that do not fit, InvalidArgument for non-finite entries, Qn not
/// symmetric positive semidefinite, Rn not symmetric positive definite or [Qn Nn; Nn' Rn] not
/// positive semidefinite, NoSolution when no stabilizing solution exists ((A, C) not detectable,
/// (A, G Qn G') with an uncontrollable mode on the imaginary axis).
LqeResult lqe(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
              const MatrixRef& Rn);
/// lqe with the noise cross-covariance Nn (q x p).
LqeResult lqe(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
              const MatrixRef& Rn, const MatrixRef& Nn);

/// A discrete-time steady-state Kalman filter for x[k+1] = A x + B u + G w, y = C x + D u + v.
///
/// - `L`: n x p predictor gain, x̂[k+1|k] = A x̂[k|k-1] + B u + L (y - C x̂[k|k-1]);
///   L = (A P C' + G Nn)(C P C' + Rn)^{-1}.
/// - `M`: n x p measurement-update (innovation) gain, x̂[k|k] = x̂[k|k-1] + M (y - C x̂[k|k-1]);
///   M = P C' (C P C' + Rn)^{-1} (MATLAB's dlqe M; L = A M when Nn = 0).
/// - `P`: a priori (prediction) error covariance, the stabilizing solution of
///   dare(A', C', G Qn G', Rn, G Nn).
/// - `Z`: a posteriori error covariance P - M C P.
/// - `estimator_poles`: eig(A - L C) (equal to eig(A - A M C) when Nn = 0).
/// - `residual`: relative residual of the Riccati equation.
struct DlqeResult {
  Matrix L;
  Matrix M;
  Matrix P;
  Matrix Z;
  CVector estimator_poles;
  double residual = 0.0;
};

/// Discrete LQE (MATLAB/Octave `dlqe(A, G, C, Qn, Rn[, Nn])`, plus the predictor gain). Sizes
/// and throws as lqe, with the unit circle in place of the imaginary axis.
DlqeResult dlqe(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
                const MatrixRef& Rn);
/// dlqe with the noise cross-covariance Nn (q x p).
DlqeResult dlqe(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
                const MatrixRef& Rn, const MatrixRef& Nn);

/// A steady-state Kalman filter for a model, with the process noise entering every state
/// (G = I, as in thesis eq. (5.1)), on the model's timebase.
///
/// - `L`, `P`, `estimator_poles`, `residual`: as LqeResult (continuous) or DlqeResult (discrete).
/// - `M`: the measurement-update gain (discrete); empty (n x 0) in continuous time.
/// - `estimator`: the filter as a model with inputs [u; y] and outputs [ŷ; x̂]:
///   x̂' = (A - LC) x̂ + [B - LD, L] [u; y], ŷ = C x̂ + D u (prediction form in discrete time).
struct KalmanResult {
  Matrix L;
  Matrix M;
  Matrix P;
  CVector estimator_poles;
  double residual = 0.0;
  lti::StateSpace estimator;
};

/// Kalman filter of `sys` (MATLAB `kalman(sys, Qn, Rn)` with the noise on every state): lqe or
/// dlqe with G = I. Sizes: Qn n x n, Rn p x p, Nn n x p. Throws as lqe / dlqe.
KalmanResult kalman(const lti::StateSpace& sys, const MatrixRef& Qn, const MatrixRef& Rn);
/// kalman with the noise cross-covariance Nn (n x p).
KalmanResult kalman(const lti::StateSpace& sys, const MatrixRef& Qn, const MatrixRef& Rn,
                    const MatrixRef& Nn);

}  // namespace motobalance::design
