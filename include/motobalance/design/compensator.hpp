// Observer-based output-feedback compensators (thesis §4.7, eq. (4.40), appendix .5) and the closed
// loop they form with the plant, every pole of the interconnection kept.
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::design {

/// Which estimate the control law u = -K x̂ uses in discrete time. In the equations u is the
/// compensator's own output -K x̂: an input r added at the plant input is unknown to it.
enum class EstimatorForm {
  /// x̂[k+1] = A x̂[k] + B u[k] + L (y[k] - C x̂[k] - D u[k]); in continuous time the only form.
  kPredictor,
  /// Franklin-Powell current estimate: x̄[k] = A x̂[k-1] + B u[k-1] (prediction, the compensator
  /// state) and x̂[k] = x̄[k] + M (y[k] - C x̄[k] - D u[k]) (measurement update); gain M from
  /// current_observer_gain. Discrete time only.
  kCurrent,
};

/// State order of the closed loop.
enum class LoopCoordinates {
  /// [x; e] with e = x - x̂ (predictor) or e = x - x̄ (current): block upper triangular,
  /// the form of thesis eqs. (4.39) and (5.16).
  kStateError,
  /// [x; x_c] with x_c the compensator state (x̂ for the predictor, x̄ for the current form).
  kStateEstimate,
};

/// The observer-based compensator from y to -u: x_c' = A_c x_c + B_c y, and
/// u = -(C_c x_c + D_c y), to be closed with negative feedback, lti::feedback(plant, compensator),
/// as MATLAB's feedback(G, tf(ss(Ac, Bc, Cc, D))) (thesis appendix .5).
///
/// Predictor form, eq. (4.40) (with the plant's D included): A_c = A - BK - L(C - DK), B_c = L,
/// C_c = K, D_c = 0, on the plant's timebase (continuous or discrete).
/// Current form (discrete only; L is the measurement-update gain M): with
/// T = (I - M D K)^{-1}, A_c = (A - BK) T (I - MC), B_c = (A - BK) T M, C_c = K T (I - MC),
/// D_c = K T M.
///
/// Sizes: K m x n, L n x p. Throws DimensionError for other sizes, TimebaseError for the current
/// form on a continuous plant, NoSolution when I - M D K is singular.
lti::StateSpace compensator(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& L,
                            EstimatorForm form = EstimatorForm::kPredictor);

/// The continuous compensator of eq. (4.40) from raw matrices (D = 0): ss(A - BK - LC, L, K, 0).
lti::StateSpace compensator(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& K,
                            const MatrixRef& L);

/// A closed loop with its poles.
///
/// - `system`: the closed-loop model.
/// - `poles`: its 2n poles, eig(A - BK) ∪ eig(A - LC) (resp. eig(A - MCA)), computed block by
///   block (balanced QR on each diagonal block; exact for the block-triangular [x; e] form), so
///   that they stay accurate when the observer gain is large (|L| ~ 1e9 next to entries of 1);
///   sorted by descending real part, then imaginary part.
struct CompensatorLoop {
  lti::StateSpace system;
  CVector poles;
};

/// The closed loop of the plant and its observer-based compensator, driven by an input r added at
/// the plant input (u = r - K x̂, the input of an impulse response taken at the plant input), with all 2n
/// states as outputs (C = I, D = 0), on the plant's timebase. No pole is cancelled.
///
/// In [x; e] coordinates:
///   predictor: x' = (A - BK) x + BK e + B r,            e' = (A - LC) e + (B - LD) r;
///   current:   x+ = (A - BK) x + BK(I - MC) e + B(I - KMD) r,  e+ = A(I - MC) e + (B - AMD) r,
/// so the poles are eig(A - BK) ∪ eig(A - LC) (resp. eig(A - MCA)), eq. (4.39). In
/// [x; x_c] coordinates the same system is transformed by the involution [I 0; I -I].
///
/// Throws as compensator.
CompensatorLoop compensator_closed_loop(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& L,
                                        EstimatorForm form = EstimatorForm::kPredictor,
                                        LoopCoordinates coordinates = LoopCoordinates::kStateError);

}  // namespace motobalance::design
