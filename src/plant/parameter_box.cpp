// The eight spread parameters and the interval enclosure of the linear model over a box of them.
#include "motobalance/plant/parameter_box.hpp"

#include <fmt/format.h>

#include "motobalance/core/check.hpp"
#include "motobalance/plant/motorcycle.hpp"

namespace motobalance::plant {

namespace {

void check_box_size(const char* what, const VectorRef& v) {
  if (v.size() != kSpreadParameters) {
    throw DimensionError(fmt::format("{}: {} entries, expected {} (one per spread parameter)", what, v.size(),
                                     kSpreadParameters));
  }
}

// The interval of nominal (1 + [lo, hi]): the factor's ends are exact doubles, the product
// rounded outward.
Interval scaled(double nominal, double lo, double hi) {
  return Interval(nominal) * (Interval(1.0) + Interval(lo, hi));
}

// A (a_matrix) or B of (2.14) from enclosed entries.
IntervalMatrix entries_matrix(const LinearEntries<Interval>& e, bool a_matrix) {
  const auto put = [](IntervalMatrix& m, int r, int c, const Interval& v) {
    m.mid(r, c) = v.mid();
    m.radius(r, c) = v.radius();
  };
  IntervalMatrix m{Matrix::Zero(3, a_matrix ? 3 : 1), Matrix::Zero(3, a_matrix ? 3 : 1)};
  if (a_matrix) {
    m.mid(0, 1) = 1.0;  // eq. (2.14): θ' = θ̇ exactly
    put(m, 1, 0, e.a10);
    put(m, 1, 2, e.a12);
    put(m, 2, 0, e.a20);
    put(m, 2, 2, e.a22);
  } else {
    put(m, 1, 0, e.b1);
    put(m, 2, 0, e.b2);
  }
  return m;
}

}  // namespace

const std::array<std::string_view, kSpreadParameters>& spread_parameter_names() {
  static constexpr std::array<std::string_view, kSpreadParameters> names{"m_r",   "m_w",   "l_AB", "l_AC",
                                                                         "I_r_B", "I_w_C", "K_e",  "R_m"};
  return names;
}

RobotParameters scaled_parameters(const RobotParameters& nominal, const VectorRef& t) {
  check_box_size("scaled_parameters", t);
  RobotParameters p = nominal;
  p.m_r = nominal.m_r * (1.0 + t(0));
  p.m_w = nominal.m_w * (1.0 + t(1));
  p.l_AB = nominal.l_AB * (1.0 + t(2));
  p.l_AC = nominal.l_AC * (1.0 + t(3));
  p.I_r_B = nominal.I_r_B * (1.0 + t(4));
  p.I_w_C = nominal.I_w_C * (1.0 + t(5));
  p.K_e = nominal.K_e * (1.0 + t(6));
  p.K_t = nominal.K_t * (1.0 + t(6));
  p.R_m = nominal.R_m * (1.0 + t(7));
  p.validate();
  return p;
}

LinearEnclosure linear_enclosure(const RobotParameters& nominal, const VectorRef& lo, const VectorRef& hi) {
  check_box_size("linear_enclosure: lo", lo);
  check_box_size("linear_enclosure: hi", hi);
  for (int i = 0; i < kSpreadParameters; ++i) {
    if (!(lo(i) > -1.0 && lo(i) <= hi(i) && std::isfinite(hi(i)))) {
      throw InvalidArgument(
          fmt::format("linear_enclosure: {} has the box [{}, {}]: it must have -1 < lo <= hi",
                      spread_parameter_names()[static_cast<size_t>(i)], lo(i), hi(i)));
    }
  }
  nominal.validate();
  const auto at = [&](double v, int i) { return scaled(v, lo(i), hi(i)); };
  LinearEnclosure out;
  const LinearEntries<Interval> entries = linear_entries<Interval>(
      at(nominal.m_r, 0), at(nominal.m_w, 1), at(nominal.l_AB, 2), at(nominal.l_AC, 3), at(nominal.I_r_B, 4),
      at(nominal.I_w_C, 5), at(nominal.K_e, 6), at(nominal.K_t, 6), at(nominal.R_m, 7), Interval(nominal.g));
  out.A = entries_matrix(entries, true);
  out.B = entries_matrix(entries, false);
  // Parameter i's derivative: d(nominal_j (1 + t_j))/dt_i = nominal_j when j's factor is t_i.
  for (int i = 0; i < kSpreadParameters; ++i) {
    const auto dual = [&](double v, int j) { return IntervalDual(at(v, j), Interval(j == i ? v : 0.0)); };
    const LinearEntries<IntervalDual> e = linear_entries<IntervalDual>(
        dual(nominal.m_r, 0), dual(nominal.m_w, 1), dual(nominal.l_AB, 2), dual(nominal.l_AC, 3),
        dual(nominal.I_r_B, 4), dual(nominal.I_w_C, 5), dual(nominal.K_e, 6), dual(nominal.K_t, 6),
        dual(nominal.R_m, 7), IntervalDual(nominal.g));
    const LinearEntries<Interval> d{e.a10.d, e.a12.d, e.a20.d, e.a22.d, e.b1.d, e.b2.d};
    IntervalMatrix dA = entries_matrix(d, true);
    dA.mid(0, 1) = 0.0;  // A(0, 1) = 1 does not move
    out.dA.push_back(std::move(dA));
    out.dB.push_back(entries_matrix(d, false));
  }
  return out;
}

}  // namespace motobalance::plant
