// JSON output of results, in the shapes of docs/contract.md (schemas: docs/schemas/).
#include "motobalance/report/json.hpp"

#include <cmath>
#include <utility>
#include <variant>

#include "motobalance/report/findings.hpp"

namespace motobalance::report {

using nlohmann::json;

json to_json(const Matrix& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json r = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}

json to_json(const CVector& v) {
  json a = json::array();
  for (auto c : v) a.push_back(json::array({c.real(), c.imag()}));
  return a;
}

namespace {

json poly_json(const Vector& p) {
  json a = json::array();
  for (auto c : p) a.push_back(c);
  return a;
}

}  // namespace

json comparison_json(const study::Comparison& c) {
  return json{{"quantity", c.quantity},
              {"printed", c.printed.text},
              {"computed", c.computed},
              {"deviation", c.deviation},
              {"within_rounding", c.within_rounding},
              {"truncated", c.truncated}};
}

json monte_carlo_bound_json(const std::optional<robot::MonteCarloBound>& bound) {
  if (!bound) return nullptr;
  const robot::MonteCarloBound& b = *bound;
  const auto fraction = [](const std::optional<double>& f) { return f ? json(*f) : json(nullptr); };
  const auto interval = [](const std::optional<robot::ProportionInterval>& i) {
    return i ? json{i->low, i->high} : json(nullptr);
  };
  return {{"beyond_limit", b.beyond_limit},
          {"fraction", b.fraction},
          {"interval_95", {b.interval.low, b.interval.high}},
          {"within_limit", b.within_limit},
          {"balanced", b.balanced},
          {"balanced_fraction", fraction(b.balanced_fraction)},
          {"balanced_interval_95", interval(b.balanced_interval)},
          {"up", b.up},
          {"up_fraction", fraction(b.up_fraction)},
          {"up_interval_95", interval(b.up_interval)}};
}

json robot_json(const plant::RobotSource& source) {
  if (!source.robot) return json{{"name", source.name}, {"origin", source.origin}, {"V_max", source.V_max}};
  json r{{"name", source.robot->name}, {"origin", source.origin}};
  for (const auto& info : plant::parameter_table()) r[info.key] = (*source.robot).*info.member;
  return r;
}

json model_body_json(const study::ModelAnalysis& m) {
  return json{{"A", to_json(m.matrices.A)},
              {"B", to_json(m.matrices.B)},
              {"C", to_json(m.matrices.C)},
              {"D", to_json(m.matrices.D)},
              {"F", to_json(m.matrices.F)},
              {"tf", {{"num", poly_json(m.tf.num())}, {"den", poly_json(m.tf.den())}}},
              {"zpk", {{"zeros", to_json(m.zeros)}, {"poles", to_json(m.poles)}, {"gain", m.zpk.gain()}}},
              {"poles", to_json(m.poles)},
              {"zeros", to_json(m.zeros)},
              {"dcgain", to_json(m.dcgain)},
              {"ctrb", to_json(m.ctrb)},
              {"ctrb_rank", m.ctrb_rank},
              {"obsv", to_json(m.obsv)},
              {"obsv_rank", m.obsv_rank}};
}

json model_json(const study::ModelAnalysis& m) {
  json j{{"schema", "motobalance.model/1"}, {"robot", robot_json(m.source)}};
  j.update(model_body_json(m));
  return j;
}

json chapter2_json(const study::Chapter2& ch2) {
  json groups = json::array();
  for (const auto& g : ch2.groups) {
    json rows = json::array();
    for (const auto& c : g.rows) rows.push_back(comparison_json(c));
    groups.push_back(json{{"id", g.id}, {"title", g.title}, {"rows", rows}, {"note", g.note}});
  }
  json findings = json::array();
  for (const auto& f : ch2.findings) findings.push_back(finding_json(f));
  return json{{"comparisons", groups}, {"findings", findings}};
}

namespace {

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json margins_json(const analysis::Margins& m) {
  json gm = json::array(), pm = json::array();
  for (const auto& g : m.gain_margins)
    gm.push_back({{"frequency", g.frequency}, {"gain", finite_or_null(g.gain)}});
  for (const auto& p : m.phase_margins)
    pm.push_back({{"frequency", p.frequency}, {"phase_deg", p.phase_deg}});
  return json{{"gain_margins", gm},
              {"phase_margins", pm},
              {"crossover", m.phase_margin ? json(m.phase_margin->frequency) : json(nullptr)},
              {"phase_margin_deg", m.phase_margin ? json(m.phase_margin->phase_deg) : json(nullptr)},
              {"open_loop_unstable", m.open_loop_unstable},
              {"closed_loop_unstable", m.closed_loop_unstable}};
}

}  // namespace

json responses_json(const std::vector<study::ResponseResult>& responses) {
  json out = json::object();
  for (const auto& r : responses) {
    out[r.name] = {{"min", r.metrics.min},
                   {"max", r.metrics.max},
                   {"peak_time", r.metrics.peak_time},
                   {"settling_time", optional_number(r.metrics.settling_time)}};
  }
  return out;
}

// The inputs of each kind of design, as loop_json writes them.
struct InputsJson {
  const study::DesignResult& d;
  const study::DesignSummary& sum;
  json& j;
  void operator()(const study::PidSpec& s) const {
    j["Kp"] = s.pid.Kp;
    j["Ki"] = s.pid.Ki;
    j["Kd"] = s.pid.Kd;
    j["Tf"] = s.pid.Tf;
    if (sum.margins) j["margins"] = margins_json(*sum.margins);
    if (sum.pidtune_gains) {
      j["pidtune"] = {{"wc", s.pidtune->first},      {"pm_deg", s.pidtune->second},
                      {"Kp", sum.pidtune_gains->Kp}, {"Ki", sum.pidtune_gains->Ki},
                      {"Kd", sum.pidtune_gains->Kd}, {"margins", margins_json(*sum.pidtune_margins)}};
    }
  }
  void operator()(const study::PlaceSpec& s) const { j["poles"] = to_json(s.poles); }
  void operator()(const study::LqrSpec&) const {
    j["Q"] = to_json(sum.Q);
    j["R"] = to_json(sum.R);
  }
  void operator()(const study::CompensatorSpec& s) const {
    j["controller"] = s.controller;
    j["observer_factor"] = s.observer_factor;
    j["observer_poles"] = to_json(sum.observer_poles);
    j["printed_poles_variant"] = s.printed_poles_variant;
    if (const auto* c = std::get_if<study::CompensatorDesign>(&d.design); c != nullptr && c->printed_poles) {
      j["printed_poles_observer"] = {{"observer_poles", to_json(c->printed_poles->poles)},
                                     {"L", to_json(c->printed_poles->observer.L)},
                                     {"responses", responses_json({c->printed_poles->theta})}};
    }
  }
  void operator()(const study::LqgSpec& s) const {
    j["controller"] = s.controller;
    j["Qn"] = to_json(s.Qn);
    j["Rn"] = to_json(s.Rn);
    j["x0"] = to_json(Matrix(s.x0));
    j["e0"] = to_json(Matrix(s.e0));
    j["estimator_poles"] = to_json(sum.observer_poles);
  }
  void operator()(const study::GainSpec&) const {}  // a gain given as it is: no design inputs
  void operator()(const study::HinfSpec& s) const {
    j["ts"] = s.ts;
    j["lean_deg"] = s.lean_deg;
    j["sensitivity_peak"] = s.sensitivity_peak;
    j["spread"] = s.spread;
    j["gamma_factor"] = s.gamma_factor;
    const auto* x = std::get_if<study::HinfDesign>(&d.design);
    if (x == nullptr) return;
    const study::HinfWeights& w = x->weights;
    j["weights"] = {{"unstable_pole", w.unstable_pole},
                    {"nyquist", w.nyquist},
                    {"delay", w.delay},
                    {"v_max", w.v_max},
                    {"lean", w.lean},
                    {"W1", w.w1},
                    {"W2", w.w2},
                    {"W3", {{"dc", w.w3_dc}, {"wc", w.w3_wc}, {"hf", w.w3_hf}}}};
    j["gamma_lower"] = x->optimum.gamma_lower;
    j["gamma_upper"] = x->optimum.gamma_upper;
    j["gamma"] = x->synthesis.gamma;
    j["synthesized_states"] = x->synthesis.K.nx();
    j["controller_states"] = x->controller.nx();
    if (x->reduction) {
      j["hankel_sv"] = to_json(Matrix(x->reduction->hankel_sv));
      j["reduction_bound"] = x->reduction->error_bound;
    }
    j["weighted_norm"] = x->weighted_norm;
    if (sum.margins) j["margins"] = margins_json(*sum.margins);
  }
  void operator()(const study::RobustSfSpec& s) const {
    j["ts"] = s.ts;
    j["spread"] = s.spread;
    if (s.time_constant > 0) j["time_constant"] = s.time_constant;
    j["Q"] = to_json(sum.Q);
    j["R"] = to_json(sum.R);
    const auto* x = std::get_if<study::RobustSfDesign>(&d.design);
    if (x == nullptr) return;
    const design::MinimaxGainResult& t = x->tuning;
    const study::RobustSfScenario& w = x->scenarios[static_cast<size_t>(t.worst)];
    j["X0"] = to_json(x->X0);
    j["delay"] = {x->delay_lo, x->delay_hi};
    j["scenarios"] = x->scenarios.size();
    j["K_start"] = to_json(x->K_start);
    // +inf (a start that leaves a scenario unstable) is null.
    j["objective_start"] = std::isfinite(t.start_objective) ? json(t.start_objective) : json(nullptr);
    j["spectral_radius_start"] = t.start_spectral_radius;
    j["objective"] = t.objective;
    j["spectral_radius"] = t.spectral_radii.maxCoeff();
    j["worst_scenario"] = {{"q", to_json(Matrix(w.q.transpose()))}, {"delay", w.delay}};
    j["evaluations"] = t.evaluations;
    j["iterations"] = t.iterations;
    j["searches"] = t.searches;
    if (!x->note.empty()) j["note"] = x->note;
  }
};

json loop_json(const study::DesignResult& d) {
  const auto& s = d.spec;
  const study::DesignSummary sum = d.summary();
  json j{{"id", s.id}, {"kind", s.kind_name()}, {"window", s.window}};
  std::visit(InputsJson{d, sum, j}, s.parameters);
  if (sum.K.size() > 0) j["K"] = to_json(sum.K);
  if (sum.L.size() > 0) j["L"] = to_json(sum.L);
  if (sum.controller_poles.size() > 0) j["controller_poles"] = to_json(sum.controller_poles);
  j["closed_loop_poles"] = to_json(sum.closed_loop_poles);
  j["stability"] = analysis::to_string(sum.stability);
  j["responses"] = responses_json(d.responses);
  return j;
}

json design_json(const study::DesignResult& d) {
  json j = loop_json(d);
  j["thesis"] = d.spec.thesis;
  if (!d.spec.inferred.empty()) j["inferred"] = d.spec.inferred;
  j["design_error"] = d.summary().design_error;
  json cmp = json::array();
  for (const auto& c : d.comparisons) cmp.push_back(comparison_json(c));
  j["comparisons"] = std::move(cmp);
  return j;
}

json ziegler_nichols_json(const design::ZieglerNicholsResult& zn) {
  json crossings = json::array(), stab = json::array();
  for (const auto& x : zn.crossings) crossings.push_back({{"gain", x.gain}, {"frequency", x.frequency}});
  for (const auto& g : zn.stabilizing) stab.push_back({finite_or_null(g.lower), finite_or_null(g.upper)});
  return json{{"Ku", optional_number(zn.Ku)},
              {"Pu", optional_number(zn.Pu)},
              {"reason", zn.reason},
              {"premise_holds", zn.premise_holds},
              {"crossings", crossings},
              {"stabilizing_gains", stab},
              {"boundary_poles", to_json(zn.boundary_poles)},
              {"boundary_oscillation_period", optional_number(zn.boundary_oscillation_period)}};
}

std::string dump(const json& j) { return j.dump(2) + "\n"; }

}  // namespace motobalance::report
