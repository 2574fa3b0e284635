// The physical bound of a Monte Carlo: each drawn robot's own from-rest limit under the profile its
// run uses, which no controller passes (robot::from_rest_limit), so that the robots started beyond
// their own limit can be counted out of what any design could balance (docs/robust.md).
#pragma once

#include <cstdint>
#include <vector>

#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/monte_carlo.hpp"
#include "motobalance/robot/robot_limits.hpp"
#include "motobalance/robot/robot_profile.hpp"

namespace motobalance::robot {

/// The limit options of a Monte Carlo run under `profile`, as the verdict's limits use them: the
/// bound |u| ≤ profile.v_limit() (the largest voltage its actuator applies) and the dead start
/// dead_time = profile.computation_delay (0 V until the first command acts; with a jitter the first
/// command acts at the delay or later, and a longer dead start only lowers the limit, so the limit
/// found stays an upper bound of the run's), without the bang-bang recovery, and the search capped
/// at `search_max` (LimitOptions::search_max; 0: not capped).
LimitOptions monte_carlo_limit_options(const RobotProfile& profile, double search_max = 0.0);

/// Robot `index`'s own from-rest limit: robot::from_rest_limit of
/// RobotPlant(Motorcycle(monte_carlo_draw(nominal, options, index).parameters),
/// plant_options(profile)) with monte_carlo_limit_options(profile, options.theta0_max), a function
/// of (nominal, profile, seed, spread, theta0_max, index) alone (fixed_lean, robots and threads do
/// not change it). The search asks only about the leans the Monte Carlo draws: a robot that
/// recovers from theta0_max is `capped` there (one push), the others are bisected below it. From
/// rest at |θ_0| ≥ its `upper` (not capped) no input history with |u| ≤ v_limit brings that robot
/// upright; by the plant's symmetry (θ, θ̇, ω, u) → −(θ, θ̇, ω, u) this holds for either sign of the
/// lean. Throws as monte_carlo_draw, validate(RobotProfile) and from_rest_limit.
FromRestLimit monte_carlo_limit(const plant::RobotParameters& nominal, const RobotProfile& profile,
                                const MonteCarloOptions& options, std::uint64_t index);

/// The own limits of the robots 0 .. options.robots − 1 of a Monte Carlo, computed once and shared
/// by every controller run on the same robots (the same nominal, profile, seed and spread, and a
/// lean range up to `theta0_max`, the search's cap). Radians.
/// - `recovers[i]`: FromRestLimit::theta0 of robot i, the largest lean found to recover (theta0_max
///   for a robot that recovers from it);
/// - `beyond[i]`: FromRestLimit::upper, the smallest lean found not to (+∞ for a robot that
///   recovers from theta0_max): robot i started at |θ_0| ≥ beyond[i] is beyond its limit
///   (recovers[i] < beyond[i] ≤ recovers[i] + resolution otherwise);
/// - `upper_bound`: the profile's driver shuts down at its limit; the limits are those of a limiting
///   driver, upper bounds (FromRestLimit::upper_bound): a robot counted beyond stays beyond, a robot
///   counted within may not be;
/// - the inputs they belong to (`seed`, `spread`, `theta0_max`, and the profile's `v_max` and
///   `dead_time`), which monte_carlo checks (a Monte Carlo of leans beyond theta0_max is refused).
struct MonteCarloLimits {
  std::uint64_t seed = 0;
  double spread = 0.0;
  double theta0_max = 0.0;
  double v_max = 0.0;
  double dead_time = 0.0;
  bool upper_bound = false;
  std::vector<double> recovers;
  std::vector<double> beyond;
};

/// monte_carlo_limit of every robot of `options`, on options.threads threads (the result does not
/// depend on their number), options.progress called as monte_carlo calls it. Throws as
/// monte_carlo_limit and validate(MonteCarloOptions).
MonteCarloLimits monte_carlo_limits(const plant::RobotParameters& nominal, const RobotProfile& profile,
                                    const MonteCarloOptions& options);

/// True when the Monte Carlo limits under `a` are those under `b`: the same plant (plant_options:
/// motor, frame, friction, power chain), voltage limit and computation delay (the dead start). The
/// sensors, the jitter and the sampling do not enter the limits.
bool same_limits(const RobotProfile& a, const RobotProfile& b);

}  // namespace motobalance::robot
