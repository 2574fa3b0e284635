// What every design kind provides, and the one table that dispatches over the kinds.
//
// A design kind is a spec type S (the inputs of a `[[design]]`) with its result type S::Design,
// and a fixed set of functions on them, found by argument-dependent lookup (see DesignKindSpec):
// its parse, its run on the model, its continuous loop, its digital controller at Ts, its discrete
// redesign at Ts (or the reason there is none) and its summary for the report. KindTable<S...>
// turns a list of such kinds into the variants a study holds and the std::visit dispatch over
// them; a kind without one of the functions fails the concept, and the compiler names the missing
// one. docs/architecture.md ("Designs and their digital controllers") has the recipe.
#pragma once

#include <concepts>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "motobalance/analysis/margins.hpp"
#include "motobalance/analysis/stability.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/digital_controller.hpp"
#include "motobalance/design/pid.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/sim/metrics.hpp"
#include "motobalance/sim/sampled_data.hpp"
#include "motobalance/study/model_analysis.hpp"
#include "motobalance/study/printed.hpp"

// The TOML table a kind parses (toml++ 3); only the kinds' sources include the library itself.
namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace motobalance::study {

/// A response on the study's grid and its metrics (docs/contract.md).
struct ResponseResult {
  std::string name;  ///< e.g. "impulse.theta"
  Vector t, y;
  sim::ResponseMetrics metrics;
};

/// What the report and the findings read of any design, computed from its typed result by the
/// kind's `summary`; a field the kind does not have stays empty.
struct DesignSummary {
  Matrix K;                   ///< 1 x n (state feedback, compensators, LQG)
  Matrix L;                   ///< n x 1 (observers, Kalman filters)
  Matrix Q, R;                ///< the weights used (lqr)
  CVector controller_poles;   ///< eig(A - BK)
  CVector observer_poles;     ///< the poles asked of the observer (N x the controller poles)
  CVector closed_loop_poles;  ///< every pole of the interconnection, none cancelled
  analysis::Stability stability = analysis::Stability::kUnstable;
  double design_error = 0;                   ///< placement error or Riccati residual of the design step
  std::optional<analysis::Margins> margins;  ///< PID loops
  std::optional<design::Pid> pidtune_gains;  ///< motobalance's own tuning for the same targets
  std::optional<analysis::Margins> pidtune_margins;
};

/// One sampled-data closed loop at Ts (docs/contract.md `discrete`): plant behind a ZOH, the
/// controller as the microcontroller runs it.
struct SampledResult {
  double Ts = 0;
  /// The discrete form used: "pid_backward_euler", "state_feedback_zoh", "compensator_tustin"
  /// (continuous designs run digitally); "dlqr", "place_mapped_poles",
  /// "compensator_mapped_poles", "lqg_kalmd", "dlqr_delay_aware" (redesigns).
  std::string method;
  /// False when the controller cannot be built at this Ts (e.g. the Tustin image of a compensator
  /// pole at s = 2 / Ts is z = infinity): `note` says why, the loop counts as unstable and
  /// `spectral_radius` is NaN.
  bool realizable = true;
  std::string note;
  CVector poles;  ///< every pole of the loop (plant, controller and delay states), z-plane
  double spectral_radius = 0;
  analysis::Stability stability = analysis::Stability::kUnstable;
  /// The largest Ts in [ts_lo, ts_hi] (sim::TsMaxOptions) below which the loop stays stable
  /// (sim::ts_max): ts_hi when stable over the whole range; nullopt when not stable at ts_lo
  /// already, or not searched (redesigns).
  std::optional<double> Ts_max;
  bool Ts_max_searched = false;
  double ts_lo = 0, ts_hi = 0;  ///< the range searched (when Ts_max_searched)
  /// The loop's responses (no delay only) at t = k Ts: metrics over every sample of the window,
  /// `t`/`y` thinned to at most 2001 samples (every sample when window / Ts <= 2000); see
  /// sim::initial_summary.
  std::vector<ResponseResult> responses;
};

/// The discrete redesign of a design on the ZOH model at Ts (same Q and R, mapped poles
/// z = e^{s Ts}, Kalman filter from the same noise intensities).
struct RedesignResult {
  /// The redesigned controller as it runs at Ts (no delay): state feedback, or the predictor
  /// observer compensator on the ZOH model; its gains are K and L below.
  design::DigitalController controller;
  Matrix K;                       ///< 1 x n discrete state-feedback gain
  Matrix L;                       ///< n x 1 predictor observer / Kalman gain (compensators, LQG)
  CVector controller_poles;       ///< eig(Ad - Bd K)
  CVector observer_poles;         ///< eig(Ad - L C)
  double design_error = 0;        ///< placement error or Riccati residual
  SampledResult discrete;         ///< the redesign's loop at Ts (no delay), with its responses
  SampledResult discrete_delay1;  ///< the same gains run with one sample of delay they ignore
  /// LQR designs: dlqr on the ZOH model augmented with the one-sample delay
  /// (design::redesign_lqr_delayed), K_ξ = [K_x, K_u] (1 x (n + 1)), and its loop with the delay
  /// (sim::sampled_delay_aware_state_feedback, method "dlqr_delay_aware").
  Matrix K_delay_aware;
  std::optional<design::DigitalController> delay_aware_controller;
  std::optional<SampledResult> delay_aware;
  std::string delay_aware_note;  ///< why there is no delay-aware redesign of an LQR design
};

/// A design's discrete redesign at Ts, or why it has none (a PID has no redesign rule, a given
/// gain no poles to map, a compensator none when its controller has none).
using RedesignOutcome = std::variant<RedesignResult, std::string>;

/// What a kind's parse sees beside its own table: the ids of the earlier state-feedback designs
/// (those a compensator or LQG may name as its controller). A state-feedback kind's parse adds
/// nothing: the table adds its id after the parse (DesignKindSpec's kStateFeedback).
struct ParseContext {
  const std::set<std::string>& state_feedback;
};

/// What a kind's run sees: the model, the response grid, the printed values of its spec, and the
/// summaries of the designs before it (by id; a compensator's and LQG's controller).
struct RunContext {
  const ModelAnalysis& model;
  double window = 5.0;  ///< response horizon, s
  double dt = 0.01;     ///< grid step, s
  const std::map<std::string, PrintedMatrix>& printed;
  std::function<const DesignSummary&(const std::string& id)> earlier;
};

/// A kind's run: its typed result and the responses on the study's grid.
template <class D>
struct RunOutput {
  D design;
  std::vector<ResponseResult> responses;
};

/// What a kind's redesign sees: the model, the period and the response window, and the redesigns
/// at Ts of the designs before it: `earlier(id)` is the controller design's redesign, or nullptr
/// with the reason it has none in `why`.
struct RedesignContext {
  const ModelAnalysis& model;
  double Ts = 0;
  double window = 5.0;
  std::function<const RedesignResult*(const std::string& id, std::string& why)> earlier;
};

/// The responses the sampled loop of a kind's continuous gains has (SampledResult::responses):
/// the measured output (PID, as its continuous response), every plant state, or none (LQG: its
/// Tustin state is not x̂, so no initial-state response; its redesign has one).
enum class SampledResponses { kOutput, kStates, kNone };

/// The functions a design kind S provides (static members of S, and overloads on S and on its
/// result S::Design, found by argument-dependent lookup). The compiler names the first missing one.
template <class S>
concept DesignKindSpec = requires(const S& s, const typename S::Design& d, const toml::table& t,
                                  const ParseContext& pc, const RunContext& rc, const RedesignContext& xc,
                                  const ModelAnalysis& m, double Ts, sim::ComputationDelay delay) {
  // The kind's word in a study file ("pid"), and whether study files may hold it.
  { S::kName } -> std::convertible_to<std::string_view>;
  { S::kInStudyFiles } -> std::convertible_to<bool>;
  // Whether compensators and LQG may take their K from it.
  { S::kStateFeedback } -> std::convertible_to<bool>;
  // The thesis chapter whose printed values it reproduces (3-5), 0 for none.
  { S::kThesisChapter } -> std::convertible_to<int>;
  // The keys of its [[design]] table (besides id, kind, thesis, window, printed, inferred), the
  // responses its run computes, the printed values it compares beside the computed ones.
  { S::input_keys() } -> std::same_as<std::vector<std::string>>;
  { S::response_names() } -> std::same_as<std::vector<std::string>>;
  { S::printed_keys() } -> std::same_as<std::vector<std::string>>;
  // TOML keys -> spec (throws ParseError / InvalidArgument naming the key as written).
  { S::parse(t, pc) } -> std::same_as<S>;
  // The id of the design it takes K from ("" for none).
  { controller_of(s) } -> std::convertible_to<std::string>;
  // Spec -> typed result and its responses.
  { run(s, rc) } -> std::same_as<RunOutput<typename S::Design>>;
  // What the report and findings read.
  { summary(d) } -> std::same_as<DesignSummary>;
  // The continuous closed loop, every pole kept, input at the plant input.
  { continuous_loop(d, m) } -> std::same_as<lti::StateSpace>;
  // Its continuous gains as the microcontroller runs them at Ts (design::realize_*).
  { digital_controller(d, m, Ts, delay) } -> std::same_as<design::DigitalController>;
  { sampled_method(s) } -> std::convertible_to<std::string>;
  { sampled_responses(s) } -> std::same_as<SampledResponses>;
  // The discrete redesign at Ts, or why there is none (throws NoSolution when it fails at Ts).
  { redesign(s, d, xc) } -> std::same_as<RedesignOutcome>;
};

/// Checks the keys of one [[design]] table against the common keys and `kind_keys`, and the keys of
/// its [design.printed] against "closed_loop_poles", `printed_keys` and the metrics of `responses`
/// (ParseError naming the key). Defined by the study (designs.cpp).
void check_design_keys(const toml::table& t, const std::vector<std::string>& kind_keys,
                       const std::vector<std::string>& printed_keys,
                       const std::vector<std::string>& responses);

/// The table of design kinds: the variants of their specs and results, and the dispatch over them
/// (std::visit, so a kind that lacks a function does not compile). The study's table is StudyKinds
/// (designs.hpp); a test instantiates it with one more kind.
template <DesignKindSpec... Kinds>
struct KindTable {
  using Parameters = std::variant<Kinds...>;
  using Designs = std::variant<typename Kinds::Design...>;

  /// The kind's word ("pid", "state_feedback").
  static std::string name(const Parameters& p) {
    return std::visit([](const auto& s) { return std::string(std::decay_t<decltype(s)>::kName); }, p);
  }
  /// The words of the kinds study files may hold, "pid, place, ...".
  static std::string study_names(const char* last_separator = ", ") {
    std::vector<std::string> names;
    ((Kinds::kInStudyFiles ? (void)names.emplace_back(Kinds::kName) : (void)0), ...);
    std::string out;
    for (size_t i = 0; i < names.size(); ++i)
      out += (i == 0 ? "" : i + 1 == names.size() ? last_separator : ", ") + names[i];
    return out;
  }
  /// The spec of kind `word` from its table: the keys checked (check_design_keys), then the
  /// kind's parse; nullopt when no kind of study files has that word. A state-feedback kind's id
  /// is added to `state_feedback` (for the compensators and LQG after it).
  static std::optional<Parameters> parse(std::string_view word, const std::string& id, const toml::table& t,
                                         std::set<std::string>& state_feedback) {
    std::optional<Parameters> out;
    const auto one = [&]<class S>(std::type_identity<S>) {
      if (out || !S::kInStudyFiles || word != S::kName) return;
      check_design_keys(t, S::input_keys(), S::printed_keys(), S::response_names());
      out = S::parse(t, ParseContext{state_feedback});
      if (S::kStateFeedback) state_feedback.insert(id);
    };
    (one(std::type_identity<Kinds>{}), ...);
    return out;
  }
  /// The input keys of a spec's kind (those `inferred` may name).
  static std::vector<std::string> input_keys(const Parameters& p) {
    return std::visit([](const auto& s) { return std::decay_t<decltype(s)>::input_keys(); }, p);
  }
  static int thesis_chapter(const Parameters& p) {
    return std::visit([](const auto& s) { return int(std::decay_t<decltype(s)>::kThesisChapter); }, p);
  }
  static std::string controller_id(const Parameters& p) {
    return std::visit([](const auto& s) { return std::string(controller_of(s)); }, p);
  }
  /// Runs the spec's kind.
  static std::pair<Designs, std::vector<ResponseResult>> run_kind(const Parameters& p, const RunContext& c) {
    return std::visit(
        [&](const auto& s) -> std::pair<Designs, std::vector<ResponseResult>> {
          auto r = run(s, c);
          return {Designs(std::move(r.design)), std::move(r.responses)};
        },
        p);
  }
  static DesignSummary summary_of(const Designs& d) {
    return std::visit([](const auto& x) { return summary(x); }, d);
  }
  static lti::StateSpace loop_of(const Designs& d, const ModelAnalysis& m) {
    return std::visit([&](const auto& x) { return continuous_loop(x, m); }, d);
  }
  static design::DigitalController realize(const Designs& d, const ModelAnalysis& m, double Ts,
                                           sim::ComputationDelay delay) {
    return std::visit([&](const auto& x) { return digital_controller(x, m, Ts, delay); }, d);
  }
  static std::string method_of(const Parameters& p) {
    return std::visit([](const auto& s) { return std::string(sampled_method(s)); }, p);
  }
  static SampledResponses responses_of(const Parameters& p) {
    return std::visit([](const auto& s) { return sampled_responses(s); }, p);
  }
  /// The redesign of a spec and its result (of the same kind: InvalidArgument otherwise).
  static RedesignOutcome redesign_of(const Parameters& p, const Designs& d, const RedesignContext& c) {
    return std::visit(
        [&](const auto& s, const auto& x) -> RedesignOutcome {
          using S = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<typename S::Design, std::decay_t<decltype(x)>>) {
            return redesign(s, x, c);
          } else {
            throw InvalidArgument("redesign: the result is not of the spec's kind");
          }
        },
        p, d);
  }
};

}  // namespace motobalance::study
