// Real polynomials as coefficient vectors, highest power first (MATLAB's convention).
#pragma once

#include "motobalance/core/types.hpp"

namespace motobalance::lti {

/// Coefficients, highest power first: [1, 2, 3] is s^2 + 2 s + 3.
using Polynomial = Eigen::VectorXd;

/// Drops leading coefficients that are exactly zero (keeps at least one coefficient).
Polynomial poly_trim(const Polynomial& p);
/// The real monic polynomial with the given roots (complex roots must come in conjugate pairs,
/// the imaginary residue of the product is discarded). Empty roots give [1].
Polynomial poly_from_roots(const CVector& roots);
/// p * q.
Polynomial poly_mul(const Polynomial& p, const Polynomial& q);
/// p + q (aligned at the constant term).
Polynomial poly_add(const Polynomial& p, const Polynomial& q);
/// p(x) for complex x (Horner).
Complex poly_eval(const Polynomial& p, Complex x);
/// Roots as eigenvalues of the companion matrix of p / p(0) (Eigen's EigenSolver, without
/// balancing: callers with badly scaled coefficients rescale the variable first, as
/// analysis::nonnegative_real_roots does). Leading zeros are trimmed first; trailing zero
/// coefficients give exact zero roots.
CVector poly_roots(const Polynomial& p);
/// Degree after trimming leading zeros (the zero polynomial has degree 0).
Eigen::Index poly_degree(const Polynomial& p);

}  // namespace motobalance::lti
