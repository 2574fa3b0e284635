// Linear-quadratic-Gaussian regulators (thesis §5.3): an LQR state feedback on the estimate of a
// steady-state Kalman filter, and the closed loop of eq. (5.16).
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::design {

/// An LQG design for x' = A x + B u + w, y = C x + D u + v (or the discrete analogue).
///
/// - `K`: m x n regulator gain (lqr / dlqr with Q, R); `S` its Riccati solution.
/// - `L`: n x p predictor gain of the Kalman filter (lqe / dlqe with G = I, Qn, Rn); `P` its
///   error covariance.
/// - `regulator`: the compensator from y to -u, compensator(sys, K, L) (eq. (4.40)), to be closed
///   with negative feedback.
/// - `closed_loop`: eq. (5.16), states [x; e] (e = x - x̂), inputs [w; v] (n + p), outputs the
///   2n states:  A_cl = [A - BK, BK; 0, A - LC], B_cl = [I, 0; I, -L], C_cl = I, D_cl = 0
///   (the model of thesis appendix .6: docs/thesis-findings.md); its initial response from
///   [x(0); e(0)] is eq. (5.19).
/// - `closed_loop_poles`: eig(A_cl) = eig(A - BK) ∪ eig(A - LC) (computed block by block),
///   sorted by descending real part, then imaginary part.
struct LqgResult {
  Matrix K;
  Matrix S;
  Matrix L;
  Matrix P;
  lti::StateSpace regulator;
  lti::StateSpace closed_loop;
  CVector closed_loop_poles;
};

/// LQG regulator of `sys` on its timebase: K from lqr(sys, Q, R) (continuous) or dlqr
/// (discrete), L from kalman(sys, Qn, Rn) (process noise on every state).
///
/// Sizes: Q n x n, R m x m, Qn n x n, Rn p x p. Throws as lqr / dlqr and lqe / dlqe.
LqgResult lqg(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R, const MatrixRef& Qn,
              const MatrixRef& Rn);

/// The closed loop (5.16) for given gains K (m x n) and L (n x p), as LqgResult::closed_loop.
/// Throws DimensionError for gains of the wrong size.
lti::StateSpace lqg_closed_loop(const lti::StateSpace& sys, const MatrixRef& K, const MatrixRef& L);

}  // namespace motobalance::design
