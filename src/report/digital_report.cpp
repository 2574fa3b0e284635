// The digital implementation chapter: every design at the study's Ts, and thesis §3.2.
#include "motobalance/report/digital_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <utility>

#include "motobalance/report/findings.hpp"
#include "motobalance/report/format.hpp"
#include "motobalance/report/json.hpp"

namespace motobalance::report {

using nlohmann::json;

namespace {

json number_or_null(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

const study::ResponseResult* find(const std::vector<study::ResponseResult>& v, const std::string& name) {
  for (const auto& x : v)
    if (x.name == name) return &x;
  return nullptr;
}

std::string settle(const std::optional<double>& v) { return v ? num(*v, 3) : std::string("—"); }

std::string verdict(const study::SampledResult& s) {
  if (!s.realizable) return "**not realizable**";
  const std::string v = analysis::to_string(s.stability);
  return fmt::format("{} {}", num(s.spectral_radius, 6),
                     s.stability == analysis::Stability::kStable ? v : "**" + v + "**");
}

// The redesign run with a delay it ignores, and (LQR) the redesign that knows its delay.
std::string with_aware(const study::RedesignResult& d) {
  std::string out = verdict(d.discrete_delay1);
  if (d.delay_aware) out += fmt::format("; delay-aware dlqr {}", verdict(*d.delay_aware));
  return out;
}

std::string ts_max(const study::SampledResult& s) {
  if (!s.Ts_max_searched) return "—";
  if (!s.Ts_max) return "none";
  return *s.Ts_max >= s.ts_hi ? fmt::format("≥ {}", num(s.ts_hi, 3)) : num(*s.Ts_max, 3);
}

// The headline response of a design: θ after the impulse, or θ from the LQG initial state.
const study::ResponseResult* headline(const std::vector<study::ResponseResult>& v) {
  const study::ResponseResult* r = find(v, "impulse.theta");
  return r ? r : find(v, "initial.theta");
}

std::string peak_abs(const study::ResponseResult* r) {
  if (r == nullptr) return "—";
  return num(std::max(std::abs(r->metrics.min), std::abs(r->metrics.max)), 3);
}

std::string roots(const CVector& v, int digits = 6) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + complex(v(i), digits);
  return out.empty() ? "none" : out;
}

std::string comparison_rows(const std::vector<study::Comparison>& rows) {
  std::string out =
      "| coefficient | printed | computed | deviation | within rounding |\n|---|---:|---:|---:|:---:|\n";
  for (const auto& c : rows) {
    out += fmt::format("| {} | {} | {} | {} | {} |\n", c.quantity, c.printed.text, num(c.computed, 6),
                       c.deviation == 0 ? std::string("0") : fmt::format("{:+.3g}", c.deviation),
                       c.within_rounding ? "yes" : (c.truncated ? "truncated" : "**no**"));
  }
  return out + "\n";
}

Matrix points(const CVector& v) {
  Matrix m(v.size(), 2);
  for (Eigen::Index i = 0; i < v.size(); ++i) m.row(i) << v(i).real(), v(i).imag();
  return m;
}

Matrix trace(const Vector& t, const Vector& y) {
  Matrix m(t.size(), 2);
  m.col(0) = t;
  m.col(1) = y;
  return m;
}

}  // namespace

json sampled_json(const study::SampledResult& s) {
  json j{{"Ts", s.Ts},
         {"spectral_radius", s.realizable ? json(s.spectral_radius) : json(nullptr)},
         {"stability", analysis::to_string(s.stability)},
         {"Ts_max", number_or_null(s.Ts_max)},
         {"method", s.method},
         {"realizable", s.realizable},
         {"poles", to_json(s.poles)}};
  if (!s.realizable) j["note"] = s.note;
  if (!s.Ts_max_searched) {
    j["Ts_max_note"] = "not searched";
  } else if (!s.Ts_max) {
    j["Ts_max_note"] = fmt::format("not stable at the smallest period searched, {} s", s.ts_lo);
  } else if (*s.Ts_max >= s.ts_hi) {
    j["Ts_max_note"] = fmt::format("stable over the whole range searched, [{}, {}] s", s.ts_lo, s.ts_hi);
  }
  if (!s.responses.empty()) j["responses"] = responses_json(s.responses);
  return j;
}

json digital_json(const study::DigitalResult& g) {
  json j;
  j["discrete"] = sampled_json(g.discrete);
  j["discrete_delay1"] = sampled_json(g.discrete_delay1);
  j["fastest_pole"] = g.fastest_pole;
  if (g.redesign) {
    const study::RedesignResult& d = *g.redesign;
    json r{{"method", d.discrete.method},
           {"K", to_json(d.K)},
           {"controller_poles", to_json(d.controller_poles)},
           {"closed_loop_poles", to_json(d.discrete.poles)},
           {"stability", analysis::to_string(d.discrete.stability)},
           {"design_error", d.design_error},
           {"responses", responses_json(d.discrete.responses)},
           {"discrete", sampled_json(d.discrete)},
           {"discrete_delay1", sampled_json(d.discrete_delay1)}};
    if (d.delay_aware) {
      r["delay_aware"] = sampled_json(*d.delay_aware);
      r["delay_aware"]["K"] = to_json(d.K_delay_aware);
    } else if (!d.delay_aware_note.empty()) {
      r["delay_aware_note"] = d.delay_aware_note;
    }
    if (d.L.size() > 0) {
      r["L"] = to_json(d.L);
      r["observer_poles"] = to_json(d.observer_poles);
    }
    j["redesign"] = std::move(r);
  } else {
    j["redesign"] = nullptr;
    j["redesign_note"] = g.redesign_note;
  }
  if (g.thesis_c2d) {
    const study::ThesisC2dResult& t = *g.thesis_c2d;
    json cmp = json::array();
    for (const auto& c : t.comparisons) cmp.push_back(comparison_json(c));
    j["thesis_c2d"] = json{{"equation", t.spec.equation},
                           {"Ts", t.spec.Ts},
                           {"num", to_json(Matrix(t.H.num().transpose()))[0]},
                           {"den", to_json(Matrix(t.H.den().transpose()))[0]},
                           {"poles", to_json(t.poles)},
                           {"zeros", to_json(t.zeros)},
                           {"pole_magnitudes", to_json(Matrix(t.pole_magnitudes.transpose()))[0]},
                           {"continuous_poles", to_json(t.continuous_poles)},
                           {"thesis_verdict", t.spec.thesis_verdict},
                           {"sampled", sampled_json(t.sampled)},
                           {"comparisons", cmp}};
    if (!t.note.empty()) j["thesis_c2d"]["note"] = t.note;
  }
  return j;
}

namespace {

// §3.2 as printed: one design's c2d(feedback(G, C), Ts, 'zoh'), its poles and the loop as run.
std::string thesis_c2d_section(const study::DigitalResult& g, const std::string& id) {
  const auto& t = *g.thesis_c2d;
  std::string md = fmt::format("### §3.2, eq. {}: c2d(feedback(G, C), {} s, 'zoh') for {}\n\n",
                               t.spec.equation, num(t.spec.Ts, 4), id);
  md += fmt::format("```\nH(z) = {}\n```\n\n", transfer_function(t.H, 5));
  if (!t.comparisons.empty()) md += comparison_rows(t.comparisons);
  if (!t.note.empty()) md += fmt::format("*{}*\n\n", t.note);
  md +=
      "| pole of H(z) | abs(z) | abs(z) - 1 | continuous closed-loop pole s | e^(s Ts) |\n"
      "|---:|---:|---:|---:|---:|\n";
  for (Eigen::Index k = 0; k < t.poles.size(); ++k) {
    Eigen::Index best = 0;
    for (Eigen::Index j = 1; j < t.continuous_poles.size(); ++j) {
      if (std::abs(std::exp(t.continuous_poles(j) * t.spec.Ts) - t.poles(k)) <
          std::abs(std::exp(t.continuous_poles(best) * t.spec.Ts) - t.poles(k)))
        best = j;
    }
    md += fmt::format("| {} | {:.9f} | {:+.3g} | {} | {} |\n", complex(t.poles(k), 6), t.pole_magnitudes(k),
                      t.pole_magnitudes(k) - 1.0, complex(t.continuous_poles(best), 5),
                      complex(std::exp(t.continuous_poles(best) * t.spec.Ts), 6));
  }
  md += fmt::format(
      "\nThe thesis calls this loop *{}*. The loop as the robot runs it (`{}`) at the thesis's Ts = {} s: "
      "ρ = {}. At the study's Ts = {} s: ρ = {} without delay, ρ = {} with one sample of delay; Ts_max "
      "(s): "
      "{} (with delay {}; none: not stable at the smallest period searched, {} s).\n\n",
      t.spec.thesis_verdict, t.sampled.method, num(t.spec.Ts, 4), verdict(t.sampled), num(g.Ts, 6),
      verdict(g.discrete), verdict(g.discrete_delay1), ts_max(g.discrete), ts_max(g.discrete_delay1),
      num(g.discrete.ts_lo, 3));
  return md;
}

// The designs not redesigned (PIDs aside) and why, and the redesigned gains.
std::string redesign_notes(const study::Reproduction& r, size_t count) {
  std::string md;
  bool notes = false;
  for (size_t i = 0; i < count; ++i) {
    const auto& g = r.digital[i];
    if (g.redesign || r.designs[i].spec.is<study::PidSpec>()) continue;
    if (!notes) md += "Not redesigned:\n\n";
    notes = true;
    md += fmt::format("- {}: {}\n", g.id, g.redesign_note);
  }
  if (notes) md += "\n";
  md += "Redesigned gains (discrete, for the ZOH model at Ts):\n\n";
  for (size_t i = 0; i < count; ++i) {
    const auto& g = r.digital[i];
    if (!g.redesign) continue;
    md += fmt::format("- {}: K = {}", g.id, matrix(g.redesign->K, 6));
    if (g.redesign->L.size() > 0) md += fmt::format(", L = {}", matrix(g.redesign->L.transpose(), 6));
    md += fmt::format("; loop poles {}\n", roots(g.redesign->discrete.poles, 4));
  }
  md += "\n";
  return md;
}

}  // namespace

std::string digital_markdown(const study::Reproduction& r, bool with_figures) {
  if (r.digital.empty()) return "";
  const size_t count = std::min(r.designs.size(), r.digital.size());
  std::string md = fmt::format("## Digital implementation at Ts = {} s\n\n", num(r.ts, 6));
  md += fmt::format(
      "The robot's microcontroller samples the sensors every Ts and holds the motor voltage until the next "
      "sample. Each continuous design is run here as it would be on the robot, against the exact "
      "zero-order-hold model of the plant: state feedback u[k] = -K x[k] applied through the hold "
      "(`state_feedback_zoh`); PIDs with backward-Euler integral and derivative (`pid_backward_euler`); "
      "observer-based compensators and LQG regulators as discrete filters, their continuous compensator "
      "converted by Tustin (`compensator_tustin`). *With delay*: the command computed from the sample at k "
      "reaches the motor at k + 1. *ρ* is the spectral radius of the whole sampled-data loop (plant, "
      "controller and delay states); stable means ρ < 1 - 1e-9. *Ts_max* is the largest sampling period in "
      "[{}, {}] s below which the loop stays stable (a logarithmic scan of {} points, then bisection). "
      "The *redesign* is the same design done in discrete time on the ZOH model at Ts: dlqr with the same Q "
      "and R, placement of the mapped poles z = e^(s Ts), observers from the mapped observer poles and the "
      "Kalman filter from the same noise intensities (kalmd); for LQR designs also dlqr on the model with "
      "the "
      "one-sample delay (*delay-aware*, u[k] = -K_x x[k] - K_u u[k-1]); its θ metrics are beside the "
      "continuous ones "
      "(|θ| max in rad, 2 % settling time in s; — where there is none).\n\n",
      num(r.ts_max_options.ts_lo, 3), num(r.ts_max_options.ts_hi, 3), r.ts_max_options.grid_points);

  // §3.2 as printed.
  for (size_t i = 0; i < count; ++i) {
    const auto& g = r.digital[i];
    if (!g.thesis_c2d) continue;
    md += thesis_c2d_section(g, r.designs[i].spec.id);
  }

  md += "### Every design as a digital controller\n\n";
  md +=
      "| design | continuous | fastest pole (rad/s) | ρ at Ts | ρ with delay | Ts_max (s) | Ts_max with "
      "delay "
      "(s) | redesign: ρ | redesign with delay | abs(θ) max: continuous / redesign | settling (s): "
      "continuous / redesign |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (size_t i = 0; i < count; ++i) {
    const auto& d = r.designs[i];
    const auto& g = r.digital[i];
    const study::ResponseResult* c = headline(d.responses);
    const study::ResponseResult* x = g.redesign ? headline(g.redesign->discrete.responses) : nullptr;
    const analysis::Stability stability = d.summary().stability;
    const std::string cont = analysis::to_string(stability);
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} / {} | {} / {} |\n", d.spec.id,
                      stability == analysis::Stability::kStable ? cont : "**" + cont + "**",
                      num(g.fastest_pole, 4), verdict(g.discrete), verdict(g.discrete_delay1),
                      ts_max(g.discrete), ts_max(g.discrete_delay1),
                      g.redesign ? verdict(g.redesign->discrete) : "—",
                      g.redesign ? with_aware(*g.redesign) : "—", peak_abs(c), peak_abs(x),
                      c ? settle(c->metrics.settling_time) : "—", x ? settle(x->metrics.settling_time) : "—");
  }
  md += "\n";
  md += redesign_notes(r, count);
  if (with_figures) {
    md += "### Figures\n\n";
    for (const auto& f : digital_figures(r, false)) {
      md += fmt::format("![Figure {}](figures/{}.png)\n\n*{} ([SVG](figures/{}.svg)).*\n\n", f.number,
                        f.plot.stem, f.caption, f.plot.stem);
    }
  }
  md += fmt::format("### Findings (digital implementation)\n\n");
  for (const auto& f : r.digital_findings) md += fmt::format("- **{}.** {}\n", f.where, finding_text(f));
  return md + "\n";
}

namespace {

// "3.8" -> "fig3_8".
std::string figure_stem(std::string number) {
  std::replace(number.begin(), number.end(), '.', '_');
  return "fig" + number;
}

// The zoom on z = 1 of a pole-zero map, where the poles that decide stability sit.
Plot zoom_on_one(const study::ThesisC2dResult& t, const std::vector<Series>& series) {
  double w = 1e-4;
  for (auto z : t.poles)
    if (std::abs(z - 1.0) < 0.01) w = std::max(w, 2.5 * std::abs(z - 1.0));
  Plot zoom;
  zoom.title = fmt::format("zoom on z = 1 (±{:.2g})", w);
  zoom.xlabel = "Real axis";
  zoom.ylabel = "Imaginary axis";
  zoom.equal_axes = true;
  zoom.xmin = 1.0 - w;
  zoom.xmax = 1.0 + w;
  zoom.ymin = -w;
  zoom.ymax = w;
  zoom.series = series;
  for (auto& x : zoom.series) x.title.clear();  // the legend is the top panel's
  // The unit circle as data: gnuplot's circle object is a coarse polygon at this scale.
  const int arc_points = 201;
  const double half = 1.5 * std::asin(std::min(1.0, w));
  Matrix arc(arc_points, 2);
  for (int k = 0; k < arc_points; ++k) {
    const double a = -half + 2.0 * half * k / (arc_points - 1);
    arc.row(k) << std::cos(a), std::sin(a);
  }
  zoom.series.insert(zoom.series.begin(), Series{"", arc, "lines lw 1 dt 2 lc rgb '#808080'", {}});
  zoom.xtic_step = w / 2;
  Matrix lab(t.poles.size(), 2);
  std::vector<std::string> text;
  for (Eigen::Index k = 0; k < t.poles.size(); ++k) {
    lab.row(k) << t.poles(k).real(), t.poles(k).imag() + 0.12 * w;
    text.push_back(fmt::format("|z| = {:.6f}", t.pole_magnitudes(k)));
  }
  zoom.series.push_back(Series{"", lab, "labels font ',10' tc rgb '#c00000'", text});
  return zoom;
}

// Pole-zero map of H(z) with the unit circle: Figures 3.8 / 3.10 for (3.6) / (3.7).
DesignFigure pole_zero_figure(const study::ThesisC2dResult& t, const std::string& pz_number,
                              const std::string& gains) {
  Plot pz;
  pz.stem = figure_stem(pz_number);
  pz.title = fmt::format("Figure {}: pole-zero map of H(z), eq. {} ({})", pz_number, t.spec.equation, gains);
  pz.xlabel = "Real axis";
  pz.ylabel = "Imaginary axis";
  pz.equal_axes = true;
  pz.unit_circle = true;
  double reach = 1.2;
  for (auto z : t.zeros) reach = std::max(reach, 1.1 * std::abs(z));
  for (auto z : t.poles) reach = std::max(reach, 1.1 * std::abs(z));
  pz.xmin = -reach;
  pz.xmax = reach;
  pz.ymin = -reach;
  pz.ymax = reach;
  pz.series.push_back(Series{"poles", points(t.poles), "points pt 2 ps 2.5 lw 2 lc rgb '#c00000'", {}});
  if (t.zeros.size() > 0)
    pz.series.push_back(Series{"zeros", points(t.zeros), "points pt 6 ps 2.5 lw 2 lc rgb '#0050c0'", {}});
  pz.below.push_back(zoom_on_one(t, pz.series));
  pz.panel_height = 480;
  return DesignFigure{pz_number, pz.title, pz};
}

// Impulse responses: continuous, the thesis's c2d, and the loop the robot would run.
DesignFigure c2d_impulse_figure(const study::DesignResult& d, const study::DigitalResult& g,
                                const std::string& im_number, const std::string& gains, double ts) {
  const study::ThesisC2dResult& t = *g.thesis_c2d;
  Plot im;
  im.stem = figure_stem(im_number);
  im.title = fmt::format("Figure {}: impulse response of θ ({})", im_number, gains);
  im.xlabel = "Time (s)";
  im.ylabel = "θ (rad)";
  im.key = "inside right bottom";
  if (const auto* c = find(d.responses, "impulse.theta"))
    im.series.push_back(Series{"continuous", trace(c->t, c->y), "lines lw 2 lc rgb '#0050c0'", {}});
  im.series.push_back(Series{fmt::format("thesis: c2d(feedback(G, C)), Ts = {} s", num(t.spec.Ts)),
                             trace(t.impulse.t, t.impulse.y),
                             "steps lw 1.5 lc rgb '#c00000'",
                             {}});
  if (const auto* s = find(g.discrete.responses, "impulse.theta")) {
    im.series.push_back(Series{fmt::format("sampled-data loop, Ts = {} s", num(ts)),
                               trace(s->t, s->y),
                               "points pt 7 ps 0.5 lc rgb '#00a050'",
                               {}});
  }
  return DesignFigure{im_number, im.title, im};
}

// One panel of Figure D.1: the curves of the designs `holds` accepts (none: no series).
Plot rho_panel(const study::Reproduction& r, const study::SpectralRadiusCurves& curves,
               const std::function<bool(const study::DesignResult&)>& holds, const char* title, bool top,
               bool bottom) {
  const Vector& grid = curves.Ts;
  const char* colours[] = {"#0050c0", "#c00000", "#00a050", "#a000a0", "#c08000",
                           "#404040", "#00a0c0", "#8080ff", "#c06080", "#60a000"};
  Plot p;
  p.title = top ? fmt::format("Figure D.1: ρ of the sampled-data loops (dotted: ρ = 1, dashed: Ts = {} s)",
                              num(r.ts))
                : "";
  p.xlabel = bottom ? "sampling period Ts (s)" : "";
  p.ylabel = fmt::format("ρ, {}", title);
  p.logx = true;
  p.zero_axes = false;
  p.xmin = grid(0);
  p.xmax = grid(grid.size() - 1);
  p.ymin = 0.6;
  p.ymax = 2.0;
  int c = 0;
  for (size_t i = 0; i < r.designs.size(); ++i) {
    const study::DesignResult& d = r.designs[i];
    if (!holds(d)) continue;
    Matrix m(grid.size(), 2);
    m.col(0) = grid;
    m.col(1) = curves.rho.row(static_cast<Eigen::Index>(i)).transpose().cwiseMin(1.99);
    const std::string dash = c >= 10 ? " dt 2" : "";
    const std::string label = d.spec.id.starts_with("compensator.")
                                  ? d.spec.id.substr(std::string("compensator.").size())
                                  : d.spec.id;
    p.series.push_back(
        Series{label, m, fmt::format("lines lw 1.5 lc rgb '{}'{}", colours[c % 10], dash), {}});
    ++c;
  }
  return p;
}

// Figure D.1: the spectral radius of every design's sampled-data loop against the sampling period,
// from the study's curves (computed when the figures were asked for, ReproduceOptions::curves);
// nullopt when no panel has a design.
std::optional<DesignFigure> spectral_radius_figure(const study::Reproduction& r, bool with_data) {
  study::SpectralRadiusCurves curves;
  if (with_data) {
    if (!r.rho_curves) {
      throw InvalidArgument(
          "digital_figures: the reproduction has no spectral-radius curves (run it with "
          "ReproduceOptions::curves)");
    }
    curves = *r.rho_curves;
  } else {
    curves.Ts = Vector::LinSpaced(2, r.ts_max_options.ts_lo, r.ts_max_options.ts_hi);
    curves.rho = Matrix::Ones(static_cast<Eigen::Index>(r.designs.size()), 2);
  }
  // A compensator's panel is its controller's (place or LQR); a controller not in the study counts
  // as a placement.
  const auto lqr_controller = [&](const study::DesignResult& d) {
    for (const auto& c : r.designs)
      if (c.spec.id == d.spec.controller()) return c.spec.is<study::LqrSpec>();
    return false;
  };
  struct Panel {
    const char* title;
    std::function<bool(const study::DesignResult&)> holds;
  };
  const std::vector<Panel> panels{
      {"PID, PD (backward Euler)", [](const study::DesignResult& d) { return d.spec.is<study::PidSpec>(); }},
      {"state feedback (ZOH)",
       [](const study::DesignResult& d) {
         return d.spec.is<study::PlaceSpec>() || d.spec.is<study::LqrSpec>();
       }},
      {"place + observer (Tustin)",
       [&](const study::DesignResult& d) {
         return d.spec.is<study::CompensatorSpec>() && !lqr_controller(d);
       }},
      {"LQR + observer, LQG (Tustin)", [&](const study::DesignResult& d) {
         return (d.spec.is<study::CompensatorSpec>() && lqr_controller(d)) || d.spec.is<study::LqgSpec>();
       }}};
  Plot first;
  int panels_drawn = 0;
  for (size_t k = 0; k < panels.size(); ++k) {
    Plot p = rho_panel(r, curves, panels[k].holds, panels[k].title, k == 0, k + 1 == panels.size());
    if (p.series.empty()) continue;
    const Vector& grid = curves.Ts;
    Matrix one(2, 2);
    one << grid(0), 1.0, grid(grid.size() - 1), 1.0;
    p.series.push_back(Series{"", one, "lines lw 1 dt 3 lc rgb 'black'", {}});
    Matrix at(2, 2);
    at << r.ts, p.ymin, r.ts, p.ymax;
    p.series.push_back(Series{"", at, "lines lw 1 dt 2 lc rgb '#808080'", {}});
    if (panels_drawn == 0) {
      first = p;
    } else {
      first.below.push_back(p);
    }
    ++panels_drawn;
  }
  if (panels_drawn == 0) return std::nullopt;
  first.stem = "fig_digital_spectral_radius";
  return DesignFigure{"D.1",
                      "Figure D.1: spectral radius of every design's sampled-data loop against the "
                      "sampling period (clipped at 2)",
                      first};
}

}  // namespace

std::vector<DesignFigure> digital_figures(const study::Reproduction& r, bool with_data) {
  std::vector<DesignFigure> out;
  const size_t count = std::min(r.designs.size(), r.digital.size());
  int extra = 0;  // figures of thesis_c2d entries other than the thesis's (3.6) and (3.7)
  for (size_t i = 0; i < count; ++i) {
    const auto& g = r.digital[i];
    if (!g.thesis_c2d) continue;
    const auto& d = r.designs[i];
    const auto& t = *g.thesis_c2d;
    const design::Pid& pid = d.spec.get<study::PidSpec>().pid;
    const std::string gains = fmt::format("K_p={}, K_i={}, K_d={}", num(pid.Kp), num(pid.Ki), num(pid.Kd));
    std::string pz_number, im_number;
    if (t.spec.equation == "(3.6)") {
      pz_number = "3.8", im_number = "3.9";
    } else if (t.spec.equation == "(3.7)") {
      pz_number = "3.10", im_number = "3.11";
    } else {
      ++extra;
      pz_number = fmt::format("C.{}", 2 * extra - 1), im_number = fmt::format("C.{}", 2 * extra);
    }
    out.push_back(pole_zero_figure(t, pz_number, gains));
    out.push_back(c2d_impulse_figure(d, g, im_number, gains, r.ts));
  }
  if (std::optional<DesignFigure> rho = spectral_radius_figure(r, with_data)) out.push_back(std::move(*rho));
  return out;
}

}  // namespace motobalance::report
