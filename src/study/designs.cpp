// The designs of chapters 3-5: parsing the study's [[design]] entries and running them.
#include "motobalance/study/designs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/keys.hpp"
#include "motobalance/design/bryson.hpp"
#include "motobalance/design/compensator.hpp"
#include "motobalance/design/digital_controller.hpp"
#include "motobalance/design/kalman.hpp"
#include "motobalance/design/lqg.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/design/pidtune.hpp"
#include "motobalance/design/place.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/sim/metrics.hpp"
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
    case DesignKind::kGain:
      return "state_feedback";
  }
  return "pid";
}

const std::string& DesignSpec::controller() const {
  static const std::string none;
  if (const auto* c = std::get_if<CompensatorSpec>(&parameters)) return c->controller;
  if (const auto* l = std::get_if<LqgSpec>(&parameters)) return l->controller;
  return none;
}

static_assert(
    std::is_same_v<std::variant_alternative_t<static_cast<size_t>(DesignKind::kLqg), DesignParameters>,
                   LqgSpec> &&
        std::is_same_v<std::variant_alternative_t<static_cast<size_t>(DesignKind::kGain), DesignParameters>,
                       GainSpec>,
    "DesignParameters lists one alternative per DesignKind, in its order");

namespace {

// The kinds a study file may hold.
constexpr DesignKind kKinds[] = {DesignKind::kPid, DesignKind::kPlace, DesignKind::kLqr,
                                 DesignKind::kCompensator, DesignKind::kLqg};

DesignKind kind_of(const std::string& s) {
  for (auto k : kKinds) {
    if (to_string(k) == s) return k;
  }
  throw ParseError(fmt::format("kind '{}' is not one of pid, place, lqr, compensator, lqg", s));
}

// The keys a [[design]] of each kind may hold (besides id, kind, thesis, window, printed).
std::vector<std::string> keys_for(DesignKind k) {
  std::vector<std::string> keys{"id", "kind", "thesis", "window", "printed", "inferred"};
  const auto add = [&](std::initializer_list<const char*> more) {
    keys.insert(keys.end(), more.begin(), more.end());
  };
  switch (k) {
    case DesignKind::kPid:
      add({"Kp", "Ki", "Kd", "Tf", "pidtune", "thesis_c2d"});
      break;
    case DesignKind::kPlace:
      add({"poles"});
      break;
    case DesignKind::kLqr:
      add({"Q", "R", "bryson"});
      break;
    case DesignKind::kCompensator:
      add({"controller", "observer_factor", "printed_poles_variant"});
      break;
    case DesignKind::kLqg:
      add({"controller", "Qn", "Rn", "x0", "e0"});
      break;
    case DesignKind::kGain:
      break;  // not in study files
  }
  return keys;
}

// The responses run_design computes for each kind (docs/contract.md, "Response names and metrics").
std::vector<std::string> responses_of(DesignKind k) {
  switch (k) {
    case DesignKind::kPid:
      return {"impulse.theta"};
    case DesignKind::kPlace:
    case DesignKind::kLqr:
    case DesignKind::kCompensator:
    case DesignKind::kGain:
      return {"impulse.theta", "impulse.theta_dot", "impulse.omega"};
    case DesignKind::kLqg:
      return {"initial.theta",   "initial.theta_dot",   "initial.omega",
              "initial.e_theta", "initial.e_theta_dot", "initial.e_omega"};
  }
  return {};
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> m{"min",       "max",           "peak",  "peak_abs",
                                          "peak_time", "settling_time", "final", "rise_time"};
  return m;
}

// The keys of [design.printed]: the values compare_printed sets beside computed ones.
std::vector<std::string> printed_keys_for(DesignKind k) {
  std::vector<std::string> keys{"closed_loop_poles"};
  switch (k) {
    case DesignKind::kPid:
      keys.insert(keys.end(), {"crossover", "phase_margin_deg"});
      break;
    case DesignKind::kPlace:
    case DesignKind::kLqr:
    case DesignKind::kGain:
      keys.push_back("K");
      break;
    case DesignKind::kCompensator:
    case DesignKind::kLqg:
      keys.insert(keys.end(), {"K", "L", "observer_poles", "controller_poles"});
      break;
  }
  for (const auto& r : responses_of(k)) {
    for (const auto& m : metric_names()) {
      keys.push_back(r + "." + m);
      keys.push_back(r + "." + m + "_deg");
    }
  }
  return keys;
}

std::string text(const toml::table& t, const char* key) {
  const toml::node* n = t.get(key);
  return n == nullptr ? std::string() : detail::string(*n, key);
}

PidSpec parse_pid(const toml::table& t) {
  PidSpec d;
  const auto gain = [&](const char* key) { return t.get(key) ? detail::number(*t.get(key), key) : 0.0; };
  d.pid.Kp = gain("Kp");
  d.pid.Ki = gain("Ki");
  d.pid.Kd = gain("Kd");
  d.pid.Tf = gain("Tf");
  if (d.pid.Tf < 0) throw ParseError(fmt::format("Tf is {}: it must be >= 0", d.pid.Tf));
  if (t.get("pidtune")) {
    const toml::table& pt = detail::table(t, "pidtune", "wc, pm_deg");
    keys::require_known("pidtune", pt, {"wc", "pm_deg"});
    const double wc = detail::number(detail::required(pt, "wc", "crossover, rad/s"), "pidtune.wc");
    const double pm = detail::number(detail::required(pt, "pm_deg", "phase margin, deg"), "pidtune.pm_deg");
    check::positive("pidtune.wc", wc);
    check::positive("pidtune.pm_deg", pm);
    d.pidtune = std::make_pair(wc, pm);
  }
  if (t.get("thesis_c2d")) {
    const toml::table& ct = detail::table(t, "thesis_c2d", "equation, Ts, num, den, thesis_verdict");
    keys::require_known("thesis_c2d", ct, {"equation", "Ts", "num", "den", "thesis_verdict"});
    ThesisC2dSpec c;
    const auto nonempty = [&](const char* key) {
      const std::string v =
          detail::string(detail::required(ct, key, "thesis_c2d"), fmt::format("thesis_c2d.{}", key));
      if (v.empty()) throw ParseError(fmt::format("thesis_c2d.{} must be a non-empty string", key));
      return v;
    };
    c.equation = nonempty("equation");
    c.thesis_verdict = nonempty("thesis_verdict");
    if (c.thesis_verdict != "stable" && c.thesis_verdict != "marginal" && c.thesis_verdict != "unstable")
      throw ParseError(fmt::format(
          "thesis_c2d.thesis_verdict is '{}': it must be stable, marginal or unstable", c.thesis_verdict));
    c.Ts = detail::number(detail::required(ct, "Ts", "thesis_c2d"), "thesis_c2d.Ts");
    check_sampling_period("thesis_c2d.Ts", c.Ts);
    c.num = detail::printed(detail::required(ct, "num", "thesis_c2d"), "thesis_c2d.num");
    c.den = detail::printed(detail::required(ct, "den", "thesis_c2d"), "thesis_c2d.den");
    d.thesis_c2d = std::move(c);
  }
  return d;
}

LqrSpec parse_lqr(const toml::table& t) {
  LqrSpec d;
  if (t.get("bryson")) {
    const toml::table& b = detail::table(t, "bryson", "x_max, u_max");
    keys::require_known("bryson", b, {"x_max", "u_max"});
    const auto limits = [&](const char* key, const char* what) {
      const std::string k = fmt::format("bryson.{}", key);
      const Vector v = detail::vector(detail::required(b, key, what), k);
      for (Eigen::Index i = 0; i < v.size(); ++i) check::positive(fmt::format("{}[{}]", k, i + 1), v(i));
      return v;
    };
    d.bryson_x_max = limits("x_max", "the largest acceptable |x_i|");
    // u_max may be left out when R is given (a hand-chosen R beside Bryson's Q, §4.5 case 3).
    if (b.get("u_max") || !t.get("R")) d.bryson_u_max = limits("u_max", "the largest acceptable |u_j|");
  }
  if (const toml::node* q = t.get("Q")) {
    d.Q = detail::matrix(*q, "Q");
    check::symmetric_definite("Q", d.Q, false);
  } else if (d.bryson_x_max.size() == 0) {
    throw ParseError("missing the required key Q (or bryson)");
  }
  if (const toml::node* r = t.get("R")) {
    d.R = detail::matrix(*r, "R");
    check::symmetric_definite("R", d.R, true);
  } else if (d.bryson_u_max.size() == 0) {
    throw ParseError("missing the required key R (or bryson)");
  }
  return d;
}

// One [[design]] (its id already read), keys as written in the file.
void parse_design(const toml::table& t, DesignSpec& d, std::set<std::string>& state_feedback) {
  const DesignKind kind =
      kind_of(detail::string(detail::required(t, "kind", "pid, place, lqr, compensator or lqg"), "kind"));
  keys::require_known("", t, keys_for(kind));
  d.thesis = text(t, "thesis");
  if (const toml::node* w = t.get("window")) {
    d.window = detail::number(*w, "window");
    check::positive("window", d.window);
  }
  const auto controller = [&] {
    std::string c =
        detail::string(detail::required(t, "controller", "the id of a place or lqr design"), "controller");
    if (!state_feedback.count(c)) {
      throw ParseError(fmt::format("controller '{}' is not an earlier place or lqr design", c));
    }
    return c;
  };
  switch (kind) {
    case DesignKind::kPid:
      d.parameters = parse_pid(t);
      break;
    case DesignKind::kPlace:
      d.parameters =
          PlaceSpec{detail::complex_vector(detail::required(t, "poles", "the closed-loop poles"), "poles")};
      state_feedback.insert(d.id);
      break;
    case DesignKind::kLqr:
      d.parameters = parse_lqr(t);
      state_feedback.insert(d.id);
      break;
    case DesignKind::kCompensator: {
      CompensatorSpec c{controller()};
      c.observer_factor = detail::number(
          detail::required(t, "observer_factor", "observer poles / controller poles"), "observer_factor");
      check::positive("observer_factor", c.observer_factor);
      if (const toml::node* f = t.get("printed_poles_variant")) {
        if (!f->is_boolean()) throw ParseError("printed_poles_variant must be true or false");
        c.printed_poles_variant = f->value<bool>().value();
      }
      d.parameters = std::move(c);
      break;
    }
    case DesignKind::kLqg: {
      LqgSpec l{controller()};
      l.Qn = detail::matrix(detail::required(t, "Qn", "process noise intensity"), "Qn");
      check::symmetric_definite("Qn", l.Qn, false);
      l.Rn = detail::matrix(detail::required(t, "Rn", "measurement noise intensity"), "Rn");
      check::symmetric_definite("Rn", l.Rn, true);
      l.x0 = detail::vector(detail::required(t, "x0", "initial state"), "x0");
      l.e0 = detail::vector(detail::required(t, "e0", "initial estimation error"), "e0");
      d.parameters = std::move(l);
      break;
    }
    case DesignKind::kGain:
      break;  // kind_of does not return it
  }
  if (t.get("printed")) {
    const toml::table& pr =
        detail::table(t, "printed", "[design.printed]: values as the thesis printed them");
    keys::require_known("printed", pr, printed_keys_for(kind));
    for (const auto& [k, v] : pr) {
      const std::string key(k.str());
      d.printed[key] = detail::printed(v, "printed." + key);
    }
  }
  if (t.get("inferred")) {
    // The inputs a study took without the thesis stating them: input keys of this kind only.
    const toml::table& inf = detail::table(t, "inferred", "{ KEY = \"why this value\" } for unstated inputs");
    std::vector<std::string> inputs;
    for (const auto& k : keys_for(kind))
      if (k != "id" && k != "kind" && k != "thesis" && k != "printed" && k != "inferred") inputs.push_back(k);
    keys::require_known("inferred", inf, inputs);
    for (const auto& [k, v] : inf) {
      const std::string key(k.str());
      const std::string why = detail::string(v, "inferred." + key);
      if (why.empty()) throw ParseError(fmt::format("inferred.{} must say why (a non-empty string)", key));
      if (!t.get(key)) throw ParseError(fmt::format("inferred.{}: the design does not give {}", key, key));
      d.inferred[key] = why;
    }
  }
}

}  // namespace

std::vector<DesignSpec> parse_designs(const std::string& text, const std::string& origin) {
  const toml::table root = detail::parse_toml(text, origin);
  std::vector<DesignSpec> out;
  const toml::node* node = root.get("design");
  if (node == nullptr) return out;
  const toml::array* arr = node->as_array();
  if (arr == nullptr || !arr->is_array_of_tables())
    throw ParseError(fmt::format("{}: design must be an array of tables ([[design]])", origin));
  std::set<std::string> ids, state_feedback;
  for (size_t i = 0; i < arr->size(); ++i) {
    const toml::table& t = *(*arr)[i].as_table();
    DesignSpec d;
    detail::in_file(fmt::format("{}: design {}", origin, i + 1), [&] {
      d.id = detail::string(detail::required(t, "id", "a string naming the design"), "id");
      if (d.id.empty()) throw ParseError("id must be a non-empty string");
    });
    detail::in_file(fmt::format("{}: design '{}'", origin, d.id), [&] {
      if (!ids.insert(d.id).second) throw ParseError("duplicate id (an earlier design has it)");
      parse_design(t, d, state_feedback);
    });
    out.push_back(std::move(d));
  }
  return out;
}

namespace {

void add_response(DesignResult& r, const std::string& name, const Vector& t, const Vector& y) {
  r.responses.push_back(response_result(name, t, y));
}

// "Q is 2x2: one row and column per state, so it must be 3x3" (`what` says why that size).
void require_size(const char* key, const Matrix& M, Eigen::Index rows, Eigen::Index cols, const char* what) {
  if (M.rows() != rows || M.cols() != cols) {
    throw DimensionError(
        fmt::format("{} is {}x{}: {}, so it must be {}x{}", key, M.rows(), M.cols(), what, rows, cols));
  }
}

void require_length(const char* key, Eigen::Index size, Eigen::Index n, const char* what) {
  if (size != n)
    throw DimensionError(fmt::format("{} has {} entries: {}, so it needs {}", key, size, what, n));
}

// Impulse responses of every state of x' = (A - BK) x + B u, y = x.
void state_feedback_responses(DesignResult& r, const ModelAnalysis& model, double dt) {
  const Eigen::Index n = model.sys.nx();
  const lti::StateSpace cl = design::state_feedback_loop(model.sys, r.K);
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
  if (metric == "final") return resp.y(resp.y.size() - 1);  // "Stability at:" of Tables 4.2-5.3
  Eigen::Index k = 0;
  resp.y.cwiseAbs().maxCoeff(&k);
  if (metric == "peak") return resp.y(k);
  if (metric == "peak_abs") return std::abs(resp.y(k));
  if (metric == "rise_time") {
    // §3.1.2.2's rise time of an impulse response: 10-90 % of the way from y(0) to its peak.
    if (k == 0) return std::nan("");
    return sim::step_metrics(resp.t.head(k + 1), resp.y.head(k + 1), resp.y(k))
        .rise_time.value_or(std::nan(""));
  }
  throw InvalidArgument(fmt::format("unknown response metric '{}'", metric));
}

// Printed roots (Tables 4.12, 4.14: observer poles) as complex numbers, rows [re] or [re, im].
CVector printed_roots(const PrintedMatrix& printed) {
  CVector v(static_cast<Eigen::Index>(printed.size()));
  for (size_t i = 0; i < printed.size(); ++i)
    v(static_cast<Eigen::Index>(i)) =
        Complex(printed[i][0].value, printed[i].size() == 2 ? printed[i][1].value : 0.0);
  return v;
}

void compare_printed(DesignResult& r) {
  const auto* typed = std::get_if<CompensatorDesign>(&r.design);
  const PrintedPolesObserver* variant =
      typed != nullptr && typed->printed_poles ? &*typed->printed_poles : nullptr;
  for (const auto& [key, printed] : r.spec.printed) {
    std::vector<Comparison> rows;
    if (key == "K") {
      rows = compare("K", printed, r.K);
    } else if (key == "L") {
      // The thesis's L was computed at its printed observer poles: set beside that computation when
      // the study asks for it (the design's own L, at N x the computed poles, is in the finding).
      rows = compare("L", printed, variant != nullptr ? variant->observer.L : r.L);
      if (variant != nullptr)
        for (Comparison& c : rows) c.quantity += " at the printed poles";
    } else if (key == "closed_loop_poles") {
      rows = compare_roots("closed-loop pole", printed, r.closed_loop_poles);
    } else if (key == "controller_poles") {
      rows = compare_roots("controller pole", printed, r.controller_poles);
    } else if (key == "observer_poles") {
      rows = compare_roots("observer pole", printed, r.observer_poles);
    } else if (key == "crossover" && r.margins && r.margins->phase_margin) {
      rows.push_back(compare("crossover (rad/s)", printed[0][0], r.margins->phase_margin->frequency));
    } else if (key == "phase_margin_deg" && r.margins && r.margins->phase_margin) {
      rows.push_back(compare("phase margin (deg)", printed[0][0], r.margins->phase_margin->phase_deg));
    } else {
      const auto dot = key.rfind('.');
      if (dot == std::string::npos)
        throw InvalidArgument(fmt::format("printed.{}: unknown printed value", key));
      const std::string response = key.substr(0, dot);
      std::string metric = key.substr(dot + 1);
      const bool degrees = metric.size() > 4 && metric.ends_with("_deg");
      if (degrees) metric.resize(metric.size() - 4);
      const ResponseResult* resp = find_response(r, response);
      if (resp == nullptr) {
        throw InvalidArgument(fmt::format("printed.{}: refers to no computed response", key));
      }
      const double v = metric_value(*resp, metric) * (degrees ? 180.0 / M_PI : 1.0);
      if (metric == "final") {
        // "Stability at: 0", "Error goes to 0: yes": the window ends within the 2 % settling band
        // about the printed value (the rounding of a printed "0" would accept anything below 0.5).
        const double band = sim::kSettlingBand * (resp->y.array() - printed[0][0].value).abs().maxCoeff() *
                            (degrees ? 180.0 / M_PI : 1.0);
        Comparison c = compare(fmt::format("{} final value (2 % band)", response), printed[0][0], v);
        c.within_rounding = std::abs(c.deviation) <= band;
        c.truncated = false;
        rows.push_back(c);
      } else {
        rows.push_back(
            compare(fmt::format("{} {}{}", response, metric, degrees ? " (deg)" : ""), printed[0][0], v));
      }
    }
    r.comparisons.insert(r.comparisons.end(), rows.begin(), rows.end());
  }
}

}  // namespace

ResponseResult response_result(const std::string& name, const Vector& t, const Vector& y) {
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    if (!std::isfinite(y(k))) {
      throw InvalidArgument(fmt::format(
          "the response {} diverges: it overflows at t = {:.6g} s (sample {} of {}{})", name, t(k), k + 1,
          y.size(), k > 0 ? fmt::format("; the last finite value is {:.3g}", y(k - 1)) : std::string()));
    }
  }
  return ResponseResult{name, t, y, sim::response_metrics(t, y, 0.0)};
}

design::ZieglerNicholsResult ziegler_nichols_on(const ModelAnalysis& model, std::string& error) {
  error.clear();
  try {
    return design::ziegler_nichols(model.tf);
  } catch (const TimebaseError&) {
    throw;  // the model is continuous and SISO: these would be the program's errors, not the model's
  } catch (const DimensionError&) {
    throw;
  } catch (const InvalidArgument& e) {  // the model's: a zero numerator
    error = e.what();
    design::ZieglerNicholsResult r;
    r.reason = "not computed: " + error;
    return r;
  }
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
  switch (spec.kind()) {
    case DesignKind::kPid: {
      const PidSpec& ps = spec.get<PidSpec>();
      const design::ClosedLoop cl = design::pid_closed_loop(model.tf, ps.pid);  // feedback(G, C), §3.1
      r.design = PidDesign{ps.pid, cl};
      r.closed_loop_poles = cl.poles;
      r.stability = cl.stability;
      r.margins = analysis::margin(cl.loop);
      if (ps.pidtune) {
        const auto tuned = design::pidtune(model.tf, ps.pidtune->first, ps.pidtune->second);
        r.pidtune_gains = tuned.pid;
        r.pidtune_margins = tuned.margins;
      }
      const sim::Response resp = sim::impulse(cl.closed_loop, spec.window, dt);
      add_response(r, "impulse.theta", resp.t, resp.output(0));
      break;
    }
    case DesignKind::kPlace: {
      const CVector& poles = spec.get<PlaceSpec>().poles;
      require_length("poles", poles.size(), n, "one per state of the model");
      const design::PlaceResult p = design::place(A, B, poles);  // §4.4
      r.design = PlaceDesign{p};
      r.K = p.K;
      r.design_error = p.max_relative_error;
      state_feedback_responses(r, model, dt);
      break;
    }
    case DesignKind::kLqr: {
      // Explicit Q and R win over Bryson's rule (§4.5), which fills in what is not given.
      const LqrSpec& ls = spec.get<LqrSpec>();
      r.Q = ls.Q;
      r.R = ls.R;
      if (ls.bryson_x_max.size() > 0)
        require_length("bryson.x_max", ls.bryson_x_max.size(), n, "one per state");
      if (ls.bryson_u_max.size() > 0)
        require_length("bryson.u_max", ls.bryson_u_max.size(), B.cols(), "one per input");
      if (r.Q.size() > 0) require_size("Q", r.Q, n, n, "one row and column per state");
      if (r.R.size() > 0) require_size("R", r.R, B.cols(), B.cols(), "one row and column per input");
      if (ls.bryson_x_max.size() > 0) {
        // Without u_max (R given by hand) the rule gives Q alone.
        const design::BrysonWeights w = design::bryson(
            ls.bryson_x_max, ls.bryson_u_max.size() > 0 ? ls.bryson_u_max : Vector(Vector::Ones(B.cols())));
        if (r.Q.size() == 0) r.Q = w.Q;
        if (r.R.size() == 0) r.R = w.R;
      }
      const design::LqrResult l = design::lqr(A, B, r.Q, r.R);  // eqs. (4.18)-(4.19)
      r.design = LqrDesign{r.Q, r.R, l};
      r.K = l.K;
      r.design_error = l.residual;
      state_feedback_responses(r, model, dt);
      break;
    }
    case DesignKind::kCompensator: {
      const CompensatorSpec& cs = spec.get<CompensatorSpec>();
      const DesignResult& ctrl = earlier.at(cs.controller);
      r.K = ctrl.K;
      r.controller_poles = ctrl.controller_poles;
      const CVector faster = design::faster_poles(ctrl.controller_poles, cs.observer_factor);  // §4.7
      r.observer_poles = faster;
      const design::ObserverResult obs = design::observer_gain(A, C, r.observer_poles);  // §4.6
      CompensatorDesign typed{r.K, obs};
      if (cs.printed_poles_variant && spec.printed.count("observer_poles")) {
        // Tables 4.12, 4.14: the thesis placed its observer at N x its printed, rounded controller
        // poles; that computation, and its closed loop's impulse θ, beside the design.
        const CVector printed = printed_roots(spec.printed.at("observer_poles"));
        require_length("printed.observer_poles", printed.size(), n, "one per state");
        PrintedPolesObserver v{printed, design::observer_gain(A, C, printed), {}};
        const lti::StateSpace loop = design::compensator_closed_loop(sys, r.K, v.observer.L).system;
        const sim::Response vr = sim::impulse(loop, spec.window, dt);
        v.theta = response_result("impulse.theta", vr.t, vr.output(0));
        typed.printed_poles = std::move(v);
      }
      r.design = std::move(typed);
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
      const LqgSpec& gs = spec.get<LqgSpec>();
      const DesignResult& ctrl = earlier.at(gs.controller);
      r.K = ctrl.K;
      r.controller_poles = ctrl.controller_poles;
      require_length("x0", gs.x0.size(), n, "one per state");
      require_length("e0", gs.e0.size(), n, "one per state");
      require_size("Qn", gs.Qn, n, n, "noise on every state");
      require_size("Rn", gs.Rn, C.rows(), C.rows(), "one row and column per output");
      const design::LqeResult k = design::lqe(A, Matrix::Identity(n, n), C, gs.Qn, gs.Rn);  // Table 5.1
      r.design = LqgDesign{r.K, k};
      r.L = k.L;
      r.observer_poles = k.estimator_poles;
      r.design_error = k.residual;
      const lti::StateSpace cl = design::lqg_closed_loop(sys, r.K, r.L);  // eq. (5.16)
      r.closed_loop_poles = analysis::pole(cl);
      r.stability = analysis::classify(r.closed_loop_poles, cl.timebase());
      Vector z0(2 * n);
      z0 << gs.x0, gs.e0;  // eq. (5.19)
      const sim::Response resp = sim::initial(cl, z0, spec.window, dt);
      const char* names[] = {"initial.theta",   "initial.theta_dot",   "initial.omega",
                             "initial.e_theta", "initial.e_theta_dot", "initial.e_omega"};
      for (Eigen::Index i = 0; i < std::min<Eigen::Index>(2 * n, 6); ++i)
        add_response(r, names[i], resp.t, resp.output(i));
      break;
    }
    case DesignKind::kGain: {
      const Matrix& K = spec.get<GainSpec>().K;
      require_size("K", K, B.cols(), n, "one row per input, one column per state");
      r.design = GivenGain{K};
      r.K = K;
      state_feedback_responses(r, model, dt);
      break;
    }
  }
  compare_printed(r);
  return r;
}

lti::StateSpace continuous_loop(const DesignResult& d, const ModelAnalysis& model) {
  struct Loop {
    const ModelAnalysis& model;
    lti::StateSpace operator()(const std::monostate&) const {
      throw InvalidArgument("continuous_loop: the result has no typed design");
    }
    lti::StateSpace operator()(const PidDesign& p) const { return lti::ss(p.loop.closed_loop); }
    lti::StateSpace operator()(const PlaceDesign& p) const {
      return design::state_feedback_loop(model.sys, p.place.K);
    }
    lti::StateSpace operator()(const LqrDesign& l) const {
      return design::state_feedback_loop(model.sys, l.lqr.K);
    }
    lti::StateSpace operator()(const CompensatorDesign& c) const {
      return design::compensator_closed_loop(model.sys, c.K, c.observer.L).system;
    }
    lti::StateSpace operator()(const LqgDesign& g) const {
      return design::lqg_closed_loop(model.sys, g.K, g.filter.L);
    }
    lti::StateSpace operator()(const GivenGain& g) const {
      return design::state_feedback_loop(model.sys, g.K);
    }
  };
  return std::visit(Loop{model}, d.design);
}

}  // namespace motobalance::study
