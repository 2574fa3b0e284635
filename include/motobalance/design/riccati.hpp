// Algebraic Riccati equations of infinite-horizon LQ control and steady-state Kalman filtering
// (thesis eqs. (4.18), (5.9)), solved through the stable invariant / deflating subspace.
#pragma once

#include "motobalance/core/types.hpp"

namespace motobalance::design {

/// Solution of an algebraic Riccati equation.
///
/// - `S`: the stabilizing solution, n x n, symmetric (returned as (S + S') / 2).
/// - `K`: the gain it defines, m x n: R^{-1}(B'S + N') (care) or (R + B'SB)^{-1}(B'SA + N') (dare).
/// - `closed_loop_poles`: eig(A - B K), n values sorted by descending real part (then imaginary).
/// - `residual`: ||Res||_F / (2 ||A'S||_F + ||G||_F + ||Q||_F) (care) or
///   ||Res||_F / (||A'SA||_F + ||S||_F + ||G||_F + ||Q||_F) (dare), where Res is the left-hand
///   side of the equation evaluated at S and G its quadratic term. About 1e-16 for a solution
///   exact to rounding; a relative measure comparable across scalings of Q and R.
struct RiccatiResult {
  Matrix S;
  Matrix K;
  CVector closed_loop_poles;
  double residual = 0.0;
};

/// Continuous algebraic Riccati equation
///   A'S + SA - (SB + N) R^{-1} (B'S + N') + Q = 0,
/// stabilizing solution (every eigenvalue of A - BK in the open left half-plane).
///
/// Sizes: A n x n, B n x m, Q n x n, R m x m, N n x m (the cross weight; the overload without N
/// takes N = 0). Requirements: R symmetric positive definite, [Q N; N' R] symmetric positive
/// semidefinite, every entry finite.
///
/// Algorithm: the data are scaled exactly (powers of two) in the inputs (R to a unit diagonal),
/// in the states by the symplectic part diag(E, E^{-1}) of LAPACK's balance (dgebal) of the
/// Hamiltonian H = [A - B R^{-1} N', -B R^{-1} B'; -(Q - N R^{-1} N'), -(A - B R^{-1} N')'], and by
/// a scalar that gives its quadratic and constant blocks equal norms. H is reduced to real Schur
/// form (dgees), its n leftmost eigenvalues are moved first (dtrsen), and S = U21 U11^{-1} from
/// the first n Schur vectors (Laub, "A Schur method for solving algebraic Riccati equations",
/// IEEE TAC 24(6), 1979). When that candidate is refused (below), the stable deflating subspace
/// of the compressed extended pencil [A 0 B; -Q -A' -N; N' B' R] - s [I 0 0; 0 I 0; 0 0 0]
/// (Van Dooren 1981; ordered QZ, dgges; states scaled by dggbal, inputs not scaled) is tried:
/// it never inverts R and keeps the small eigenvalues that B R^{-1} B' rounds away in H when R
/// is tiny next to Q (cheap control, closed-loop poles many decades apart; the relative residual
/// is then limited by the equation's conditioning, not eps; an example with numbers is in
/// docs/thesis-findings.md). Either
/// candidate is then refined by Newton steps (Kleinman 1968; each step
/// a Lyapunov equation solved by Bartels-Stewart with dtrsyl) as long as they halve the residual.
///
/// Acceptance does not threshold the eigenvalues: an eigenvalue 1e-13 from the axis is fine when
/// the answer checks out. The candidate is refused (NoSolution) when U11 is singular to working
/// precision (reciprocal condition number <= eps: (A, B) not stabilizable), when the computed
/// closed loop has a pole with Re >= 0, when S is not positive semidefinite (relative tolerance
/// 1e-10), or when the relative residual after refinement exceeds 1e-8: these are what an
/// uncontrollable or unobservable mode on the imaginary axis produces. Every such message names
/// the Hamiltonian eigenvalue closest to the axis, its |Re| and |Re| / |s|.
///
/// Throws DimensionError for sizes that do not fit, InvalidArgument for non-finite entries, an
/// R that is not symmetric positive definite or weights that are not symmetric positive
/// semidefinite, and NoSolution when no stabilizing solution exists (above).
RiccatiResult care(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R);
/// care with the cross weight N (n x m).
RiccatiResult care(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                   const MatrixRef& N);

/// Discrete algebraic Riccati equation
///   A'SA - S - (A'SB + N)(R + B'SB)^{-1}(B'SA + N') + Q = 0,
/// stabilizing solution (every eigenvalue of A - BK strictly inside the unit circle).
///
/// Sizes and requirements as for care (R symmetric positive definite, [Q N; N' R] symmetric
/// positive semidefinite). A may be singular: nothing is inverted but R inside an orthogonal
/// compression.
///
/// Algorithm: the extended symplectic pencil
///   [A 0 B; -Q I -N; N' 0 R] - z [I 0 0; 0 A' 0; 0 -B' 0]
/// of size 2n + m is compressed to 2n x 2n by an orthogonal transformation that annihilates
/// its last m columns (Van Dooren, "A generalized eigenvalue approach for solving Riccati
/// equations", SIAM J. Sci. Stat. Comput. 2(2), 1981). The data are scaled exactly as for care,
/// the state scaling taken from the symplectic part of LAPACK's balance of the pencil (dggbal).
/// The pencil is reduced by QZ with the eigenvalues inside the unit circle ordered first (dgges
/// with a selection function; exactly n of them are required), S = Z21 Z11^{-1} from the first n
/// right Schur vectors, and the solution is refined by Newton steps (Hewer 1971; each Stein
/// equation mapped to a Lyapunov equation by the Cayley transform) as long as they halve the
/// residual.
///
/// Throws as care (no eigenvalue threshold; the same checks of the basis, the closed loop, the
/// semidefiniteness and the residual), with the unit circle in place of the imaginary axis; the
/// messages name the pencil eigenvalue closest to the circle and ||z| - 1|.
RiccatiResult dare(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R);
/// dare with the cross weight N (n x m).
RiccatiResult dare(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                   const MatrixRef& N);

/// The relative residual of a candidate solution S of the continuous equation (the measure of
/// RiccatiResult::residual). Sizes as for care; no checks beyond sizes.
double care_residual(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                     const MatrixRef& N, const MatrixRef& S);
/// The relative residual of a candidate solution S of the discrete equation.
double dare_residual(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                     const MatrixRef& N, const MatrixRef& S);

}  // namespace motobalance::design
