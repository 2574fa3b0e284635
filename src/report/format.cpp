// Number and model formatting for reports.
#include "motobalance/report/format.hpp"

#include <fmt/format.h>

#include <cmath>

namespace motobalance::report {

double chop(double v, double scale) { return std::abs(v) <= 1e-12 * scale ? 0.0 : v; }

CVector chop(const CVector& v, double scale) {
  CVector out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i)
    out(i) = Complex(chop(v(i).real(), scale), chop(v(i).imag(), scale));
  return out;
}

std::string num(double v, int digits) {
  if (v == 0.0) return "0";
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  return fmt::format("{:.{}g}", v, digits);
}

std::string complex(Complex c, int digits) {
  // An imaginary part below half a unit of the last digit printed for |c| prints as a real number:
  // at 4 digits 0.9065 + 5.5e-05i cannot be told from 0.9065 - 5.5e-05i or from two real poles
  // 0.90652 and 0.90648, and a double pole that rounding splits one way or the other (a pair of
  // reals, a complex pair) prints alike.
  const double half_unit = 0.5 * std::abs(c) * std::pow(10.0, 1 - digits);
  if (std::abs(c.imag()) < half_unit) return num(c.real(), digits);
  return fmt::format("{} {} {}i", num(c.real(), digits), c.imag() < 0 ? "-" : "+",
                     num(std::abs(c.imag()), digits));
}

std::string poly(const Vector& p_in, const std::string& var, int digits) {
  const double scale = p_in.size() ? p_in.cwiseAbs().maxCoeff() : 0.0;
  Vector p = p_in;
  for (auto& c : p) c = chop(c, scale);
  std::string out;
  const Eigen::Index n = p.size() - 1;
  for (Eigen::Index i = 0; i <= n; ++i) {
    const double c = p(i);
    if (c == 0.0 && n > 0) continue;
    const Eigen::Index power = n - i;
    std::string mag = num(std::abs(c), digits);
    std::string term;
    if (power == 0) {
      term = mag;
    } else {
      term = fmt::format("{}{}{}", mag == "1" ? std::string() : mag + " ", var,
                         power > 1 ? fmt::format("^{}", power) : std::string());
    }
    if (out.empty()) {
      out = fmt::format("{}{}", c < 0 ? "-" : "", term);
    } else {
      out += fmt::format(" {} {}", c < 0 ? '-' : '+', term);
    }
  }
  return out.empty() ? "0" : out;
}

std::string transfer_function(const lti::TransferFunction& g, int digits) {
  const std::string var = g.is_discrete() ? "z" : "s";
  return fmt::format("({}) / ({})", poly(g.num(), var, digits), poly(g.den(), var, digits));
}

namespace {

std::string factors(const CVector& roots, const std::string& var, int digits) {
  std::string out;
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    const Complex r = roots(i);
    if (r.imag() < 0) continue;  // printed with its conjugate
    if (r.imag() > 0) {
      // (s^2 - 2 Re r s + |r|^2)
      Vector q(3);
      q << 1.0, -2.0 * r.real(), std::norm(r);
      out += fmt::format("({})", poly(q, var, digits));
    } else if (r.real() == 0.0) {
      out += var;
    } else {
      out += fmt::format("({} {} {})", var, r.real() < 0 ? "+" : "-", num(std::abs(r.real()), digits));
    }
  }
  return out.empty() ? "1" : out;
}

}  // namespace

std::string zpk(const lti::Zpk& g, int digits) {
  const std::string var = g.timebase().is_discrete() ? "z" : "s";
  double scale = 0;
  for (auto v : g.zeros()) scale = std::max(scale, std::abs(v));
  for (auto v : g.poles()) scale = std::max(scale, std::abs(v));
  return fmt::format("{} {} / ({})", num(g.gain(), digits), factors(chop(g.zeros(), scale), var, digits),
                     factors(chop(g.poles(), scale), var, digits));
}

std::string matrix(const Matrix& m, int digits) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      out += fmt::format("{}{}", j ? ", " : "", num(m(i, j), digits));
    if (i + 1 < m.rows()) out += "; ";
  }
  return out + "]";
}

}  // namespace motobalance::report
