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
Finding about(const DesignResult& d, const std::string& where, FindingData data) {
  Finding f{where, std::move(data)};
  if (!d.spec.thesis.empty()) f.refs.push_back(d.spec.thesis);
  return f;
}

// The printed value `key` as printed, when the study gives it.
std::optional<std::string> printed_text(const PrintedValues& printed, const std::string& key) {
  if (!printed.contains(key)) return std::nullopt;
  return printed.at(key)[0][0].text;
}

// §3.1.2: the printed Ku and Pu against the exact crossings of the proportional loop, its
// stabilizing gain intervals and the closed-loop poles at Ku.
Finding ziegler_nichols_finding(const Reproduction& r) {
  const auto& zn = r.ziegler_nichols;
  finding::ZieglerNichols v{.printed_Ku = printed_text(r.printed, "zn.Ku"),
                            .printed_Pu = printed_text(r.printed, "zn.Pu"),
                            .reason = zn.reason,
                            .boundary_period = zn.boundary_oscillation_period};
  if (!r.ziegler_nichols_error.empty()) v.error = r.ziegler_nichols_error;
  for (const auto& x : zn.crossings) v.crossings.push_back({.gain = x.gain, .frequency = x.frequency});
  for (const auto& x : zn.stabilizing) v.stabilizing.push_back({.lower = x.lower, .upper = x.upper});
  for (auto p : zn.boundary_poles) v.boundary_poles.push_back(p);
  return Finding{"§3.1.2, Ziegler-Nichols", std::move(v), {"§3.1.2"}};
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
// (at its printed poles, N x its printed, rounded controller poles). Then printed observer poles that
// are not N x the controller's printed poles (Table 4.14's -101).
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
  finding::PrintedPolesObserver o{.factor = N,
                                  .printed_poles = printed_list(d.spec.printed.at("observer_poles")),
                                  .L_reproduced = L_reproduced};
  if (theta != nullptr) {
    o.theta = {.theta_min = theta->metrics.min,
               .theta_max = theta->metrics.max,
               .variant_theta_min = v.theta.metrics.min,
               .variant_theta_max = v.theta.metrics.max};
  }
  for (Eigen::Index i = 0; i < d.summary().observer_poles.size(); ++i)
    o.poles.push_back(d.summary().observer_poles(i));
  for (Eigen::Index i = 0; i < d.summary().L.size(); ++i)
    o.L.push_back({.printed_poles = v.observer.L(i),
                   .design = d.summary().L(i),
                   .relative = d.summary().L(i) / v.observer.L(i) - 1.0});
  out.push_back(about(d, where, std::move(o)));
  out.back().refs.push_back("Tables 4.12, 4.14");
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
  finding::PrintedPolesNotNTimes g{.factor = N, .controller = spec.controller, .L_reproduced = L_reproduced};
  CVector scaled = v.poles;
  for (Eigen::Index i = 0; i < v.poles.size(); ++i) {
    const Complex p = v.poles(i);
    Eigen::Index best = 0;
    for (Eigen::Index j = 1; j < printed_ctrl.size(); ++j)
      if (std::abs(printed_ctrl(j) - p) < std::abs(printed_ctrl(best) - p)) best = j;
    if (std::abs(printed_ctrl(best) - p) > 1e-9 * std::abs(p)) {
      g.off.push_back({.index = static_cast<std::size_t>(i) + 1,
                       .printed = p,
                       .controller_pole = printed_ctrl(best) / N,
                       .n_times = printed_ctrl(best)});
      scaled(i) = printed_ctrl(best);
    }
  }
  if (g.off.empty()) return out;
  const design::ObserverResult at_n = design::observer_gain(r.model.sys.A(), r.model.sys.C(), scaled);
  for (Eigen::Index i = 0; i < at_n.L.size(); ++i) g.L_at_n_times.push_back(at_n.L(i));
  out.push_back(about(d, where, std::move(g)));
  out.back().refs.push_back("Table 4.14");
  return out;
}

// Tables 4.2-4.15: a degree cell against the radian cell of the same metric. Consistent when some
// value within the radian cell's rounding, in degrees, rounds or truncates to the degree cell.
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
    out.push_back(about(d, where,
                        finding::DegreeCell{.quantity = rad_it->first,
                                            .printed_deg = deg.text,
                                            .printed_rad = rad.text,
                                            .rad_in_deg = rad.value * kDeg,
                                            .deg_lo = lo,
                                            .deg_hi = hi}));
  }
  return out;
}

// §3.1.2.2: a printed rise time that is not the 10-90 % rise time but the peak time.
std::vector<Finding> rise_time_findings(const DesignResult& d, const std::string& where) {
  std::vector<Finding> out;
  for (const Comparison& cmp : d.comparisons) {
    const auto at = cmp.quantity.find(" rise_time");
    if (at == std::string::npos || cmp.within_rounding || cmp.truncated) continue;
    for (const auto& x : d.responses) {
      if (x.name != cmp.quantity.substr(0, at)) continue;
      if (!compare("", cmp.printed, x.metrics.peak_time).within_rounding) continue;
      out.push_back(about(d, where,
                          finding::RiseTimeIsPeakTime{.response = x.name,
                                                      .printed = cmp.printed.text,
                                                      .peak_time = x.metrics.peak_time,
                                                      .rise_time = cmp.computed}));
    }
  }
  return out;
}

// Tables 4.2-5.3, "Stability at: 0" of a loop that is not stable: the window ends near 0, the loop does not
// stay: the responses that end within the 2 % band.
std::vector<Finding> final_value_findings(const DesignResult& d, const std::string& where) {
  if (d.summary().stability == analysis::Stability::kStable) return {};
  finding::FinalValueHidesLoop f{.window = d.spec.window, .stability = d.summary().stability};
  for (const Comparison& cmp : d.comparisons)
    if (cmp.quantity.find("final value") != std::string::npos && cmp.within_rounding)
      f.responses.push_back(cmp.quantity.substr(0, cmp.quantity.find(" final value")));
  if (f.responses.empty()) return {};
  return {about(d, where, std::move(f))};
}

// A closed loop that is not stable: its rightmost pole, whether it is a PID's integrator pole at s = 0
// on the plant's zero at s = 0, and every closed-loop pole.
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
  finding::NotStable v{
      .stability = d.summary().stability, .rightmost = worst, .integrator_meets_zero = integrator};
  for (auto p : d.summary().closed_loop_poles) v.poles.push_back(p);
  Finding f = about(d, where, std::move(v));
  if (integrator) f.refs.push_back("chapter 2");
  return f;
}

// The printed values of `d` beyond rounding: a factor-of-ten finding for each, and their count and the
// worst of them.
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
      out.push_back(about(d, where,
                          finding::FactorOfTen{.quantity = cmp.quantity,
                                               .printed = cmp.printed.text,
                                               .computed = cmp.computed,
                                               .ratio = ratio}));
    }
  }
  if (off > 0 && worst != nullptr) {
    out.push_back(
        about(d, where,
              finding::NotReproduced{
                  .off = count(off),
                  .count = count(d.comparisons.size()),
                  .worst_quantity = worst->quantity,
                  .worst_printed = worst->printed.text,
                  .worst_computed = std::isfinite(worst->computed) ? worst->computed : std::nan("")}));
  }
  return out;
}

// §4.5: Bryson's rule against the weights the design computes with (the rule's R when the maxima
// give u_max).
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
  const std::array<double, 3> rule_Q{w.Q(0, 0), w.Q(1, 1), w.Q(2, 2)};
  const std::array<double, 3> Q{d.summary().Q(0, 0), d.summary().Q(1, 1), d.summary().Q(2, 2)};
  const double R = d.summary().R(0, 0);
  Finding f =
      hand_r ? about(d, where, finding::BrysonHandR{.rule_Q = rule_Q, .Q = Q, .R = R})
             : about(d, where, finding::BrysonRounded{.rule_Q = rule_Q, .rule_R = w.R(0, 0), .Q = Q, .R = R});
  f.refs.push_back(hand_r ? "eq. (4.28)" : "eqs. (4.26)-(4.28)");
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
      for (auto p : d.summary().closed_loop_poles) {
        if (p.imag() < 0 || std::abs(p.real()) >= 0.05) continue;
        out.push_back(
            about(d, where,
                  finding::SlowPole{
                      .pole = p, .time_constant = 1.0 / std::abs(p.real()), .window = d.spec.window}));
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
