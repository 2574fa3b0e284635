// Root locus of a SISO loop: the closed-loop poles of feedback(k G, 1) as the gain k >= 0 varies.
#pragma once

#include <vector>

#include "motobalance/lti/state_space.hpp"

namespace motobalance::analysis {

/// Branches of the locus: `poles.col(j)` are the closed-loop poles at `gains[j]`, and row i is
/// one continuous branch (poles matched between neighbouring gains by nearest assignment).
struct RootLocus {
  Vector gains;
  CMatrix poles;  // n x gains.size()
};

/// Closed-loop poles eig(A - k B C / (1 + k D)) for each gain (SISO only), for negative unity
/// feedback u = -k y. Throws DimensionError for a non-SISO model.
RootLocus rlocus(const lti::StateSpace& sys, const Vector& gains);
/// The same with an automatic gain grid: 0, then logarithmically spaced gains refined where the
/// poles move fast, up to the gain at which every finite-zero branch has come within 1 % of its
/// zero and the asymptotic branches are ~10 times the largest pole or zero magnitude away.
RootLocus rlocus(const lti::StateSpace& sys);

}  // namespace motobalance::analysis
