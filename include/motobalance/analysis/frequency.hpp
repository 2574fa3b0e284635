// Frequency response of SISO models: G(jw) (continuous) or G(e^{jw Ts}) (discrete), Bode data,
// and the polynomial forms of a frequency response in a real variable that the margin and
// Ziegler-Nichols computations solve exactly.
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/polynomial.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"
#include "motobalance/lti/zpk.hpp"

namespace motobalance::analysis {

/// The point of the stability boundary at angular frequency `omega` (rad/s): s = j omega on a
/// continuous timebase, z = exp(j omega Ts) on a discrete one.
Complex frequency_point(const lti::Timebase& timebase, double omega);

/// Frequency response G(j w_k) (continuous) or G(exp(j w_k Ts)) (discrete) at each frequency
/// w_k of `omega` (rad/s, any real values). The value at a pole on the boundary is infinite or
/// NaN (division by zero), as the rational function itself. Returns a vector of omega.size().
/// Throws InvalidArgument for a non-finite frequency.
CVector freqresp(const lti::TransferFunction& g, const VectorRef& omega);
/// The same for a zero-pole-gain model (products of the factors, no polynomial expansion).
CVector freqresp(const lti::Zpk& g, const VectorRef& omega);
/// Channel `output` <- `input` of a state-space model: C (pI - A)^{-1} B + D with p = jw or
/// exp(jw Ts), one complex LU solve per frequency (no conversion to a transfer function).
/// Throws DimensionError for a channel index out of range, InvalidArgument for a non-finite
/// frequency.
CVector freqresp(const lti::StateSpace& sys, const VectorRef& omega, Eigen::Index output = 0,
                 Eigen::Index input = 0);

/// `points` values spaced logarithmically from `w_min` to `w_max` (frequencies in rad/s, or
/// sampling periods), 10^(a + (b - a) k / (points - 1)) with a = log10 w_min, b = log10 w_max;
/// both ends exactly as given. Throws InvalidArgument unless 0 < w_min < w_max (finite) and
/// points >= 2.
Vector log_grid(double w_min, double w_max, Eigen::Index points);

/// Bode data on a frequency grid: magnitude 20 log10 |G| in dB and phase arg G in degrees,
/// unwrapped along the grid (the first value lies in (-180, 180], every later one is shifted
/// by a multiple of 360 so that it differs from its predecessor by at most 180).
struct Bode {
  Vector omega;         ///< rad/s, as given (or the automatic grid)
  Vector magnitude_db;  ///< 20 log10 |G(jw)|
  Vector phase_deg;     ///< unwrapped phase, degrees
};
/// Bode data of `g` on the grid `omega` (ascending for the unwrapping to make sense).
Bode bode(const lti::TransferFunction& g, const VectorRef& omega);
/// Bode data on an automatic logarithmic grid (50 points per decade, rounded up): from the power of
/// ten at or below a tenth of the smallest to the power of ten at or above ten times the largest
/// non-zero pole or zero magnitude (continuous); discrete: the magnitudes are those of log(z)/Ts,
/// the grid ends at the Nyquist frequency pi/Ts and starts at most at pi/(100 Ts). A model
/// without such features is treated as one with a feature at 1 rad/s (0.1 ... 10 rad/s).
Bode bode(const lti::TransferFunction& g);
/// Bode data of channel `output` <- `input` of a state-space model (evaluated by freqresp).
Bode bode(const lti::StateSpace& sys, const VectorRef& omega, Eigen::Index output = 0,
          Eigen::Index input = 0);

/// A complex polynomial in a real variable x, split as P(x) = re(x) + j im(x) with real
/// polynomials re and im (coefficients highest power first, both of the same length).
struct ComplexPolynomial {
  lti::Polynomial re;
  lti::Polynomial im;
};

/// p(j w) as a polynomial in the real frequency w: s^k = j^k w^k gives the real part from the
/// even powers (signs alternating) and the imaginary part from the odd powers.
ComplexPolynomial on_imaginary_axis(const lti::Polynomial& p);
/// (1 - j v)^m p(z) on the unit circle z = exp(j theta), written in v = tan(theta / 2) through
/// z = (1 + j v) / (1 - j v): a polynomial in v of degree <= m. `m` must be >= the degree of p;
/// using the same m for a numerator and a denominator keeps their ratio equal to the transfer
/// function. theta in [0, pi) maps to v in [0, inf); z = -1 (theta = pi) is v = infinity.
/// Throws InvalidArgument when m < deg p.
ComplexPolynomial on_unit_circle(const lti::Polynomial& p, Eigen::Index m);

/// The distinct real roots x >= 0 of the real polynomial `p`, ascending. Roots from the
/// eigenvalues of the companion matrix of p rescaled to unit root magnitude (x = sigma y with
/// sigma the geometric mean of the root magnitudes), kept when their imaginary part is below
/// 1e-6 of their magnitude (enough for a double root, which a companion matrix splits by about
/// sqrt(eps)), then polished by Newton's method on p in real arithmetic (the polished value is
/// kept when it stays within 1e-3 of the estimate); roots closer than
/// 1e-7 relative are merged (a multiple root is reported once). Roots exactly at zero
/// (trailing zero coefficients) are reported as exactly 0. The zero polynomial has no roots by
/// convention here (the callers treat "identically zero" themselves).
Vector nonnegative_real_roots(const lti::Polynomial& p);

}  // namespace motobalance::analysis
