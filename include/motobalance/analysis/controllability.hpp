// Controllability and observability matrices and their numerical rank (thesis §4.2).
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::analysis {

/// [B, AB, ..., A^{n-1} B], eq. (4.1). A n x n, B n x m.
Matrix ctrb(const MatrixRef& A, const MatrixRef& B);
/// [C; CA; ...; C A^{n-1}], eq. (4.3) (the transpose of the thesis's column form). C p x n.
Matrix obsv(const MatrixRef& A, const MatrixRef& C);
Matrix ctrb(const lti::StateSpace& sys);
Matrix obsv(const lti::StateSpace& sys);

/// Numerical rank: the number of singular values (LAPACK dgesdd) above `tol`. The default
/// tolerance (tol < 0) is MATLAB's: max(rows, cols) * eps * sigma_max. For a Krylov matrix such as
/// ctrb or obsv of a large model this is the rank of that matrix in floating point, not the
/// dimension of the controllable subspace: its columns A^k B align with the dominant
/// eigenvectors, its singular values decay geometrically, and a generic (controllable) model of
/// 50 or more states typically gets a rank well below n. Throws InvalidArgument for non-finite
/// entries (the Krylov matrix of a large unstable model can overflow), NoSolution when the SVD
/// does not converge.
Eigen::Index rank(const MatrixRef& M, double tol = -1.0);

/// The dimension of the controllable subspace of (A, B), by the staircase reduction: orthogonal
/// similarity transformations bring (A, B) to block upper Hessenberg form, each step finding the
/// rank of the block that drives the states not yet reached (column-pivoted QR; a diagonal entry of
/// R counts when above n^2 eps ||B||_F in the first step, whose block is B, and n^2 eps ||A||_F in the
/// later ones, whose blocks are parts of A: so scaling B or A by a positive number leaves the answer
/// as it is; scaling single states does not, as for any numerical rank). It never forms A^k B, so it
/// neither overflows nor suffers the
/// Krylov matrix's decay of singular values (see rank). P. Van Dooren, "The generalized eigenstructure
/// problem in linear system theory", IEEE Trans. Automat. Control 26 (1981) 111-129; A. Varga,
/// "Computation of irreducible generalized state-space realizations", Kybernetika 26 (1990).
/// Throws DimensionError for mismatched sizes, InvalidArgument for non-finite entries.
Eigen::Index controllable_dimension(const MatrixRef& A, const MatrixRef& B);

/// controllable_dimension(A, B) == n.
bool is_controllable(const MatrixRef& A, const MatrixRef& B);
/// Dual of is_controllable.
bool is_observable(const MatrixRef& A, const MatrixRef& C);

}  // namespace motobalance::analysis
