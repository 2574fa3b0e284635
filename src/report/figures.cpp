// Figures of the reproduction report.
#include "motobalance/report/figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motobalance/report/format.hpp"

namespace motobalance::report {

namespace {

Matrix points(const CVector& v) {
  Matrix m(v.size(), 2);
  for (Eigen::Index i = 0; i < v.size(); ++i) m.row(i) << v(i).real(), v(i).imag();
  return m;
}

double radius_of(const study::ModelAnalysis& model) {
  double r = 1.0;
  for (auto p : model.poles) r = std::max(r, std::abs(p));
  for (auto z : model.zeros) r = std::max(r, std::abs(z));
  return r;
}

// An s-plane figure of the model: real and imaginary axes in 1/s, spanning ±x_half and ±y_half.
Plot s_plane(const std::string& stem, const std::string& title, double x_half, double y_half) {
  Plot p;
  p.stem = stem;
  p.title = title;
  p.xlabel = "Real axis (1/s)";
  p.ylabel = "Imaginary axis (1/s)";
  p.xmin = -x_half;
  p.xmax = x_half;
  p.ymin = -y_half;
  p.ymax = y_half;
  return p;
}

}  // namespace

Plot pole_zero_figure(const study::ModelAnalysis& model, const std::string& stem) {
  const double r = radius_of(model);
  Plot p = s_plane(stem, "Pole-zero map of G(s) = θ(s)/V_m(s)", 1.25 * r, 0.6 * r);
  p.series.push_back(Series{"poles", points(model.poles), "points pt 2 ps 2.5 lw 2 lc rgb '#c00000'", {}});
  if (model.zeros.size() > 0) {
    p.series.push_back(Series{"zeros", points(model.zeros), "points pt 6 ps 2.5 lw 2 lc rgb '#0050c0'", {}});
  }
  // Value labels next to each pole and zero.
  Matrix lab(model.poles.size() + model.zeros.size(), 2);
  std::vector<std::string> text;
  Eigen::Index k = 0;
  for (auto v : model.poles) {
    lab.row(k++) << v.real(), v.imag() + 0.06 * r;
    text.push_back(fmt::format("{:.4g}", v.real()));
  }
  for (auto v : model.zeros) {
    lab.row(k++) << v.real(), v.imag() - 0.06 * r;
    text.push_back(num(chop(v.real(), r), 3));
  }
  p.series.push_back(Series{"", lab, "labels font ',10' tc rgb '#404040'", text});
  return p;
}

Plot root_locus_figure(const study::ModelAnalysis& model, const std::string& stem) {
  const auto& rl = model.root_locus;
  const double r = radius_of(model);
  Plot p = s_plane(stem, "Root locus of -G(s): closed-loop poles of 1 - k G(s) = 0, k = -K_p ≥ 0", 1.6 * r,
                   6.0 * r);
  const char* colours[] = {"#c00000", "#0070c0", "#00a050", "#a000a0", "#c08000", "#404040"};
  for (Eigen::Index b = 0; b < rl.poles.rows(); ++b) {
    p.series.push_back(Series{fmt::format("branch from {}", complex(rl.poles(b, 0), 4)),
                              points(rl.poles.row(b).transpose()),
                              fmt::format("lines lw 2 lc rgb '{}'", colours[b % 6]),
                              {}});
  }
  p.series.push_back(
      Series{"open-loop poles (k = 0)", points(model.poles), "points pt 2 ps 2.5 lw 2 lc rgb 'black'", {}});
  if (model.zeros.size() > 0) {
    p.series.push_back(Series{"zeros", points(model.zeros), "points pt 6 ps 2.5 lw 2 lc rgb 'black'", {}});
  }
  // Gain marks at powers of ten along every branch.
  std::vector<std::string> text;
  std::vector<Complex> marks;
  const double kmax = rl.gains(rl.gains.size() - 1);
  for (int e = -3; std::pow(10.0, e) <= kmax; ++e) {
    const double target = std::pow(10.0, e);
    Eigen::Index best = 1;
    for (Eigen::Index j = 1; j < rl.gains.size(); ++j) {
      if (std::abs(std::log(rl.gains(j) / target)) < std::abs(std::log(rl.gains(best) / target))) best = j;
    }
    for (Eigen::Index b = 0; b < rl.poles.rows(); ++b) {
      const Complex z = rl.poles(b, best);
      if (std::abs(z.real()) > 1.6 * r || std::abs(z.imag()) > 6 * r) continue;
      if (z.imag() < 0) continue;                             // label the upper half only
      if (std::abs(z - rl.poles(b, 0)) < 0.03 * r) continue;  // not yet moved off its pole
      bool crowded = false;
      for (auto m : marks) crowded = crowded || std::abs(m - z) < 0.12 * r;
      if (crowded) continue;
      marks.push_back(z);
      text.push_back(fmt::format("k=10^{{{}}}", e));
    }
  }
  if (!marks.empty()) {
    Matrix m(static_cast<Eigen::Index>(marks.size()), 2);
    for (size_t i = 0; i < marks.size(); ++i)
      m.row(static_cast<Eigen::Index>(i)) << marks[i].real(), marks[i].imag();
    p.series.push_back(Series{"gain k at the mark", m, "points pt 7 ps 0.9 lc rgb '#404040'", {}});
    Matrix l = m;
    l.col(0).array() += 0.05 * r;
    p.series.push_back(Series{"", l, "labels left font ',9' tc rgb '#404040'", text});
  }
  return p;
}

}  // namespace motobalance::report

namespace motobalance::report {

namespace {

const study::DesignResult* find_design(const study::Reproduction& r, const std::string& id) {
  for (const auto& d : r.designs)
    if (d.spec.id == id) return &d;
  return nullptr;
}

const study::ResponseResult* find_response(const study::DesignResult& d, const std::string& name) {
  for (const auto& x : d.responses)
    if (x.name == name) return &x;
  return nullptr;
}

Matrix trace(const study::ResponseResult& r, double scale = 1.0) {
  Matrix m(r.t.size(), 2);
  m.col(0) = r.t;
  m.col(1) = r.y * scale;
  return m;
}

const char* kColours[] = {"#0050c0", "#c00000", "#00a050", "#a000a0"};

struct Spec {
  const char* number;
  const char* title;
  std::vector<const char*> ids;
  std::vector<const char*> labels;
};

// Figures 5.3-5.6: the LQG states and estimation errors, one panel each.
void add_lqg_figures(const study::Reproduction& r, std::vector<DesignFigure>& out) {
  struct Lqg {
    const char* id;
    const char* states_fig;
    const char* errors_fig;
    const char* title;
  };
  for (const Lqg& g :
       {Lqg{"lqg.case1", "5.3", "5.4", "LQG case 1"}, Lqg{"lqg.case2", "5.5", "5.6", "LQG case 2"}}) {
    const study::DesignResult* d = find_design(r, g.id);
    if (d == nullptr) continue;
    const char* state_names[] = {"initial.theta", "initial.theta_dot", "initial.omega"};
    const char* error_names[] = {"initial.e_theta", "initial.e_theta_dot", "initial.e_omega"};
    const char* ylabels[] = {"θ (rad)", "θ̇ (rad/s)", "ω (rad/s)"};
    const char* elabels[] = {"error of θ (rad)", "error of θ̇ (rad/s)", "error of ω (rad/s)"};
    for (int which = 0; which < 2; ++which) {
      Plot first;
      bool ok = true;
      for (int i = 0; i < 3; ++i) {
        const study::ResponseResult* resp = find_response(*d, which == 0 ? state_names[i] : error_names[i]);
        if (resp == nullptr) {
          ok = false;
          break;
        }
        Plot p;
        p.title = i == 0 ? fmt::format("Figure {}: {} response to the initial condition (5.19), {}",
                                       which == 0 ? g.states_fig : g.errors_fig,
                                       which == 0 ? "state" : "error", g.title)
                         : "";
        p.xlabel = i == 2 ? "Time (s)" : "";
        p.ylabel = which == 0 ? ylabels[i] : elabels[i];
        p.series.push_back(Series{"", trace(*resp), fmt::format("lines lw 2 lc rgb '{}'", kColours[i]), {}});
        if (i == 0) {
          first = p;
        } else {
          first.below.push_back(p);
        }
      }
      if (!ok) continue;
      const std::string number = which == 0 ? g.states_fig : g.errors_fig;
      std::string stem = number;
      std::replace(stem.begin(), stem.end(), '.', '_');
      first.stem = "fig" + stem;
      out.push_back(DesignFigure{number, first.title, first});
    }
  }
}

}  // namespace

std::vector<DesignFigure> design_figures(const study::Reproduction& r) {
  const std::vector<Spec> single{
      {"3.2", "Impulse response, PID by Ziegler-Nichols (K_p=-4657, K_i=-130000, K_d=-41.3)", {"pid.zn"}, {}},
      {"3.3", "Impulse response, PD by Ziegler-Nichols (K_p=-6209, K_d=-55.1)", {"pd.zn"}, {}},
      {"3.4", "Impulse response, PD with K_p=-2209, K_d=-70", {"pd.tuned"}, {}},
      {"3.5", "Impulse response, PID from pidtune (K_p=-256, K_i=-733, K_d=-22.4)", {"pid.pidtune"}, {}},
      {"3.6", "Impulse response, PID by trial and error (K_p=-280, K_i=-60, K_d=-23)", {"pid.trial"}, {}},
      {"4.2", "Impulse response of θ, pole placement case 1", {"place.case1"}, {}},
      {"4.3", "Impulse response of θ, pole placement case 2", {"place.case2"}, {}},
      {"4.4", "Impulse response of θ, pole placement case 3", {"place.case3"}, {}},
      {"4.5", "Impulse response of θ, pole placement case 4", {"place.case4"}, {}},
      {"4.6", "Impulse response of θ, pole placement case 5", {"place.case5"}, {}},
      {"4.7", "Impulse response of θ, LQR with Q = I, r = 0.01", {"lqr.case1"}, {}},
      {"4.8", "Impulse response of θ, LQR by Bryson's rule, r = 0.0069", {"lqr.case2"}, {}},
      {"4.9", "Impulse response of θ, LQR by Bryson's rule, r = 0.000069", {"lqr.case3"}, {}},
      {"4.12",
       "Impulse response of θ: placement case 1 with Luenberger observers",
       {"compensator.place.case1.x5", "compensator.place.case1.x8", "compensator.place.case1.x10"},
       {"observer 5x faster", "observer 8x faster", "observer 10x faster"}},
      {"4.13",
       "Impulse response of θ: LQR case 3 with Luenberger observers",
       {"compensator.lqr.case3.x5", "compensator.lqr.case3.x8", "compensator.lqr.case3.x10"},
       {"observer 5x faster", "observer 8x faster", "observer 10x faster"}},
  };
  std::vector<DesignFigure> out;
  for (const Spec& s : single) {
    Plot p;
    std::string stem = s.number;
    std::replace(stem.begin(), stem.end(), '.', '_');  // "4.12" -> fig4_12
    p.stem = "fig" + stem;
    p.title = fmt::format("Figure {}: {}", s.number, s.title);
    p.xlabel = "Time (s)";
    p.ylabel = "θ (rad)";
    bool complete = true;
    for (size_t k = 0; k < s.ids.size(); ++k) {
      const study::DesignResult* d = find_design(r, s.ids[k]);
      const study::ResponseResult* resp = d ? find_response(*d, "impulse.theta") : nullptr;
      if (resp == nullptr) {
        complete = false;
        break;
      }
      p.series.push_back(Series{k < s.labels.size() ? s.labels[k] : "θ(t), impulse at V_m",
                                trace(*resp),
                                fmt::format("lines lw 2 lc rgb '{}'", kColours[k % 4]),
                                {}});
    }
    if (complete) out.push_back(DesignFigure{s.number, p.title, p});
  }
  add_lqg_figures(r, out);
  return out;
}

}  // namespace motobalance::report
