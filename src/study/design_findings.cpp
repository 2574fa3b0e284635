// Findings of chapters 3-5, as data computed from the design results (report::finding_text phrases
// them).
#include <fmt/format.h>

#include <cmath>

#include "motobalance/design/bryson.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::study {

namespace {

std::int64_t count(size_t n) { return static_cast<std::int64_t>(n); }

// A finding about design `d`, at `where`, referring to where the thesis has the design.
Finding about(const DesignResult& d, const std::string& where, FindingKind kind) {
  Finding f{where};
  f.kind = kind;
  if (!d.spec.thesis.empty()) f.refs.push_back(d.spec.thesis);
  return f;
}

// §3.1.2. Values: printed_Ku, printed_Pu (as printed, when the study gives them), reason (the
// design layer's words on Ku and Pu), error (why the step could not run on this model, only then),
// boundary_period (the lightly damped pair's period at the
// boundary gain, when there is one). Items: crossing.<n> (gain, frequency: where the roots of
// the proportional loop cross the imaginary axis), stabilizing.<n> (lower, upper: a stabilizing
// gain interval, +-inf at its open ends, null in JSON), boundary_pole.<n> (s: the closed-loop poles at Ku).
Finding ziegler_nichols_finding(const Reproduction& r) {
  const auto& zn = r.ziegler_nichols;
  Finding f{"§3.1.2, Ziegler-Nichols"};
  f.kind = FindingKind::kZieglerNichols;
  f.refs = {"§3.1.2"};
  for (const char* key : {"Ku", "Pu"}) {
    const std::string k = std::string("zn.") + key;
    if (r.printed.contains(k)) f.values.add(std::string("printed_") + key, r.printed.at(k)[0][0].text);
  }
  f.values.add("reason", zn.reason);
  if (!r.ziegler_nichols_error.empty()) f.values.add("error", r.ziegler_nichols_error);
  if (zn.boundary_oscillation_period) f.values.add("boundary_period", *zn.boundary_oscillation_period);
  for (size_t i = 0; i < zn.crossings.size(); ++i) {
    FindingItem item{fmt::format("crossing.{}", i + 1)};
    item.values.add("gain", zn.crossings[i].gain).add("frequency", zn.crossings[i].frequency);
    f.items.push_back(std::move(item));
  }
  for (size_t i = 0; i < zn.stabilizing.size(); ++i) {
    FindingItem item{fmt::format("stabilizing.{}", i + 1)};
    item.values.add("lower", zn.stabilizing[i].lower).add("upper", zn.stabilizing[i].upper);
    f.items.push_back(std::move(item));
  }
  for (Eigen::Index i = 0; i < zn.boundary_poles.size(); ++i) {
    FindingItem item{fmt::format("boundary_pole.{}", i + 1)};
    item.values.add("s", zn.boundary_poles(i));
    f.items.push_back(std::move(item));
  }
  return f;
}

// Printed poles (Tables 4.12, 4.14) as printed: "-1735, -48.35 + 0.7i".
std::string printed_list(const PrintedMatrix& p) {
  std::string out;
  for (const auto& row : p) {
    out += out.empty() ? "" : ", ";
    out += row.size() == 2 && row[1].value != 0
               ? fmt::format("{} {} {}i", row[0].text, row[1].value < 0 ? "-" : "+",
                             row[1].text.substr(row[1].text[0] == '-' ? 1 : 0))
               : row[0].text;
  }
  return out;
}

// Tables 4.12, 4.14: the design's observer (N x the computed controller poles) beside the thesis's
// (at its printed poles, N x its printed, rounded controller poles). Values: factor, printed_poles
// (as printed), L_reproduced (the L rows, at the printed poles, within rounding), and with an
// impulse θ: theta_min, theta_max (the design's), variant_theta_min, variant_theta_max. Items:
// pole.<i> (design: the design's observer pole), L.<i> (printed_poles: L at the printed poles,
// design: the design's L, relative: design / printed_poles - 1).
// Then printed observer poles that are not N x the controller's printed poles (Table 4.14's -101):
// values factor, controller, L_reproduced; items off.<i> (printed, controller_pole: the printed
// controller pole, n_times: N x it), L.<i> (at_n_times: L with N x the printed controller poles).
std::vector<Finding> printed_poles_findings(const Reproduction& r, const DesignResult& d,
                                            const std::string& where) {
  const auto* typed = std::get_if<CompensatorDesign>(&d.design);
  if (typed == nullptr || !typed->printed_poles) return {};
  const PrintedPolesObserver& v = *typed->printed_poles;
  const auto& spec = d.spec.get<CompensatorSpec>();
  const double N = spec.observer_factor;
  bool L_reproduced = d.spec.printed.count("L") > 0;
  for (const Comparison& cmp : d.comparisons)
    if (cmp.quantity.rfind("L(", 0) == 0)
      L_reproduced = L_reproduced && (cmp.within_rounding || cmp.truncated);
  const ResponseResult* theta = nullptr;
  for (const auto& x : d.responses)
    if (x.name == "impulse.theta") theta = &x;
  std::vector<Finding> out;
  Finding f = about(d, where, FindingKind::kPrintedPolesObserver);
  f.refs.push_back("Tables 4.12, 4.14");
  f.values.add("factor", N)
      .add("printed_poles", printed_list(d.spec.printed.at("observer_poles")))
      .add("L_reproduced", L_reproduced);
  if (theta != nullptr) {
    f.values.add("theta_min", theta->metrics.min)
        .add("theta_max", theta->metrics.max)
        .add("variant_theta_min", v.theta.metrics.min)
        .add("variant_theta_max", v.theta.metrics.max);
  }
  for (Eigen::Index i = 0; i < d.summary().observer_poles.size(); ++i)
    f.items.push_back(
        {fmt::format("pole.{}", i + 1), FindingValues().add("design", d.summary().observer_poles(i))});
  for (Eigen::Index i = 0; i < d.summary().L.size(); ++i) {
    f.items.push_back(
        {fmt::format("L.{}", i + 1), FindingValues()
                                         .add("printed_poles", v.observer.L(i))
                                         .add("design", d.summary().L(i))
                                         .add("relative", d.summary().L(i) / v.observer.L(i) - 1.0)});
  }
  out.push_back(std::move(f));
  const DesignResult* ctrl = nullptr;
  for (const DesignResult& x : r.designs)
    if (x.spec.id == spec.controller) ctrl = &x;
  if (ctrl == nullptr || !ctrl->spec.printed.count("closed_loop_poles")) return out;
  const CVector printed_ctrl = N * [&] {
    const PrintedMatrix& p = ctrl->spec.printed.at("closed_loop_poles");
    CVector w(static_cast<Eigen::Index>(p.size()));
    for (size_t i = 0; i < p.size(); ++i)
      w(static_cast<Eigen::Index>(i)) = Complex(p[i][0].value, p[i].size() == 2 ? p[i][1].value : 0.0);
    return w;
  }();
  // N x a printed pole is exact arithmetic: a printed observer pole that differs from it at all was
  // not computed as N x the printed controller pole.
  Finding g = about(d, where, FindingKind::kPrintedPolesNotNTimes);
  g.refs.push_back("Table 4.14");
  g.values.add("factor", N).add("controller", spec.controller).add("L_reproduced", L_reproduced);
  CVector scaled = v.poles;
  for (Eigen::Index i = 0; i < v.poles.size(); ++i) {
    const Complex p = v.poles(i);
    Eigen::Index best = 0;
    for (Eigen::Index j = 1; j < printed_ctrl.size(); ++j)
      if (std::abs(printed_ctrl(j) - p) < std::abs(printed_ctrl(best) - p)) best = j;
    if (std::abs(printed_ctrl(best) - p) > 1e-9 * std::abs(p)) {
      g.items.push_back({fmt::format("off.{}", i + 1), FindingValues()
                                                           .add("printed", p)
                                                           .add("controller_pole", printed_ctrl(best) / N)
                                                           .add("n_times", printed_ctrl(best))});
      scaled(i) = printed_ctrl(best);
    }
  }
  if (g.items.empty()) return out;
  const design::ObserverResult o = design::observer_gain(r.model.sys.A(), r.model.sys.C(), scaled);
  for (Eigen::Index i = 0; i < o.L.size(); ++i)
    g.items.push_back({fmt::format("L.{}", i + 1), FindingValues().add("at_n_times", o.L(i))});
  out.push_back(std::move(g));
  return out;
}

// Tables 4.2-4.15: a degree cell against the radian cell of the same metric. Consistent when some
// value within the radian cell's rounding, in degrees, rounds or truncates to the degree cell.
// Values: quantity (the radian cell's key), printed_deg, printed_rad (as printed), rad_in_deg (the
// radian cell in degrees), deg_lo, deg_hi (its rounding interval in degrees).
std::vector<Finding> degree_cell_findings(const DesignResult& d, const std::string& where) {
  constexpr double kDeg = 180.0 / M_PI;
  std::vector<Finding> out;
  for (const auto& [key, deg_cell] : d.spec.printed) {
    if (!key.ends_with("_deg")) continue;
    const auto rad_it = d.spec.printed.find(key.substr(0, key.size() - 4));
    if (rad_it == d.spec.printed.end()) continue;
    const PrintedValue& deg = deg_cell[0][0];
    const PrintedValue& rad = rad_it->second[0][0];
    const double lo = (rad.value - rad.half_unit) * kDeg, hi = (rad.value + rad.half_unit) * kDeg;
    const double unit = 2 * deg.half_unit;
    const auto overlaps = [&](double a, double b) { return a <= hi * (1 + 1e-12) && b >= lo * (1 - 1e-12); };
    const bool rounded = overlaps(deg.value - deg.half_unit, deg.value + deg.half_unit);
    // Truncation cuts printed digits, not an integer's placeholder zeros (as compare()).
    const bool truncated = deg.decimals >= 0 && (deg.value >= 0 ? overlaps(deg.value, deg.value + unit)
                                                                : overlaps(deg.value - unit, deg.value));
    if (rounded || truncated) continue;
    Finding f = about(d, where, FindingKind::kDegreeCell);
    f.values.add("quantity", rad_it->first)
        .add("printed_deg", deg.text)
        .add("printed_rad", rad.text)
        .add("rad_in_deg", rad.value * kDeg)
        .add("deg_lo", lo)
        .add("deg_hi", hi);
    out.push_back(std::move(f));
  }
  return out;
}

// §3.1.2.2: a printed rise time that is not the 10-90 % rise time but the peak time. Values:
// response, printed (as printed), peak_time, rise_time (the 10-90 % one).
std::vector<Finding> rise_time_findings(const DesignResult& d, const std::string& where) {
  std::vector<Finding> out;
  for (const Comparison& cmp : d.comparisons) {
    const auto at = cmp.quantity.find(" rise_time");
    if (at == std::string::npos || cmp.within_rounding || cmp.truncated) continue;
    for (const auto& x : d.responses) {
      if (x.name != cmp.quantity.substr(0, at)) continue;
      if (!compare("", cmp.printed, x.metrics.peak_time).within_rounding) continue;
      Finding f = about(d, where, FindingKind::kRiseTimeIsPeakTime);
      f.values.add("response", x.name)
          .add("printed", cmp.printed.text)
          .add("peak_time", x.metrics.peak_time)
          .add("rise_time", cmp.computed);
      out.push_back(std::move(f));
    }
  }
  return out;
}

// Tables 4.2-5.3, "Stability at: 0" of a loop that is not stable: the window ends near 0, the loop does not
// stay. Values: window (s), stability (the loop's verdict). Items: the responses that end within
// the 2 % band (by name, no values).
std::vector<Finding> final_value_findings(const DesignResult& d, const std::string& where) {
  if (d.summary().stability == analysis::Stability::kStable) return {};
  Finding f = about(d, where, FindingKind::kFinalValueHidesLoop);
  for (const Comparison& cmp : d.comparisons)
    if (cmp.quantity.find("final value") != std::string::npos && cmp.within_rounding)
      f.items.push_back(FindingItem{cmp.quantity.substr(0, cmp.quantity.find(" final value"))});
  if (f.items.empty()) return {};
  f.values.add("window", d.spec.window)
      .add("stability", std::string(analysis::to_string(d.summary().stability)));
  return {f};
}

// A closed loop that is not stable. Values: stability, rightmost (the pole with the largest real
// part), integrator_meets_zero (a PID's integrator pole at s = 0 on the plant's zero at s = 0).
// Items: p<n> (s: every closed-loop pole).
Finding not_stable_finding(const Reproduction& r, const DesignResult& d, const std::string& where) {
  Complex worst = d.summary().closed_loop_poles.size() ? d.summary().closed_loop_poles(0) : Complex();
  for (auto p : d.summary().closed_loop_poles)
    if (p.real() > worst.real()) worst = p;
  double scale = 1.0;
  for (auto p : d.summary().closed_loop_poles) scale = std::max(scale, std::abs(p));
  bool origin = false;
  for (auto p : d.summary().closed_loop_poles) origin = origin || std::abs(p) <= 1e-12 * scale;
  bool plant_zero_at_origin = false;
  for (auto z : r.model.zeros) plant_zero_at_origin = plant_zero_at_origin || std::abs(z) <= 1e-12 * scale;
  const bool integrator =
      origin && plant_zero_at_origin && d.spec.is<PidSpec>() && d.spec.get<PidSpec>().pid.Ki != 0;
  Finding f = about(d, where, FindingKind::kNotStable);
  if (integrator) f.refs.push_back("chapter 2");
  f.values.add("stability", std::string(analysis::to_string(d.summary().stability)))
      .add("rightmost", worst)
      .add("integrator_meets_zero", integrator);
  for (Eigen::Index i = 0; i < d.summary().closed_loop_poles.size(); ++i) {
    FindingItem item{fmt::format("p{}", i + 1)};
    item.values.add("s", d.summary().closed_loop_poles(i));
    f.items.push_back(std::move(item));
  }
  return f;
}

// The printed values of `d` beyond rounding: a factor-of-ten finding for each (values quantity,
// printed, computed, ratio = computed / printed) and their count (values off, count, worst.quantity,
// worst.printed, worst.computed: NaN when the metric does not exist, a response that does not settle).
std::vector<Finding> comparison_findings(const DesignResult& d, const std::string& where) {
  std::vector<Finding> out;
  size_t off = 0;
  const Comparison* worst = nullptr;
  double worst_rel = -1;
  for (const Comparison& cmp : d.comparisons) {
    if (cmp.within_rounding || cmp.truncated) continue;
    ++off;
    const double rel = std::abs(cmp.deviation) / std::max(std::abs(cmp.printed.value), 1e-300);
    if (!std::isfinite(cmp.computed) || rel > worst_rel) {
      worst_rel = std::isfinite(cmp.computed) ? rel : 1e300;
      worst = &cmp;
    }
    const double ratio = cmp.computed / cmp.printed.value;
    if (std::isfinite(ratio) && (std::abs(ratio / 10 - 1) < 0.03 || std::abs(ratio * 10 - 1) < 0.03)) {
      Finding f = about(d, where, FindingKind::kFactorOfTen);
      f.values.add("quantity", cmp.quantity)
          .add("printed", cmp.printed.text)
          .add("computed", cmp.computed)
          .add("ratio", ratio);
      out.push_back(std::move(f));
    }
  }
  if (off > 0 && worst != nullptr) {
    Finding f = about(d, where, FindingKind::kNotReproduced);
    f.values.add("off", count(off))
        .add("count", count(d.comparisons.size()))
        .add("worst.quantity", worst->quantity)
        .add("worst.printed", worst->printed.text)
        .add("worst.computed", std::isfinite(worst->computed) ? worst->computed : std::nan(""));
    out.push_back(std::move(f));
  }
  return out;
}

// §4.5: Bryson's rule against the weights the design computes with. Values: rule.Q11, rule.Q22,
// rule.Q33 (and rule.R when the maxima give u_max) from the rule, Q11, Q22, Q33 and R used.
std::vector<Finding> bryson_findings(const DesignResult& d, const std::string& where) {
  const LqrSpec* lqr = std::get_if<LqrSpec>(&d.spec.parameters);
  if (lqr == nullptr || lqr->bryson_x_max.size() == 0) return {};
  const bool hand_r = lqr->bryson_u_max.size() == 0;
  // Bryson's Q with a hand-chosen R: only Q comes from the rule.
  const design::BrysonWeights w =
      design::bryson(lqr->bryson_x_max, hand_r ? Vector::Ones(d.summary().R.rows()) : lqr->bryson_u_max);
  if (!hand_r && (w.Q - d.summary().Q).norm() <= 1e-12 * w.Q.norm() &&
      (w.R - d.summary().R).norm() <= 1e-12 * w.R.norm())
    return {};
  Finding f = about(d, where, hand_r ? FindingKind::kBrysonHandR : FindingKind::kBrysonRounded);
  f.refs.push_back(hand_r ? "eq. (4.28)" : "eqs. (4.26)-(4.28)");
  f.values.add("rule.Q11", w.Q(0, 0)).add("rule.Q22", w.Q(1, 1)).add("rule.Q33", w.Q(2, 2));
  if (!hand_r) f.values.add("rule.R", w.R(0, 0));
  f.values.add("Q11", d.summary().Q(0, 0))
      .add("Q22", d.summary().Q(1, 1))
      .add("Q33", d.summary().Q(2, 2))
      .add("R", d.summary().R(0, 0));
  return {f};
}

}  // namespace

std::vector<Finding> design_findings(const Reproduction& r) {
  std::vector<Finding> out{ziegler_nichols_finding(r)};
  const auto append = [&](std::vector<Finding> fs) {
    for (Finding& f : fs) out.push_back(std::move(f));
  };
  for (const DesignResult& d : r.designs) {
    const std::string where = fmt::format("{} ({})", d.spec.id, d.spec.thesis);
    if (d.summary().stability != analysis::Stability::kStable) {
      out.push_back(not_stable_finding(r, d, where));
    } else {
      // Values: pole, time_constant (1 / |Re|), window.
      for (auto p : d.summary().closed_loop_poles) {
        if (p.imag() < 0 || std::abs(p.real()) >= 0.05) continue;
        Finding f = about(d, where, FindingKind::kSlowPole);
        f.values.add("pole", p).add("time_constant", 1.0 / std::abs(p.real())).add("window", d.spec.window);
        out.push_back(std::move(f));
      }
    }
    append(comparison_findings(d, where));
    append(printed_poles_findings(r, d, where));
    append(degree_cell_findings(d, where));
    append(final_value_findings(d, where));
    append(rise_time_findings(d, where));
    append(bryson_findings(d, where));
  }
  return out;
}

}  // namespace motobalance::study
