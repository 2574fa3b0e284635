// H∞ synthesis: the central controller of the γ-suboptimal problem (Glover & Doyle 1988) for a
// generalized plant, the γ-iteration towards the optimum, and the mixed-sensitivity problem
// (MATLAB's hinfsyn, augw and mixsyn).
#pragma once

#include <optional>
#include <string>

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::design {

/// How hinfsyn searches γ.
/// - `tolerance`: relative width of the final bracket, (γ − γ_lower) ≤ tolerance·γ, in [1e-12, 0.5];
/// - `gamma_max`: the largest γ tried (the search doubles from the lower bound up to it).
struct HinfsynOptions {
  double tolerance = 1e-6;
  double gamma_max = 1e8;
};

/// What hinfsyn found.
/// - `K`: the central controller, `ncon` outputs by `nmeas` inputs, u = K y (positive feedback), as
///   many states as P, on P's timebase;
/// - `closed_loop`: lft(P, K), from P's first inputs w to its first outputs z;
/// - `gamma_lower`, `gamma_upper`: the optimum's bracket: the largest level where the four
///   conditions were found to fail (or the bound max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ]) no
///   controller can beat) and the smallest where they hold;
/// - `gamma`: the level K was built for: gamma_upper, or a little above it when the central
///   controller's loop at gamma_upper did not meet it (rounding, near the optimum);
/// - `closed_loop_norm`: the H∞ norm of the closed loop, ≤ gamma (1 + 1e-8);
/// - `X`, `Y`: the two Riccati solutions at `gamma` (of the normalized plant; continuous time:
///   a discrete plant is solved through the unit bilinear map);
/// - `iterations`: the levels tried.
struct HinfsynResult {
  lti::StateSpace K{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0)};
  lti::StateSpace closed_loop{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0)};
  double gamma = 0, gamma_lower = 0, gamma_upper = 0, closed_loop_norm = 0;
  Matrix X, Y;
  int iterations = 0;
};

/// The H∞ controller of the generalized plant `P` (inputs [w; u], u its last `ncon`; outputs [z; y],
/// y its last `nmeas`) with γ within `options.tolerance` of the optimum: bisection (geometric) of
/// the level on the four conditions, for the plant normalized so that D12 = [0; I], D21 = [0 I]
/// (orthogonal changes of w and z, invertible ones of u and y):
///  1. γ > max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ]);
///  2. the X Riccati equation (R = D1•ᵀD1• − diag(γ²I, 0)) has a stabilizing solution X ≥ 0;
///  3. so has the Y equation (R̃ = D•1D•1ᵀ − diag(γ²I, 0)), Y ≥ 0;
///  4. ρ(XY) < γ²;
/// then the central controller at the bracket's top, whose loop is checked (stable, H∞ norm within
/// the level; the level raised by 1e-6, 4e-6, ... of it where rounding leaves the loop above it).
/// D22 ≠ 0 is handled by K = K0 (I + D22 K0)⁻¹. A discrete P is solved as the continuous plant of
/// the unit bilinear map z = (1 + s)/(1 − s) (which keeps stability and the norm) and the
/// controller mapped back.
/// Throws DimensionError for a partition that does not fit (ncon, nmeas ≥ 1; ncon ≤ p1 = outputs −
/// nmeas; nmeas ≤ m1 = inputs − ncon), InvalidArgument for non-finite entries or bad options, and
/// NoSolution naming the condition for an ill-posed plant: D12 without full column rank, D21
/// without full row rank, P12 = (A, B2, C1, D12) or P21 = (A, B1, C2, D21) with a zero on the
/// imaginary axis (on the unit circle), or no level up to gamma_max that meets the conditions (with
/// the failing condition of gamma_max: e.g. (A, B2) not stabilizable).
HinfsynResult hinfsyn(const lti::StateSpace& P, Eigen::Index nmeas, Eigen::Index ncon,
                      const HinfsynOptions& options = {});

/// The central controller at the level `gamma` (gamma_upper = gamma; gamma_lower the D11 bound):
/// throws NoSolution naming the first of the four conditions above that fails there (or the loop
/// check), besides the errors of hinfsyn.
HinfsynResult hinfsyn_at(const lti::StateSpace& P, Eigen::Index nmeas, Eigen::Index ncon, double gamma);

/// The mixed-sensitivity plant of MATLAB's augw: inputs [w; u], outputs [z1; z2; z3; e] with
/// e = w − G u, z1 = W1 e, z2 = W2 u, z3 = W3 G u (a weight left out gives no output). States
/// [x_G; x_W1; x_W2; x_W3]. Throws DimensionError when a weight's size does not fit G (W1 and W3:
/// ny(G) inputs, W2: nu(G) inputs), TimebaseError on mixed timebases.
lti::StateSpace augw(const lti::StateSpace& G, const std::optional<lti::StateSpace>& W1,
                     const std::optional<lti::StateSpace>& W2, const std::optional<lti::StateSpace>& W3);

/// A first-order weight with |W(0)| = dc, |W(j wc)| = 1 and |W(∞)| = hf (MATLAB's makeweight):
/// W(s) = hf + b (dc − hf)/(s + b), b = wc √((1 − hf²)/(dc² − 1)). Throws InvalidArgument unless
/// all three are finite and > 0 with dc > 1 > hf or dc < 1 < hf.
lti::StateSpace makeweight(double dc, double wc, double hf);

/// hinfsyn on augw(G, W1, W2, W3) with nmeas = ny(G), ncon = nu(G): the controller u = K e that
/// minimizes ‖[W1 S; W2 K S; W3 T]‖∞, S = (I + G K)⁻¹, T = G K S (negative feedback of y on u: K
/// acts on e = r − y).
HinfsynResult mixsyn(const lti::StateSpace& G, const std::optional<lti::StateSpace>& W1,
                     const std::optional<lti::StateSpace>& W2, const std::optional<lti::StateSpace>& W3,
                     const HinfsynOptions& options = {});

}  // namespace motobalance::design
