// Exact imaginary-axis crossings of the proportional loop and the Ziegler-Nichols rules.
#include "motobalance/design/ziegler_nichols.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "motobalance/analysis/frequency.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/analysis/stability.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/polynomial.hpp"

namespace motobalance::design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

lti::Polynomial derivative(const lti::Polynomial& p) {
  const Eigen::Index d = p.size() - 1;
  if (d <= 0) return lti::Polynomial::Zero(1);
  lti::Polynomial r(d);
  for (Eigen::Index i = 0; i < d; ++i) r(i) = p(i) * static_cast<double>(d - i);
  return r;
}

void check_plant(const lti::TransferFunction& G, const char* what) {
  lti::require_continuous(G.timebase(), what);
  if (lti::poly_trim(G.num()).cwiseAbs().maxCoeff() == 0.0) {
    throw InvalidArgument(fmt::format("{}: the plant's numerator is zero, no gain moves its poles", what));
  }
}

lti::Polynomial characteristic(const lti::TransferFunction& G, double K) {
  return lti::poly_add(G.den(), K * G.num());
}

CVector closed_loop_roots(const lti::TransferFunction& G, double K) {
  return analysis::sort_desc_real(lti::poly_roots(characteristic(G, K)));
}

bool stable_at(const lti::TransferFunction& G, double K) {
  return analysis::classify(closed_loop_roots(G, K), G.timebase()) == analysis::Stability::kStable;
}

std::string describe(const std::vector<GainInterval>& iv) {
  if (iv.empty()) return "no proportional gain stabilizes the loop";
  std::string s = "proportional gains stabilize the loop exactly for K in ";
  for (size_t i = 0; i < iv.size(); ++i) {
    if (i > 0) s += " and ";
    s += fmt::format("({:.8g}, {:.8g})", iv[i].lower, iv[i].upper);
  }
  return s;
}

}  // namespace

std::vector<AxisCrossing> axis_crossings(const lti::TransferFunction& G) {
  check_plant(G, "axis_crossings");
  const auto n = analysis::on_imaginary_axis(G.num());
  const auto d = analysis::on_imaginary_axis(G.den());
  const lti::Polynomial e = lti::poly_add(lti::poly_mul(d.re, n.im), -lti::poly_mul(d.im, n.re));
  Vector ws;
  if (lti::poly_trim(e).cwiseAbs().maxCoeff() == 0.0) {
    ws = Vector::Zero(1);  // den / num real for every w: only w = 0 can be told apart
  } else {
    ws = analysis::nonnegative_real_roots(e);
  }
  const lti::Polynomial dnum = derivative(G.num()), dden = derivative(G.den());
  std::vector<AxisCrossing> out;
  for (double w : ws) {
    const Complex s(0.0, w);
    const Complex nv = lti::poly_eval(G.num(), s), dv = lti::poly_eval(G.den(), s);
    // A zero of G on the axis (to rounding: |num(jw)| within 1e-12 of the sum of its terms' sizes):
    // no finite gain puts a root there. The motorcycle's exact model has its zero at s = 0.
    const lti::Polynomial abs_num = G.num().cwiseAbs();
    if (std::abs(nv) <= 1e-12 * std::abs(lti::poly_eval(abs_num, Complex(std::max(std::abs(w), 1.0), 0.0))))
      continue;
    const Complex k = -dv / nv;
    if (std::abs(k.imag()) > 1e-6 * std::abs(k)) continue;  // spurious root of the eliminant
    const double K = k.real();
    const Complex slope = lti::poly_eval(dden, s) + K * lti::poly_eval(dnum, s);
    AxisCrossing c{K, w, Complex(0.0, 0.0), CrossingDirection::kTouches};
    if (std::abs(slope) >
        1e-12 * (std::abs(lti::poly_eval(dden, s)) + std::abs(K * lti::poly_eval(dnum, s)))) {
      c.root_velocity = -nv / slope;
      const double re = c.root_velocity.real();
      if (re > 1e-9 * std::abs(c.root_velocity)) c.direction = CrossingDirection::kEntersRhp;
      if (re < -1e-9 * std::abs(c.root_velocity)) c.direction = CrossingDirection::kLeavesRhp;
    } else {
      c.root_velocity = Complex(std::numeric_limits<double>::quiet_NaN(), 0.0);
    }
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [](const AxisCrossing& a, const AxisCrossing& b) { return a.gain < b.gain; });
  return out;
}

std::vector<GainInterval> stabilizing_gains(const lti::TransferFunction& G) {
  const std::vector<AxisCrossing> crossings = axis_crossings(G);
  std::vector<double> b;
  b.reserve(crossings.size() + 1);
  for (const auto& c : crossings) b.push_back(c.gain);
  if (lti::poly_degree(G.num()) == lti::poly_degree(G.den())) b.push_back(-1.0 / lti::poly_trim(G.num())(0));
  std::sort(b.begin(), b.end());
  b.erase(
      std::unique(b.begin(), b.end(),
                  [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(std::abs(x), 1.0); }),
      b.end());
  std::vector<GainInterval> iv;
  if (b.empty()) {
    if (stable_at(G, 0.0)) iv.push_back({-kInf, kInf});
    return iv;
  }
  auto test = [&](double lo, double hi, double at) {
    if (stable_at(G, at)) iv.push_back({lo, hi});
  };
  test(-kInf, b.front(), b.front() - std::max(1.0, std::abs(b.front())));
  for (size_t i = 0; i + 1 < b.size(); ++i) test(b[i], b[i + 1], 0.5 * (b[i] + b[i + 1]));
  test(b.back(), kInf, b.back() + std::max(1.0, std::abs(b.back())));
  return iv;
}

ZieglerNicholsResult ziegler_nichols(const lti::TransferFunction& G, GainSign sign) {
  check_plant(G, "ziegler_nichols");
  ZieglerNicholsResult r;
  r.crossings = axis_crossings(G);
  r.stabilizing = stabilizing_gains(G);
  double sgn = 1.0;
  if (sign == GainSign::kNegative) sgn = -1.0;
  if (sign == GainSign::kAuto) sgn = lti::poly_trim(G.num())(0) < 0.0 ? -1.0 : 1.0;
  const char* sign_word = sgn > 0 ? "positive" : "negative";

  const AxisCrossing* first = nullptr;
  for (const auto& c : r.crossings) {
    if (c.gain * sgn > 0.0 && (first == nullptr || std::abs(c.gain) < std::abs(first->gain))) first = &c;
  }
  const std::string range = describe(r.stabilizing);
  if (first == nullptr) {
    r.reason = fmt::format(
        "no {} gain puts a closed-loop root on the imaginary axis, so there is no "
        "ultimate gain; {}",
        sign_word, range);
    return r;
  }
  r.Ku = first->gain;
  const double lo = std::min(0.0, *r.Ku), hi = std::max(0.0, *r.Ku);
  for (const auto& iv : r.stabilizing)
    r.premise_holds = r.premise_holds || (iv.lower <= lo && iv.upper >= hi);
  r.boundary_poles = closed_loop_roots(G, *r.Ku);
  double best = -kInf;
  for (auto p : r.boundary_poles) {
    if (std::abs(p.imag()) > 1e-9 * std::max(1.0, std::abs(p)) && p.real() > best) {
      best = p.real();
      r.boundary_oscillation_period = 2.0 * std::numbers::pi / std::abs(p.imag());
    }
  }
  std::string what;
  if (first->frequency > 0.0) {
    r.Pu = 2.0 * std::numbers::pi / first->frequency;
    what = fmt::format(
        "the first {} gain with a root on the imaginary axis is Ku = {:.8g}, roots +-{:.8g}i, "
        "a sustained oscillation of period Pu = {:.8g} s",
        sign_word, *r.Ku, first->frequency, *r.Pu);
  } else {
    what = fmt::format(
        "the first {} gain with a root on the imaginary axis is K = {:.8g}, where a real root "
        "passes through s = 0: no sustained oscillation, so there is no ultimate period",
        sign_word, *r.Ku);
    if (r.boundary_oscillation_period) {
      what += fmt::format(" (the least damped oscillating poles there have period {:.8g} s)",
                          *r.boundary_oscillation_period);
    }
  }
  const std::string premise =
      r.premise_holds ? "the loop is stable for every gain between 0 and Ku, as the method presumes"
                      : "the loop is NOT stable for the gains between 0 and Ku, so the ultimate-cycle "
                        "premise (stable at small gains, unstable beyond Ku) fails";
  r.reason = fmt::format("{}; {}; {}", what, premise, range);
  return r;
}

ZieglerNicholsResult ziegler_nichols(const lti::StateSpace& G, GainSign sign) {
  lti::require_siso(G, "ziegler_nichols");
  return ziegler_nichols(lti::tf(G), sign);
}

ZieglerNicholsGains ziegler_nichols_gains(ZieglerNicholsRule rule, double Ku, double Pu) {
  check::finite("Ku", Ku);
  if (Ku == 0.0) throw InvalidArgument("Ku = 0: the ultimate gain must be non-zero");
  check::positive("Pu", Pu);
  ZieglerNicholsGains g{0.0, std::nullopt, std::nullopt, 0.0, 0.0};
  switch (rule) {
    case ZieglerNicholsRule::kP:
      g.Kp = 0.5 * Ku;
      break;
    case ZieglerNicholsRule::kPI:
      g.Kp = 0.45 * Ku;
      g.Ti = Pu / 1.2;
      break;
    case ZieglerNicholsRule::kPD:
      g.Kp = 0.8 * Ku;
      g.Td = Pu / 8.0;
      break;
    case ZieglerNicholsRule::kPID:
      g.Kp = 0.6 * Ku;
      g.Ti = 0.5 * Pu;
      g.Td = Pu / 8.0;
      break;
  }
  if (g.Ti) g.Ki = g.Kp / *g.Ti;
  if (g.Td) g.Kd = g.Kp * *g.Td;
  return g;
}

}  // namespace motobalance::design
