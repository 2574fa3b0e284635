// Poles, transmission zeros and DC gain of LTI models.
#pragma once

#include <vector>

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

/// Invariant zeros of a system of any size p x m (lti::invariant_zeros): the finite s at which the
/// system pencil [A - sI, B; C, D] drops below its normal rank, from the pencil reduced by
/// orthogonal transformations to a regular one (Emami-Naeini & Van Dooren 1982) and LAPACK's QZ
/// (dggev) on that. The reduction removes the zeros at infinity structurally, so no threshold on
/// the size of an eigenvalue is involved; a SISO model has exactly n - r zeros (r = relative
/// degree, lti::markov_lead). Sorted as pole().
CVector zero(const lti::StateSpace& sys);
/// Roots of the numerator.
CVector zero(const lti::TransferFunction& g);
CVector zero(const lti::Zpk& g);

/// Steady-state gain: G(0) (continuous) or G(1) (discrete), p x m, as D - C A^{-1} B or
/// D + C (I - A)^{-1} B. When A (or I - A) is singular by FullPivLU's rank test (a pole at s = 0,
/// z = 1, or an uncontrollable/unobservable one there) every entry is +infinity.
Matrix dcgain(const lti::StateSpace& sys);

/// Sorts complex values by descending real part, then descending imaginary part.
CVector sort_desc_real(CVector v);

/// Greedy nearest matching: each target in order takes the nearest candidate not taken yet
/// (|target - candidate|, the first one on a tie). Returns, per target, the candidate's index,
/// -1 once every candidate is taken. Not an optimal assignment: a target's choice can take a
/// later target's nearest candidate.
std::vector<Eigen::Index> nearest_match(const CVector& targets, const CVector& candidates);

}  // namespace motobalance::analysis
