// The unit bilinear (Cayley) map between discrete and continuous time, z = (1 + s) / (1 − s): it
// takes the unit circle onto the imaginary axis (z = e^{jθ} ↔ s = j tan(θ/2)) and the unit disk
// onto the left half-plane, so it keeps stability and every frequency-response norm (the H∞ norm
// among them). The H∞ computations of the discrete case go through it.
#pragma once

#include "motobalance/lti/state_space.hpp"

namespace motobalance::lti {

/// The continuous system G_c(s) = G_d((1 + s) / (1 − s)) of the discrete `sys`:
/// A_c = (A + I)⁻¹(A − I), B_c = √2 (A + I)⁻¹ B, C_c = √2 C (A + I)⁻¹, D_c = D − C (A + I)⁻¹ B.
/// Throws TimebaseError for a continuous `sys`, NoSolution when A has an eigenvalue at z = −1
/// (A + I singular to working precision: the map sends it to s = ∞).
StateSpace unit_bilinear_to_continuous(const StateSpace& sys);

/// The inverse map: the discrete system, sampling time `ts`, G_d(z) = G_c((z − 1) / (z + 1)) of the
/// continuous `sys`: A_d = (I − A)⁻¹(I + A), B_d = √2 (I − A)⁻¹ B, C_d = √2 C (I − A)⁻¹,
/// D_d = D + C (I − A)⁻¹ B. Throws TimebaseError for a discrete `sys`, InvalidArgument for a bad
/// `ts`, NoSolution when A has an eigenvalue at s = 1.
StateSpace unit_bilinear_to_discrete(const StateSpace& sys, double ts);

}  // namespace motobalance::lti
