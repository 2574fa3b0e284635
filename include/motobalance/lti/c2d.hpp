// Discretization of continuous-time models (c2d) and its inverse (d2c), MATLAB's names and methods.
#pragma once

#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"
#include "motobalance/lti/zpk.hpp"

namespace motobalance::lti {

/// How a continuous model is turned into a discrete one (and back).
enum class C2dMethod {
  /// Zero-order hold: the input is held constant over each sampling interval. Exact for
  /// piecewise-constant inputs (thesis §3.2, eq. (3.5)).
  kZoh,
  /// First-order (triangle) hold: the input is interpolated linearly between samples
  /// (non-causal). Exact for piecewise-linear inputs.
  kFoh,
  /// Bilinear (Tustin) transformation s = beta (z - 1) / (z + 1), beta = 2 / Ts, or
  /// beta = w0 / tan(w0 Ts / 2) with pre-warping at w0.
  kTustin,
  /// Matched pole-zero mapping z = e^{s Ts} of a SISO model, gain matched at DC.
  kMatched,
};

/// Discretizes a continuous state-space model with sampling time `Ts` (seconds).
///
/// - kZoh: with M = [[A, B], [0, 0]] ((n+m) x (n+m)), e^{M Ts} = [[Ad, Bd], [0, I]], i.e.
///   Ad = e^{A Ts}, Bd = (integral_0^Ts e^{A s} ds) B; C and D are unchanged. The states are
///   the continuous states at the sampling instants.
/// - kFoh: with M = [[A, B, 0], [0, 0, I / Ts], [0, 0, 0]] ((n+2m) square), e^{M Ts} holds
///   Phi = e^{A Ts}, Gamma1 = integral_0^Ts e^{A s} ds B and
///   Gamma2 = (1/Ts) integral_0^Ts e^{A s} (Ts - s) ds B. The triangle-hold equivalent is
///   Ad = Phi, Bd = Gamma1 + (Phi - I) Gamma2, Cd = C, Dd = D + C Gamma2, whose state is
///   xi[k] = x(k Ts) - Gamma2 u[k] (Franklin, Powell & Workman, "Digital Control of Dynamic
///   Systems", 3rd ed., ch. 6, the triangle-hold equivalent). The same realization as MATLAB's and Octave's
///   'foh'.
/// - kTustin: with alpha = 1 / beta and W = (I - alpha A)^{-1}, the balanced realization
///   Ad = W (I + alpha A), Bd = sqrt(2 alpha) W B, Cd = sqrt(2 alpha) C W,
///   Dd = D + alpha C W B (as MATLAB and SLICOT AB04MD; Franklin, Powell & Workman ch. 6).
///   `prewarp_rad_s` = w0 > 0 pre-warps at w0 rad/s: beta = w0 / tan(w0 Ts / 2), so that the
///   frequency responses agree exactly at w0; it must lie below the Nyquist frequency pi / Ts.
/// - kMatched: SISO only; computed through the zero-pole-gain form (see the Zpk overload) and
///   realized in controllable canonical form.
///
/// The matrix exponential is motobalance::expm: LAPACK's diagonal balancing (dgebal) of M, then
/// Eigen's scaling-and-squaring Padé exponential (unsupported MatrixFunctions, Higham 2005).
/// Returns a model with the same n, m, p (kMatched: the canonical realization of the mapped
/// zpk) on the timebase `Ts`.
/// Throws TimebaseError when `sys` is already discrete, InvalidArgument when `Ts` is not finite
/// and > 0 or `prewarp_rad_s` is negative, non-finite, at or above pi / Ts or given with a
/// method other than kTustin; DimensionError for kMatched on a non-SISO model; NoSolution for
/// kTustin when I - alpha A is numerically singular (reciprocal condition number <= eps: A has an
/// eigenvalue at or near s = beta).
StateSpace c2d(const StateSpace& sys, double Ts, C2dMethod method = C2dMethod::kZoh,
               double prewarp_rad_s = 0.0);

/// Discretizes a continuous transfer function. kMatched maps zeros and poles directly (see the
/// Zpk overload); the other methods go through the controllable canonical realization,
/// c2d(ss(g), ...), and back with tf(). Throws as the StateSpace overload; InvalidArgument for
/// an improper `g` unless kMatched.
TransferFunction c2d(const TransferFunction& g, double Ts, C2dMethod method = C2dMethod::kZoh,
                     double prewarp_rad_s = 0.0);

/// Discretizes a continuous zero-pole-gain model.
///
/// kMatched: every pole p and finite zero z is mapped to e^{p Ts}, e^{z Ts}. A strictly proper
/// model with r = (#poles - #zeros) > 0 has r zeros at infinity; r - 1 of them are placed at
/// z = -1 (the Nyquist frequency) and one is left at infinity, so that the discrete model keeps
/// one sample of delay (MATLAB's and Octave's convention; an improper model gets no zeros at
/// -1). The gain is chosen so that G_d(z0) = G(s0) with z0 = e^{s0 Ts} for the real point
/// s0 = 0 (DC gain matched), unless a pole or zero lies within sqrt(eps) of s0, in which case
/// s0 is moved right in steps of 0.1 / Ts until none does (so a model with an integrator is
/// matched at s0 = 0.1 / Ts). Franklin, Powell & Workman ch. 6 (pole-zero mapping).
/// Other methods: zpk(c2d(ss(g), ...)). Throws as the StateSpace overload.
Zpk c2d(const Zpk& g, double Ts, C2dMethod method = C2dMethod::kZoh, double prewarp_rad_s = 0.0);

/// The continuous model whose discretization is `sys` (inverse of c2d), for kZoh and kTustin.
///
/// - kZoh: with M = [[Ad, Bd], [0, I]], A and B are the blocks of log(M) / Ts (the principal
///   matrix logarithm, Eigen's inverse scaling and squaring, Higham 2008); C, D unchanged.
///   Discrete poles are mapped by s = log(z) / Ts, so only poles with |arg z| < pi have a
///   continuous preimage on the principal branch.
/// - kTustin: the inverse of the bilinear realization above: A = (Ad + I)^{-1} (Ad - I) / alpha,
///   B = sqrt(2 / alpha) (Ad + I)^{-1} Bd, C = sqrt(2 / alpha) Cd (Ad + I)^{-1},
///   D = Dd - Cd (Ad + I)^{-1} Bd, alpha = 1 / beta with beta from `Ts` = sys.ts() and
///   `prewarp_rad_s` as in c2d.
///
/// Throws TimebaseError when `sys` is continuous; NoSolution for kZoh when Ad has an eigenvalue
/// at zero or on the negative real axis (no real logarithm; tolerance: |Im z| <= 1e-12 |z| and
/// Re z <= 0, or |z| <= 1e-14 max(1, ||Ad||_1)), for kTustin when Ad + I is numerically singular
/// (reciprocal condition number <= eps: an eigenvalue at or near z = -1);
/// InvalidArgument for kFoh and kMatched (not supported) and for a bad `prewarp_rad_s`.
StateSpace d2c(const StateSpace& sys, C2dMethod method = C2dMethod::kZoh, double prewarp_rad_s = 0.0);

/// "zoh", "foh", "tustin", "matched".
const char* to_string(C2dMethod method);

}  // namespace motobalance::lti
