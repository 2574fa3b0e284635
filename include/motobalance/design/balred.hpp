// Model order reduction by balanced truncation (MATLAB's balred with the Truncate method, and the
// Hankel singular values of hsvd), for continuous models with unstable modes kept as they are.
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::design {

/// What balred found.
/// - `reduced`: the model of the asked order, on the model's timebase: the unstable modes
///   (Re λ ≥ 0) unchanged, the stable part balanced and truncated;
/// - `hankel_sv`: the Hankel singular values of the stable part, descending (√eig(P Q) of its
///   controllability and observability Gramians);
/// - `unstable`: the number of modes kept as they are;
/// - `error_bound`: 2 Σ of the discarded Hankel singular values, the bound on ‖G − G_r‖∞ of
///   balanced truncation (Enns 1984, Glover 1984); the error is also at least the first discarded
///   value.
struct BalredResult {
  lti::StateSpace reduced{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0)};
  Vector hankel_sv;
  Eigen::Index unstable = 0;
  double error_bound = 0;
};

/// Balanced truncation of a continuous model G = (A, B, C, D) to `order` states:
///  1. the ordered real Schur form of A (LAPACK dgees, stable eigenvalues first) and the Sylvester
///     equation T11 X − X T22 + T12 = 0 (dtrsyl) split G into a stable part G_s and an unstable
///     part G_u, G = G_s + G_u;
///  2. the Gramians of G_s, A P + P Aᵀ + B Bᵀ = 0 and Aᵀ Q + Q A + Cᵀ C = 0 (Bartels-Stewart);
///  3. the square-root method (Laub, Heath, Paige and Ward 1987): P = Zc Zcᵀ, Q = Zo Zoᵀ, the SVD
///     Zoᵀ Zc = U Σ Vᵀ, and the projection of G_s on its order − unstable leading balanced states;
///  4. G_r = G_s,r + G_u (D kept).
/// Throws TimebaseError for a discrete model, InvalidArgument unless unstable ≤ order ≤ nx (a model
/// cannot lose an unstable mode) or for non-finite entries, and NoSolution when the kept Hankel
/// singular values include one at rounding level (the stable part has fewer controllable and
/// observable states than asked: ask for fewer).
BalredResult balred(const lti::StateSpace& sys, Eigen::Index order);

}  // namespace motobalance::design
