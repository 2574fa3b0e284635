// Figures of the reproduction report.
#include "motobalance/report/figures.hpp"

#include <fmt/format.h>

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

}  // namespace

Plot pole_zero_figure(const study::ModelAnalysis& model, const std::string& stem) {
  Plot p;
  p.stem = stem;
  p.title = "Pole-zero map of G(s) = θ(s)/V_m(s)";
  p.xlabel = "Real axis (1/s)";
  p.ylabel = "Imaginary axis (1/s)";
  const double r = radius_of(model);
  p.xmin = -1.25 * r;
  p.xmax = 1.25 * r;
  p.ymin = -0.6 * r;
  p.ymax = 0.6 * r;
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
  Plot p;
  p.stem = stem;
  p.title = "Root locus of -G(s): closed-loop poles of 1 - k G(s) = 0, k = -K_p ≥ 0";
  p.xlabel = "Real axis (1/s)";
  p.ylabel = "Imaginary axis (1/s)";
  const double r = radius_of(model);
  p.xmin = -1.6 * r;
  p.xmax = 1.6 * r;
  p.ymin = -6.0 * r;
  p.ymax = 6.0 * r;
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
