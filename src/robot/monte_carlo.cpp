// Monte Carlo robustness: the draws of robot i, the thread pool that runs the robots, the counts
// and the Wilson interval.
#include "motobalance/robot/monte_carlo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motobalance/core/error.hpp"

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
  r.runs = std::move(runs);
  return r;
}

}  // namespace detail
}  // namespace motobalance::robot
