// Helpers shared by the design sources (not part of the public API).
#pragma once

#include <string_view>

#include "motobalance/core/types.hpp"
#include "motobalance/design/riccati.hpp"

namespace motobalance::design::detail {

/// eig(M) by LAPACK dgeev (balanced), sorted by descending real part, then descending imaginary part.
CVector eigenvalues(const MatrixRef& M);

/// The diagonal D of LAPACK's scaling-only balance (dgebal 'S'): D^{-1} M D has rows and
/// columns of comparable norms. Powers of 2, so scaling by D is exact.
Vector balancing_scale(const MatrixRef& M);

/// (M + M') / 2.
Matrix symmetrize(const MatrixRef& M);

/// Solves the continuous Lyapunov equation F' X + X F = C (F n x n, C n x n) by Bartels-Stewart:
/// real Schur form of F (Eigen) and the quasi-triangular Sylvester solver dtrsyl (LAPACK).
/// Throws NoSolution when F and -F share an eigenvalue (dtrsyl reports a perturbed problem).
Matrix lyapunov_continuous(const MatrixRef& F, const MatrixRef& C);

/// Validates the common inputs of the Riccati solvers: A n x n, B n x m, Q n x n, R m x m,
/// N n x m, all finite; R symmetric positive definite; Q symmetric and [Q N; N' R] positive
/// semidefinite. `q_name`, `r_name`, `n_name` name the weights in messages.
void check_riccati_data(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                        const MatrixRef& N, std::string_view q_name = "Q", std::string_view r_name = "R",
                        std::string_view n_name = "N");

/// The stabilizing solution of the continuous Riccati equation of `care` (A'S + SA − (SB + N) R⁻¹
/// (B'S + N') + Q = 0, A − BK stable) for a symmetric, nonsingular but possibly indefinite R and a
/// Q and N of any sign (the H-infinity equations), from the extended Hamiltonian pencil (ordered QZ)
/// and Newton refinement. No definiteness of S is required (the caller checks what it needs).
/// Sizes are the caller's to check. Throws NoSolution as care, `what` naming the equation.
RiccatiResult care_indefinite(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                              const MatrixRef& N, std::string_view what);

/// Greedy matching of `achieved` to `desired` (each achieved value used once, desired values
/// taken in order): the largest |d - a| / |d| (absolute distance where d = 0).
double max_matched_relative_error(const CVector& desired, const CVector& achieved);

}  // namespace motobalance::design::detail
