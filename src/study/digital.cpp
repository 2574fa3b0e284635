// The digital implementation of every design at Ts: sampled-data loops, Ts_max, redesigns, §3.2.
#include "motobalance/study/digital.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "kinds/kind_util.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/core/enum_names.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/redesign.hpp"
#include "motobalance/lti/c2d.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/sim/metrics.hpp"
#include "motobalance/sim/response_summary.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::study {

namespace {

// A loop that cannot be built at this Ts (NoSolution: e.g. the Tustin image of a compensator pole
// at s = 2 / Ts is z = infinity) is recorded as not realizable, not as a failure of the study.
SampledResult evaluate(const std::function<sim::SampledLoop()>& build, double Ts, const std::string& method,
                       std::optional<sim::SampledLoop>* keep = nullptr) {
  try {
    sim::SampledLoop loop = build();
    SampledResult r = kinds::to_result(loop, Ts, method);
    if (keep != nullptr) *keep = std::move(loop);
    return r;
  } catch (const NoSolution& e) {
    SampledResult r;
    r.Ts = Ts;
    r.method = method;
    r.realizable = false;
    r.note = e.what();
    r.spectral_radius = std::nan("");
    return r;
  }
}

// Unrealizable sampling periods count as not stable (spectral radius +inf).
void search_ts_max(SampledResult& r, const std::function<sim::SampledLoop(double)>& loop,
                   const sim::TsMaxOptions& o) {
  const std::function<double(double)> radius = [&](double T) {
    try {
      return loop(T).spectral_radius;
    } catch (const NoSolution&) {
      return std::numeric_limits<double>::infinity();
    }
  };
  r.Ts_max = sim::ts_max(radius, o).ts_max;
  r.Ts_max_searched = true;
  r.ts_lo = o.ts_lo;
  r.ts_hi = o.ts_hi;
}

double fastest(const DesignSummary& d) {
  double m = 0;
  for (Eigen::Index i = 0; i < d.closed_loop_poles.size(); ++i)
    m = std::max(m, std::abs(d.closed_loop_poles(i)));
  for (Eigen::Index i = 0; i < d.observer_poles.size(); ++i) m = std::max(m, std::abs(d.observer_poles(i)));
  return m;
}

// The sampled loop's responses of a design's continuous gains (SampledResult::responses).
std::vector<ResponseResult> continuous_gain_responses(const DesignResult& d, const sim::SampledLoop& loop,
                                                      const ModelAnalysis& model, double Ts) {
  switch (StudyKinds::responses_of(d.spec.parameters)) {
    case SampledResponses::kOutput:
      return kinds::impulse_responses(loop, model, d.spec.window, Ts, true);
    case SampledResponses::kStates:
      return kinds::impulse_responses(loop, model, d.spec.window, Ts, false);
    case SampledResponses::kNone:
      break;
  }
  return {};
}

}  // namespace

std::string sampled_method(const DesignSpec& spec) { return StudyKinds::method_of(spec.parameters); }

RedesignOutcome redesign_at(const DesignResult& d, const ModelAnalysis& model,
                            const std::map<std::string, DigitalResult>& earlier, double Ts) {
  const RedesignContext context{
      model, Ts, d.spec.window, [&](const std::string& id, std::string& why) -> const RedesignResult* {
        const auto it = earlier.find(id);
        if (it == earlier.end()) {
          why = fmt::format("the controller {} has no digital result to take K from", id);
          return nullptr;
        }
        if (!it->second.redesign) {
          why = fmt::format("the controller {} has no discrete redesign ({})", id, it->second.redesign_note);
          return nullptr;
        }
        return &*it->second.redesign;
      }};
  try {
    return StudyKinds::redesign_of(d.spec.parameters, d.design, context);
  } catch (const NoSolution& e) {  // the redesign itself fails at this Ts (e.g. the ZOH model's placement)
    return std::string(e.what());
  }
}

void check_sampling_period(const std::string& what, double Ts) {
  if (!(Ts >= kMinSamplingPeriod && Ts <= kMaxSamplingPeriod)) {
    throw InvalidArgument(fmt::format("{} is {} s: it must lie in [{}, {}] s", what, Ts, kMinSamplingPeriod,
                                      kMaxSamplingPeriod));
  }
}

design::DigitalController digital_controller(const DesignResult& d, const ModelAnalysis& model, double Ts,
                                             sim::ComputationDelay delay) {
  return StudyKinds::realize(d.design, model, Ts, delay);
}

ZohModels::ZohModels(lti::StateSpace plant) : plant_(std::move(plant)) {}

lti::StateSpace ZohModels::at(double Ts) const {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = models_.find(Ts);
    if (it != models_.end()) return it->second;
  }
  lti::StateSpace m = sim::zoh_model(plant_, Ts);  // outside the lock: the other threads go on
  const std::lock_guard<std::mutex> lock(mutex_);
  return models_.emplace(Ts, std::move(m)).first->second;
}

sim::SampledLoop sampled_design_loop(const DesignResult& d, const ModelAnalysis& model, double Ts,
                                     sim::ComputationDelay delay, const ZohModels* zoh) {
  design::DigitalController c = digital_controller(d, model, Ts, delay);
  return zoh ? sim::sampled_loop(zoh->at(Ts), c) : sim::sampled_loop(model.sys, c);
}

sim::SpectralRadiusCurve spectral_radius_curve(const DesignResult& d, const ModelAnalysis& model,
                                               const VectorRef& Ts_grid, sim::ComputationDelay delay) {
  sim::SpectralRadiusCurve out{Ts_grid, Vector(Ts_grid.size())};
  for (Eigen::Index i = 0; i < Ts_grid.size(); ++i) {
    check::positive("Ts_grid entry", Ts_grid(i));
    try {
      out.spectral_radius(i) = sampled_design_loop(d, model, Ts_grid(i), delay).spectral_radius;
    } catch (const NoSolution&) {
      out.spectral_radius(i) = std::nan("");  // not realizable at this Ts (e.g. a Tustin pole at z = inf)
    }
  }
  return out;
}

SpectralRadiusCurves spectral_radius_curves(const Reproduction& r, int points) {
  if (points < 2)
    throw InvalidArgument(fmt::format("spectral_radius_curves: points = {} must be >= 2", points));
  SpectralRadiusCurves out;
  out.Ts = sim::log_grid(std::max(1e-4, r.ts_max_options.ts_lo), r.ts_max_options.ts_hi, points);
  out.rho.resize(static_cast<Eigen::Index>(r.designs.size()), points);
  for (size_t i = 0; i < r.designs.size(); ++i)
    out.rho.row(static_cast<Eigen::Index>(i)) =
        spectral_radius_curve(r.designs[i], r.model, out.Ts).spectral_radius;
  return out;
}

void search_design_ts_max(SampledResult& r, const DesignResult& d, const ModelAnalysis& model,
                          sim::ComputationDelay delay, const sim::TsMaxOptions& ts_max_options,
                          const ZohModels* zoh) {
  search_ts_max(
      r, [&](double T) { return sampled_design_loop(d, model, T, delay, zoh); }, ts_max_options);
}

namespace {

void set_redesign(std::optional<RedesignResult>& redesign, std::string& note, RedesignOutcome outcome) {
  if (auto* x = std::get_if<RedesignResult>(&outcome)) {
    redesign = std::move(*x);
  } else {
    note = std::get<std::string>(std::move(outcome));
  }
}

}  // namespace

DigitalResult digital_implementation(const DesignResult& d, const ModelAnalysis& model,
                                     const std::map<std::string, DigitalResult>& earlier, double Ts,
                                     const sim::TsMaxOptions& ts_max_options, TsMaxSearch search) {
  check_sampling_period("sampling time Ts", Ts);
  DigitalResult r;
  r.id = d.spec.id;
  r.Ts = Ts;
  r.fastest_pole = fastest(d.summary());
  const std::string method = sampled_method(d.spec);
  try {
    r.controller = digital_controller(d, model, Ts, sim::ComputationDelay::kNone);
  } catch (const NoSolution&) {
    // Not realizable at this Ts: the sampled results below say why.
  }
  for (const auto delay : {sim::ComputationDelay::kNone, sim::ComputationDelay::kOneSample}) {
    std::optional<sim::SampledLoop> loop;
    SampledResult& out = delay == sim::ComputationDelay::kNone ? r.discrete : r.discrete_delay1;
    out = evaluate([&] { return sampled_design_loop(d, model, Ts, delay); }, Ts, method, &loop);
    if (search == TsMaxSearch::kNow) search_design_ts_max(out, d, model, delay, ts_max_options);
    // Responses of the loop without delay, as its kind has them.
    if (loop && delay == sim::ComputationDelay::kNone)
      out.responses = continuous_gain_responses(d, *loop, model, Ts);
  }
  set_redesign(r.redesign, r.redesign_note, redesign_at(d, model, earlier, Ts));
  if (const auto* pid = d.get_if<PidDesign>())
    r.thesis_c2d = thesis_c2d(d.spec.get<PidSpec>(), *pid, model, d.spec.window);
  return r;
}

namespace {

constexpr EnumNames<Gains, 2> kGainsNames{
    {{Gains::kContinuous, "continuous"}, {Gains::kRedesign, "redesign"}}};

}  // namespace

std::string to_string(Gains g) { return name_of(kGainsNames, g); }

std::optional<Gains> parse_gains(std::string_view word) { return parse_as(kGainsNames, word); }

Gains gains_option(std::string_view word) {
  if (const std::optional<Gains> g = parse_gains(word)) return *g;
  throw InvalidArgument(fmt::format("--gains is '{}': it must be {}", word, alternatives(kGainsNames)));
}

Gains default_gains(const DigitalResult& d) { return d.redesign ? Gains::kRedesign : Gains::kContinuous; }

const design::DigitalController& select_controller(const DigitalResult& d, Gains g) {
  if (g == Gains::kRedesign) {
    if (!d.redesign)
      throw InvalidArgument(fmt::format("--gains redesign: {} has none ({})", d.id, d.redesign_note));
    return d.redesign->controller;
  }
  if (!d.controller) {
    throw InvalidArgument(fmt::format("--gains continuous: {} is not realizable at Ts = {} s ({})", d.id,
                                      d.Ts, d.discrete.note));
  }
  return *d.controller;
}

const design::DigitalController* DigitalControllers::get(Gains g) const {
  if (g == Gains::kRedesign) return redesign ? &redesign->controller : nullptr;
  return continuous ? &*continuous : nullptr;
}

DigitalControllers digital_controllers(const std::vector<DesignResult>& designs, const ModelAnalysis& model,
                                       const std::string& id, double Ts) {
  check_sampling_period("sampling time Ts", Ts);
  const auto it =
      std::find_if(designs.begin(), designs.end(), [&](const DesignResult& d) { return d.spec.id == id; });
  if (it == designs.end()) throw InvalidArgument(fmt::format("digital_controllers: no design '{}'", id));
  const DesignResult& d = *it;
  DigitalControllers r;
  r.id = id;
  r.Ts = Ts;
  try {
    r.continuous = digital_controller(d, model, Ts, sim::ComputationDelay::kNone);
  } catch (const NoSolution& e) {
    r.continuous_note = e.what();
  }
  // The reproduction's `earlier` holds every design before this one; a redesign reads only its
  // controller design's entry, so that one alone is computed (from the designs before it, as there).
  std::map<std::string, DigitalResult> earlier;
  const std::string controller = d.spec.controller();
  const std::vector<DesignResult> before(designs.begin(), it);
  if (!controller.empty() && std::any_of(before.begin(), before.end(),
                                         [&](const DesignResult& x) { return x.spec.id == controller; })) {
    DigitalControllers c = digital_controllers(before, model, controller, Ts);
    DigitalResult& e = earlier[c.id];
    e.id = c.id;
    e.Ts = Ts;
    e.redesign = std::move(c.redesign);
    e.redesign_note = std::move(c.redesign_note);
  }
  set_redesign(r.redesign, r.redesign_note, redesign_at(d, model, earlier, Ts));
  return r;
}

}  // namespace motobalance::study
