// A closed interval of reals with outward rounding: every operation returns an interval that holds
// the exact result for every pair of points of its operands, whatever the rounding of the
// operation, so formulas evaluated in it give rigorous enclosures (docs/robust.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "motobalance/core/error.hpp"
#include "motobalance/core/types.hpp"

namespace motobalance {

/// [lo, hi] with lo <= hi, both finite. Arithmetic rounds outward: the result of a round-to-nearest
/// operation is within half an ulp of the exact one, so moving each end one ulp outward
/// (std::nextafter) encloses it (R. E. Moore, R. B. Kearfott, M. J. Cloud, "Introduction to
/// Interval Analysis", SIAM 2009, ch. 2-3, with this rounding in place of directed rounding modes).
/// A double converts to the point interval [v, v] (so a formula written for a scalar S takes
/// literals). Throws InvalidArgument for an end that is not finite, lo > hi, or a division by an
/// interval that holds 0.
class Interval {
 public:
  Interval() = default;
  // NOLINTNEXTLINE(google-explicit-constructor): a formula templated on the scalar takes literals.
  Interval(double v) : Interval(v, v) {}
  /// [lo, hi]; throws InvalidArgument unless both are finite and lo <= hi.
  Interval(double lo, double hi) : lo_(lo), hi_(hi) {
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi))
      throw InvalidArgument("Interval: the ends must be finite with lo <= hi");
  }

  double lo() const { return lo_; }
  double hi() const { return hi_; }
  /// A point inside the interval, the midpoint to rounding.
  double mid() const { return std::clamp(lo_ + 0.5 * (hi_ - lo_), lo_, hi_); }
  /// A radius r with [mid() - r, mid() + r] holding the interval (rounded up).
  double radius() const {
    const double m = mid();
    return std::nextafter(std::max(m - lo_, hi_ - m), std::numeric_limits<double>::infinity());
  }
  /// The largest |v| of the interval.
  double mag() const { return std::max(std::abs(lo_), std::abs(hi_)); }
  bool contains(double v) const { return lo_ <= v && v <= hi_; }

  friend Interval operator+(const Interval& a, const Interval& b) {
    return outward(a.lo_ + b.lo_, a.hi_ + b.hi_);
  }
  friend Interval operator-(const Interval& a, const Interval& b) {
    return outward(a.lo_ - b.hi_, a.hi_ - b.lo_);
  }
  friend Interval operator-(const Interval& a) { return Interval(-a.hi_, -a.lo_); }  // exact
  friend Interval operator*(const Interval& a, const Interval& b) {
    const double p[4] = {a.lo_ * b.lo_, a.lo_ * b.hi_, a.hi_ * b.lo_, a.hi_ * b.hi_};
    return outward(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
  }
  friend Interval operator/(const Interval& a, const Interval& b) {
    if (b.contains(0.0)) throw InvalidArgument("Interval: division by an interval that holds 0");
    const double q[4] = {a.lo_ / b.lo_, a.lo_ / b.hi_, a.hi_ / b.lo_, a.hi_ / b.hi_};
    return outward(*std::min_element(q, q + 4), *std::max_element(q, q + 4));
  }

 private:
  // The ends of a rounded result moved one ulp outward (a product or quotient of exact zeros and
  // exact results is widened too: harmless, and it keeps one rule).
  static Interval outward(double lo, double hi) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    return Interval(std::nextafter(lo, -kInf), std::nextafter(hi, kInf));
  }

  double lo_ = 0.0, hi_ = 0.0;
};

/// An entrywise enclosure of a set of matrices: every member X has |X_ij - mid_ij| <= radius_ij.
/// `mid` and `radius` have the same size; radius >= 0.
struct IntervalMatrix {
  Matrix mid, radius;
};

}  // namespace motobalance
