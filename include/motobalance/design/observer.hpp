// Full-order Luenberger observers (thesis §4.6): gains by pole placement on the dual pair, and
// the "N times faster than the controller" rule of §4.7.
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/timebase.hpp"

namespace motobalance::design {

/// An observer design.
///
/// - `L`: n x p gain.
/// - `achieved_poles`: the estimation-error poles, eig(A - LC) (prediction observer) or
///   eig(A - LCA) (current observer), sorted by descending real part, then imaginary part.
/// - `max_relative_error`: as PlaceResult::max_relative_error.
struct ObserverResult {
  Matrix L;
  CVector achieved_poles;
  double max_relative_error = 0.0;
};

/// Luenberger (prediction) observer gain L (n x p) with eig(A - LC) = `poles`, eq. (4.35):
/// L = place(A', C', poles)', the MATLAB idiom of thesis §4.6.1. The same gain serves the
/// continuous observer x̂' = A x̂ + B u + L (y - C x̂), eq. (4.31), and the discrete predictor
/// x̂[k+1] = A x̂[k] + B u[k] + L (y[k] - C x̂[k]).
///
/// Sizes: A n x n, C p x n, `poles` n values. Throws as place (on the dual pair): NoSolution
/// when (A, C) is not observable or a pole is repeated more than rank(C) times.
ObserverResult observer_gain(const MatrixRef& A, const MatrixRef& C, const CVector& poles);
/// observer_gain with real poles.
ObserverResult observer_gain(const MatrixRef& A, const MatrixRef& C, const Vector& poles);
/// observer_gain on the A and C of a model (either timebase).
ObserverResult observer_gain(const lti::StateSpace& sys, const CVector& poles);

/// Current-estimate observer gain M (n x p) for discrete time (Franklin, Powell, Workman,
/// "Digital Control of Dynamic Systems", 3rd ed., §8.2.3): the measurement update
/// x̂[k] = x̄[k] + M (y[k] - C x̄[k]) after the prediction x̄[k] = A x̂[k-1] + B u[k-1] gives the
/// error dynamics e[k+1] = (A - M C A) e[k], so M = place(A', (CA)', poles)'.
///
/// Sizes as observer_gain. Throws as place on the pair (A', (CA)'): NoSolution when (A, CA) is
/// not observable (in particular when A is singular on an observed direction).
ObserverResult current_observer_gain(const MatrixRef& A, const MatrixRef& C, const CVector& poles);
/// current_observer_gain on a discrete-time model; throws TimebaseError for a continuous one.
ObserverResult current_observer_gain(const lti::StateSpace& sys, const CVector& poles);

/// The observer poles "N times faster than the controller" (thesis §4.7): N * p for each pole p.
/// Throws InvalidArgument unless N is finite and positive.
CVector faster_poles(const CVector& poles, double N);
/// The same rule on a timebase: N * p in continuous time, and the matching z-plane map
/// p^N in discrete time (z = e^{sT}, so s -> N s is z -> z^N; principal branch for complex p).
/// Throws InvalidArgument as above, and for a negative real z-plane pole with non-integer N.
CVector faster_poles(const CVector& poles, double N, const lti::Timebase& timebase);

}  // namespace motobalance::design
