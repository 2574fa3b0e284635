// The designs of chapters 3-5: parsing the study's [[design]] entries and running them.
#include "motobalance/study/designs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/keys.hpp"
#include "motobalance/sim/metrics.hpp"
#include "toml_util.hpp"

namespace motobalance::study {

namespace {

// The keys every [[design]] may hold, besides its kind's input keys.
const std::vector<std::string>& common_keys() {
  static const std::vector<std::string> k{"id", "kind", "thesis", "window", "printed", "inferred"};
  return k;
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> m{"min",       "max",           "peak",  "peak_abs",
                                          "peak_time", "settling_time", "final", "rise_time"};
  return m;
}

std::string text(const toml::table& t, const char* key) {
  const toml::node* n = t.get(key);
  return n == nullptr ? std::string() : detail::string(*n, key);
}

// The [design.printed] values, their keys checked by check_design_keys.
std::map<std::string, PrintedMatrix> parse_printed(const toml::table& t) {
  std::map<std::string, PrintedMatrix> out;
  if (!t.get("printed")) return out;
  const toml::table& pr = *t.get("printed")->as_table();
  for (const auto& [k, v] : pr) {
    const std::string key(k.str());
    out[key] = detail::printed(v, "printed." + key);
  }
  return out;
}

// The inputs a study took without the thesis stating them: input keys of this kind only.
std::map<std::string, std::string> parse_inferred(const toml::table& t,
                                                  const std::vector<std::string>& inputs) {
  std::map<std::string, std::string> out;
  if (!t.get("inferred")) return out;
  std::vector<std::string> allowed{"window"};
  allowed.insert(allowed.end(), inputs.begin(), inputs.end());
  const toml::table& inf = detail::table(t, "inferred", "{ KEY = \"why this value\" } for unstated inputs");
  keys::require_known("inferred", inf, allowed);
  for (const auto& [k, v] : inf) {
    const std::string key(k.str());
    const std::string why = detail::string(v, "inferred." + key);
    if (why.empty()) throw ParseError(fmt::format("inferred.{} must say why (a non-empty string)", key));
    if (!t.get(key)) throw ParseError(fmt::format("inferred.{}: the design does not give {}", key, key));
    out[key] = why;
  }
  return out;
}

// One [[design]] (its id already read), keys as written in the file.
void parse_design(const toml::table& t, DesignSpec& d, std::set<std::string>& state_feedback) {
  const std::string kinds = StudyKinds::study_names(" or ");
  const std::string word = detail::string(detail::required(t, "kind", kinds), "kind");
  std::optional<DesignParameters> p = StudyKinds::parse(word, d.id, t, state_feedback);
  if (!p) throw ParseError(fmt::format("kind '{}' is not one of {}", word, StudyKinds::study_names()));
  d.parameters = std::move(*p);
  d.thesis = text(t, "thesis");
  if (const toml::node* w = t.get("window")) {
    d.window = detail::number(*w, "window");
    check::positive("window", d.window);
  }
  d.printed = parse_printed(t);
  d.inferred = parse_inferred(t, StudyKinds::input_keys(d.parameters));
}

}  // namespace

void check_design_keys(const toml::table& t, const std::vector<std::string>& kind_keys,
                       const std::vector<std::string>& printed_keys,
                       const std::vector<std::string>& responses) {
  std::vector<std::string> keys = common_keys();
  keys.insert(keys.end(), kind_keys.begin(), kind_keys.end());
  keys::require_known("", t, keys);
  if (!t.get("printed")) return;
  std::vector<std::string> printed{"closed_loop_poles"};
  printed.insert(printed.end(), printed_keys.begin(), printed_keys.end());
  for (const auto& r : responses) {
    for (const auto& m : metric_names()) {
      printed.push_back(fmt::format("{}.{}", r, m));
      printed.push_back(fmt::format("{}.{}_deg", r, m));
    }
  }
  const toml::table& pr = detail::table(t, "printed", "[design.printed]: values as the thesis printed them");
  keys::require_known("printed", pr, printed);
}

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

void compare_printed(DesignResult& r) {
  const DesignSummary s = r.summary();
  const auto* typed = r.get_if<CompensatorDesign>();
  const PrintedPolesObserver* variant =
      typed != nullptr && typed->printed_poles ? &*typed->printed_poles : nullptr;
  for (const auto& [key, printed] : r.spec.printed) {
    std::vector<Comparison> rows;
    if (key == "K") {
      rows = compare("K", printed, s.K);
    } else if (key == "L") {
      // The thesis's L was computed at its printed observer poles: set beside that computation when
      // the study asks for it (the design's own L, at N x the computed poles, is in the finding).
      rows = compare("L", printed, variant != nullptr ? variant->observer.L : s.L);
      if (variant != nullptr)
        for (Comparison& c : rows) c.quantity += " at the printed poles";
    } else if (key == "closed_loop_poles") {
      rows = compare_roots("closed-loop pole", printed, s.closed_loop_poles);
    } else if (key == "controller_poles") {
      rows = compare_roots("controller pole", printed, s.controller_poles);
    } else if (key == "observer_poles") {
      rows = compare_roots("observer pole", printed, s.observer_poles);
    } else if (key == "crossover" && s.margins && s.margins->phase_margin) {
      rows.push_back(compare("crossover (rad/s)", printed[0][0], s.margins->phase_margin->frequency));
    } else if (key == "phase_margin_deg" && s.margins && s.margins->phase_margin) {
      rows.push_back(compare("phase margin (deg)", printed[0][0], s.margins->phase_margin->phase_deg));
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
  std::map<std::string, DesignSummary> summaries;
  const RunContext context{model, spec.window, dt, spec.printed,
                           [&](const std::string& id) -> const DesignSummary& {
                             const auto it = summaries.find(id);
                             if (it != summaries.end()) return it->second;
                             return summaries.emplace(id, earlier.at(id).summary()).first->second;
                           }};
  auto [design, responses] = StudyKinds::run_kind(spec.parameters, context);
  DesignResult r{spec, std::move(design), std::move(responses), {}};
  compare_printed(r);
  return r;
}

DesignResult given_gain(const Matrix& K, const ModelAnalysis& model, double window, double dt) {
  DesignSpec spec;
  spec.id = "given";
  spec.window = window;
  spec.parameters = GainSpec{K};
  return run_design(spec, model, {}, dt);
}

lti::StateSpace continuous_loop(const DesignResult& d, const ModelAnalysis& model) {
  return StudyKinds::loop_of(d.design, model);
}

}  // namespace motobalance::study
