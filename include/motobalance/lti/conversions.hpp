// Conversions between state-space, transfer-function and zero-pole-gain forms.
#pragma once

#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"
#include "motobalance/lti/zpk.hpp"

namespace motobalance::lti {

/// G(s) = C (sI - A)^{-1} B + D of a SISO model (or of channel `output` <- `input` of a MIMO one).
/// Poles from eig(A) (all n of them: nothing is cancelled, the channel is not made minimal), zeros
/// and gain from the reduced system pencil (lti::invariant_zeros, lti::markov_lead: exactly
/// n - r zeros for relative degree r); the polynomial coefficients are then formed from these
/// well-computed roots. G = 0 gives the numerator [0].
/// Throws DimensionError for an index out of range.
TransferFunction ss2tf(const StateSpace& sys, Eigen::Index output = 0, Eigen::Index input = 0);
/// Zero-pole-gain form of a SISO channel, computed as in ss2tf.
Zpk ss2zpk(const StateSpace& sys, Eigen::Index output = 0, Eigen::Index input = 0);
/// Controllable canonical realization (companion form) of a proper transfer function.
/// Throws InvalidArgument for an improper one.
StateSpace tf2ss(const TransferFunction& g);
/// Roots of numerator and denominator; gain = leading numerator coefficient (den is monic).
Zpk tf2zpk(const TransferFunction& g);
/// Expands the products into polynomials.
TransferFunction zpk2tf(const Zpk& g);
/// tf2ss(zpk2tf(g)).
StateSpace zpk2ss(const Zpk& g);

/// MATLAB-named overloads. tf(StateSpace) and zpk(StateSpace) take a SISO model only (DimensionError
/// otherwise; use ss2tf / ss2zpk for one channel of a MIMO model).
TransferFunction tf(const StateSpace& sys);
TransferFunction tf(const Zpk& g);
Zpk zpk(const StateSpace& sys);
Zpk zpk(const TransferFunction& g);
StateSpace ss(const TransferFunction& g);
StateSpace ss(const Zpk& g);

}  // namespace motobalance::lti
