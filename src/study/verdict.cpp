#include "motobalance/study/verdict.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/parallel.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/plant/robot_scenarios.hpp"
#include "motobalance/robot/monte_carlo_limits.hpp"
#include "motobalance/robot/robot_controller.hpp"
#include "motobalance/robot/robot_limits.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/study/digital.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::study {

namespace {

constexpr double kDeg = 0.017453292519943295;

void check_options(const VerdictOptions& o) {
  check_sampling_period("--ts", o.ts);
  if (o.ts < kMinVerdictTs) {
    throw InvalidArgument(fmt::format(
        "--ts is {} s: the verdict runs at {} s (1 kHz) or slower: each of its thousands of runs costs "
        "horizon / ts samples of {} RK4 steps, and faster than 10 times the kit's 100 Hz that buys no "
        "accuracy (the design and digital commands take --ts down to 1e-06 s)",
        o.ts, kMinVerdictTs, o.substeps));
  }
  if (o.profile != "ideal" && o.profile != "kit") {
    throw InvalidArgument(fmt::format("--profile is '{}': it must be ideal or kit", o.profile));
  }
  if (!(std::isfinite(o.horizon) && o.horizon > 0.0 && o.horizon <= 600.0)) {
    throw InvalidArgument(fmt::format("--horizon is {} s: it must lie in (0, 600] s", o.horizon));
  }
  if (o.horizon < o.ts) {
    throw InvalidArgument(
        fmt::format("--horizon is {} s: it must be at least one sample (--ts {} s)", o.horizon, o.ts));
  }
  if (o.horizon / o.ts > kMaxVerdictSamples) {
    throw InvalidArgument(fmt::format(
        "--horizon is {} s at --ts {} s: {:.4g} samples per run, more than the verdict's {:g} (600 s at "
        "100 Hz); use a shorter --horizon or a larger --ts",
        o.horizon, o.ts, o.horizon / o.ts, kMaxVerdictSamples));
  }
  if (o.substeps < 1 || o.substeps > 10000) {
    throw InvalidArgument(fmt::format("--substeps is {}: it must lie in [1, 10000]", o.substeps));
  }
  if (o.threads < 0) throw InvalidArgument(fmt::format("--threads is {}: it must be >= 0", o.threads));
  if (o.monte_carlo < 0 || o.monte_carlo > robot::kMaxMonteCarloRobots) {
    throw InvalidArgument(fmt::format(
        "--monte-carlo is {}: it must lie in [0, {}] (more robots sharpen the balanced fraction's "
        "interval no further than +-0.06 % and cost hours)",
        o.monte_carlo, robot::kMaxMonteCarloRobots));
  }
  if (!(std::isfinite(o.spread) && o.spread >= 0.0 && o.spread < 1.0)) {
    throw InvalidArgument(fmt::format("--spread is {}: it must lie in [0, 1)", o.spread));
  }
  if (o.seeds < 1 || o.seeds > 100000) {
    throw InvalidArgument(fmt::format("--seeds is {}: it must lie in [1, 100000]", o.seeds));
  }
}

// The kit profile runs the robot's computation delay within each sample: a period below it is
// refused in the words of what set it (`what`: "--ts is 0.001 s"), since the delay may be the
// kit's default, a key the user never wrote. `remedy` ends the message.
void check_kit_ts(const plant::RobotSource& robot, const std::string& what, const std::string& remedy) {
  const plant::TimingParameters& t = robot.hardware.timing;
  throw InvalidArgument(fmt::format(
      "{}: the kit profile needs a sampling period of at least the robot's computation delay and its jitter, "
      "{} s ([timing] computation_delay + computation_jitter of the robot file, or the kit's defaults when "
      "it gives none); {}",
      what, t.computation_delay + t.computation_jitter, remedy));
}

// `what` names the sampling period in messages ("--ts is 0.01 s").
robot::RobotProfile profile_of(const plant::RobotSource& robot, const VerdictOptions& o,
                               const std::string& what, const std::string& remedy) {
  const double v_max = robot.robot->V_max;
  if (o.profile != "kit") return robot::ideal_profile(v_max, o.ts, o.substeps);
  const plant::TimingParameters& t = robot.hardware.timing;
  if (t.computation_delay + t.computation_jitter > o.ts) check_kit_ts(robot, what, remedy);
  return robot::kit_profile(robot.hardware, v_max, o.ts, o.substeps);
}

std::string ts_option(double ts) { return fmt::format("--ts is {} s", ts); }

// One run of `c` on the robot from the lean theta0 at rest.
robot::RobotSummary run_from(const plant::Motorcycle& m, const robot::RobotProfile& p,
                             const robot::RobotController& c, double theta0, const VerdictOptions& o,
                             const robot::RobotRunOptions& ro, std::uint64_t stream = 0) {
  robot::RobotController copy = c;
  const std::uint64_t seed = robot::RobotNoise::stream_key(o.seed, stream);
  return robot::simulate_robot<float>(m, p, copy, Eigen::Vector3d(theta0, 0.0, 0.0), o.horizon, seed, ro)
      .summary;
}

// The region of attraction of a controller under a profile (docs/robot-simulation.md, "Region of
// attraction"): stream s of the search is the noise key RobotNoise::stream_key(seed, s), so its
// stream 0 is the run from 2°'s; the profiles with noise (the kit's) confirm the edge with
// `seeds` streams. `upper_bound`: the from-rest limit, which no controller passes.
robot::RegionOfAttraction roa_of(const plant::Motorcycle& m, const robot::RobotProfile& p,
                                 const robot::RobotController& c, const VerdictOptions& o,
                                 const std::optional<double>& upper_bound, bool confirm = true) {
  robot::RobotRunOptions ro;
  ro.fall_angle = o.roa.fall_angle;
  ro.stop_off_upright = true;  // the search asks "does it stay up": a run stops once it cannot
  robot::RoaOptions roa = o.roa;
  roa.noisy = confirm && !(p.exact_state && !p.quantize_duty);  // the ideal profile has no noise
  roa.confirm_streams = o.seeds;
  roa.upper_bound = upper_bound;
  // The search's runs in parallel too (its result is that of one thread): the callers run a few
  // searches at a time, and a thread whose search ended first would otherwise wait for the others.
  roa.threads = thread_count(o.threads);
  return robot::region_of_attraction(
      [&](double theta0, std::uint64_t stream) {
        return robot::stays_up(run_from(m, p, c, theta0, o, ro, stream).outcome);
      },
      roa);
}

// The limits of the plant the runs use (its friction and power chain), at the largest command the
// profile's actuator applies; with a computation delay also from the runs' dead start.
VerdictLimits limits_of(const plant::Motorcycle& m, const robot::RobotProfile& profile,
                        const VerdictOptions& o) {
  robot::LimitOptions lo;
  lo.v_max = profile.v_limit();
  const robot::RobotPlant limit_plant(m, robot::plant_options(profile));
  VerdictLimits out;
  out.static_limit = robot::static_limit(limit_plant, lo.v_max);
  const robot::FromRestLimit from_rest = robot::from_rest_limit(limit_plant, lo);
  out.from_rest = std::min(from_rest.theta0, o.roa.fall_angle);
  out.from_rest_is_upper_bound = from_rest.upper_bound;
  if (profile.computation_delay > 0) {
    lo.dead_time = profile.computation_delay;
    out.from_rest_dead_start = std::min(robot::from_rest_limit(limit_plant, lo).theta0, o.roa.fall_angle);
  }
  out.fall = o.roa.fall_angle;
  return out;
}

// The fraction of the Monte Carlo's robots starting within ±2° that stayed up (1 when none did): the
// eligibility rule's robustness. The robots from larger leans are drawn up to the nominal region of
// attraction, beyond the physical limit of the weaker robots of the spread, so their fraction is
// reported, not required.
double near_upright_up_fraction(const robot::MonteCarloResult& mc) {
  long n = 0, up = 0;
  for (const robot::MonteCarloRun& r : mc.runs) {
    if (std::abs(r.theta0) >= 2.0 * kDeg) continue;
    ++n;
    if (robot::stays_up(r.outcome)) ++up;
  }
  return n > 0 ? static_cast<double>(up) / static_cast<double>(n) : 1.0;
}

// The Monte Carlo's leans: uniform in ±max(2°, the variant's region of attraction), so that it
// covers the near-upright leans and every lean the variant claims to recover from.
double monte_carlo_lean(const robot::RegionOfAttraction& roa) { return std::max(2.0 * kDeg, roa.roa); }

// The largest Monte Carlo lean of any variant: a region of attraction lies below its scans' end,
// the from-rest limit's bound (`roa_bound`) or the fall angle.
double monte_carlo_lean_cap(const std::optional<double>& roa_bound, const VerdictOptions& o) {
  return std::min(std::max(2.0 * kDeg, roa_bound.value_or(o.roa.fall_angle)),
                  std::nextafter(o.roa.fall_angle, 0.0));
}

// The Monte Carlo's robots: the verdict's count, spread, seed and horizon.
robot::MonteCarloOptions monte_carlo_options(const VerdictOptions& o) {
  robot::MonteCarloOptions mc;
  mc.robots = o.monte_carlo;
  mc.spread = o.spread;
  mc.horizon = o.horizon;
  mc.seed = o.seed;
  mc.run.fall_angle = o.roa.fall_angle;
  return mc;
}

using LimitsPtr = std::shared_ptr<const robot::MonteCarloLimits>;

// The Monte Carlo robots' own from-rest limits under `profile` (none without a Monte Carlo): the
// robots are the same for every variant, so this runs once per profile, on the verdict's threads.
// `lean` caps the search: every variant's leans lie within it (MonteCarloLimits::theta0_max).
LimitsPtr monte_carlo_limits_of(const plant::Motorcycle& m, const robot::RobotProfile& profile,
                                const VerdictOptions& o, double lean) {
  if (o.monte_carlo <= 0) return nullptr;
  robot::MonteCarloOptions mc = monte_carlo_options(o);
  mc.threads = thread_count(o.threads);
  mc.theta0_max = lean;
  return std::make_shared<const robot::MonteCarloLimits>(
      robot::monte_carlo_limits(m.parameters(), profile, mc));
}

std::optional<robot::MonteCarloResult> monte_carlo_of(const plant::Motorcycle& m,
                                                      const robot::RobotProfile& kit,
                                                      const robot::RobotController& c, double lean,
                                                      const VerdictOptions& o, const LimitsPtr& limits) {
  if (o.monte_carlo <= 0) return std::nullopt;
  robot::MonteCarloOptions mc = monte_carlo_options(o);
  mc.threads = 1;  // the variants (or scenarios) already run in parallel
  mc.theta0_max = std::min(lean, std::nextafter(o.roa.fall_angle, 0.0));
  mc.limits = limits;
  return robot::monte_carlo<float>(m.parameters(), kit, c, mc);
}

// The largest push on the running loop (rad/s; robot::RobotRunOptions::push_rate) that every one of
// kPushStreams noise streams recovers from: balanced upright until kPushTime, pushed, and judged by
// the run's outcome at the horizon. Bisection from a bracket found by doubling; 0 when the loop does
// not even stay up unpushed.
double push_tolerance(const plant::Motorcycle& m, const robot::RobotProfile& p,
                      const robot::RobotController& c, const VerdictOptions& o) {
  const auto recovers = [&](double rate) {
    robot::RobotRunOptions ro;
    ro.fall_angle = o.roa.fall_angle;
    ro.push_time = kPushTime;
    ro.push_rate = rate;
    const int streams = p.exact_state && p.computation_jitter == 0 ? 1 : kPushStreams;  // no noise: one
    for (int s = 0; s < streams; ++s)
      if (!robot::stays_up(run_from(m, p, c, 0.0, o, ro, s).outcome)) return false;
    return true;
  };
  if (!recovers(0.0)) return 0.0;
  double lo = 0.0, hi = 10.0 * kDeg;
  constexpr double kLargest = 2000.0 * kDeg;  // far beyond what a 12 V wheel can absorb
  while (hi < kLargest && recovers(hi)) {
    lo = hi;
    hi *= 2.0;
  }
  if (hi >= kLargest) return lo;
  while (hi - lo > kPushResolution) {
    const double mid = 0.5 * (lo + hi);
    (recovers(mid) ? lo : hi) = mid;
  }
  return lo;
}

ScenarioRun run_scenario(const VerdictDesign& v, const plant::Motorcycle& m, const robot::RobotProfile& p,
                         const VerdictOptions& o, const std::optional<double>& upper_bound,
                         const LimitsPtr& limits) {
  const robot::RobotController c(v.controller, p.v_max);
  ScenarioRun out;
  out.roa = roa_of(m, p, c, o, upper_bound);
  robot::RobotRunOptions ro;
  ro.fall_angle = o.roa.fall_angle;
  out.from_2deg = run_from(m, p, c, 2.0 * kDeg, o, ro);
  out.monte_carlo = monte_carlo_of(m, p, c, monte_carlo_lean(v.roa), o, limits);
  return out;
}

void evaluate(VerdictDesign& v, const plant::Motorcycle& m, const robot::RobotProfile& p,
              const std::optional<robot::RobotProfile>& kit, const LimitsPtr& kit_limits,
              const lti::StateSpace& plant_model, const VerdictOptions& o,
              const std::optional<double>& upper_bound) {
  const robot::RobotController c(v.controller, p.v_max);
  v.roa = roa_of(m, p, c, o, upper_bound);
  robot::RobotRunOptions record;
  record.fall_angle = o.roa.fall_angle;
  record.record_trajectory = true;
  robot::RobotController copy = c;
  robot::RobotRun run =
      robot::simulate_robot<float>(m, p, copy, Eigen::Vector3d(2.0 * kDeg, 0.0, 0.0), o.horizon,
                                   robot::RobotNoise::stream_key(o.seed, 0), record);
  v.from_2deg = run.summary;
  if (run.trajectory) v.trajectory_2deg = std::move(*run.trajectory);
  if (kit) v.monte_carlo = monte_carlo_of(m, *kit, c, monte_carlo_lean(v.roa), o, kit_limits);
  v.worst_roa = v.roa.roa;
  try {
    v.margins = sim::sampled_margins(plant_model, v.controller);
  } catch (const Error& e) {
    v.margins_note = e.what();
  }
}

constexpr int kSensitivityVariants = 3;
constexpr double kRobustFraction = 0.99;

// The sensitivity of one variant as independent jobs: each delay's ROA scan and push search, and
// each other rate's ROA scan, so that the threads share the pieces of every variant rather than
// take one variant each (kSensitivityVariants variants on fewer threads left one thread idle for a
// whole variant). `jobs` gets the pieces; `finish` (after they ran) fills what depends on them.
struct SensitivityPieces {
  Sensitivity* s = nullptr;
  std::vector<std::optional<double>> rate_roa;  // per rate, when run as a job
  std::vector<std::string> rate_note;           // per rate: why it was not run (empty: it was)
  std::vector<bool> own_rate;                   // per rate: the verdict's own (the row of its delay)
};

void sensitivity_jobs(SensitivityPieces& piece, const robot::RobotController& c, const VerdictDesign& v,
                      const plant::RobotSource& robot, const Reproduction& r, const plant::Motorcycle& m,
                      const robot::RobotProfile& base, const VerdictOptions& o,
                      const std::optional<double>& upper_bound, std::vector<std::function<void()>>& jobs) {
  Sensitivity& s = *piece.s;
  s = Sensitivity{v.id, v.gains};
  // None, the robot's, the 100 kHz bus's (the kit's scenario), half a period and a whole one.
  s.delays = {0.0, robot.hardware.timing.computation_delay, 0.0024, 0.5 * o.ts, o.ts};
  std::sort(s.delays.begin(), s.delays.end());
  s.delays.erase(std::unique(s.delays.begin(), s.delays.end()), s.delays.end());
  s.roa_by_delay.assign(s.delays.size(), std::nullopt);
  s.push_by_delay.assign(s.delays.size(), std::nullopt);
  for (size_t j = 0; j < s.delays.size(); ++j) {
    const double d = s.delays[j];
    if (d > o.ts) {
      s.notes.push_back(fmt::format("delay {} s exceeds Ts = {} s", d, o.ts));
      continue;
    }
    robot::RobotProfile p = base;
    p.computation_delay = d;
    p.computation_jitter = std::min(p.computation_jitter, o.ts - d);  // the loop keeps its period
    // The grid scan under stream 0 alone (not confirmed, unlike the variant's own ROA): a
    // comparison between delays on the same noise, at a tenth of the cost.
    jobs.push_back([&s, &m, &c, &o, &upper_bound, p, j] {
      s.roa_by_delay[j] = roa_of(m, p, c, o, upper_bound, false).roa;
    });
    if (o.horizon >= kPushTime + 4.0) {
      jobs.push_back([&s, &m, &c, &o, p, j] { s.push_by_delay[j] = push_tolerance(m, p, c, o); });
    } else if (d == s.delays.front()) {
      s.notes.push_back(
          fmt::format("no push test: the horizon {} s is shorter than the push at {} s and 4 s "
                      "to settle",
                      o.horizon, kPushTime));
    }
  }
  s.rates = {100.0, 200.0, 500.0};
  piece.rate_roa.assign(s.rates.size(), std::nullopt);
  piece.rate_note.assign(s.rates.size(), std::string());
  piece.own_rate.assign(s.rates.size(), false);
  for (size_t j = 0; j < s.rates.size(); ++j) {
    const double hz = s.rates[j];
    VerdictOptions at = o;
    at.ts = 1.0 / hz;
    if (at.ts == o.ts) {  // the verdict's own rate: the row of its own delay (the same runs)
      piece.own_rate[j] = true;
      continue;
    }
    jobs.push_back([&piece, &robot, &r, &m, &v, &upper_bound, at, hz, j] {
      try {
        const robot::RobotProfile p = profile_of(robot, at, fmt::format("Ts = {} s", at.ts), "not run");
        // The variant's design at this rate, from the design results the verdict already has.
        const DigitalControllers dcs = digital_controllers(r.designs, r.model, v.id, at.ts);
        const design::DigitalController* dc = dcs.get(v.gains);
        if (!dc)
          throw InvalidArgument(fmt::format("{} has no {} variant at {} Hz", v.id, to_string(v.gains), hz));
        piece.rate_roa[j] = roa_of(m, p, robot::RobotController(*dc, p.v_max), at, upper_bound, false).roa;
      } catch (const InvalidArgument& e) {
        piece.rate_note[j] = fmt::format("{} Hz: {}", hz, e.what());
      }
    });
  }
}

// The rows that come from the jobs' results, in the order of the rates.
void finish_sensitivity(SensitivityPieces& piece, const robot::RobotProfile& base) {
  Sensitivity& s = *piece.s;
  for (size_t j = 0; j < s.rates.size(); ++j) {
    if (piece.own_rate[j]) {
      const auto own = std::find(s.delays.begin(), s.delays.end(), base.computation_delay);
      s.roa_by_rate.push_back(s.roa_by_delay[static_cast<size_t>(own - s.delays.begin())]);
    } else if (!piece.rate_note[j].empty()) {
      s.roa_by_rate.push_back(std::nullopt);
      s.notes.push_back(piece.rate_note[j]);
    } else {
      s.roa_by_rate.push_back(piece.rate_roa[j]);
    }
  }
}

// The verdict's profile and, with a Monte Carlo, the kit profile: the Monte Carlo runs under it
// whatever the verdict's profile; without one the kit profile is not made, so the ideal profile is
// not held to the kit's computation delay.
struct Profiles {
  robot::RobotProfile nominal;
  std::optional<robot::RobotProfile> kit;
  LimitsPtr kit_limits;  // the Monte Carlo robots' own limits under the kit profile
};

Profiles profiles_of(const plant::RobotSource& robot, const VerdictOptions& options) {
  const plant::TimingParameters& t = robot.hardware.timing;
  Profiles out{profile_of(robot, options, ts_option(options.ts),
                          fmt::format("use --ts {} or more, or --profile ideal (no delay)",
                                      t.computation_delay + t.computation_jitter)),
               std::nullopt, nullptr};
  if (options.monte_carlo > 0) {
    VerdictOptions kit_options = options;
    kit_options.profile = "kit";
    out.kit = profile_of(
        robot, kit_options, ts_option(options.ts) + " with --monte-carlo",
        fmt::format("the Monte Carlo runs the kit profile: use --ts {} or more, or no --monte-carlo",
                    t.computation_delay + t.computation_jitter));
  }
  return out;
}

// The profiles of the scenarios, in the order of Verdict::scenarios.
struct ScenarioProfiles {
  std::vector<robot::RobotProfile> profiles;
  std::vector<bool> is_nominal;   // the scenario's value is the nominal one: its runs are the nominal runs
  std::vector<LimitsPtr> limits;  // per scenario, the Monte Carlo robots' own limits (none when nominal)
};

// The Monte Carlo limits of the last of `s.profiles`: none for a nominal scenario (its runs are the
// nominal ones), those of the kit profile or of an earlier scenario with the same limits (a sensor,
// jitter or sampling scenario), else computed.
LimitsPtr scenario_limits(const ScenarioProfiles& s, const plant::Motorcycle& m, const Profiles& nominal,
                          const VerdictOptions& options, double lean) {
  if (s.is_nominal.back() || options.monte_carlo <= 0) return nullptr;
  const robot::RobotProfile& p = s.profiles.back();
  if (nominal.kit && robot::same_limits(p, *nominal.kit)) return nominal.kit_limits;
  for (size_t j = 0; j + 1 < s.profiles.size(); ++j)
    if (s.limits[j] && robot::same_limits(p, s.profiles[j])) return s.limits[j];
  return monte_carlo_limits_of(m, p, options, lean);
}

// The scenarios (kit profile): each one's profile, and its limits in out.scenarios. A scenario
// whose delay does not fit the period is an error of the robot file's sets, named as such.
ScenarioProfiles add_scenarios(Verdict& out, const plant::RobotSource& robot, const plant::Motorcycle& m,
                               const VerdictOptions& options, const Profiles& profiles, double lean) {
  ScenarioProfiles s;
  if (options.profile != "kit" || !options.scenarios) return s;
  for (const plant::Scenario& sc : plant::expand_scenarios(robot.hardware, robot.scenarios)) {
    plant::RobotHardware nominal = robot.hardware;
    s.is_nominal.push_back(*plant::find_hardware_key(sc.key)->field(nominal) == sc.value);
    plant::RobotSource variant = robot;
    variant.hardware = sc.hardware;
    s.profiles.push_back(
        profile_of(variant, options, fmt::format("[scenarios] {} at --ts {} s", sc.name, options.ts),
                   "use a larger --ts, --no-scenarios, or change the scenario set in the robot file"));
    out.scenarios.push_back({sc.name, sc.key, sc.value, limits_of(m, s.profiles.back(), options)});
    s.limits.push_back(scenario_limits(s, m, profiles, options, lean));
  }
  return s;
}

// The kit profile's hardware numbers, each with its source and the values its scenarios give it.
void add_hardware(Verdict& out, const plant::RobotSource& robot, const VerdictOptions& options) {
  if (options.profile != "kit") return;
  plant::RobotHardware hw = robot.hardware;  // the key table hands out mutable pointers
  for (const plant::HardwareKey& k : plant::hardware_keys()) {
    HardwareNumber h{k.table, k.key, k.unit, *k.field(hw), plant::provenance(robot, k.key)};
    if (options.scenarios)
      for (const plant::ScenarioSet& set : robot.scenarios)
        if (set.key == k.key) h.scenario_values = set.values;
    out.hardware.push_back(std::move(h));
  }
}

// The ROA scans stop at the from-rest limit: no input within the actuator's limit brings the
// robot up from a larger lean, whatever the rate, delay or noise (they only take from it). The
// limit lies within the limit search's resolution above the value found (its bracket's lower end).
std::optional<double> scan_bound(const VerdictLimits& limits) {
  if (!limits.from_rest) return std::nullopt;
  return *limits.from_rest + robot::LimitOptions{}.resolution;
}

// The variants of the study's designs on the robot: the continuous gains run digitally and the
// redesign, each where the digital study has one; a design with neither is skipped with its note.
void add_variants(Verdict& out, const Reproduction& r) {
  for (const DigitalResult& d : r.digital) {
    bool any = false;
    if (d.controller) {
      out.designs.push_back({d.id, Gains::kContinuous, *d.controller, d.discrete.spectral_radius});
      any = true;
    }
    if (d.redesign) {
      out.designs.push_back(
          {d.id, Gains::kRedesign, d.redesign->controller, d.redesign->discrete.spectral_radius});
      any = true;
    }
    if (!any) out.skipped.push_back({d.id, d.discrete.note});
  }
  out.digital = r.digital;
}

// Every variant on its own, spread over the threads; results in study order whatever the count,
// and the error of the first variant (in study order) that fails.
void evaluate_variants(Verdict& out, const plant::Motorcycle& m, const Profiles& profiles,
                       const lti::StateSpace& plant_model, const VerdictOptions& options,
                       const std::optional<double>& roa_bound) {
  std::mutex progress_mutex;
  size_t done = 0;
  ParallelJobs jobs(out.designs.size(), thread_count(options.threads), [&](size_t k) {
    try {
      evaluate(out.designs[k], m, profiles.nominal, profiles.kit, profiles.kit_limits, plant_model, options,
               roa_bound);
    } catch (const Error& e) {  // a programming error keeps its type
      throw InvalidArgument(
          fmt::format("{} ({}): {}", out.designs[k].id, to_string(out.designs[k].gains), e.what()));
    }
    if (options.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(++done, out.designs.size());
    }
  });
  jobs.wait();
}

bool eligible(const VerdictDesign& v) {
  return robot::stays_up(v.from_2deg.outcome) && v.spectral_radius < 1.0 &&
         (!v.monte_carlo || near_upright_up_fraction(*v.monte_carlo) >= kRobustFraction);
}

// The search over the scenarios, carried from one variant to the next.
struct ScenarioSearch {
  const std::vector<VerdictScenario>* scenarios;
  const ScenarioProfiles* profiles;
  const plant::Motorcycle* m;
  const VerdictOptions* options;
  std::vector<double> hardness;  // per scenario, the lowest ROA any variant had there
  double best_worst = -1.0;      // the widest worst case of the variants run so far
  size_t run = 0;                // the variants run so far
};

// The scenarios todo[first, first + n) of `v`, in parallel; then each one's ROA lowers the
// scenario's hardness and may be the variant's worst case.
void run_batch(VerdictDesign& v, const std::vector<size_t>& todo, size_t first, size_t n, ScenarioSearch& s) {
  const VerdictOptions& options = *s.options;
  ParallelJobs sj(n, thread_count(options.threads), [&](size_t i) {
    const size_t j = todo[first + i];
    const VerdictScenario& sc = (*s.scenarios)[j];
    try {
      // The same profile and noise streams give the nominal runs again: reuse them.
      v.scenarios[j] = s.profiles->is_nominal[j] ? ScenarioRun{true, v.roa, v.from_2deg, v.monte_carlo}
                                                 : run_scenario(v, *s.m, s.profiles->profiles[j], options,
                                                                scan_bound(sc.limits), s.profiles->limits[j]);
      v.scenarios[j].run = true;
    } catch (const Error& e) {
      throw InvalidArgument(
          fmt::format("{} ({}) under [scenarios] {}: {}", v.id, to_string(v.gains), sc.name, e.what()));
    }
  });
  sj.wait();
  for (size_t i = 0; i < n; ++i) {
    const size_t j = todo[first + i];
    s.hardness[j] = std::min(s.hardness[j], v.scenarios[j].roa.roa);
    if (v.scenarios[j].roa.roa < v.worst_roa) {
      v.worst_roa = v.scenarios[j].roa.roa;
      v.worst_scenario = j;
    }
  }
}

// One variant under the scenarios, unless its nominal ROA is already below the best worst case.
// The scenarios run in batches of the thread count, the hardest so far (the lowest ROA any variant
// had there) first; once one is below the best worst case the variant cannot win, and the rest are
// not run (with all_scenarios they are).
void run_under_scenarios(VerdictDesign& v, ScenarioSearch& s) {
  const VerdictOptions& options = *s.options;
  if (!options.all_scenarios && s.run > 0 && v.roa.roa < s.best_worst) {
    v.scenarios_note = fmt::format(
        "not run under the scenarios: its nominal ROA {:.3f}° is below the best worst case {:.3f}°, and "
        "a "
        "worst case is never above the nominal one",
        v.roa.roa / kDeg, s.best_worst / kDeg);
    return;
  }
  v.scenarios.assign(s.profiles->profiles.size(), ScenarioRun{});
  std::vector<size_t> todo(s.profiles->profiles.size());
  for (size_t j = 0; j < todo.size(); ++j) todo[j] = j;
  std::stable_sort(todo.begin(), todo.end(),
                   [&](size_t a, size_t b) { return s.hardness[a] < s.hardness[b]; });
  const size_t batch = static_cast<size_t>(thread_count(options.threads));
  for (size_t first = 0; first < todo.size(); first += batch) {
    const size_t n = std::min(batch, todo.size() - first);
    run_batch(v, todo, first, n, s);
    if (!options.all_scenarios && s.run > 0 && v.worst_roa < s.best_worst && first + n < todo.size()) {
      v.scenarios_complete = false;
      v.scenarios_note = fmt::format(
          "stopped after {} of the {} scenarios: under {} its ROA {:.3f}° is below the best worst case "
          "{:.3f}°, so it cannot win (its worst case is at most that)",
          first + n, todo.size(), (*s.scenarios)[*v.worst_scenario].name, v.worst_roa / kDeg,
          s.best_worst / kDeg);
      break;
    }
  }
  s.best_worst = std::max(s.best_worst, v.worst_roa);
  ++s.run;
}

// The scenarios, eligible variants first by nominal region of attraction (widest first): a
// variant's worst case is at most its nominal ROA, so once that is below the best worst case found
// the rest cannot win (they are run all the same with all_scenarios).
void run_scenarios(Verdict& out, const ScenarioProfiles& profiles, const plant::Motorcycle& m,
                   const VerdictOptions& options) {
  if (out.scenarios.empty()) return;
  std::vector<size_t> candidates;
  for (size_t k = 0; k < out.designs.size(); ++k) {
    if (eligible(out.designs[k])) {
      candidates.push_back(k);
    } else {
      out.designs[k].scenarios_note = "not run under the scenarios: not eligible on the nominal robot";
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [&](size_t a, size_t b) {
    const VerdictDesign &x = out.designs[a], &y = out.designs[b];
    if (x.roa.roa != y.roa.roa) return x.roa.roa > y.roa.roa;
    return x.from_2deg.rms_voltage < y.from_2deg.rms_voltage;
  });
  ScenarioSearch s{&out.scenarios, &profiles, &m, &options,
                   std::vector<double>(profiles.profiles.size(), std::numeric_limits<double>::infinity())};
  for (size_t k : candidates) run_under_scenarios(out.designs[k], s);
}

// The ranking of the rule: the eligible variants first, run under every scenario before those
// that were not (whose worst case is unknown, at most their nominal one), each group by worst
// region of attraction (widest first), then RMS voltage from 2° (lowest first).
std::vector<size_t> ranking(const Verdict& out) {
  const auto rank_group = [&](const VerdictDesign& v) {
    if (!eligible(v)) return 2;
    return out.scenarios.empty() || !v.scenarios.empty() ? 0 : 1;
  };
  std::vector<size_t> order(out.designs.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const VerdictDesign &x = out.designs[a], &y = out.designs[b];
    if (rank_group(x) != rank_group(y)) return rank_group(x) < rank_group(y);
    if (x.worst_roa != y.worst_roa) return x.worst_roa > y.worst_roa;
    return x.from_2deg.rms_voltage < y.from_2deg.rms_voltage;
  });
  return order;
}

// The best variants of the ranking against delay and rate, their pieces spread over the threads.
void add_sensitivity(Verdict& out, const std::vector<size_t>& order, const plant::RobotSource& robot,
                     const Reproduction& r, const plant::Motorcycle& m, const VerdictOptions& options,
                     const std::optional<double>& roa_bound) {
  out.sensitivity.resize(std::min(order.size(), size_t(kSensitivityVariants)));
  const robot::RobotProfile base = profile_of(robot, options, ts_option(options.ts), "");
  std::vector<SensitivityPieces> pieces(out.sensitivity.size());
  std::vector<robot::RobotController> controllers;
  controllers.reserve(out.sensitivity.size());
  std::vector<std::function<void()>> jobs;
  for (size_t i = 0; i < out.sensitivity.size(); ++i) {
    const VerdictDesign& v = out.designs[order[i]];
    pieces[i].s = &out.sensitivity[i];
    controllers.emplace_back(v.controller, base.v_max);
    sensitivity_jobs(pieces[i], controllers.back(), v, robot, r, m, base, options, roa_bound, jobs);
  }
  ParallelJobs sensitivity(jobs.size(), thread_count(options.threads), [&](size_t k) { jobs[k](); });
  sensitivity.wait();
  for (SensitivityPieces& piece : pieces) finish_sensitivity(piece, base);
}

}  // namespace

std::string recommendation_rule() {
  return "among the variants whose linear sampled-data loop is stable (ρ < 1) and that keep the nominal "
         "robot up from 2° (balanced, or a limit cycle within 1°; with a Monte Carlo, at least 99 % of its "
         "robots that start within ±2°), the widest worst-case region "
         "of attraction over the nominal robot and the robot file's scenarios (the kit profile; the nominal "
         "one alone otherwise); ties go to the lower RMS voltage from 2°";
}

Verdict verdict(const plant::RobotSource& robot, std::string_view study_text, const std::string& origin,
                const VerdictOptions& options) {
  check_options(options);
  if (!robot.robot) {
    throw InvalidArgument(fmt::format(
        "{}: the verdict runs the nonlinear equations (2.6)-(2.12), which need the physical parameters of a "
        "[robot] table; this file gives only the matrices of a [model]",
        robot.origin));
  }
  Verdict out{robot, origin, options};
  const plant::Motorcycle m(*robot.robot);
  Profiles profiles = profiles_of(robot, options);
  ReproduceOptions ro;
  ro.ts = options.ts;
  const Reproduction r = reproduce(robot, study_text, origin, ro);

  out.limits = limits_of(m, profiles.nominal, options);
  const std::optional<double> roa_bound = scan_bound(out.limits);
  const double lean_cap = monte_carlo_lean_cap(roa_bound, options);
  if (profiles.kit) profiles.kit_limits = monte_carlo_limits_of(m, *profiles.kit, options, lean_cap);
  const ScenarioProfiles scenario_profiles = add_scenarios(out, robot, m, options, profiles, lean_cap);
  add_hardware(out, robot, options);
  add_variants(out, r);
  evaluate_variants(out, m, profiles, r.model.sys, options, roa_bound);
  run_scenarios(out, scenario_profiles, m, options);
  const std::vector<size_t> order = ranking(out);
  if (!order.empty() && eligible(out.designs[order.front()])) out.recommended = order.front();
  if (options.sensitivity) add_sensitivity(out, order, robot, r, m, options, roa_bound);
  if (out.recommended) {
    const VerdictDesign& b = out.designs[*out.recommended];
    const double bound = *out.limits.from_rest;
    out.why = fmt::format(
        "{}: {} ({}) recovers from every lean of the {:.3g}° grid up to {:.3f}° on the nominal robot, {:.1f} "
        "% "
        "of the from-rest limit {:.3f}° that no controller can pass",
        recommendation_rule(), b.id, to_string(b.gains), b.roa.resolution / kDeg, b.roa.roa / kDeg,
        100.0 * b.roa.roa / bound, bound / kDeg);
    if (out.limits.from_rest_dead_start) {
      out.why += fmt::format(" ({:.1f} % of {:.3f}°, the bound with the runs' dead start)",
                             100.0 * b.roa.roa / *out.limits.from_rest_dead_start,
                             *out.limits.from_rest_dead_start / kDeg);
    }
    if (!out.scenarios.empty()) {
      out.why += fmt::format(
          "; over the {} scenarios its worst case is {:.3f}° ({})", out.scenarios.size(), b.worst_roa / kDeg,
          b.worst_scenario ? out.scenarios[*b.worst_scenario].name : std::string("nominal"));
    }
  } else {
    out.why = "no variant meets the rule";
  }
  return out;
}

RunResult run_variant(const plant::RobotSource& robot, std::string_view study_text, const std::string& origin,
                      const RunOptions& options) {
  VerdictOptions vo;
  vo.ts = options.ts;
  vo.profile = options.profile;
  vo.horizon = options.horizon;
  vo.substeps = options.substeps;
  vo.seed = options.seed;
  check_options(vo);
  if (!options.x0.allFinite()) {
    throw InvalidArgument("--theta-deg, --theta-dot, --omega: the initial state must be finite");
  }
  if (!(std::abs(options.x0(0)) < vo.roa.fall_angle)) {
    throw InvalidArgument(fmt::format(
        "--theta-deg is {}: the initial lean must be below the fall angle, {}° (the robot has fallen there)",
        options.x0(0) / kDeg, vo.roa.fall_angle / kDeg));
  }
  if (!robot.robot) {
    throw InvalidArgument(fmt::format(
        "{}: a run simulates the nonlinear equations (2.6)-(2.12), which need the physical parameters of a "
        "[robot] table; this file gives only the matrices of a [model]",
        robot.origin));
  }
  const robot::RobotProfile profile = profile_of(
      robot, vo, ts_option(options.ts),
      fmt::format("use --ts {} or more, or --profile ideal (no delay)",
                  robot.hardware.timing.computation_delay + robot.hardware.timing.computation_jitter));
  ReproduceOptions ro;
  ro.ts = options.ts;
  const Reproduction r = reproduce(robot, study_text, origin, ro);
  const DigitalResult* d = nullptr;
  std::string ids;
  for (const auto& x : r.digital) {
    if (x.id == options.design) d = &x;
    ids += (ids.empty() ? "" : ", ") + x.id;
  }
  if (d == nullptr) {
    throw InvalidArgument(
        fmt::format("--design: '{}' is not a design of {} (one of: {})", options.design, origin, ids));
  }
  RunResult out;
  out.id = d->id;
  out.gains = options.gains.value_or(default_gains(*d));
  const design::DigitalController* c = &select_controller(*d, out.gains);
  out.method = c->method;
  out.profile = profile;
  out.fall_angle = vo.roa.fall_angle;
  out.noise_key = robot::RobotNoise::stream_key(options.seed, 0);
  robot::RobotRunOptions record;
  record.fall_angle = vo.roa.fall_angle;
  record.record_trajectory = true;
  out.run_options = record;
  robot::RobotController controller(*c, profile.v_max);
  const plant::Motorcycle m(*robot.robot);
  out.run = robot::simulate_robot<float>(m, profile, controller, options.x0, options.horizon, out.noise_key,
                                         record);
  return out;
}

}  // namespace motobalance::study
