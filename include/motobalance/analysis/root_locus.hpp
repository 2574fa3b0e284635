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
/// The same with an automatic gain grid: 0, then 301 logarithmically spaced gains from 1e-9 kmax
/// to kmax = (10 R)^r / |g| (R the largest pole or zero magnitude, at least 1; r >= 1 and g the
/// relative degree and high-frequency gain of lti::markov_lead), where the asymptotic branches
/// (k |g|)^(1/r) are about 10 R away; then up to 6 bisection passes insert the midpoint wherever a
/// pole moves by more than 2 % of R between neighbouring gains (at most 20000 gains). Whether the
/// finite branches have reached their zeros at kmax is not checked. Every gain costs one
/// eigenvalue problem of order n. G = 0 gives the gains 0 and 1 (the poles do not move).
RootLocus rlocus(const lti::StateSpace& sys);

}  // namespace motobalance::analysis
