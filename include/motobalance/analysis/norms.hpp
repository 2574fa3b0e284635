// System norms: the H∞ norm of a state-space model (MATLAB's hinfnorm / norm(sys, Inf)).
#pragma once

#include "motobalance/lti/state_space.hpp"

namespace motobalance::analysis {

/// The H∞ norm of a model: sup over frequency of the largest singular value of its response.
/// - `value`: the norm (+∞ for a model with a pole on or beyond the stability boundary);
/// - `frequency`: a frequency where it is attained (rad/s; for a discrete model within [0, π/Ts]);
/// - `lower`, `upper`: the bracket the computation proved, upper − lower ≤ 2·tolerance·lower.
struct HinfNorm {
  double value = 0, frequency = 0, lower = 0, upper = 0;
};

/// The H∞ norm of `sys` to the relative `tolerance` (in (0, 0.1]) by the level-set method of
/// Boyd, Balakrishnan and Kabamba / Bruinsma and Steinbuch (Systems & Control Letters 14(4), 1990):
/// γ is below the norm exactly when the Hamiltonian
///   [A + B R⁻¹DᵀC, B R⁻¹ Bᵀ; −Cᵀ(I + D R⁻¹ Dᵀ)C, −(A + B R⁻¹DᵀC)ᵀ],  R = γ²I − DᵀD,
/// has an eigenvalue jω on the imaginary axis; each step evaluates the response at the midpoints of
/// those ω and raises the lower bound, until a level (1 + 2 tolerance)·lower has none. A discrete
/// model goes through the unit bilinear map (lti/bilinear.hpp), which keeps the norm. A model
/// without states has the norm σ̄(D). Throws InvalidArgument for a tolerance out of range or
/// non-finite entries.
HinfNorm hinfnorm(const lti::StateSpace& sys, double tolerance = 1e-10);

/// The largest singular value of the response of `sys` at the frequency `omega` (rad/s): at
/// s = jω (continuous) or z = e^{jωTs} (discrete).
double sigma_max(const lti::StateSpace& sys, double omega);

}  // namespace motobalance::analysis
