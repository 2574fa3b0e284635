// Invariant zeros and the structure at infinity of a state-space system, from the system pencil
// (used by the conversions ss -> tf/zpk, analysis::zero and the root locus).
#pragma once

#include "motobalance/core/types.hpp"

namespace motobalance::lti {

/// Relative degree r of a SISO model (D != 0 gives 0) and its high-frequency gain, the first
/// non-zero Markov parameter C A^{r-1} B (or D). Computed by the same orthogonal reduction of the
/// system pencil as invariant_zeros (so that the number of finite zeros is exactly n - r): each
/// step compresses C onto one state with a Householder reflector, and a Markov parameter is
/// negligible when it is below the rank tolerance of the pencil, eps * (n + 1) * ||[A B; C D]||_F
/// after the states are scaled by LAPACK's dgebal (a perturbation of the pencil of the size of its
/// rounding errors), independent of ||A||^r.
/// The gain is the product of the compressed ||C|| of each step and the final D, never a power
/// of A. A zero transfer function gives r = -1 and gain 0.
/// Throws DimensionError unless A is n x n, B n x 1, C 1 x n and D 1 x 1.
struct MarkovLead {
  Eigen::Index relative_degree;
  double gain;
};
MarkovLead markov_lead(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D);

/// Invariant zeros of a system with any number of outputs p and inputs m: the finite values of s
/// at which the system pencil [A - s I, B; C, D] ((n + p) x (n + m)) loses rank below its normal
/// rank. Algorithm of Emami-Naeini & Van Dooren, "Computation of zeros of linear multivariable
/// systems", Automatica 18(4), 1982: the pencil is reduced by orthogonal transformations (SVD of
/// D, QR with column pivoting of the rows of C that D does not reach) to one with the same finite
/// zeros and an invertible D, applied once to the system and once to its dual; the last
/// reduction's [C D] is compressed by a QR factorization and the zeros are the generalized
/// eigenvalues of the remaining regular pencil, by LAPACK's QZ (dggev). The states are first
/// scaled by LAPACK's diagonal balancing of A (dgebal 'S': T^{-1} A T, T^{-1} B, C T); rank
/// decisions use the tolerance eps * max(n + p, n + m) * ||[A B; C D]||_F of the scaled system.
/// The zeros include the decoupling zeros
/// of uncontrollable or unobservable modes that the pencil keeps (as MATLAB's and Octave's
/// tzero); a generic non-square system has none. Returned unsorted, conjugate pairs exact.
/// Throws DimensionError when the sizes do not fit, NoSolution when the QZ iteration fails.
CVector invariant_zeros(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D);

}  // namespace motobalance::lti
