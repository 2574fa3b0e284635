// Frequency responses, Bode data and the real-variable polynomial forms of G on the boundary.
#include "motobalance/analysis/frequency.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"

namespace motobalance::analysis {

namespace {

void check_omega(const VectorRef& omega) {
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    if (!std::isfinite(omega(k))) {
      throw InvalidArgument(fmt::format("omega({}) is {}: every frequency must be finite", k + 1, omega(k)));
    }
  }
}

Bode bode_from(const VectorRef& omega, const CVector& values) {
  Bode b{omega, Vector(omega.size()), Vector(omega.size())};
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (Eigen::Index k = 0; k < values.size(); ++k) {
    b.magnitude_db(k) = 20.0 * std::log10(std::abs(values(k)));
    double ph = std::arg(values(k)) * kDeg;
    if (k > 0 && std::isfinite(ph) && std::isfinite(b.phase_deg(k - 1))) {
      ph += 360.0 * std::round((b.phase_deg(k - 1) - ph) / 360.0);
    }
    b.phase_deg(k) = ph;
  }
  return b;
}

// Complex polynomial helpers (highest power first).
using CPoly = Eigen::VectorXcd;

CPoly cpoly_mul(const CPoly& p, const CPoly& q) {
  CPoly r = CPoly::Zero(p.size() + q.size() - 1);
  for (Eigen::Index i = 0; i < p.size(); ++i) r.segment(i, q.size()) += p(i) * q;
  return r;
}

// Value and derivative of a real polynomial at a real point (Horner).
void horner(const lti::Polynomial& p, double x, double& value, double& slope) {
  value = 0.0;
  slope = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    slope = slope * x + value;
    value = value * x + p(i);
  }
}

}  // namespace

Complex frequency_point(const lti::Timebase& timebase, double omega) {
  if (timebase.is_discrete()) return std::polar(1.0, omega * timebase.ts());
  return Complex(0.0, omega);
}

CVector freqresp(const lti::TransferFunction& g, const VectorRef& omega) {
  check_omega(omega);
  CVector out(omega.size());
  for (Eigen::Index k = 0; k < omega.size(); ++k) out(k) = g(frequency_point(g.timebase(), omega(k)));
  return out;
}

CVector freqresp(const lti::Zpk& g, const VectorRef& omega) {
  check_omega(omega);
  CVector out(omega.size());
  for (Eigen::Index k = 0; k < omega.size(); ++k) out(k) = g(frequency_point(g.timebase(), omega(k)));
  return out;
}

CVector freqresp(const lti::StateSpace& sys, const VectorRef& omega, Eigen::Index output,
                 Eigen::Index input) {
  if (output < 0 || output >= sys.ny() || input < 0 || input >= sys.nu()) {
    throw DimensionError(
        fmt::format("freqresp: channel ({}, {}) is out of range for a model with {} outputs "
                    "and {} inputs",
                    output, input, sys.ny(), sys.nu()));
  }
  check_omega(omega);
  const Eigen::Index n = sys.nx();
  const CMatrix A = sys.A().cast<Complex>();
  const CVector b = sys.B().col(input).cast<Complex>();
  const Eigen::RowVectorXcd c = sys.C().row(output).cast<Complex>();
  CVector out(omega.size());
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    Complex v = sys.D()(output, input);
    if (n > 0) {
      const CMatrix M = frequency_point(sys.timebase(), omega(k)) * CMatrix::Identity(n, n) - A;
      v += (c * Eigen::PartialPivLU<CMatrix>(M).solve(b))(0);
    }
    out(k) = v;
  }
  return out;
}

Vector log_grid(double w_min, double w_max, Eigen::Index points) {
  check::positive("w_min", w_min);
  check::positive("w_max", w_max);
  if (!(w_min < w_max)) {
    throw InvalidArgument(fmt::format("log_grid: w_min = {} must be below w_max = {}", w_min, w_max));
  }
  if (points < 2) throw InvalidArgument(fmt::format("log_grid: points = {} must be at least 2", points));
  Vector w(points);
  const double a = std::log10(w_min), b = std::log10(w_max);
  for (Eigen::Index k = 0; k < points; ++k) {
    w(k) = std::pow(10.0, a + (b - a) * static_cast<double>(k) / static_cast<double>(points - 1));
  }
  w(0) = w_min;
  w(points - 1) = w_max;
  return w;
}

Bode bode(const lti::TransferFunction& g, const VectorRef& omega) {
  return bode_from(omega, freqresp(g, omega));
}

Bode bode(const lti::StateSpace& sys, const VectorRef& omega, Eigen::Index output, Eigen::Index input) {
  return bode_from(omega, freqresp(sys, omega, output, input));
}

Bode bode(const lti::TransferFunction& g) {
  const bool discrete = g.is_discrete();
  const double nyquist = discrete ? std::numbers::pi / g.ts() : std::numeric_limits<double>::infinity();
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  auto feature = [&](Complex r) {
    const double m = discrete ? std::abs(std::log(r)) / g.ts() : std::abs(r);
    if (m > 0.0 && std::isfinite(m)) {
      lo = std::min(lo, m);
      hi = std::max(hi, m);
    }
  };
  for (auto r : pole(g)) feature(r);
  for (auto r : zero(g)) feature(r);
  if (hi == 0.0) {
    lo = 1.0;
    hi = 1.0;
  }
  double w_min = std::pow(10.0, std::floor(std::log10(lo)) - 1.0);
  double w_max = std::pow(10.0, std::ceil(std::log10(hi)) + 1.0);
  if (discrete) {
    w_max = nyquist;
    w_min = std::min(w_min, nyquist / 100.0);
  }
  const double decades = std::log10(w_max / w_min);
  const auto points = static_cast<Eigen::Index>(std::ceil(50.0 * decades)) + 1;
  const Vector w = log_grid(w_min, w_max, std::max<Eigen::Index>(points, 2));
  return bode(g, w);
}

ComplexPolynomial on_imaginary_axis(const lti::Polynomial& p) {
  const Eigen::Index d = p.size() - 1;
  ComplexPolynomial out{lti::Polynomial::Zero(p.size()), lti::Polynomial::Zero(p.size())};
  for (Eigen::Index i = 0; i <= d; ++i) {
    const Eigen::Index k = d - i;  // power of s
    // j^k: 1, j, -1, -j.
    switch (k % 4) {
      case 0:
        out.re(i) = p(i);
        break;
      case 1:
        out.im(i) = p(i);
        break;
      case 2:
        out.re(i) = -p(i);
        break;
      default:
        out.im(i) = -p(i);
        break;
    }
  }
  return out;
}

ComplexPolynomial on_unit_circle(const lti::Polynomial& p_in, Eigen::Index m) {
  const lti::Polynomial p = lti::poly_trim(p_in);
  const Eigen::Index d = p.size() - 1;
  if (m < d) {
    throw InvalidArgument(
        fmt::format("on_unit_circle: m = {} is below the degree {} of the polynomial", m, d));
  }
  CPoly plus(2), minus(2);  // 1 + j v and 1 - j v, highest power first
  plus << Complex(0, 1), Complex(1, 0);
  minus << Complex(0, -1), Complex(1, 0);
  CPoly acc = CPoly::Zero(m + 1);
  for (Eigen::Index i = 0; i <= d; ++i) {
    const Eigen::Index k = d - i;  // power of z
    CPoly term = CPoly::Constant(1, Complex(p(i), 0.0));
    for (Eigen::Index q = 0; q < k; ++q) term = cpoly_mul(term, plus);
    for (Eigen::Index q = 0; q < m - k; ++q) term = cpoly_mul(term, minus);
    acc += term;
  }
  return ComplexPolynomial{acc.real(), acc.imag()};
}

Vector nonnegative_real_roots(const lti::Polynomial& p_in) {
  const lti::Polynomial p = lti::poly_trim(p_in);
  std::vector<double> roots;
  if (p.cwiseAbs().maxCoeff() == 0.0) return Vector(0);
  Eigen::Index d = p.size() - 1;
  Eigen::Index zeros = 0;
  while (zeros < d && p(d - zeros) == 0.0) ++zeros;
  if (zeros > 0) roots.push_back(0.0);
  const lti::Polynomial q = p.head(p.size() - zeros);
  d = q.size() - 1;
  if (d > 0) {
    const double sigma = std::pow(std::abs(q(d)) / std::abs(q(0)), 1.0 / static_cast<double>(d));
    lti::Polynomial c(q.size());
    for (Eigen::Index i = 0; i <= d; ++i) c(i) = q(i) * std::pow(sigma, -static_cast<double>(i)) / q(0);
    const CVector ys = lti::poly_roots(c);
    for (auto y : ys) {
      const Complex x = sigma * y;
      if (std::abs(x.imag()) > 1e-6 * std::abs(x)) continue;
      double r = x.real();
      // Newton polishing in real arithmetic; a double root (p' ~ 0) keeps the eigenvalue estimate.
      double xr = r;
      for (int it = 0; it < 60; ++it) {
        double v, s;
        horner(q, xr, v, s);
        if (v == 0.0 || s == 0.0) break;
        const double step = v / s;
        xr -= step;
        if (std::abs(step) <= 4.0 * std::numeric_limits<double>::epsilon() * std::abs(xr)) break;
      }
      if (std::isfinite(xr) && std::abs(xr - r) <= 1e-3 * std::max(std::abs(r), sigma)) r = xr;
      if (r > 0.0) roots.push_back(r);
    }
  }
  std::sort(roots.begin(), roots.end());
  // A multiple root comes back as a cluster (spread ~ eps^(1/multiplicity)): merged into one.
  std::vector<double> distinct;
  for (double r : roots) {
    if (distinct.empty() || std::abs(r - distinct.back()) > 1e-7 * std::abs(r)) {
      distinct.push_back(r);
    } else {
      distinct.back() = 0.5 * (distinct.back() + r);
    }
  }
  Vector out(static_cast<Eigen::Index>(distinct.size()));
  for (size_t i = 0; i < distinct.size(); ++i) out(static_cast<Eigen::Index>(i)) = distinct[i];
  return out;
}

}  // namespace motobalance::analysis
