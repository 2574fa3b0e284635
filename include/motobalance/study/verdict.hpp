// The real-robot verdict (docs/contract.md, "Verdict"): every design of a study run by its embedded
// controller on the nonlinear, sampled, saturated robot, with the robot's physical limits.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motobalance/design/digital_controller.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/robot/monte_carlo.hpp"
#include "motobalance/robot/region_of_attraction.hpp"
#include "motobalance/robot/robot_sim.hpp"
#include "motobalance/sim/sampled_data.hpp"
#include "motobalance/study/digital.hpp"

namespace motobalance::study {

/// The smallest sampling period of the verdict, s (1 kHz, ten times the kit's rate). A verdict
/// runs thousands of nonlinear runs (regions of attraction on a 0.01° grid, sensitivities, noise
/// streams), each of horizon / ts samples of `substeps` RK4 steps: at 1e-4 s a 1 s verdict took
/// minutes, for an RK4 step far finer than the dynamics need.
inline constexpr double kMinVerdictTs = 1e-3;
/// The largest number of samples of one run, horizon / ts: 600 s, the longest horizon, at 100 Hz.
inline constexpr double kMaxVerdictSamples = 60000;

/// The options of `motobalance verdict`.
/// - `ts`: the sampling period (s) the designs run at (their digital controllers and redesigns),
///   in [kMinVerdictTs, 1], with horizon / ts at most kMaxVerdictSamples. The kit profile (and a
///   Monte Carlo, which runs it) also needs ts >= the robot's computation delay; the ideal profile
///   has no delay.
/// - `profile`: "ideal" (docs/contract.md) or "kit" (the robot file's [sensors], [actuator], [timing]).
/// - `horizon`: the length of every run (s).
/// - `substeps`: RK4 steps per sample (the contract asks for a step fine enough that the ROA
///   moves by < 0.005° when it is halved; see tests).
/// - `seed`: keys the kit profile's noise (the ideal profile has none).
/// - `seeds`: kit profile: the noise streams N that confirm the region of attraction's edge and
///   the size of the pooled check below it (robot::RoaOptions::confirm_streams; stream s is
///   robot::RobotNoise::stream_key(seed, s)); with no failure in N runs the failure probability is
///   below 1 - 0.05^(1/N) at 95 % confidence (< 1 % from N = 299, the default). The ideal profile
///   runs stream 0 alone (it has no noise).
/// - `monte_carlo`: robots of the Monte Carlo robustness run per variant (0: none): every physical
///   parameter drawn within ±`spread` of nominal (robot::monte_carlo), the kit profile, a lean drawn
///   in ±max(2°, the variant's ROA), seeded with `seed`, with the physical bound of each robot's own
///   from-rest limit (robot::monte_carlo_limits, computed once per profile for all variants).
/// - `threads`: designs run in parallel (0: every core).
/// - `progress`: called with (variants done, variants) as they finish (from any thread, one call
///   at a time).
struct VerdictOptions {
  double ts = 0.01;
  std::string profile = "ideal";
  double horizon = 10.0;
  int substeps = 20;
  std::uint64_t seed = 1;
  int seeds = robot::zero_failure_runs(robot::kRoaFailureRate, robot::kRoaConfidence);
  long monte_carlo = 0;
  double spread = 0.2;
  int threads = 0;
  std::function<void(size_t, size_t)> progress{};
  robot::RoaOptions roa{};
  /// Kit profile: run the robot file's scenario sets (plant::RobotSource::scenarios). The
  /// recommendation then maximizes the worst region of attraction over the nominal robot and its
  /// scenarios. Ignored by the ideal profile (it has no hardware).
  bool scenarios = true;
  /// With scenarios: evaluate every eligible variant under every scenario, instead of stopping
  /// where a variant's nominal region of attraction (an upper bound of its worst case) can no
  /// longer beat the best worst case found (the result is the same recommendation).
  bool all_scenarios = false;
  /// Run the sensitivity table (Verdict::sensitivity: the best variants against delay, push and
  /// rate). It is computed after the ranking and never read by the recommendation, so false gives
  /// the same designs, ranking and recommendation with an empty table (`motobalance export`, which
  /// only needs the recommended design).
  bool sensitivity = true;
};

/// One variant of a design: its continuous gains run digitally (Gains::kContinuous) or its
/// discrete redesign (Gains::kRedesign).
/// - `controller`: what was run (the library's value; the robot runs its embedded form).
/// - `spectral_radius`: of the linear sampled-data loop (no delay).
/// - `roa`: the region of attraction (robot::region_of_attraction) under the profile, its scans
///   stopped at the from-rest limit; a lean counts as recovered when the run is balanced (a
///   limit cycle does not count).
/// - `from_2deg`: the run from θ_0 = 2°.
/// - `margins`: at the plant input of the linear sampled-data loop; nullopt with `margins_note`
///   when they cannot be computed.
/// One variant under one scenario: its region of attraction, its run from 2° and, with a Monte
/// Carlo, its robots.
struct ScenarioRun {
  bool run = false;  ///< false: not run (the variant was stopped before, see scenarios_note)
  robot::RegionOfAttraction roa{};
  robot::RobotSummary from_2deg{};
  std::optional<robot::MonteCarloResult> monte_carlo{};
};

struct VerdictDesign {
  std::string id;
  Gains gains = Gains::kContinuous;
  design::DigitalController controller;
  double spectral_radius = 0.0;
  robot::RegionOfAttraction roa{};
  robot::RobotSummary from_2deg{};
  robot::RobotTrajectory trajectory_2deg{};  ///< the samples of the run from 2° (for figures)
  std::optional<sim::SampledMargins> margins{};
  std::string margins_note{};
  std::optional<robot::MonteCarloResult> monte_carlo{};  ///< when VerdictOptions::monte_carlo > 0
  /// Under each of Verdict::scenarios, in order; empty when the variant was not run under them
  /// (`scenarios_note` says why: not eligible, or its nominal ROA cannot beat the best worst case);
  /// entries with `run` false were not run (a scenario already put it below the best worst case).
  std::vector<ScenarioRun> scenarios{};
  std::string scenarios_note{};
  /// The smallest region of attraction over the nominal robot and the scenarios run (rad), and
  /// where (an index into Verdict::scenarios; nullopt: the nominal robot).
  double worst_roa = 0.0;
  std::optional<size_t> worst_scenario{};
  /// False when the variant was stopped before every scenario ran: worst_roa is then an upper bound.
  bool scenarios_complete = true;
};

/// The robot's limits (radians), for the plant the runs use (its friction and power chain) and the
/// largest command of the profile's actuator: the static limit (stall torque against gravity), the
/// largest lean at rest from which some admissible input brings the robot upright, the same when
/// the input can act only from t = computation_delay (0 V before: the runs' start; set when the
/// profile has a delay), the fall angle.
struct VerdictLimits {
  double static_limit = 0.0;
  std::optional<double> from_rest{};
  std::optional<double> from_rest_dead_start{};
  double fall = 0.0;
  /// The driver shuts down at its current limit: the full push is not known to be the best input,
  /// and the from-rest limits are those of a limiting driver, upper bounds (robot::FromRestLimit).
  bool from_rest_is_upper_bound = false;
};

/// How the region of attraction of one of the best variants changes with the computation delay
/// (0, the kit's real delay from [timing], one full sample: the command computed at t_k applied
/// from t_k + d) and with the loop rate (100, 200, 500 Hz: the design realized again at that
/// period), under the verdict's profile. nullopt entries could not run (with the reason in
/// `notes`, e.g. a delay longer than the period).
struct Sensitivity {
  std::string id;
  Gains gains = Gains::kContinuous;
  std::vector<double> delays{};  ///< s
  std::vector<std::optional<double>> roa_by_delay{};
  /// On the running loop: the largest push (a step of θ̇, rad/s, at t = kPushTime while balancing
  /// upright) that the loop recovers from under every one of kPushStreams noise streams, per delay
  /// (the jitter kept); found by bisection to kPushResolution.
  std::vector<std::optional<double>> push_by_delay{};
  std::vector<double> rates{};  ///< Hz
  std::vector<std::optional<double>> roa_by_rate{};
  std::vector<std::string> notes{};
};

/// When the push of Sensitivity::push_by_delay comes (s), how many noise streams must recover from
/// it, and the bisection's resolution (rad/s: 0.5°/s).
inline constexpr double kPushTime = 2.0;
inline constexpr int kPushStreams = 3;
inline constexpr double kPushResolution = 0.5 * 0.017453292519943295;

/// One scenario of the verdict (plant::Scenario) and the robot's limits in it.
struct VerdictScenario {
  std::string name, key;
  double value = 0.0;
  VerdictLimits limits{};
};

/// A hardware number the kit profile used: its table, key, unit, value, where it comes from
/// (plant::provenance) and the values its scenario set gives it (empty: none).
struct HardwareNumber {
  std::string table, key, unit;
  double value = 0.0;
  plant::Provenance source;
  std::vector<double> scenario_values{};
};

struct Verdict {
  plant::RobotSource robot;
  std::string study_origin;
  VerdictOptions options;
  VerdictLimits limits{};
  std::vector<VerdictDesign> designs{};
  /// Designs of the study that have no variant on the robot, with the reason.
  std::vector<std::pair<std::string, std::string>> skipped{};
  /// The recommended variant (an index into designs) and the rule that chose it.
  std::optional<size_t> recommended{};
  std::string why{};
  /// Delay and rate sensitivity of the best variants (the widest regions of attraction).
  std::vector<Sensitivity> sensitivity{};
  /// Kit profile with scenarios: the scenarios run, and every hardware number with its source.
  std::vector<VerdictScenario> scenarios{};
  std::vector<HardwareNumber> hardware{};
  /// Every design of the study at options.ts, as the reproduction the variants come from
  /// (Reproduction::digital): `motobalance export` selects its controller here.
  std::vector<DigitalResult> digital{};
};

/// Runs the verdict. The robot must have physical parameters (a [robot] table: the nonlinear
/// equations need them). Throws InvalidArgument for bad options (each named), a robot without
/// parameters, and as study::reproduce.
Verdict verdict(const plant::RobotSource& robot, std::string_view study_text, const std::string& origin,
                const VerdictOptions& options = {});

/// The options of `motobalance run`: one variant of one design of a study, run once by the
/// verdict's simulator (the same profile, fall angle and noise stream as the verdict's run from 2°).
/// - `design`: a design id of the study; `gains`: the variant, or nullopt for default_gains (the
///   redesign when the design has one, as `motobalance export`).
/// - `profile`, `ts`, `horizon`, `substeps`: as VerdictOptions (checked the same way).
/// - `seed`: keys the kit profile's noise; the run uses stream robot::RobotNoise::stream_key(seed, 0),
///   the stream of the verdict's run from 2° with the same --seed.
/// - `x0`: [θ, θ̇, ω] at t = 0 (rad, rad/s, rad/s); |θ| below the fall angle.
struct RunOptions {
  std::string design;
  std::optional<Gains> gains;
  std::string profile = "ideal";
  double ts = 0.01;
  double horizon = 10.0;
  int substeps = 20;
  std::uint64_t seed = 1;
  Eigen::Vector3d x0 = Eigen::Vector3d::Zero();
};

/// One run: which variant ran (`gains` resolved, `method` of its digital controller), under which
/// profile and fall angle (rad), with which noise key, and the run with its samples.
struct RunResult {
  std::string id;
  Gains gains = Gains::kContinuous;
  std::string method;
  robot::RobotProfile profile;
  double fall_angle = 0.0;
  std::uint64_t noise_key = 0;
  robot::RobotRunOptions run_options{};  ///< the thresholds and settle window the outcome used
  robot::RobotRun run;
};

/// Runs one variant from `options.x0`. Throws InvalidArgument for bad options (named by their
/// command-line option: --design, --gains, --theta-deg, ...), a robot without parameters, and as
/// study::reproduce.
RunResult run_variant(const plant::RobotSource& robot, std::string_view study_text, const std::string& origin,
                      const RunOptions& options);

/// The rule of Verdict::recommended, in words.
std::string recommendation_rule();

}  // namespace motobalance::study
