// Eigenvalues of a general real matrix through LAPACK (dgeev, with balancing).
#pragma once

#include "motobalance/core/types.hpp"

namespace motobalance {

/// The eigenvalues of the square matrix M, in LAPACK's order (conjugate pairs adjacent, positive
/// imaginary part first). dgeev balances M (permutation and diagonal scaling, dgebal 'B') before
/// the QR algorithm, which keeps the eigenvalues of badly scaled matrices (closed loops with
/// gains of 1e9 next to entries of order 1) accurate where an unbalanced QR loses digits.
/// Throws DimensionError unless M is square, InvalidArgument for non-finite entries, NoSolution
/// when the QR algorithm does not converge.
CVector eigenvalues(const MatrixRef& M);

}  // namespace motobalance
