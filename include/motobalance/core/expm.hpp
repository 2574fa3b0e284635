// The matrix exponential with balancing.
#pragma once

#include "motobalance/core/types.hpp"

namespace motobalance {

/// e^M for a square M: LAPACK's diagonal balancing (dgebal, scaling only: M_b = D^{-1} M D), then
/// Eigen's scaling-and-squaring Padé exponential (Higham 2005) of M_b, then D e^{M_b} D^{-1}.
/// Balancing keeps the exponential accurate for badly scaled matrices such as an observer-based
/// closed loop with gains of 1e9 (as Octave's expm does). Throws DimensionError unless square.
Matrix expm(const MatrixRef& M);

}  // namespace motobalance
