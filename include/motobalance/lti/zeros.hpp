// Transmission zeros from the Rosenbrock system pencil (used by conversions and analysis::zero).
#pragma once

#include "motobalance/core/types.hpp"

namespace motobalance::lti {

/// Relative degree r of a SISO model (D != 0 gives 0) and its high-frequency gain, the first
/// Markov parameter C A^{r-1} B (or D) that is not negligible (relative tolerance 1e-12 of
/// ||C|| ||A||^{r-1} ||B||). A zero transfer function gives r = -1 and gain 0.
struct MarkovLead {
  Eigen::Index relative_degree;
  double gain;
};
MarkovLead markov_lead(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D);

/// Finite generalized eigenvalues of the pencil ([A B; C D], [I 0; 0 0]) of a square system, by
/// Eigen's real QZ. For SISO the count n - r is known and the n - r eigenvalues farthest from
/// infinity are kept; for MIMO an eigenvalue is finite when |beta| > 1e-10 |alpha| (chordal test).
CVector rosenbrock_zeros(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D);

}  // namespace motobalance::lti
