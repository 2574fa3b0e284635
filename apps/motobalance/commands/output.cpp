// Rendering and writing for the design and simulate commands (nothing is computed here).
#include "output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/report/format.hpp"

namespace motobalance::cli {

namespace {

// The unit of a response from the state it shows (CONTRACT.md names: "<kind>.<state>").
std::string unit_of(const std::string& name) {
  const auto dot = name.rfind('.');
  const std::string state = dot == std::string::npos ? name : name.substr(dot + 1);
  if (state == "theta" || state == "e_theta") return "rad";
  if (state == "theta_dot" || state == "omega" || state == "e_theta_dot" || state == "e_omega")
    return "rad/s";
  return "";
}

}  // namespace

std::string aligned(const Lines& lines) {
  size_t width = 0;
  for (const auto& [label, value] : lines) width = std::max(width, label.size());
  std::string out;
  for (const auto& [label, value] : lines) out += fmt::format("  {:<{}} = {}\n", label, width, value);
  return out;
}

std::string weights(const Matrix& m) {
  if (m.size() == 1) return report::num(m(0, 0), 6);
  if (m.rows() == m.cols() && m.rows() > 0 && Matrix(m.diagonal().asDiagonal()) == m) {
    std::string out = "diag(";
    for (Eigen::Index i = 0; i < m.rows(); ++i) out += (i ? ", " : "") + report::num(m(i, i), 6);
    return out + ")";
  }
  return report::matrix(m, 6);
}

std::string pole_list(const CVector& poles) {
  if (poles.size() == 0) return "none";
  const CVector p = report::chop(poles, poles.cwiseAbs().maxCoeff());
  std::string out;
  for (Eigen::Index i = 0; i < p.size(); ++i) out += (i ? ", " : "") + report::complex(p(i), 5);
  return out;
}

std::string robot_line(const plant::RobotSource& source) {
  return fmt::format("Robot: {} ({})\n", source.name, source.origin);
}

std::string metrics_text(const std::string& title, const std::vector<study::ResponseResult>& responses,
                         double window, double dt) {
  std::string out =
      fmt::format("{} (window {} s, grid step {} s):\n", title, report::num(window, 6), report::num(dt, 6));
  size_t width = 8;
  for (const auto& r : responses) width = std::max(width, r.name.size());
  out += fmt::format("  {:<{}}  {:>12}  {:>12}  {:>6}  {:>10}  {}\n", "response", width, "min", "max", "unit",
                     "peak time", "settling time");
  for (const auto& r : responses) {
    const auto& m = r.metrics;
    const std::string settle =
        m.settling_time ? report::num(*m.settling_time, 4) + " s" : "does not settle in the window";
    out += fmt::format("  {:<{}}  {:>12}  {:>12}  {:>6}  {:>10}  {}\n", r.name, width, report::num(m.min, 5),
                       report::num(m.max, 5), unit_of(r.name), report::num(m.peak_time, 4) + " s", settle);
  }
  return out;
}

std::string responses_csv(const std::vector<study::ResponseResult>& responses) {
  if (responses.empty()) throw InvalidArgument("--csv: this design has no responses to write");
  const Vector& t = responses.front().t;
  for (const auto& r : responses) {
    if (r.t.size() != t.size() || r.y.size() != t.size() || r.t != t) {
      throw InvalidArgument(
          fmt::format("--csv: response {} is not on the grid of {}", r.name, responses.front().name));
    }
  }
  std::string out = "t";
  for (const auto& r : responses) out += "," + r.name;
  out += "\n";
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    out += fmt::format("{:.10g}", t(k));
    for (const auto& r : responses) out += fmt::format(",{:.10g}", r.y(k));
    out += "\n";
  }
  return out;
}

std::string digital_text(const study::DigitalResult& g) {
  const auto loop = [](const study::SampledResult& s) {
    const std::string v = study::sampled_verdict_text(s);
    return s.Ts_max_searched ? fmt::format("{}; Ts_max = {}", v, study::ts_max_text(s)) : v;
  };
  Lines lines{
      {"method", g.discrete.method},
      {"sampled-data loop", loop(g.discrete)},
      {"with one sample delay", loop(g.discrete_delay1)},
      {"fastest continuous pole",
       fmt::format("{} rad/s (|s| Ts = {}; Nyquist pi / Ts = {} rad/s)", report::num(g.fastest_pole, 4),
                   report::num(g.fastest_pole * g.Ts, 3), report::num(M_PI / g.Ts, 4))}};
  if (g.redesign) {
    const study::RedesignResult& x = *g.redesign;
    lines.push_back({"redesign", x.discrete.method});
    lines.push_back({"redesign K", report::matrix(x.K, 5)});
    if (x.L.size() > 0) lines.push_back({"redesign L", report::matrix(x.L, 5)});
    lines.push_back({"redesign loop", loop(x.discrete)});
    lines.push_back({"redesign with delay", loop(x.discrete_delay1)});
    if (x.delay_aware) {
      lines.push_back({"delay-aware dlqr K", report::matrix(x.K_delay_aware, 5)});
      lines.push_back({"delay-aware loop", loop(*x.delay_aware)});
    }
  } else {
    lines.push_back({"redesign", g.redesign_note});
  }
  return fmt::format("\nAs a digital controller at Ts = {} s (plant behind a zero-order hold):\n{}",
                     report::num(g.Ts, 6), aligned(lines));
}

}  // namespace motobalance::cli
