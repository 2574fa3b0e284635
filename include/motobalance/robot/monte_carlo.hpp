// Monte Carlo robustness of a controller on the simulated robot: N robots whose physical
// parameters are drawn around the nominal ones, each run from a random lean with the controller
// designed for the nominal robot; the fraction that balances, with its confidence interval.
#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <type_traits>
#include <vector>

#include "motobalance/core/parallel.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/robot_batch.hpp"
#include "motobalance/robot/robot_sim.hpp"

namespace motobalance::robot {

struct MonteCarloLimits;  // robot/monte_carlo_limits.hpp

/// The largest number of robots of one Monte Carlo. At N = 10^5 the 95 % interval of a balanced
/// fraction near 0.99 is already +-0.06 %, and a kit robot costs about 1-1.6 ms of one core, so a
/// variant takes minutes there: a larger N buys no precision a verdict uses, only hours and the
/// memory of one MonteCarloRun (40 bytes) per robot.
inline constexpr long kMaxMonteCarloRobots = 100000;

/// The Monte Carlo's inputs (docs/contract.md, "Verdict", `monte_carlo`).
/// - `robots` N in [1, kMaxMonteCarloRobots].
/// - `spread` in [0, 1): every physical parameter of plant::RobotParameters (m_r, m_w, l_AB, l_AC,
///   I_r_B, I_w_C, K_e = K_t, R_m) is drawn independently and uniformly in nominal (1 ± spread);
///   K_e and K_t are one draw used for both (in SI units they are the same constant of the motor).
///   g and V_max stay nominal (gravity is not a property of the robot; the voltage limit is the
///   profile's).
/// - `theta0_max` (rad) in [0, run.fall_angle): the initial lean is uniform in ±theta0_max, from
///   rest (θ̇ = ω = 0); with `fixed_lean` every robot starts at +theta0_max.
/// - `horizon` (s), `run`: as simulate_robot.
/// - `seed`: robot i's parameters, lean and noise come from the stream
///   RobotNoise(RobotNoise::stream_key(seed, i)) (robot::monte_carlo_draw), so the numbers do not
///   depend on the number of threads or on how the robots are split among them.
/// - `threads` >= 1 (default: the hardware's).
/// - `batched`: run the robots lanes-at-a-time (robot::RobotBatch) when the controller is an
///   embedded::StateFeedback<T, 3> and RobotBatch::supports the profile (the ideal profile);
///   false forces simulate_robot for every robot.
/// - `progress`: when set, called from the calling thread (never concurrently) with the number of
///   robots done and N, about every 0.1 s and once at the end. The library prints nothing.
/// - `limits`: when set, the robots' own from-rest limits (robot::monte_carlo_limits of the same
///   nominal, profile, seed and spread, at least N robots, searched up to a theta0_max at least
///   this one's): the result then has its MonteCarloResult::bound and each run its
///   MonteCarloRun::beyond_limit.
struct MonteCarloOptions {
  long robots = 1000;
  double spread = 0.2;
  double theta0_max = 2.0 * 0.017453292519943295;
  bool fixed_lean = false;
  double horizon = 10.0;
  std::uint64_t seed = 1;
  int threads = thread_count(0);  // one per hardware thread
  bool batched = true;
  RobotRunOptions run{};
  std::function<void(long done, long total)> progress;
  std::shared_ptr<const MonteCarloLimits> limits;
};

/// Robot i of a Monte Carlo: its parameters, its initial lean (rad) and the seed of its run's
/// sensor noise.
struct MonteCarloDraw {
  plant::RobotParameters parameters;
  double theta0 = 0.0;
  std::uint64_t noise_seed = 0;
};

/// Robot `index` of the Monte Carlo `options` around `nominal`, a function of (seed, index) alone:
/// from RobotNoise r(RobotNoise::stream_key(seed, index)), in this order, u = r.uniform() for
/// m_r, m_w, l_AB, l_AC, I_r_B, I_w_C, K_e (= K_t), R_m (each nominal (1 + spread (2u − 1))), then
/// one for θ_0 = theta0_max (2u − 1) (drawn, and ignored, with fixed_lean), then noise_seed =
/// r.next(). Throws as validate(MonteCarloOptions).
MonteCarloDraw monte_carlo_draw(const plant::RobotParameters& nominal, const MonteCarloOptions& options,
                                std::uint64_t index);

/// Throws InvalidArgument naming the option: robots not in [1, kMaxMonteCarloRobots], spread not in [0, 1),
/// theta0_max not in [0, run.fall_angle), horizon not finite and > 0, threads < 1.
void validate(const MonteCarloOptions& options);

/// A binomial proportion's confidence interval.
struct ProportionInterval {
  double low = 0.0, high = 1.0;
};

/// The Wilson score interval of k successes in n trials at the normal quantile z (1.959963984540054
/// for 95 %): with p = k/n,
///   (p + z²/(2n) ± z sqrt(p(1 − p)/n + z²/(4n²))) / (1 + z²/n),
/// E. B. Wilson, "Probable inference, the law of succession, and statistical inference", J. Amer.
/// Statist. Assoc. 22 (1927) 209-212; recommended over the Wald interval by Brown, Cai & DasGupta,
/// "Interval estimation for a binomial proportion", Statist. Sci. 16 (2001) 101-133. It stays in
/// [0, 1] and is not empty at k = 0 or k = n. Throws InvalidArgument unless 0 <= k <= n, n >= 1.
ProportionInterval wilson_interval(long k, long n, double z = 1.959963984540054);

/// One robot's result.
struct MonteCarloRun {
  double theta0 = 0.0;  ///< rad, its initial lean
  RobotOutcome outcome = RobotOutcome::kDrifting;
  bool beyond_limit = false;      ///< |θ_0| ≥ its own from-rest limit (with MonteCarloOptions::limits)
  double max_abs_theta = 0.0;     ///< rad (RobotSummary)
  std::optional<double> fell_at;  ///< s
};

/// What the robots' own limits say of a Monte Carlo (MonteCarloOptions::limits). `beyond_limit`
/// robots started at |θ_0| at or beyond their own from-rest limit: no controller balances them, nor
/// keeps them up, so no design's balanced or up fraction on these robots can exceed
/// `fraction` = (N − beyond_limit) / N; `interval` is its 95 % Wilson interval, that of the share of
/// robots (of this spread and lean range) that any design could balance. Among the
/// `within_limit` = N − beyond_limit others, `balanced` settled and `up` stayed up, with their
/// fractions and intervals (empty when within_limit is 0).
struct MonteCarloBound {
  long beyond_limit = 0;
  double fraction = 1.0;
  ProportionInterval interval;
  long within_limit = 0, balanced = 0, up = 0;
  std::optional<double> balanced_fraction;
  std::optional<ProportionInterval> balanced_interval;
  std::optional<double> up_fraction;
  std::optional<ProportionInterval> up_interval;
};

/// The Monte Carlo's result: counts, the balanced fraction with its 95 % Wilson interval, and
/// every robot's run in index order (for histograms). `balanced` counts the settled robots alone;
/// `up` = balanced + limit_cycle those that stayed up (robot::stays_up), with its own fraction and
/// interval.
struct MonteCarloResult {
  long robots = 0, balanced = 0, fell = 0, drifting = 0, limit_cycle = 0, up = 0;
  double balanced_fraction = 0.0;
  ProportionInterval interval;  ///< 95 % Wilson score interval of balanced_fraction
  double up_fraction = 0.0;
  ProportionInterval up_interval;  ///< 95 % Wilson score interval of up_fraction
  double spread = 0.0;
  double theta0_max = 0.0;  ///< rad, the initial leans' range (MonteCarloOptions::theta0_max)
  std::uint64_t seed = 0;
  bool batched = false;                  ///< true when robot::RobotBatch ran the robots
  std::optional<MonteCarloBound> bound;  ///< with MonteCarloOptions::limits
  std::vector<MonteCarloRun> runs;
};

namespace detail {
/// The counts, fraction and interval of `runs`, and with options.limits the bound.
MonteCarloResult summarize(std::vector<MonteCarloRun> runs, const MonteCarloOptions& options, bool batched);
/// Throws InvalidArgument unless options.limits (when set) belong to these robots: the same seed
/// and spread, at least options.robots of them, searched up to options.theta0_max or beyond, and
/// the profile's v_limit and computation delay.
void check_limits(const MonteCarloOptions& options, const RobotProfile& profile);

template <class C>
struct IsStateFeedback3 : std::false_type {};
template <class T>
struct IsStateFeedback3<embedded::StateFeedback<T, 3>> : std::true_type {};
}  // namespace detail

/// The Monte Carlo of `controller` (the one designed for the nominal robot, as on a real robot:
/// every robot gets a copy, reset by simulate_robot) on robots drawn around `nominal`, each run
/// under `profile` (the verdict uses the kit profile) for options.horizon from [θ_0, 0, 0].
///
/// `Controller` needs to be copyable, with `void reset(const T*)` and `T step(const T*)` as
/// simulate_robot; T is its scalar. The robots run on options.threads threads, each robot's numbers
/// fixed by (seed, index), so the result is the same for any thread count. With options.batched,
/// an embedded::StateFeedback<T, 3> under a profile RobotBatch::supports runs lanes-at-a-time
/// (result.batched; the same runs to rounding, see RobotBatch). With options.limits, the bound
/// (MonteCarloResult::bound).
/// Throws as validate(MonteCarloOptions), detail::check_limits, plant::Motorcycle and simulate_robot.
template <class T = float, class Controller>
MonteCarloResult monte_carlo(const plant::RobotParameters& nominal, const RobotProfile& profile,
                             const Controller& controller, const MonteCarloOptions& options) {
  validate(options);
  validate(profile);
  detail::check_limits(options, profile);
  const plant::Motorcycle nominal_robot(nominal);  // validates the nominal parameters
  std::vector<MonteCarloRun> runs(static_cast<size_t>(options.robots));
  RobotRunOptions run_options = options.run;
  run_options.record_trajectory = false;  // only the summaries are kept
  const auto record = [&](long i, double theta0, const RobotSummary& s) {
    runs[static_cast<size_t>(i)] = MonteCarloRun{
        .theta0 = theta0, .outcome = s.outcome, .max_abs_theta = s.max_abs_theta, .fell_at = s.fell_at};
  };
  bool batched = false;
  if constexpr (detail::IsStateFeedback3<Controller>::value) {
    if (options.batched && RobotBatch::supports(profile) && options.run.push_time < 0) {
      batched = true;
      const RobotBatch prototype(profile, options.horizon, run_options);
      parallel_for(
          options.robots, RobotBatch::kWidth, options.threads,
          [&](long begin, long end) {
            RobotBatch batch = prototype;
            double theta0[RobotBatch::kWidth];
            for (long i = begin; i < end; ++i) {
              const MonteCarloDraw d = monte_carlo_draw(nominal, options, static_cast<std::uint64_t>(i));
              theta0[i - begin] = d.theta0;
              batch.add(plant::Motorcycle(d.parameters), Eigen::Vector3d(d.theta0, 0.0, 0.0));
            }
            const std::vector<RobotSummary> s = batch.run(controller);
            for (long i = begin; i < end; ++i)
              record(i, theta0[i - begin], s[static_cast<size_t>(i - begin)]);
          },
          options.progress);
    }
  }
  if (!batched) {
    parallel_for(
        options.robots, 8, options.threads,
        [&](long begin, long end) {
          for (long i = begin; i < end; ++i) {
            const MonteCarloDraw d = monte_carlo_draw(nominal, options, static_cast<std::uint64_t>(i));
            Controller c = controller;
            const RobotRun run = simulate_robot<T>(plant::Motorcycle(d.parameters), profile, c,
                                                   Eigen::Vector3d(d.theta0, 0.0, 0.0), options.horizon,
                                                   d.noise_seed, run_options);
            record(i, d.theta0, run.summary);
          }
        },
        options.progress);
  }
  return detail::summarize(std::move(runs), options, batched);
}

}  // namespace motobalance::robot
