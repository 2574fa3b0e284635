// Conversions between state-space, transfer-function and zero-pole-gain forms.
#pragma once

#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"
#include "motobalance/lti/zpk.hpp"

namespace motobalance::lti {

/// G(s) = C (sI - A)^{-1} B + D of a SISO model (or of channel `output` <- `input` of a MIMO one).
/// Poles from eig(A), zeros from the Rosenbrock system pencil, gain from the first non-zero Markov
/// parameter; so the polynomial coefficients are formed from well-computed roots.
/// Throws DimensionError for an index out of range.
TransferFunction ss2tf(const StateSpace& sys, Eigen::Index output = 0, Eigen::Index input = 0);
/// Zero-pole-gain form of a SISO channel, computed as in ss2tf.
Zpk ss2zpk(const StateSpace& sys, Eigen::Index output = 0, Eigen::Index input = 0);
/// Controllable canonical realization (companion form) of a proper transfer function.
StateSpace tf2ss(const TransferFunction& g);
/// Roots of numerator and denominator; gain = leading numerator coefficient (den is monic).
Zpk tf2zpk(const TransferFunction& g);
/// Expands the products into polynomials.
TransferFunction zpk2tf(const Zpk& g);
/// tf2ss(zpk2tf(g)).
StateSpace zpk2ss(const Zpk& g);

/// MATLAB-named overloads.
TransferFunction tf(const StateSpace& sys);
TransferFunction tf(const Zpk& g);
Zpk zpk(const StateSpace& sys);
Zpk zpk(const TransferFunction& g);
StateSpace ss(const TransferFunction& g);
StateSpace ss(const Zpk& g);

}  // namespace motobalance::lti
