// Every design of a study as the digital controller it must become at a sampling period Ts (thesis
// §3.2 and its first future work): the continuous design run by a sampler and a zero-order hold,
// with and without one sample of computation delay, its largest workable sampling period, its
// discrete redesign, and the thesis's own c2d(feedback(G, C), Ts, 'zoh') computation.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motobalance/analysis/stability.hpp"
#include "motobalance/design/digital_controller.hpp"
#include "motobalance/lti/transfer_function.hpp"
#include "motobalance/sim/sampled_data.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/finding.hpp"

namespace motobalance::study {

/// Everything the digital chapter says about one design.
struct DigitalResult {
  std::string id;
  double Ts = 0;
  /// The largest |s| of the continuous loop's poles (observer poles included), rad/s; with
  /// Ts it tells whether a loop at 1/Ts can follow the design at all (|s| Ts > pi: beyond the
  /// Nyquist frequency).
  double fastest_pole = 0;
  /// The continuous gains as the microcontroller runs them at Ts, no delay (digital_controller);
  /// nullopt when not realizable at Ts (discrete.note says why).
  std::optional<design::DigitalController> controller;
  SampledResult discrete;         ///< the continuous gains run digitally, no delay (with responses)
  SampledResult discrete_delay1;  ///< the same with one sample of computation delay
  std::optional<RedesignResult> redesign;
  std::string redesign_note;  ///< why there is no redesign (redesign empty), or ""
  std::optional<ThesisC2dResult> thesis_c2d;
};

/// Which gains a design runs with at a sampling period: its continuous gains run digitally
/// (DigitalResult::controller) or its discrete redesign (RedesignResult::controller). The JSON
/// documents, the firmware header and the command line spell them "continuous" and "redesign"
/// (docs/contract.md); to_string and parse_gains are the one place of those words.
enum class Gains { kContinuous, kRedesign };

/// "continuous" or "redesign".
std::string to_string(Gains g);
/// The gains a word names ("continuous", "redesign"), or nullopt for any other word.
std::optional<Gains> parse_gains(std::string_view word);
/// parse_gains of the --gains option's word; throws InvalidArgument naming --gains for any other.
Gains gains_option(std::string_view word);

/// The gains a design runs with when none are asked for: its redesign when it has one, else its
/// continuous gains.
Gains default_gains(const DigitalResult& d);

/// The controller of `d` with gains `g`. Throws InvalidArgument naming --gains when there is none
/// (no redesign, with its reason; continuous gains not realizable at d.Ts, with the reason).
const design::DigitalController& select_controller(const DigitalResult& d, Gains g);

/// One design's digital controllers at a sampling period, without the rest of its digital
/// implementation (no Ts_max search, no continuous-gain responses, no thesis c2d): what a caller
/// that runs a controller at another rate needs.
struct DigitalControllers {
  std::string id;
  double Ts = 0;
  /// The continuous gains realized at Ts (digital_controller, no delay), as
  /// DigitalResult::controller; nullopt when not realizable, with the reason in continuous_note.
  std::optional<design::DigitalController> continuous;
  std::string continuous_note;
  /// The discrete redesign at Ts, as DigitalResult::redesign; nullopt with the reason in
  /// redesign_note (as DigitalResult::redesign_note).
  std::optional<RedesignResult> redesign;
  std::string redesign_note;
  /// The controller with gains `g`, or nullptr when there is none.
  const design::DigitalController* get(Gains g) const;
};

/// The digital controllers of design `id` of `designs` (a study's designs in study order, as
/// Reproduction::designs) on `model` at Ts: the same controllers as digital_implementation in a
/// reproduction at that Ts. A compensator or LQG regulator takes its redesigned K from its
/// controller design's redesign at Ts, which is computed when that design comes before it (as the
/// reproduction's `earlier`). Throws InvalidArgument for an id not in `designs` and for a Ts
/// outside [kMinSamplingPeriod, kMaxSamplingPeriod].
DigitalControllers digital_controllers(const std::vector<DesignResult>& designs, const ModelAnalysis& model,
                                       const std::string& id, double Ts);

/// The verdict and Ts_max search of a sampled-data loop, as findings record it
/// (report::sampled_verdict_text and report::ts_max_text phrase it).
LoopVerdict loop_verdict(const SampledResult& s);

/// The sampling periods the digital implementation accepts, s: from the smallest period of the
/// Ts_max search to 1 s (a loop slower than 1 Hz cannot balance the robot, and e^{A Ts} of a fast
/// closed loop overflows beyond).
inline constexpr double kMinSamplingPeriod = 1e-6;
inline constexpr double kMaxSamplingPeriod = 1.0;
/// Throws InvalidArgument naming `what` unless kMinSamplingPeriod <= Ts <= kMaxSamplingPeriod.
void check_sampling_period(const std::string& what, double Ts);

/// A continuous design as the digital controller that runs its gains at Ts (its kind's
/// digital_controller): PIDs in backward Euler form (design::realize_pid), state feedback sampled
/// and held (design::realize_state_feedback), compensators and LQG regulators emulated by Tustin
/// (design::realize_emulated_compensator). Throws as those functions (NoSolution: not
/// realizable at this Ts).
design::DigitalController digital_controller(const DesignResult& d, const ModelAnalysis& model, double Ts,
                                             sim::ComputationDelay delay = sim::ComputationDelay::kNone);

/// The ZOH models of one continuous plant (sim::zoh_model), each sampling period's computed once:
/// the Ts_max scans of every design, with and without delay, evaluate the same grid periods.
/// Safe to share between threads.
class ZohModels {
 public:
  explicit ZohModels(lti::StateSpace plant);
  /// zoh_model(plant, Ts), from the cache when this Ts (its exact value) was asked for before.
  lti::StateSpace at(double Ts) const;

 private:
  lti::StateSpace plant_;
  mutable std::mutex mutex_;
  mutable std::map<double, lti::StateSpace> models_;
};

/// The sampled-data loop of a continuous design at Ts: sim::sampled_loop(model.sys,
/// digital_controller(d, model, Ts, delay)), the plant's ZOH model from `zoh` when given (a
/// ZohModels of model.sys). Throws as those functions.
sim::SampledLoop sampled_design_loop(const DesignResult& d, const ModelAnalysis& model, double Ts,
                                     sim::ComputationDelay delay, const ZohModels* zoh = nullptr);

/// The spectral radius of sampled_design_loop(d, model, Ts, delay) at every Ts of `Ts_grid`
/// (sim::spectral_radius_curve), for the figure of spectral radius against the sampling period.
sim::SpectralRadiusCurve spectral_radius_curve(const DesignResult& d, const ModelAnalysis& model,
                                               const VectorRef& Ts_grid,
                                               sim::ComputationDelay delay = sim::ComputationDelay::kNone);

/// The method name of sampled_design_loop for a design's kind ("pid_backward_euler", ...).
std::string sampled_method(const DesignSpec& spec);

/// The discrete redesign of design `d` at Ts (its kind's `redesign`), or the reason there is none:
/// the kind has no redesign rule, the controller a compensator or LQG takes K from has no redesign
/// at Ts, or the redesign fails at Ts (NoSolution, e.g. a placement the ZOH model cannot take).
/// `earlier` holds the digital results at Ts of the designs before it (only the redesign and its
/// note of the controller design are read).
RedesignOutcome redesign_at(const DesignResult& d, const ModelAnalysis& model,
                            const std::map<std::string, DigitalResult>& earlier, double Ts);

/// The digital implementation of design `d` at Ts: its sampled-data loops (with Ts_max searched
/// with `ts_max_options`), its redesign (`earlier` holds the digital results of the designs
/// before it, whose redesigned K a compensator or LQG uses) and, when the spec asks for it, the
/// thesis's c2d computation. A redesign that fails (e.g. a placement the ZOH model cannot take)
/// is left empty with the error in redesign_note; a loop that cannot be built at Ts is marked
/// not realizable. Throws InvalidArgument for a Ts outside [kMinSamplingPeriod,
/// kMaxSamplingPeriod].
/// With TsMaxSearch::kLater the Ts_max fields are left unsearched, for search_design_ts_max to
/// fill (reproduce runs those searches on several threads).
enum class TsMaxSearch { kNow, kLater };
DigitalResult digital_implementation(const DesignResult& d, const ModelAnalysis& model,
                                     const std::map<std::string, DigitalResult>& earlier, double Ts,
                                     const sim::TsMaxOptions& ts_max_options = {},
                                     TsMaxSearch search = TsMaxSearch::kNow);

/// Searches Ts_max of design `d`'s sampled-data loop with `delay` (sampled_design_loop; a period
/// at which the loop cannot be built counts as not stable): sets r.Ts_max, r.Ts_max_searched,
/// r.ts_lo and r.ts_hi, nothing else.
void search_design_ts_max(SampledResult& r, const DesignResult& d, const ModelAnalysis& model,
                          sim::ComputationDelay delay, const sim::TsMaxOptions& ts_max_options,
                          const ZohModels* zoh = nullptr);

}  // namespace motobalance::study
