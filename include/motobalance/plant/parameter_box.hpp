// The linearization (2.14) written once on the scalar, so that the same formulas give the model of
// one robot (double) and a rigorous enclosure of the models of every robot in a box of parameters
// (Interval); and the eight physical parameters a spread moves (robot::MonteCarloOptions).
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "motobalance/core/interval.hpp"
#include "motobalance/core/types.hpp"
#include "motobalance/plant/robot.hpp"

namespace motobalance::plant {

/// The entries of A and B of eq. (2.14) that are not 0 or 1 (A(0, 1) = 1):
/// with A_1 = m_r l_AB^2 + m_w l_AC^2 + I_r^B + I_w^C, B_1 = m_r l_AB + m_w l_AC, J = A_1 - I_w^C,
/// k_m = K_t / R_m:
///   a10 = g B_1 / J, a12 = k_m K_e / J, a20 = -g B_1 / J, a22 = -A_1 k_m K_e / (I_w^C J),
///   b1 = -k_m / J, b2 = A_1 k_m / (I_w^C J).
template <class S>
struct LinearEntries {
  S a10, a12, a20, a22, b1, b2;
};

/// LinearEntries from the parameters, in scalar S (double: Motorcycle::linearize; Interval: an
/// enclosure over intervals of the parameters). The order of the operations is the one
/// Motorcycle::linearize has always used, so the double path gives the same bits.
template <class S>
LinearEntries<S> linear_entries(const S& m_r, const S& m_w, const S& l_AB, const S& l_AC, const S& I_r_B,
                                const S& I_w_C, const S& K_e, const S& K_t, const S& R_m, const S& g) {
  const S a1 = m_r * l_AB * l_AB + m_w * l_AC * l_AC + I_r_B + I_w_C;
  const S b1 = m_r * l_AB + m_w * l_AC;
  const S J = a1 - I_w_C;
  const S km = K_t / R_m;
  return {g * b1 / J, km * K_e / J,         -(g * b1) / J, -(a1 * km * K_e) / (I_w_C * J),
          -km / J,    a1 * km / (I_w_C * J)};
}

/// The number of physical parameters a spread moves.
inline constexpr int kSpreadParameters = 8;

/// Their names in order: m_r, m_w, l_AB, l_AC, I_r_B, I_w_C, K_e (K_e = K_t, one factor), R_m
/// (the order of robot::monte_carlo_draw).
const std::array<std::string_view, kSpreadParameters>& spread_parameter_names();

/// `nominal` with parameter i multiplied by (1 + t(i)) (t: kSpreadParameters entries; K_e and K_t
/// both by (1 + t(6))). Throws DimensionError for t's size, InvalidArgument when a parameter
/// becomes invalid (RobotParameters::validate).
RobotParameters scaled_parameters(const RobotParameters& nominal, const VectorRef& t);

/// A value and its derivative with respect to one parameter, both enclosed (forward-mode
/// differentiation in Interval arithmetic), for linear_entries.
struct IntervalDual {
  Interval v, d;
  IntervalDual(double c) : v(c), d(0.0) {}  // NOLINT(google-explicit-constructor): literals
  IntervalDual(Interval value, Interval derivative) : v(value), d(derivative) {}
  friend IntervalDual operator+(const IntervalDual& a, const IntervalDual& b) {
    return {a.v + b.v, a.d + b.d};
  }
  friend IntervalDual operator-(const IntervalDual& a, const IntervalDual& b) {
    return {a.v - b.v, a.d - b.d};
  }
  friend IntervalDual operator-(const IntervalDual& a) { return {-a.v, -a.d}; }
  friend IntervalDual operator*(const IntervalDual& a, const IntervalDual& b) {
    return {a.v * b.v, a.d * b.v + a.v * b.d};
  }
  friend IntervalDual operator/(const IntervalDual& a, const IntervalDual& b) {
    return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)};
  }
};

/// An entrywise enclosure of A and B of (2.14) over every robot whose parameter i is
/// nominal_i (1 + t_i) with t_i in [lo(i), hi(i)] (K_e and K_t one factor, enclosed as two
/// independent ones: wider, still rigorous): linear_entries in Interval arithmetic; and of their
/// derivatives ∂A/∂t_i, ∂B/∂t_i over the same box (`dA[i]`, `dB[i]`, linear_entries in
/// IntervalDual; K_e and K_t both depend on t_6).
/// Throws DimensionError for the sizes, InvalidArgument unless -1 < lo(i) <= hi(i).
struct LinearEnclosure {
  IntervalMatrix A, B;
  std::vector<IntervalMatrix> dA{}, dB{};
};
LinearEnclosure linear_enclosure(const RobotParameters& nominal, const VectorRef& lo, const VectorRef& hi);

}  // namespace motobalance::plant
