// Monte Carlo robustness: the draws of robot i, the thread pool that runs the robots, the counts
// and the Wilson interval.
#include "motobalance/robot/monte_carlo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/robot/monte_carlo_limits.hpp"

namespace motobalance::robot {

void validate(const MonteCarloOptions& o) {
  if (o.robots < 1)
    throw InvalidArgument(fmt::format("monte carlo: robots is {}: it must be at least 1", o.robots));
  if (o.robots > kMaxMonteCarloRobots) {
    throw InvalidArgument(
        fmt::format("monte carlo: robots is {}: it must be at most {}", o.robots, kMaxMonteCarloRobots));
  }
  if (!(o.spread >= 0 && o.spread < 1))
    throw InvalidArgument(fmt::format("monte carlo: spread is {}: it must be in [0, 1)", o.spread));
  if (!(o.theta0_max >= 0 && o.theta0_max < o.run.fall_angle)) {
    throw InvalidArgument(
        fmt::format("monte carlo: theta0_max is {} rad: it must be in [0, {}) (the fall angle)", o.theta0_max,
                    o.run.fall_angle));
  }
  if (!std::isfinite(o.horizon) || !(o.horizon > 0))
    throw InvalidArgument(
        fmt::format("monte carlo: horizon is {}: it must be finite and positive", o.horizon));
  if (o.threads < 1)
    throw InvalidArgument(fmt::format("monte carlo: threads is {}: it must be at least 1", o.threads));
}

MonteCarloDraw monte_carlo_draw(const plant::RobotParameters& nominal, const MonteCarloOptions& options,
                                std::uint64_t index) {
  validate(options);
  RobotNoise r(RobotNoise::stream_key(options.seed, index));
  const auto draw = [&](double v) { return v * (1.0 + options.spread * (2.0 * r.uniform() - 1.0)); };
  MonteCarloDraw d;
  d.parameters = nominal;
  plant::RobotParameters& p = d.parameters;
  p.m_r = draw(nominal.m_r);
  p.m_w = draw(nominal.m_w);
  p.l_AB = draw(nominal.l_AB);
  p.l_AC = draw(nominal.l_AC);
  p.I_r_B = draw(nominal.I_r_B);
  p.I_w_C = draw(nominal.I_w_C);
  // One motor constant: K_e (V s/rad) and K_t (N m/A) are equal in SI units.
  const double factor = 1.0 + options.spread * (2.0 * r.uniform() - 1.0);
  p.K_e = nominal.K_e * factor;
  p.K_t = nominal.K_t * factor;
  p.R_m = draw(nominal.R_m);
  const double lean = options.theta0_max * (2.0 * r.uniform() - 1.0);
  d.theta0 = options.fixed_lean ? options.theta0_max : lean;
  d.noise_seed = r.next();
  return d;
}

ProportionInterval wilson_interval(long k, long n, double z) {
  if (n < 1 || k < 0 || k > n)
    throw InvalidArgument(fmt::format("wilson interval: {} successes in {} trials", k, n));
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (p + z2 / (2.0 * nn)) / (1.0 + z2 / nn);
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / (1.0 + z2 / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace detail {

void check_limits(const MonteCarloOptions& o, const RobotProfile& profile) {
  if (!o.limits) return;
  const MonteCarloLimits& l = *o.limits;
  const LimitOptions lo = monte_carlo_limit_options(profile);
  const auto fail = [](const std::string& why) {
    throw InvalidArgument("monte carlo: the robots' limits were computed for other robots: " + why);
  };
  if (l.seed != o.seed) fail(fmt::format("seed {}, not {}", l.seed, o.seed));
  if (l.spread != o.spread) fail(fmt::format("spread {}, not {}", l.spread, o.spread));
  if (l.theta0_max > 0 && o.theta0_max > l.theta0_max)
    fail(fmt::format("leans up to {} rad, not {} rad", l.theta0_max, o.theta0_max));
  if (l.beyond.size() < static_cast<size_t>(o.robots) || l.recovers.size() != l.beyond.size())
    fail(fmt::format("{} robots, not {}", l.beyond.size(), o.robots));
  if (l.v_max != lo.v_max || l.dead_time != lo.dead_time) {
    fail(fmt::format("v_max {} V and dead start {} s, not the profile's {} V and {} s", l.v_max, l.dead_time,
                     lo.v_max, lo.dead_time));
  }
}

// The bound of `runs` against their robots' own limits (MonteCarloBound), marking each run.
MonteCarloBound bound_of(std::vector<MonteCarloRun>& runs, const MonteCarloLimits& limits) {
  MonteCarloBound b;
  for (size_t i = 0; i < runs.size(); ++i) {
    MonteCarloRun& run = runs[i];
    run.beyond_limit = std::abs(run.theta0) >= limits.beyond[i];
    if (run.beyond_limit) {
      ++b.beyond_limit;
      continue;
    }
    ++b.within_limit;
    if (run.outcome == RobotOutcome::kBalanced) ++b.balanced;
    if (stays_up(run.outcome)) ++b.up;
  }
  const long n = static_cast<long>(runs.size());
  b.fraction = static_cast<double>(n - b.beyond_limit) / static_cast<double>(n);
  b.interval = wilson_interval(n - b.beyond_limit, n);
  if (b.within_limit > 0) {
    const double within = static_cast<double>(b.within_limit);
    b.balanced_fraction = static_cast<double>(b.balanced) / within;
    b.balanced_interval = wilson_interval(b.balanced, b.within_limit);
    b.up_fraction = static_cast<double>(b.up) / within;
    b.up_interval = wilson_interval(b.up, b.within_limit);
  }
  return b;
}

MonteCarloResult summarize(std::vector<MonteCarloRun> runs, const MonteCarloOptions& options, bool batched) {
  MonteCarloResult r;
  r.robots = static_cast<long>(runs.size());
  r.theta0_max = options.theta0_max;
  for (const MonteCarloRun& run : runs) {
    switch (run.outcome) {
      case RobotOutcome::kBalanced:
        ++r.balanced;
        break;
      case RobotOutcome::kFell:
        ++r.fell;
        break;
      case RobotOutcome::kDrifting:
        ++r.drifting;
        break;
      case RobotOutcome::kLimitCycle:
        ++r.limit_cycle;
        break;
    }
  }
  r.balanced_fraction = static_cast<double>(r.balanced) / static_cast<double>(r.robots);
  r.interval = wilson_interval(r.balanced, r.robots);
  r.up = r.balanced + r.limit_cycle;
  r.up_fraction = static_cast<double>(r.up) / static_cast<double>(r.robots);
  r.up_interval = wilson_interval(r.up, r.robots);
  r.spread = options.spread;
  r.seed = options.seed;
  r.batched = batched;
  if (options.limits) r.bound = bound_of(runs, *options.limits);
  r.runs = std::move(runs);
  return r;
}

}  // namespace detail
}  // namespace motobalance::robot
