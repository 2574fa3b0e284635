// The designs of chapters 3-5: parsing the study's [[design]] entries and running them.
#include "motobalance/study/designs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/bryson.hpp"
#include "motobalance/design/compensator.hpp"
#include "motobalance/design/kalman.hpp"
#include "motobalance/design/lqg.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/design/pidtune.hpp"
#include "motobalance/design/place.hpp"
#include "motobalance/sim/response.hpp"
#include "motobalance/study/digital.hpp"
#include "toml_util.hpp"

namespace motobalance::study {

std::string to_string(DesignKind kind) {
  switch (kind) {
    case DesignKind::kPid:
      return "pid";
    case DesignKind::kPlace:
      return "place";
    case DesignKind::kLqr:
      return "lqr";
    case DesignKind::kCompensator:
      return "compensator";
    case DesignKind::kLqg:
      return "lqg";
  }
  return "pid";
}

namespace {

DesignKind kind_of(const std::string& s, const std::string& where) {
  for (auto k :
       {DesignKind::kPid, DesignKind::kPlace, DesignKind::kLqr, DesignKind::kCompensator, DesignKind::kLqg}) {
    if (to_string(k) == s) return k;
  }
  throw ParseError(fmt::format("{}: kind '{}' is not one of pid, place, lqr, compensator, lqg", where, s));
}

const std::set<std::string>& keys_for(DesignKind k) {
  static const std::set<std::string> pid{"Kp", "Ki", "Kd", "Tf", "pidtune", "thesis_c2d"}, place{"poles"},
      lqr{"Q", "R", "bryson"}, comp{"controller", "observer_factor"},
      lqg{"controller", "Qn", "Rn", "x0", "e0"};
  switch (k) {
    case DesignKind::kPid:
      return pid;
    case DesignKind::kPlace:
      return place;
    case DesignKind::kLqr:
      return lqr;
    case DesignKind::kCompensator:
      return comp;
    case DesignKind::kLqg:
      return lqg;
  }
  return pid;
}

const toml::node& required(const toml::table& t, const char* key, const std::string& where) {
  const toml::node* n = t.get(key);
  if (n == nullptr) throw ParseError(fmt::format("{}: missing the required key {}", where, key));
  return *n;
}

}  // namespace

std::vector<DesignSpec> parse_designs(const std::string& text, const std::string& origin) {
  const toml::table root = detail::parse_toml(text, origin);
  std::vector<DesignSpec> out;
  const toml::node* node = root.get("design");
  if (node == nullptr) return out;
  const toml::array* arr = node->as_array();
  if (arr == nullptr)
    throw ParseError(fmt::format("{}: 'design' must be an array of tables ([[design]])", origin));
  std::set<std::string> ids, state_feedback;
  for (size_t i = 0; i < arr->size(); ++i) {
    const toml::table* t = (*arr)[i].as_table();
    std::string where = fmt::format("{}: design {}", origin, i + 1);
    if (t == nullptr) throw ParseError(where + " must be a table");
    DesignSpec d;
    if (const auto id = (*t)["id"].value<std::string>()) {
      d.id = *id;
    } else {
      throw ParseError(where + ": missing the required key id (a string)");
    }
    where = fmt::format("{}: design '{}'", origin, d.id);
    if (!ids.insert(d.id).second) throw ParseError(where + ": duplicate id");
    const auto kind = (*t)["kind"].value<std::string>();
    if (!kind) throw ParseError(where + ": missing the required key kind");
    d.kind = kind_of(*kind, where);
    d.thesis = (*t)["thesis"].value<std::string>().value_or("");
    if (const toml::node* w = t->get("window")) {
      d.window = detail::number(*w, where + " window");
      if (!(d.window > 0) || !std::isfinite(d.window))
        throw ParseError(where + ": window must be a positive number of seconds");
    }
    const auto& allowed = keys_for(d.kind);
    for (const auto& [k, v] : *t) {
      const std::string key(k.str());
      if (key == "id" || key == "kind" || key == "thesis" || key == "window" || key == "printed") continue;
      if (!allowed.count(key))
        throw ParseError(fmt::format("{}: unknown key {} for a {} design", where, key, *kind));
    }
    switch (d.kind) {
      case DesignKind::kPid:
        d.pid.Kp = t->get("Kp") ? detail::number(*t->get("Kp"), where + " Kp") : 0.0;
        d.pid.Ki = t->get("Ki") ? detail::number(*t->get("Ki"), where + " Ki") : 0.0;
        d.pid.Kd = t->get("Kd") ? detail::number(*t->get("Kd"), where + " Kd") : 0.0;
        d.pid.Tf = t->get("Tf") ? detail::number(*t->get("Tf"), where + " Tf") : 0.0;
        if (const toml::table* pt = (*t)["pidtune"].as_table()) {
          d.pidtune = std::make_pair(
              detail::number(required(*pt, "wc", where + " pidtune"), where + " pidtune.wc"),
              detail::number(required(*pt, "pm_deg", where + " pidtune"), where + " pidtune.pm_deg"));
        }
        if (const toml::node* c2d = t->get("thesis_c2d")) {
          const toml::table* ct = c2d->as_table();
          const std::string w = where + " thesis_c2d";
          if (ct == nullptr) throw ParseError(w + " must be a table (equation, Ts, num, den)");
          for (const auto& [k, v] : *ct) {
            const std::string key(k.str());
            if (key != "equation" && key != "Ts" && key != "num" && key != "den" && key != "thesis_verdict")
              throw ParseError(
                  fmt::format("{}: unknown key {} (equation, Ts, num, den, thesis_verdict)", w, key));
          }
          ThesisC2dSpec c;
          const auto text = [&](const char* key) {
            const auto v = (*ct)[key].value<std::string>();
            if (!v || v->empty()) throw ParseError(fmt::format("{}: {} must be a non-empty string", w, key));
            return *v;
          };
          c.equation = text("equation");
          c.thesis_verdict = text("thesis_verdict");
          if (c.thesis_verdict != "stable" && c.thesis_verdict != "marginal" &&
              c.thesis_verdict != "unstable")
            throw ParseError(fmt::format("{}.thesis_verdict must be stable, marginal or unstable", w));
          c.Ts = detail::number(required(*ct, "Ts", w), w + ".Ts");
          if (!(c.Ts >= kMinSamplingPeriod && c.Ts <= kMaxSamplingPeriod)) {
            throw ParseError(fmt::format("{}.Ts = {} s must lie in [{}, {}] s", w, c.Ts, kMinSamplingPeriod,
                                         kMaxSamplingPeriod));
          }
          c.num = detail::printed(required(*ct, "num", w), w + ".num");
          c.den = detail::printed(required(*ct, "den", w), w + ".den");
          d.thesis_c2d = std::move(c);
        }
        break;
      case DesignKind::kPlace:
        d.poles = detail::complex_vector(required(*t, "poles", where), where + " poles");
        state_feedback.insert(d.id);
        break;
      case DesignKind::kLqr:
        if (const toml::table* b = (*t)["bryson"].as_table()) {
          d.bryson_x_max = detail::vector(required(*b, "x_max", where + " bryson"), where + " bryson.x_max");
          d.bryson_u_max = detail::vector(required(*b, "u_max", where + " bryson"), where + " bryson.u_max");
        }
        if (const toml::node* q = t->get("Q")) {
          d.Q = detail::matrix(*q, where + " Q");
        } else if (d.bryson_x_max.size() == 0) {
          throw ParseError(where + ": missing the required key Q (or bryson)");
        }
        if (const toml::node* r = t->get("R")) {
          d.R = detail::matrix(*r, where + " R");
        } else if (d.bryson_u_max.size() == 0) {
          throw ParseError(where + ": missing the required key R");
        }
        state_feedback.insert(d.id);
        break;
      case DesignKind::kCompensator:
      case DesignKind::kLqg: {
        const auto c = (*t)["controller"].value<std::string>();
        if (!c)
          throw ParseError(where + ": missing the required key controller (the id of a place or lqr design)");
        if (!state_feedback.count(*c)) {
          throw ParseError(
              fmt::format("{}: controller '{}' is not an earlier place or lqr design", where, *c));
        }
        d.controller = *c;
        if (d.kind == DesignKind::kCompensator) {
          d.observer_factor =
              detail::number(required(*t, "observer_factor", where), where + " observer_factor");
          if (!(d.observer_factor > 0)) throw ParseError(where + ": observer_factor must be positive");
        } else {
          d.Qn = detail::matrix(required(*t, "Qn", where), where + " Qn");
          d.Rn = detail::matrix(required(*t, "Rn", where), where + " Rn");
          d.x0 = detail::vector(required(*t, "x0", where), where + " x0");
          d.e0 = detail::vector(required(*t, "e0", where), where + " e0");
        }
        break;
      }
    }
    if (const toml::table* pr = (*t)["printed"].as_table()) {
      for (const auto& [k, v] : *pr) {
        d.printed[std::string(k.str())] = detail::printed(v, fmt::format("{} printed.{}", where, k.str()));
      }
    }
    out.push_back(std::move(d));
  }
  return out;
}

namespace {

void add_response(DesignResult& r, const std::string& name, const Vector& t, const Vector& y) {
  r.responses.push_back(ResponseResult{name, t, y, sim::response_metrics(t, y, 0.0)});
}

// Impulse responses of every state of x' = (A - BK) x + B u, y = x.
void state_feedback_responses(DesignResult& r, const ModelAnalysis& model, double dt) {
  const Matrix& A = model.sys.A();
  const Matrix& B = model.sys.B();
  const Eigen::Index n = A.rows();
  const lti::StateSpace cl(A - B * r.K, B, Matrix::Identity(n, n), Matrix::Zero(n, 1));
  r.controller_poles = analysis::pole(cl);
  r.closed_loop_poles = r.controller_poles;
  r.stability = analysis::classify(r.closed_loop_poles, cl.timebase());
  const sim::Response resp = sim::impulse(cl, r.spec.window, dt);
  const char* names[] = {"impulse.theta", "impulse.theta_dot", "impulse.omega"};
  for (Eigen::Index i = 0; i < std::min<Eigen::Index>(n, 3); ++i)
    add_response(r, names[i], resp.t, resp.output(i));
}

const ResponseResult* find_response(const DesignResult& r, const std::string& name) {
  for (const auto& x : r.responses)
    if (x.name == name) return &x;
  return nullptr;
}

double metric_value(const ResponseResult& resp, const std::string& metric) {
  const auto& m = resp.metrics;
  if (metric == "min") return m.min;
  if (metric == "max") return m.max;
  if (metric == "peak_time") return m.peak_time;
  if (metric == "settling_time") return m.settling_time.value_or(std::nan(""));
  Eigen::Index k = 0;
  resp.y.cwiseAbs().maxCoeff(&k);
  if (metric == "peak") return resp.y(k);
  if (metric == "peak_abs") return std::abs(resp.y(k));
  throw InvalidArgument(fmt::format("unknown response metric '{}'", metric));
}

void compare_printed(DesignResult& r) {
  for (const auto& [key, printed] : r.spec.printed) {
    std::vector<Comparison> rows;
    if (key == "K") {
      rows = compare("K", printed, r.K);
    } else if (key == "L") {
      rows = compare("L", printed, r.L);
    } else if (key == "closed_loop_poles") {
      rows = compare_roots("closed-loop pole", printed, r.closed_loop_poles);
    } else if (key == "observer_poles") {
      rows = compare_roots("observer pole", printed, r.observer_poles);
    } else if (key == "crossover" && r.margins && r.margins->phase_margin) {
      rows.push_back(compare("crossover (rad/s)", printed[0][0], r.margins->phase_margin->frequency));
    } else if (key == "phase_margin_deg" && r.margins && r.margins->phase_margin) {
      rows.push_back(compare("phase margin (deg)", printed[0][0], r.margins->phase_margin->phase_deg));
    } else {
      const auto dot = key.rfind('.');
      if (dot == std::string::npos)
        throw InvalidArgument(fmt::format("design {}: unknown printed key {}", r.spec.id, key));
      const std::string response = key.substr(0, dot);
      std::string metric = key.substr(dot + 1);
      const bool degrees = metric.size() > 4 && metric.ends_with("_deg");
      if (degrees) metric.resize(metric.size() - 4);
      const ResponseResult* resp = find_response(r, response);
      if (resp == nullptr) {
        throw InvalidArgument(
            fmt::format("design {}: printed {} refers to no computed response", r.spec.id, key));
      }
      const double v = metric_value(*resp, metric) * (degrees ? 180.0 / M_PI : 1.0);
      rows.push_back(
          compare(fmt::format("{} {}{}", response, metric, degrees ? " (deg)" : ""), printed[0][0], v));
    }
    r.comparisons.insert(r.comparisons.end(), rows.begin(), rows.end());
  }
}

}  // namespace

design::ZieglerNicholsResult ziegler_nichols_on(const ModelAnalysis& model) {
  return design::ziegler_nichols(model.tf);
}

DesignResult run_design(const DesignSpec& spec, const ModelAnalysis& model,
                        const std::map<std::string, DesignResult>& earlier, double dt) {
  DesignResult r;
  r.spec = spec;
  const lti::StateSpace& sys = model.sys;
  const Matrix& A = sys.A();
  const Matrix& B = sys.B();
  const Matrix& C = sys.C();
  const Eigen::Index n = A.rows();
  switch (spec.kind) {
    case DesignKind::kPid: {
      const design::ClosedLoop cl = design::pid_closed_loop(model.tf, spec.pid);  // feedback(G, C), §3.1
      r.closed_loop_poles = cl.poles;
      r.stability = cl.stability;
      r.margins = analysis::margin(cl.loop);
      if (spec.pidtune) {
        const auto tuned = design::pidtune(model.tf, spec.pidtune->first, spec.pidtune->second);
        r.pidtune_gains = tuned.pid;
        r.pidtune_margins = tuned.margins;
      }
      const sim::Response resp = sim::impulse(cl.closed_loop, spec.window, dt);
      add_response(r, "impulse.theta", resp.t, resp.output(0));
      break;
    }
    case DesignKind::kPlace: {
      const design::PlaceResult p = design::place(A, B, spec.poles);  // §4.4
      r.K = p.K;
      r.design_error = p.max_relative_error;
      state_feedback_responses(r, model, dt);
      break;
    }
    case DesignKind::kLqr: {
      // Explicit Q and R win over Bryson's rule (§4.5), which fills in what is not given.
      r.Q = spec.Q;
      r.R = spec.R;
      if (spec.bryson_x_max.size() > 0) {
        const design::BrysonWeights w = design::bryson(spec.bryson_x_max, spec.bryson_u_max);
        if (r.Q.size() == 0) r.Q = w.Q;
        if (r.R.size() == 0) r.R = w.R;
      }
      const design::LqrResult l = design::lqr(A, B, r.Q, r.R);  // eqs. (4.18)-(4.19)
      r.K = l.K;
      r.design_error = l.residual;
      state_feedback_responses(r, model, dt);
      break;
    }
    case DesignKind::kCompensator: {
      const DesignResult& ctrl = earlier.at(spec.controller);
      r.K = ctrl.K;
      r.controller_poles = ctrl.controller_poles;
      r.observer_poles = design::faster_poles(ctrl.controller_poles, spec.observer_factor);
      const design::ObserverResult obs = design::observer_gain(A, C, r.observer_poles);  // §4.6
      r.L = obs.L;
      r.design_error = obs.max_relative_error;
      // The closed loop of appendix .5 in [x; e] coordinates, eq. (4.39); impulse at the plant input.
      const design::CompensatorLoop loop = design::compensator_closed_loop(sys, r.K, r.L);
      const lti::StateSpace& cl = loop.system;
      r.closed_loop_poles = analysis::sort_desc_real(loop.poles);  // eig(A - BK) and eig(A - LC), block-wise
      r.stability = analysis::classify(r.closed_loop_poles, cl.timebase());
      const sim::Response resp = sim::impulse(cl, spec.window, dt);
      add_response(r, "impulse.theta", resp.t, resp.output(0));
      add_response(r, "impulse.theta_dot", resp.t, resp.output(1));
      add_response(r, "impulse.omega", resp.t, resp.output(2));
      break;
    }
    case DesignKind::kLqg: {
      const DesignResult& ctrl = earlier.at(spec.controller);
      r.K = ctrl.K;
      r.controller_poles = ctrl.controller_poles;
      if (spec.x0.size() != n || spec.e0.size() != n) {
        throw DimensionError(fmt::format("design {}: x0 and e0 need {} entries", spec.id, n));
      }
      const design::LqeResult k = design::lqe(A, Matrix::Identity(n, n), C, spec.Qn, spec.Rn);  // Table 5.1
      r.L = k.L;
      r.observer_poles = k.estimator_poles;
      r.design_error = k.residual;
      const lti::StateSpace cl = design::lqg_closed_loop(sys, r.K, r.L);  // eq. (5.16)
      r.closed_loop_poles = analysis::pole(cl);
      r.stability = analysis::classify(r.closed_loop_poles, cl.timebase());
      Vector z0(2 * n);
      z0 << spec.x0, spec.e0;  // eq. (5.19)
      const sim::Response resp = sim::initial(cl, z0, spec.window, dt);
      const char* names[] = {"initial.theta",   "initial.theta_dot",   "initial.omega",
                             "initial.e_theta", "initial.e_theta_dot", "initial.e_omega"};
      for (Eigen::Index i = 0; i < std::min<Eigen::Index>(2 * n, 6); ++i)
        add_response(r, names[i], resp.t, resp.output(i));
      break;
    }
  }
  compare_printed(r);
  return r;
}

}  // namespace motobalance::study
