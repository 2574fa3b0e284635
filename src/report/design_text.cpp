// Readable text of a design, a simulation and a Kalman filter, as the CLI prints them.
#include "motobalance/report/design_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/report/findings.hpp"
#include "motobalance/report/format.hpp"

namespace motobalance::report {

namespace {

// The unit of a response from the state it shows (docs/contract.md, "Response names and metrics":
// "<excitation>.<state>").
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
  if (m.size() == 1) return num(m(0, 0), 6);
  if (m.rows() == m.cols() && m.rows() > 0 && Matrix(m.diagonal().asDiagonal()) == m) {
    std::string out = "diag(";
    for (Eigen::Index i = 0; i < m.rows(); ++i) out += (i ? ", " : "") + num(m(i, i), 6);
    return out + ")";
  }
  return matrix(m, 6);
}

std::string pole_list(const CVector& poles) {
  if (poles.size() == 0) return "none";
  const CVector p = chop(poles, poles.cwiseAbs().maxCoeff());
  std::string out;
  for (Eigen::Index i = 0; i < p.size(); ++i) out += (i ? ", " : "") + complex(p(i), 5);
  return out;
}

std::string robot_line(const plant::RobotSource& source) {
  return fmt::format("Robot: {} ({})\n", source.name, source.origin);
}

std::string metrics_text(const std::string& title, const std::vector<study::ResponseResult>& responses,
                         double window, double dt) {
  std::string out = fmt::format("{} (window {} s, grid step {} s):\n", title, num(window, 6), num(dt, 6));
  size_t width = 8;
  for (const auto& r : responses) width = std::max(width, r.name.size());
  out += fmt::format("  {:<{}}  {:>12}  {:>12}  {:>6}  {:>10}  {}\n", "response", width, "min", "max", "unit",
                     "peak time", "settling time");
  for (const auto& r : responses) {
    const auto& m = r.metrics;
    const std::string settle =
        m.settling_time ? num(*m.settling_time, 4) + " s" : "does not settle in the window";
    out += fmt::format("  {:<{}}  {:>12}  {:>12}  {:>6}  {:>10}  {}\n", r.name, width, num(m.min, 5),
                       num(m.max, 5), unit_of(r.name), num(m.peak_time, 4) + " s", settle);
  }
  return out;
}

Lines pid_lines(const study::DesignResult& d) {
  const design::Pid& c = d.spec.get<study::PidSpec>().pid;
  const study::DesignSummary s = d.summary();
  Lines lines{{"Kp", num(c.Kp, 6)},
              {"Ki", num(c.Ki, 6)},
              {"Kd", num(c.Kd, 6)},
              {"Tf", num(c.Tf, 6)},
              {"closed-loop poles", pole_list(s.closed_loop_poles)}};
  if (s.margins) {
    const auto& pm = s.margins->phase_margin;
    const auto& gm = s.margins->gain_margin;
    lines.push_back(
        {"phase margin", pm ? fmt::format("{} deg at {} rad/s", num(pm->phase_deg, 4), num(pm->frequency, 5))
                            : "none (|L| never crosses 1)"});
    lines.push_back({"gain margin", gm ? fmt::format("{} ({} dB) at {} rad/s", num(gm->gain, 4),
                                                     num(gm->gain_db, 4), num(gm->frequency, 5))
                                       : "infinite (L never reaches the negative real axis)"});
  }
  return lines;
}

Lines controller_lines(const study::DesignResult& c) {
  const study::DesignSummary s = c.summary();
  if (c.spec.is<study::GainSpec>())
    return {{"controller", "the given state feedback"}, {"K", matrix(s.K, 5)}};
  if (c.spec.is<study::PlaceSpec>()) {
    return {{"controller", "pole placement"},
            {"requested poles", pole_list(c.spec.get<study::PlaceSpec>().poles)},
            {"K", matrix(s.K, 5)}};
  }
  return {{"controller", "LQR"},
          {"Q", weights(s.Q)},
          {"R", weights(s.R)},
          {"K", matrix(s.K, 5)},
          {"Riccati residual", num(s.design_error, 3) + " (relative)"}};
}

std::string digital_text(const study::DigitalResult& g) {
  const auto loop = [](const study::SampledResult& s) {
    const study::LoopVerdict l = study::loop_verdict(s);
    const std::string v = sampled_verdict_text(l);
    return l.Ts_max_searched ? fmt::format("{}; Ts_max = {}", v, ts_max_text(l)) : v;
  };
  Lines lines{{"method", g.discrete.method},
              {"sampled-data loop", loop(g.discrete)},
              {"with one sample delay", loop(g.discrete_delay1)},
              {"fastest continuous pole",
               fmt::format("{} rad/s (|s| Ts = {}; Nyquist pi / Ts = {} rad/s)", num(g.fastest_pole, 4),
                           num(g.fastest_pole * g.Ts, 3), num(M_PI / g.Ts, 4))}};
  if (g.redesign) {
    const study::RedesignResult& x = *g.redesign;
    lines.push_back({"redesign", x.discrete.method});
    lines.push_back({"redesign K", matrix(x.K, 5)});
    if (x.L.size() > 0) lines.push_back({"redesign L", matrix(x.L, 5)});
    lines.push_back({"redesign loop", loop(x.discrete)});
    lines.push_back({"redesign with delay", loop(x.discrete_delay1)});
    if (x.delay_aware) {
      lines.push_back({"delay-aware dlqr K", matrix(x.K_delay_aware, 5)});
      lines.push_back({"delay-aware loop", loop(*x.delay_aware)});
    }
  } else {
    lines.push_back({"redesign", g.redesign_note});
  }
  return fmt::format("\nAs a digital controller at Ts = {} s (plant behind a zero-order hold):\n{}",
                     num(g.Ts, 6), aligned(lines));
}

namespace {

// The title, the lines and the caption of the responses of one kind of design (design_text).
struct DesignLines {
  std::string title;
  Lines lines;
  const char* responses = "Response of every state to an impulse at the plant input u";
};

// One overload per kind's spec: what `motobalance design` prints of it.
struct KindText {
  const study::DesignResult& d;
  const study::DesignSummary& s;
  const study::DesignResult* controller;

  DesignLines operator()(const study::PidSpec&) const {
    return {"PID controller C(s) = Kp + Ki/s + Kd s/(Tf s + 1), loop feedback(G, C) (thesis §3.1)",
            pid_lines(d), "Response of theta to an impulse at the plant input u"};
  }
  DesignLines operator()(const study::PlaceSpec& p) const {
    return {"pole placement u = -K x (thesis §4.4)",
            {{"requested poles", pole_list(p.poles)},
             {"K", matrix(s.K, 5)},
             {"closed-loop poles", pole_list(s.closed_loop_poles)},
             {"placement error", num(s.design_error, 3) + " (largest relative pole error)"}}};
  }
  DesignLines operator()(const study::LqrSpec&) const {
    return {"linear-quadratic regulator u = -K x (thesis §4.5)",
            {{"Q", weights(s.Q)},
             {"R", weights(s.R)},
             {"K", matrix(s.K, 5)},
             {"closed-loop poles", pole_list(s.closed_loop_poles)},
             {"Riccati residual", num(s.design_error, 3) + " (relative)"}}};
  }
  DesignLines operator()(const study::CompensatorSpec& c) const {
    DesignLines out{
        "Luenberger observer and state feedback u = -K x_hat (thesis §4.6-4.7)", controller_part(), {}};
    out.lines.push_back({"observer factor", num(c.observer_factor, 6)});
    out.lines.push_back({"observer poles", pole_list(s.observer_poles)});
    out.lines.push_back({"L", matrix(s.L, 5)});
    out.lines.push_back({"observer error", num(s.design_error, 3) + " (largest relative pole error)"});
    out.lines.push_back({"closed-loop poles", pole_list(s.closed_loop_poles)});
    return out;
  }
  DesignLines operator()(const study::LqgSpec& g) const {
    DesignLines out{"LQG: Kalman filter and state feedback u = -K x_hat (thesis §5.2-5.3)", controller_part(),
                    "Initial response of [x; e] from [x0; e0]"};
    out.lines.push_back({"Qn", weights(g.Qn)});
    out.lines.push_back({"Rn", weights(g.Rn)});
    out.lines.push_back({"L", matrix(s.L, 5)});
    out.lines.push_back({"estimator poles", pole_list(s.observer_poles)});
    out.lines.push_back({"Riccati residual", num(s.design_error, 3) + " (relative, filter)"});
    out.lines.push_back({"x0", matrix(Matrix(g.x0.transpose()), 6)});
    out.lines.push_back({"e0", matrix(Matrix(g.e0.transpose()), 6)});
    out.lines.push_back({"closed-loop poles", pole_list(s.closed_loop_poles)});
    return out;
  }
  DesignLines operator()(const study::GainSpec&) const {
    return {"the given state feedback u = -K x",
            {{"K", matrix(s.K, 5)}, {"closed-loop poles", pole_list(s.closed_loop_poles)}}};
  }
  DesignLines operator()(const study::HinfSpec& h) const {
    const auto* x = d.get_if<study::HinfDesign>();
    if (x == nullptr) throw InvalidArgument("design_text: an hinf spec without its design");
    const study::HinfWeights& w = x->weights;
    DesignLines out{
        "mixed-sensitivity H-infinity controller u = K (r - theta), min ||[W1 S; W2 K S; W3 T]|| "
        "(beyond the thesis)",
        {},
        "Response of theta to an impulse at the plant input u"};
    out.lines.push_back({"unstable pole", fmt::format("{} rad/s (the loop's bandwidth must lie above it)",
                                                      num(w.unstable_pole, 5))});
    out.lines.push_back(
        {"delay", fmt::format("tau = ts/2 + computation delay = {} s (ts = {} s; Nyquist {} rad/s)",
                              num(w.delay, 4), num(h.ts, 6), num(w.nyquist, 4))});
    out.lines.push_back(
        {"W1", fmt::format("{} = 1 / sensitivity_peak {}", num(w.w1, 4), num(h.sensitivity_peak, 4))});
    out.lines.push_back({"W2", fmt::format("{} V^-1 = lean {} deg / V_max {} V", num(w.w2, 4),
                                           num(h.lean_deg, 4), num(w.v_max, 4))});
    out.lines.push_back({"W3", fmt::format("makeweight({}, {}, {}): spread at DC, 100 % at pi/(3 tau) rad/s",
                                           num(w.w3_dc, 4), num(w.w3_wc, 5), num(w.w3_hf, 3))});
    out.lines.push_back({"optimum", fmt::format("gamma in [{}, {}]", num(x->optimum.gamma_lower, 7),
                                                num(x->optimum.gamma_upper, 7))});
    out.lines.push_back({"gamma", fmt::format("{} ({} x the optimum; {} states)", num(x->synthesis.gamma, 7),
                                              num(h.gamma_factor, 4), x->synthesis.K.nx())});
    if (x->reduction) {
      out.lines.push_back(
          {"reduction",
           fmt::format("balanced truncation to {} states (Hankel values {}; bound {})", x->controller.nx(),
                       matrix(Matrix(x->reduction->hankel_sv.transpose()), 4),
                       num(x->reduction->error_bound, 3))});
    }
    out.lines.push_back({"weighted norm", fmt::format("{} (the controller run)", num(x->weighted_norm, 6))});
    out.lines.push_back({"controller poles", pole_list(analysis::pole(x->controller))});
    out.lines.push_back({"closed-loop poles", pole_list(s.closed_loop_poles)});
    return out;
  }
  DesignLines operator()(const study::RobustSfSpec& r) const {
    const auto* x = d.get_if<study::RobustSfDesign>();
    if (x == nullptr) throw InvalidArgument("design_text: a robust_sf spec without its design");
    const design::MinimaxGainResult& t = x->tuning;
    const study::RobustSfScenario& w = x->scenarios[static_cast<size_t>(t.worst)];
    DesignLines out{
        "robust state feedback u = -K x, K minimizing the worst quadratic cost over the scenario robots "
        "(beyond the thesis)",
        {}};
    out.lines.push_back(
        {"scenarios", fmt::format("{} (the corners of the +-{} box and the nominal robot, delay "
                                  "{} and {} s, ts = {} s)",
                                  x->scenarios.size(), num(r.spread, 4), num(x->delay_lo, 4),
                                  num(x->delay_hi, 4), num(r.ts, 6))});
    if (r.time_constant > 0)
      out.lines.push_back({"time constant", fmt::format("every loop faster than {} s (decay {} per sample)",
                                                        num(r.time_constant, 4), num(r.options.decay, 6))});
    out.lines.push_back({"Q", weights(s.Q)});
    out.lines.push_back({"R", weights(s.R)});
    out.lines.push_back(
        {"start",
         fmt::format("K = {} (dlqr, nominal), worst cost {}, worst spectral radius {}", matrix(x->K_start, 5),
                     num(t.start_objective, 6), num(t.start_spectral_radius, 6))});
    out.lines.push_back({"K", matrix(s.K, 5)});
    out.lines.push_back(
        {"worst cost",
         fmt::format("{} (worst spectral radius {}; {} evaluations, {} iterations)", num(t.objective, 6),
                     num(t.spectral_radii.maxCoeff(), 6), t.evaluations, t.iterations)});
    out.lines.push_back({"worst scenario", fmt::format("q = {}, delay {} s",
                                                       matrix(Matrix(w.q.transpose()), 3), num(w.delay, 4))});
    if (!x->note.empty()) out.lines.push_back({"note", x->note});
    out.lines.push_back({"closed-loop poles", pole_list(s.closed_loop_poles)});
    return out;
  }
  // An observer's or LQG's controller, then its poles.
  Lines controller_part() const {
    if (controller == nullptr) throw InvalidArgument("design_text: an observer or LQG needs its controller");
    Lines lines = controller_lines(*controller);
    lines.push_back({"controller poles", pole_list(s.controller_poles)});
    return lines;
  }
};

}  // namespace

std::string design_text(const study::DesignResult& d, const study::DesignResult* controller,
                        const plant::RobotSource& source, double dt) {
  const study::DesignSummary s = d.summary();
  DesignLines text = std::visit(KindText{d, s, controller}, d.spec.parameters);
  text.lines.push_back({"stability", analysis::to_string(s.stability)});
  std::string out = robot_line(source) + "Design: " + text.title + "\n" + aligned(text.lines) + "\n";
  out += metrics_text(text.responses, d.responses, d.spec.window, dt);
  return out;
}

std::string simulation_text(const study::DesignResult& d, const std::optional<Vector>& x0,
                            const plant::RobotSource& source, double window, double dt) {
  const bool pid = d.spec.is<study::PidSpec>();
  const study::DesignSummary s = d.summary();
  Lines lines;
  std::string title;
  if (pid) {
    title = "PID loop feedback(G, C), C(s) = Kp + Ki/s + Kd s/(Tf s + 1)";
    lines = pid_lines(d);
  } else {
    title = "state feedback u = -K x, x' = (A - BK) x";
    lines = {{"K", matrix(s.K, 5)}, {"closed-loop poles", pole_list(s.closed_loop_poles)}};
    if (x0) lines.push_back({"x0", matrix(Matrix(x0->transpose()), 6)});
  }
  lines.push_back({"stability", analysis::to_string(s.stability)});
  const char* what = pid  ? "Response of theta to an impulse at the plant input u"
                     : x0 ? "Free response of every state from x0 (u = 0)"
                          : "Response of every state to an impulse at the plant input u";
  return robot_line(source) + "Simulation: " + title + "\n" + aligned(lines) + "\n" +
         metrics_text(what, d.responses, window, dt);
}

std::string kalman_text(const design::LqeResult& k, const Matrix& Qn, const Matrix& Rn,
                        analysis::Stability stability, const plant::RobotSource& source) {
  const Lines lines{{"Qn", weights(Qn)},
                    {"Rn", weights(Rn)},
                    {"L", matrix(k.L, 5)},
                    {"P", matrix(k.P, 5)},
                    {"estimator poles", pole_list(k.estimator_poles)},
                    {"stability", analysis::to_string(stability) + " (of the estimator error, eig(A - LC))"},
                    {"Riccati residual", num(k.residual, 3) + " (relative)"}};
  return robot_line(source) +
         "Design: steady-state Kalman filter x_hat' = A x_hat + B u + L (y - C x_hat), noise on every "
         "state (thesis §5.2)\n" +
         aligned(lines);
}

}  // namespace motobalance::report
