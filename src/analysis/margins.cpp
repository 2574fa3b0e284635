// Exact gain and phase margins at every crossover, and the closed-loop facts behind them.
#include "motobalance/analysis/margins.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motobalance/analysis/frequency.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/polynomial.hpp"

namespace motobalance::analysis {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// |P|^2 - |Q|^2 and Im(P conj Q) for complex polynomials P = num, Q = den on the boundary.
lti::Polynomial magnitude_equation(const ComplexPolynomial& n, const ComplexPolynomial& d) {
  const lti::Polynomial nn = lti::poly_add(lti::poly_mul(n.re, n.re), lti::poly_mul(n.im, n.im));
  const lti::Polynomial dd = lti::poly_add(lti::poly_mul(d.re, d.re), lti::poly_mul(d.im, d.im));
  return lti::poly_add(nn, -dd);
}

lti::Polynomial phase_equation(const ComplexPolynomial& n, const ComplexPolynomial& d) {
  return lti::poly_add(lti::poly_mul(n.im, d.re), -lti::poly_mul(n.re, d.im));
}

Eigen::Index count_unstable(const CVector& poles, const lti::Timebase& tb) {
  Eigen::Index c = 0;
  for (auto p : poles) {
    const double v = tb.is_discrete() ? std::abs(p) - 1.0 : p.real();
    if (v > kStabilityTolerance) ++c;
  }
  return c;
}

void add_phase_crossover(Margins& m, double w, Complex L) {
  if (!std::isfinite(L.real()) || !std::isfinite(L.imag())) return;
  if (!(L.real() < 0.0) || std::abs(L.imag()) > 1e-6 * std::abs(L)) return;
  const double gain = 1.0 / std::abs(L);
  m.gain_margins.push_back(GainMargin{w, gain, 20.0 * std::log10(gain), L});
}

void add_gain_crossover(Margins& m, double w, Complex L) {
  if (!std::isfinite(L.real()) || !std::isfinite(L.imag())) return;
  if (std::abs(std::abs(L) - 1.0) > 1e-6) return;  // guards against a spurious polynomial root
  m.phase_margins.push_back(PhaseMargin{w, std::arg(-L) * kDeg, L});
}

}  // namespace

Margins margin(const lti::TransferFunction& L) {
  if (L.num().cwiseAbs().maxCoeff() == 0.0) {
    throw InvalidArgument("margin: the loop L is identically zero, it has no crossovers");
  }
  Margins m{};
  const lti::Timebase& tb = L.timebase();
  const bool discrete = tb.is_discrete();
  const double ts = tb.ts();

  ComplexPolynomial n, d;
  if (discrete) {
    const Eigen::Index deg = std::max(lti::poly_degree(L.num()), lti::poly_degree(L.den()));
    n = on_unit_circle(L.num(), deg);
    d = on_unit_circle(L.den(), deg);
  } else {
    n = on_imaginary_axis(L.num());
    d = on_imaginary_axis(L.den());
  }
  // Boundary variable x (w or v = tan(w Ts / 2)) to frequency in rad/s.
  auto to_omega = [&](double x) { return discrete ? 2.0 * std::atan(x) / ts : x; };
  auto loop_at = [&](double w) { return L(frequency_point(tb, w)); };

  const lti::Polynomial mag = magnitude_equation(n, d);
  for (double x : nonnegative_real_roots(mag)) {
    const double w = to_omega(x);
    add_gain_crossover(m, w, loop_at(w));
  }
  const lti::Polynomial ph = phase_equation(n, d);
  if (lti::poly_trim(ph).cwiseAbs().maxCoeff() == 0.0) {
    add_phase_crossover(m, 0.0, loop_at(0.0));  // L real everywhere: report w = 0 only
  } else {
    for (double x : nonnegative_real_roots(ph)) {
      const double w = to_omega(x);
      add_phase_crossover(m, w, loop_at(w));
    }
  }
  if (discrete) {
    // z = -1 (v = infinity) is outside the polynomial variable's range: check it directly.
    const double wn = std::numbers::pi / ts;
    const Complex Ln = L(Complex(-1.0, 0.0));
    add_phase_crossover(m, wn, Ln);
    if (std::abs(std::abs(Ln) - 1.0) <= 1e-12) add_gain_crossover(m, wn, Ln);
  }
  auto by_freq = [](const auto& a, const auto& b) { return a.frequency < b.frequency; };
  std::sort(m.gain_margins.begin(), m.gain_margins.end(), by_freq);
  std::sort(m.phase_margins.begin(), m.phase_margins.end(), by_freq);
  for (const auto& g : m.gain_margins) {
    if (!m.gain_margin || std::abs(g.gain_db) < std::abs(m.gain_margin->gain_db)) m.gain_margin = g;
  }
  for (const auto& p : m.phase_margins) {
    if (!m.phase_margin || std::abs(p.phase_deg) < std::abs(m.phase_margin->phase_deg)) m.phase_margin = p;
  }

  const lti::Polynomial cl = lti::poly_add(L.den(), L.num());
  if (lti::poly_trim(cl).cwiseAbs().maxCoeff() == 0.0) {
    throw NoSolution("margin: 1 + L is identically zero, the closed loop is not defined");
  }
  m.closed_loop_poles = sort_desc_real(lti::poly_roots(cl));
  m.closed_loop_stability = classify(m.closed_loop_poles, tb);
  m.open_loop_unstable = count_unstable(lti::poly_roots(L.den()), tb);
  m.closed_loop_unstable = count_unstable(m.closed_loop_poles, tb);
  m.nyquist_encirclements = m.closed_loop_unstable - m.open_loop_unstable;
  return m;
}

Margins margin(const lti::StateSpace& L) {
  lti::require_siso(L, "margin");
  return margin(lti::tf(L));
}

}  // namespace motobalance::analysis
