// Poles, transmission zeros and DC gain of LTI models.
#pragma once

#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"
#include "motobalance/lti/zpk.hpp"

namespace motobalance::analysis {

/// Eigenvalues of A (balanced LAPACK dgeev, motobalance::eigenvalues), sorted by descending real
/// part, then descending imaginary part.
CVector pole(const lti::StateSpace& sys);
/// Roots of the denominator, sorted as above.
CVector pole(const lti::TransferFunction& g);
CVector pole(const lti::Zpk& g);

/// Transmission (invariant) zeros of a square system (p == m): the finite generalized eigenvalues
/// of the Rosenbrock pencil ([A B; C D], [I 0; 0 0]), computed with LAPACK's QZ (dggev). For a
/// SISO model the number of finite zeros is n - r (r = relative degree, from the Markov
/// parameters), so infinite eigenvalues are told apart by count, not by a threshold. Sorted as
/// pole(). Throws DimensionError for a non-square system.
CVector zero(const lti::StateSpace& sys);
/// Roots of the numerator.
CVector zero(const lti::TransferFunction& g);
CVector zero(const lti::Zpk& g);

/// Steady-state gain: G(0) (continuous) or G(1) (discrete), p x m. Infinite entries where the
/// model has a pole at s = 0 (z = 1).
Matrix dcgain(const lti::StateSpace& sys);

/// Sorts complex values by descending real part, then descending imaginary part.
CVector sort_desc_real(CVector v);

}  // namespace motobalance::analysis
