// Findings of chapters 3-5: computed from the design results, each with its numbers.
#include <fmt/format.h>

#include <cmath>

#include "motobalance/design/bryson.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/study/reproduction.hpp"
#include "text.hpp"

namespace motobalance::study {

namespace {

std::string c(Complex z) { return detail::complex_text(z); }

std::string list(const CVector& v) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + c(v(i));
  return out;
}

std::string capitalized(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  if (!s.empty() && s.back() != '.') s += '.';
  return s;
}

Finding ziegler_nichols_finding(const Reproduction& r) {
  const auto& zn = r.ziegler_nichols;
  std::string crossings;
  for (const auto& x : zn.crossings) {
    crossings +=
        fmt::format("{}K = {:.6g} at w = {:.5g} rad/s", crossings.empty() ? "" : "; ", x.gain, x.frequency);
  }
  std::string stabilizing;
  for (const auto& g : zn.stabilizing) {
    stabilizing += fmt::format("{}({:.6g}, {:.6g})", stabilizing.empty() ? "" : ", ", g.lower, g.upper);
  }
  // What the study printed (zn.Ku, zn.Pu), when it gives them.
  std::string reported;
  for (const char* key : {"Ku", "Pu"}) {
    const std::string k = std::string("zn.") + key;
    if (r.printed.contains(k)) {
      reported += fmt::format("{}{} = {}{}", reported.empty() ? "" : " and ", key, r.printed.at(k)[0][0].text,
                              std::string(key) == "Pu" ? " s" : "");
    }
  }
  std::string text = fmt::format(
      "{}Computed exactly on this model (u = -K y): the roots of the proportional loop cross the imaginary "
      "axis at {}; proportional gains that stabilize the loop: {}. {}",
      reported.empty() ? "" : fmt::format("The thesis reports {}. ", reported),
      crossings.empty() ? "no gain" : crossings, stabilizing.empty() ? "none" : stabilizing,
      capitalized(zn.reason));
  if (zn.boundary_poles.size() > 0) {
    text += fmt::format(" Closed-loop poles at the boundary gain: {}", list(zn.boundary_poles));
    if (zn.boundary_oscillation_period) {
      text += fmt::format(
          "; the lightly damped pair has period {:.5g} s, which is what the thesis measured as Pu "
          "from the peaks of an impulse response",
          *zn.boundary_oscillation_period);
    }
    text += ".";
  }
  return Finding{"§3.1.2, Ziegler-Nichols", text};
}

// A gain (Tables 4.6-4.14: L) as "a, b, c" for the findings.
std::string matrix_list(const Matrix& m) {
  std::string out;
  for (Eigen::Index i = 0; i < m.size(); ++i) out += fmt::format("{}{:.6g}", i ? ", " : "", m(i));
  return out;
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
// (at its printed poles, N x its printed, rounded controller poles), and printed poles that are not
// N x printed.
std::vector<Finding> printed_poles_findings(const Reproduction& r, const DesignResult& d,
                                            const std::string& where) {
  const auto* typed = std::get_if<CompensatorDesign>(&d.design);
  if (typed == nullptr || !typed->printed_poles) return {};
  const PrintedPolesObserver& v = *typed->printed_poles;
  const auto& spec = d.spec.get<CompensatorSpec>();
  const double N = spec.observer_factor;
  std::string rel;
  for (Eigen::Index i = 0; i < d.L.size(); ++i)
    rel += fmt::format("{}{:+.2g} %", i ? ", " : "", 100.0 * (d.L(i) / v.observer.L(i) - 1.0));
  bool L_reproduced = d.spec.printed.count("L") > 0;
  for (const Comparison& cmp : d.comparisons)
    if (cmp.quantity.rfind("L(", 0) == 0)
      L_reproduced = L_reproduced && (cmp.within_rounding || cmp.truncated);
  const ResponseResult* theta = nullptr;
  for (const auto& x : d.responses)
    if (x.name == "impulse.theta") theta = &x;
  std::vector<Finding> out;
  out.push_back(
      {where,
       fmt::format(
           "The thesis placed this observer at its printed poles {} ({:g} x its printed, rounded controller "
           "poles); this design places it at {:g} x the computed controller poles ({}). At the printed "
           "poles L = [{}]{}; at the computed poles L = [{}] ({} relative to the printed-poles L){}.",
           printed_list(d.spec.printed.at("observer_poles")), N, N, list(d.observer_poles),
           matrix_list(v.observer.L),
           L_reproduced ? ", which reproduces the printed L: the thesis computed its L this way (the "
                          "table's L rows compare that computation)"
                        : "",
           matrix_list(d.L), rel,
           theta == nullptr
               ? std::string()
               : fmt::format(", and the impulse response of θ spans [{:.4g}, {:.4g}] rad instead of "
                             "[{:.4g}, {:.4g}] rad at the printed poles",
                             theta->metrics.min, theta->metrics.max, v.theta.metrics.min,
                             v.theta.metrics.max))});
  // Printed observer poles that are not N x the controller's printed poles.
  const DesignResult* ctrl = nullptr;
  for (const DesignResult& x : r.designs)
    if (x.spec.id == spec.controller) ctrl = &x;
  if (ctrl == nullptr || !ctrl->spec.printed.count("closed_loop_poles")) return out;
  const CVector printed_ctrl = N * [&] {
    const PrintedMatrix& p = ctrl->spec.printed.at("closed_loop_poles");
    CVector v(static_cast<Eigen::Index>(p.size()));
    for (size_t i = 0; i < p.size(); ++i)
      v(static_cast<Eigen::Index>(i)) = Complex(p[i][0].value, p[i].size() == 2 ? p[i][1].value : 0.0);
    return v;
  }();
  // N x a printed pole is exact arithmetic: a printed observer pole that differs from it at all was
  // not computed as N x the printed controller pole.
  std::string off;
  CVector scaled = v.poles;
  for (Eigen::Index i = 0; i < v.poles.size(); ++i) {
    const Complex p = v.poles(i);
    Eigen::Index best = 0;
    for (Eigen::Index j = 1; j < printed_ctrl.size(); ++j)
      if (std::abs(printed_ctrl(j) - p) < std::abs(printed_ctrl(best) - p)) best = j;
    if (std::abs(printed_ctrl(best) - p) > 1e-9 * std::abs(p)) {
      off += fmt::format("{}{} (not {:g} x {} = {})", off.empty() ? "" : "; ", c(p), N,
                         c(printed_ctrl(best) / N), c(printed_ctrl(best)));
      scaled(i) = printed_ctrl(best);
    }
  }
  if (!off.empty()) {
    const design::ObserverResult o = design::observer_gain(r.model.sys.A(), r.model.sys.C(), scaled);
    out.push_back(
        {where,
         fmt::format("Printed observer poles that are not {:g} x the printed controller poles of {}: "
                     "{}. With {:g} x the printed controller poles L would be [{}]{}.",
                     N, spec.controller, off, N, matrix_list(o.L),
                     L_reproduced ? ": the printed L is reproduced with the printed observer poles, so "
                                    "the thesis computed with those"
                                  : "")});
  }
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
    out.push_back(
        {where, fmt::format("The degree cell of {} contradicts its own radian cell: printed {}° beside "
                            "{} rad = {:.4g}° ({:.4g}° to {:.4g}° within the radian cell's "
                            "rounding).",
                            rad_it->first, deg.text, rad.text, rad.value * kDeg, lo, hi)});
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
      if (compare("", cmp.printed, x.metrics.peak_time).within_rounding)
        out.push_back({where, fmt::format("The printed rise time {} s of {} is its peak time ({:.3g} s, the "
                                          "time from 0 to the peak); its 10-90 % rise time is {:.3g} s.",
                                          cmp.printed.text, x.name, x.metrics.peak_time, cmp.computed)});
    }
  }
  return out;
}

// Tables 4.2-5.3, "Stability at: 0" of a loop that is not stable: the window ends near 0, the loop does not
// stay.
std::vector<Finding> final_value_findings(const DesignResult& d, const std::string& where) {
  if (d.stability == analysis::Stability::kStable) return {};
  std::string settled;
  for (const Comparison& cmp : d.comparisons)
    if (cmp.quantity.find("final value") != std::string::npos && cmp.within_rounding)
      settled += (settled.empty() ? "" : ", ") + cmp.quantity.substr(0, cmp.quantity.find(" final value"));
  if (settled.empty()) return {};
  return {{where, fmt::format("{} end within the 2 % band about 0 at the end of the {:g} s window, as the "
                              "thesis's \"stability at 0\" says, but the loop is {}: the window hides it.",
                              settled, d.spec.window, analysis::to_string(d.stability))}};
}

}  // namespace

std::vector<Finding> design_findings(const Reproduction& r) {
  std::vector<Finding> out{ziegler_nichols_finding(r)};
  for (const DesignResult& d : r.designs) {
    const std::string where = fmt::format("{} ({})", d.spec.id, d.spec.thesis);
    if (d.stability != analysis::Stability::kStable) {
      Complex worst = d.closed_loop_poles.size() ? d.closed_loop_poles(0) : Complex();
      for (auto p : d.closed_loop_poles)
        if (p.real() > worst.real()) worst = p;
      std::string why;
      double scale = 1.0;
      for (auto p : d.closed_loop_poles) scale = std::max(scale, std::abs(p));
      bool origin = false;
      for (auto p : d.closed_loop_poles) origin = origin || std::abs(p) <= 1e-12 * scale;
      bool plant_zero_at_origin = false;
      for (auto z : r.model.zeros)
        plant_zero_at_origin = plant_zero_at_origin || std::abs(z) <= 1e-12 * scale;
      if (origin && plant_zero_at_origin && d.spec.kind() == DesignKind::kPid &&
          d.spec.get<PidSpec>().pid.Ki != 0) {
        why =
            " The pole at s = 0 is the PID's integrator meeting the plant's zero at s = 0 (chapter 2): it "
            "cancels "
            "in θ(s), so the angle's impulse response looks settled, but the integrator state and the wheel "
            "speed "
            "never return to zero.";
      }
      out.push_back(
          {where, fmt::format("The closed loop is {}, not stable as the thesis concludes: its rightmost "
                              "pole is {} (every pole: {}).{}",
                              analysis::to_string(d.stability), c(worst), list(d.closed_loop_poles), why)});
    } else {
      for (auto p : d.closed_loop_poles) {
        if (p.imag() < 0 || std::abs(p.real()) >= 0.05) continue;
        out.push_back(
            {where, fmt::format("Stable, but with a slow pole {} (time constant {:.3g} s): the {:g} s "
                                "window shows a settled response while this mode has barely started to "
                                "decay; the robot must stand for minutes.",
                                c(p), 1.0 / std::abs(p.real()), d.spec.window)});
      }
    }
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
        out.push_back(
            {where, fmt::format("{}: printed {}, computed {:.4g}: a factor of ten, most likely a misplaced "
                                "decimal point in the thesis.",
                                cmp.quantity, cmp.printed.text, cmp.computed)});
      }
    }
    if (off > 0 && worst != nullptr) {
      out.push_back(
          {where, fmt::format("{} of {} printed values are not reproduced within rounding; the largest "
                              "difference is {}: printed {}, computed {}.",
                              off, d.comparisons.size(), worst->quantity, worst->printed.text,
                              std::isfinite(worst->computed) ? fmt::format("{:.6g}", worst->computed)
                                                             : std::string("none (does not settle)"))});
    }
    for (Finding& f : printed_poles_findings(r, d, where)) out.push_back(std::move(f));
    for (Finding& f : degree_cell_findings(d, where)) out.push_back(std::move(f));
    for (Finding& f : final_value_findings(d, where)) out.push_back(std::move(f));
    for (Finding& f : rise_time_findings(d, where)) out.push_back(std::move(f));
    const LqrSpec* lqr = std::get_if<LqrSpec>(&d.spec.parameters);
    if (lqr != nullptr && lqr->bryson_x_max.size() > 0 && lqr->bryson_u_max.size() == 0) {
      // Bryson's Q with a hand-chosen R: only Q comes from the rule.
      const design::BrysonWeights w = design::bryson(lqr->bryson_x_max, Vector::Ones(d.R.rows()));
      out.push_back(
          {where, fmt::format("Bryson's rule with these maxima gives Q = diag({:.6g}, {:.6g}, {:.6g}); the "
                              "thesis computes with Q = diag({:g}, {:g}, {:g}) (eq. (4.28) rounds it) "
                              "and an R = {:g} chosen by hand, not by the rule (§4.5: r is \"reduced\" "
                              "while Q stays), and so does this study to reproduce it.",
                              w.Q(0, 0), w.Q(1, 1), w.Q(2, 2), d.Q(0, 0), d.Q(1, 1), d.Q(2, 2), d.R(0, 0))});
    } else if (lqr != nullptr && lqr->bryson_x_max.size() > 0) {
      const design::BrysonWeights w = design::bryson(lqr->bryson_x_max, lqr->bryson_u_max);
      if ((w.Q - d.Q).norm() > 1e-12 * w.Q.norm() || (w.R - d.R).norm() > 1e-12 * w.R.norm()) {
        out.push_back(
            {where, fmt::format("Bryson's rule with these maxima gives Q = diag({:.6g}, {:.6g}, {:.6g}) and "
                                "R = {:.6g}; the thesis computes with Q = diag({:g}, {:g}, {:g}), R = {:g} "
                                "(eqs. (4.26)-(4.28) round them), and so does this study to reproduce it.",
                                w.Q(0, 0), w.Q(1, 1), w.Q(2, 2), w.R(0, 0), d.Q(0, 0), d.Q(1, 1), d.Q(2, 2),
                                d.R(0, 0))});
      }
    }
  }
  return out;
}

}  // namespace motobalance::study
