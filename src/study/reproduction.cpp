// The study runner: chapter 2, Ziegler-Nichols and every design of the study, in order.
#include "motobalance/study/reproduction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/keys.hpp"
#include "motobalance/core/parallel.hpp"
#include "motobalance/sim/response.hpp"
#include "toml_util.hpp"

namespace motobalance::data {
std::string_view thesis_study_toml();
}

namespace motobalance::study {

std::string_view builtin_thesis_study() { return data::thesis_study_toml(); }

namespace {

// The [printed."<id>"] tables a study may give and their keys: what reproduce_chapter2 (Table 2.1,
// eqs. (2.14)-(2.20), appendix .2, (4.2), (4.4)) and the Ziegler-Nichols comparison (zn) use.
const std::vector<std::pair<std::string, std::vector<std::string>>>& printed_tables() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> t = [] {
    std::vector<std::string> params;
    for (const auto& info : plant::parameter_table()) params.emplace_back(info.key);
    return std::vector<std::pair<std::string, std::vector<std::string>>>{
        {"table_2_1", params},
        {"eq_2_14", {"A", "B"}},
        {"appendix_2", {"A", "B"}},
        {"eq_2_16", {"num", "den"}},
        {"eq_2_17", {"gain", "zeros", "poles"}},
        {"eq_2_20", {"F"}},
        {"eq_4_2", {"ctrb"}},
        {"eq_4_4", {"obsv"}},
        {"zn", {"Ku", "Pu", "pid_Kp", "pid_Ki", "pid_Kd", "pd_Kp", "pd_Kd"}}};
  }();
  return t;
}

// A study holds [study], [printed."<id>"] tables and [[design]] entries, with known keys only.
void check_study_keys(const toml::table& root, const std::string& origin) {
  keys::require_known(origin, root, {"study", "printed", "design"});
  if (const toml::node* s = root.get("study")) {
    if (!s->is_table()) throw ParseError(origin + ": study must be a table ([study])");
    keys::require_known(origin + ": [study]", *s->as_table(), {"name", "grid", "ts"});
  }
  if (const toml::node* p = root.get("printed")) {
    if (!p->is_table()) throw ParseError(origin + ": printed must be a table ([printed.\"<id>\"])");
    std::vector<std::string> ids;
    for (const auto& [id, keys] : printed_tables()) ids.push_back(id);
    keys::require_known(origin + ": [printed]", *p->as_table(), ids);
    for (const auto& [id, keys] : printed_tables()) {
      if (const toml::table* t = (*p->as_table())[id].as_table())
        keys::require_known(fmt::format("{}: [printed.{}]", origin, id), *t, keys);
    }
  }
}

}  // namespace

namespace {

// The [study] table and the [[design]] entries, checked; the model of the robot.
struct StudyInput {
  std::string name;
  double grid = 0.01;
  double ts = 0.01;
  PrintedValues printed;
  std::vector<DesignSpec> specs;
};

// [study] name, grid and ts (options.ts overrides ts).
void read_study_table(const toml::table& root, const std::string& origin, const ReproduceOptions& options,
                      StudyInput& in) {
  const std::string where = origin + ": [study]";
  if (const toml::table* study = root["study"].as_table()) {
    detail::in_file(where, [&] {
      if (const toml::node* n = study->get("name")) in.name = detail::string(*n, "name");
      if (const toml::node* g = study->get("grid")) {
        in.grid = detail::number(*g, "grid");
        check::positive("grid", in.grid);
      }
    });
  }
  if (const toml::node* t = root["study"]["ts"].node()) {
    detail::in_file(where, [&] {
      in.ts = detail::number(*t, "ts");
      check_sampling_period("ts", in.ts);
    });
  }
  if (options.ts) {
    check_sampling_period("--ts", *options.ts);
    in.ts = *options.ts;
  }
}

StudyInput read_study(std::string_view study_text, const std::string& origin,
                      const ReproduceOptions& options) {
  const std::string text(study_text);
  const toml::table root = detail::parse_toml(text, origin);
  check_study_keys(root, origin);
  StudyInput in;
  in.name = origin;
  read_study_table(root, origin, options, in);
  in.printed = PrintedValues::parse(text, origin);
  in.specs = parse_designs(text, origin);
  for (const DesignSpec& spec : in.specs) {
    if (spec.window < in.grid) {
      throw ParseError(
          fmt::format("{}: design '{}': window is {} s: it must be at least the grid step, [study] "
                      "grid = {} s",
                      origin, spec.id, spec.window, in.grid));
    }
    if (spec.window / in.grid + 1 > sim::kMaxGridPoints) {
      throw ParseError(fmt::format(
          "{}: design '{}': window is {} s with [study] grid = {} s: {:.4g} grid points, more than the "
          "{:g} a response may have; use a larger grid or a shorter window",
          origin, spec.id, spec.window, in.grid, spec.window / in.grid + 1, sim::kMaxGridPoints));
    }
  }
  return in;
}

// Every design in study order; a compensator or LQG sees the designs before it.
std::vector<DesignResult> run_specs(const std::vector<DesignSpec>& specs, const ModelAnalysis& model,
                                    double grid, const std::string& origin) {
  std::vector<DesignResult> out;
  std::map<std::string, DesignResult> done;
  for (const DesignSpec& spec : specs) {
    DesignResult d = in_context(fmt::format("{}: design '{}'", origin, spec.id),
                                [&] { return run_design(spec, model, done, grid); });
    done.emplace(spec.id, d);
    out.push_back(std::move(d));
  }
  return out;
}

// Ts_max is searched over [1e-6, 0.1] s, and beyond the study's Ts when that is larger.
sim::TsMaxOptions ts_max_options_for(double ts) {
  sim::TsMaxOptions o;
  o.ts_hi = std::max(o.ts_hi, 2.0 * ts);
  return o;
}

}  // namespace

StudyDesigns run_designs(const plant::RobotSource& robot, std::string_view study_text,
                         const std::string& origin, const ReproduceOptions& options) {
  const StudyInput in = read_study(study_text, origin, options);
  StudyDesigns s{origin, in.grid, in.ts, ts_max_options_for(in.ts),
                 analyze_model(robot, options.curves ? RootLocusPolicy::kCompute : RootLocusPolicy::kSkip)};
  s.designs = run_specs(in.specs, s.model, s.grid, origin);
  return s;
}

namespace {

// The digital result of designs[i] at ts and, first, of the controller design it takes K from.
DigitalResult digital_of(const StudyDesigns& s, std::size_t i) {
  const DesignResult& d = s.designs[i];
  std::map<std::string, DigitalResult> earlier;
  const std::string controller = d.spec.controller();
  for (std::size_t k = 0; k < i && !controller.empty(); ++k)
    if (s.designs[k].spec.id == controller) earlier.emplace(controller, digital_of(s, k));
  return in_context(fmt::format("{}: design '{}': at Ts = {} s", s.study_origin, d.spec.id, s.ts),
                    [&] { return digital_implementation(d, s.model, earlier, s.ts, s.ts_max_options); });
}

}  // namespace

DigitalResult design_digital(const StudyDesigns& s, const std::string& id) {
  std::string ids;
  for (std::size_t i = 0; i < s.designs.size(); ++i) {
    if (s.designs[i].spec.id == id) return digital_of(s, i);
    ids += (ids.empty() ? "" : ", ") + s.designs[i].spec.id;
  }
  throw InvalidArgument(
      fmt::format("--design: '{}' is not a design of {} (one of: {})", id, s.study_origin, ids));
}

Reproduction reproduce(const plant::RobotSource& robot, std::string_view study_text,
                       const std::string& origin, const ReproduceOptions& options) {
  const StudyInput in = read_study(study_text, origin, options);
  const std::string& name = in.name;
  const double grid = in.grid, ts = in.ts;
  const PrintedValues& printed = in.printed;
  // The root locus is Figure 2.5's alone: computed with the figures' curves.
  ModelAnalysis model =
      analyze_model(robot, options.curves ? RootLocusPolicy::kCompute : RootLocusPolicy::kSkip);
  Chapter2 ch2 = reproduce_chapter2(model, printed);
  Reproduction r{.study_name = name,
                 .study_origin = origin,
                 .grid = grid,
                 .printed = printed,
                 .model = model,
                 .chapter2 = std::move(ch2),
                 .ziegler_nichols = {}};
  r.ziegler_nichols = ziegler_nichols_on(r.model, r.ziegler_nichols_error);
  // §3.1.2 and Table 3.2: the thesis's Ku is the gain at the s = 0 crossing and its Pu the period
  // of the lightly damped pair there, so those are what the printed values are set beside.
  const auto& zn = r.ziegler_nichols;
  if (zn.Ku && zn.boundary_oscillation_period) {
    const double Ku = *zn.Ku, Pu = *zn.boundary_oscillation_period;
    const auto pid = design::ziegler_nichols_gains(design::ZieglerNicholsRule::kPID, Ku, Pu);
    const auto pd = design::ziegler_nichols_gains(design::ZieglerNicholsRule::kPD, Ku, Pu);
    // Each printed value that the study gives (none: no comparison rows).
    const std::pair<const char*, std::pair<const char*, double>> rows[] = {
        {"zn.Ku", {"Ku", Ku}},
        {"zn.Pu", {"Pu (s)", Pu}},
        {"zn.pid_Kp", {"PID Kp = 0.6 Ku", pid.Kp}},
        {"zn.pid_Ki", {"PID Ki = 2 Kp / Pu", pid.Ki}},
        {"zn.pid_Kd", {"PID Kd = Kp Pu / 8", pid.Kd}},
        {"zn.pd_Kp", {"PD Kp = 0.8 Ku", pd.Kp}},
        {"zn.pd_Kd", {"PD Kd = Kp Pu / 8", pd.Kd}}};
    for (const auto& [key, row] : rows) {
      if (printed.contains(key))
        r.zn_comparisons.push_back(compare(row.first, printed.at(key)[0][0], row.second));
    }
  }
  r.designs = run_specs(in.specs, r.model, r.grid, origin);
  r.findings = design_findings(r);
  r.ts = ts;
  r.ts_max_options = ts_max_options_for(ts);
  // The Ts_max searches (two per design, most of the digital chapter's work) depend on the design
  // alone: they run on the worker threads while this one computes the rest in design order.
  const std::size_t n = r.designs.size();
  std::vector<SampledResult> searched(2 * n);
  constexpr sim::ComputationDelay kDelays[] = {sim::ComputationDelay::kNone,
                                               sim::ComputationDelay::kOneSample};
  const ZohModels zoh(r.model.sys);
  ParallelJobs searches(2 * n, thread_count(options.threads), [&](std::size_t k) {
    const DesignResult& d = r.designs[k / 2];
    in_context(fmt::format("{}: design '{}': Ts_max", origin, d.spec.id), [&] {
      search_design_ts_max(searched[k], d, r.model, kDelays[k % 2], r.ts_max_options, &zoh);
    });
  });
  std::map<std::string, DigitalResult> digital;
  for (const DesignResult& d : r.designs) {
    DigitalResult g = in_context(fmt::format("{}: design '{}': at Ts = {} s", origin, d.spec.id, ts), [&] {
      return digital_implementation(d, r.model, digital, ts, r.ts_max_options, TsMaxSearch::kLater);
    });
    digital.emplace(d.spec.id, g);
    r.digital.push_back(std::move(g));
  }
  searches.wait();
  for (std::size_t i = 0; i < n; ++i) {
    for (const std::size_t k : {2 * i, 2 * i + 1}) {
      SampledResult& to = k % 2 == 0 ? r.digital[i].discrete : r.digital[i].discrete_delay1;
      to.Ts_max = searched[k].Ts_max;
      to.Ts_max_searched = searched[k].Ts_max_searched;
      to.ts_lo = searched[k].ts_lo;
      to.ts_hi = searched[k].ts_hi;
    }
  }
  r.digital_findings = digital_findings(r);
  if (options.curves) r.rho_curves = spectral_radius_curves(r);
  return r;
}

}  // namespace motobalance::study
