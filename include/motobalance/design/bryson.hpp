// Bryson's rule for LQR weights (thesis §4.5, eqs. (4.24)-(4.28)).
#pragma once

#include "motobalance/core/types.hpp"

namespace motobalance::design {

/// Diagonal LQR weights from the largest acceptable magnitudes.
///
/// - `Q`: n x n, Q = diag(1 / x_max,i^2).
/// - `R`: m x m, R = diag(1 / u_max,j^2).
struct BrysonWeights {
  Matrix Q;
  Matrix R;
};

/// Bryson's rule (Bryson and Ho, "Applied Optimal Control", 1975; thesis §4.5): each state and
/// input is weighted by the inverse square of its largest acceptable absolute value, so that
/// every term of the cost is 1 at its limit (the thesis's limits: docs/thesis-findings.md).
///
/// Sizes: `max_abs_state` n values, `max_abs_input` m values, each finite and > 0 (n, m >= 1).
/// Throws InvalidArgument otherwise (DimensionError for an empty vector).
BrysonWeights bryson(const Vector& max_abs_state, const Vector& max_abs_input);

}  // namespace motobalance::design
