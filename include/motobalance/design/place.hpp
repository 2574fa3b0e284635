// Pole placement by state feedback (thesis §4.4): a gain K with eig(A - BK) at chosen locations,
// computed by the robust eigenvector method of Kautsky, Nichols and Van Dooren.
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::design {

/// A pole-placement design: the control law u = -K x.
///
/// - `K`: m x n gain.
/// - `achieved_poles`: eig(A - BK), sorted by descending real part, then imaginary part.
/// - `max_relative_error`: the largest, over the desired poles p (in the order given), of
///   |p - a| / |p| where a is the achieved pole matched to p (greedy nearest matching, each
///   achieved pole used once; the absolute distance for p = 0).
struct PlaceResult {
  Matrix K;
  CVector achieved_poles;
  double max_relative_error = 0.0;
};

/// State feedback K (m x n) with eig(A - BK) = `poles` (MATLAB/Octave `place(A, B, poles)`),
/// for continuous or discrete time alike (the algebra is the same).
///
/// Sizes: A n x n, B n x m, `poles` n values, closed under complex conjugation (a pair is
/// matched within 1e-10 relative distance and placed as an exact conjugate pair). A pole may be
/// repeated up to rank(B) times (values within 1e-8 relative distance count as repeated).
///
/// Algorithm (Kautsky, Nichols, Van Dooren, "Robust pole assignment in linear state feedback",
/// Int. J. Control 41(5), 1985): with B = [U0 U1][Z; 0] (QR), the closed-loop eigenvector of a
/// pole p must lie in S_p = null(U1'(A - pI)), an m-dimensional space (orthonormal basis from an
/// SVD). Eigenvectors are chosen in these spaces so that the eigenvector matrix X is as well
/// conditioned as possible ("method 0": sweeps that turn each column towards the normal of the
/// others; a conjugate pair is updated together, as its real and imaginary parts), and then
/// K = Z^{-1} U0' (A - X Λ X^{-1}) with Λ real block diagonal. For m = 1 each S_p is a line, so
/// X and the (unique) gain follow without iteration and without characteristic-polynomial
/// coefficients. A rank-deficient B is reduced to its range first (B = U_r Σ_r V_r', K = V_r K_r).
/// The placement is then repeated in the state coordinates that balance the closed loop just
/// found (dgebal scaling, powers of two), and the result with the smaller max_relative_error is
/// returned. No iteration stops on reaching a tolerance: at most 50 sweeps, or until the
/// condition number of X changes by less than 1e-6 relative; max_relative_error reports what was
/// achieved, which for large or ill-conditioned problems can be far from rounding level.
///
/// Throws DimensionError for sizes that do not fit or a number of poles other than n,
/// InvalidArgument for non-finite entries or poles and a set not closed under conjugation,
/// NoSolution for an uncontrollable pair (analysis::is_controllable), for a pole repeated
/// more than rank(B) times, and when the computed gain is not finite (the eigenvectors of the
/// requested poles numerically dependent).
PlaceResult place(const MatrixRef& A, const MatrixRef& B, const CVector& poles);
/// place with real poles.
PlaceResult place(const MatrixRef& A, const MatrixRef& B, const Vector& poles);
/// place on the A and B of a model of either timebase (s-plane or z-plane poles accordingly).
PlaceResult place(const lti::StateSpace& sys, const CVector& poles);

}  // namespace motobalance::design
