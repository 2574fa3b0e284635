// Each Monte Carlo robot's own from-rest limit under the profile its run uses: the same plant and
// limit options as the verdict's nominal limits, with robot i's drawn parameters.
#include "motobalance/robot/monte_carlo_limits.hpp"

#include <limits>

#include "motobalance/robot/robot_plant.hpp"
#include "motobalance/robot/robot_sim.hpp"

namespace motobalance::robot {

LimitOptions monte_carlo_limit_options(const RobotProfile& profile, double search_max) {
  validate(profile);
  LimitOptions lo;
  lo.v_max = profile.v_limit();
  lo.dead_time = profile.computation_delay;
  lo.recovery = false;  // only the bracket is compared with the leans
  lo.search_max = search_max;
  return lo;
}

FromRestLimit monte_carlo_limit(const plant::RobotParameters& nominal, const RobotProfile& profile,
                                const MonteCarloOptions& options, std::uint64_t index) {
  const MonteCarloDraw d = monte_carlo_draw(nominal, options, index);
  const RobotPlant plant(plant::Motorcycle(d.parameters), plant_options(profile));
  return from_rest_limit(plant, monte_carlo_limit_options(profile, options.theta0_max));
}

MonteCarloLimits monte_carlo_limits(const plant::RobotParameters& nominal, const RobotProfile& profile,
                                    const MonteCarloOptions& options) {
  validate(options);
  const LimitOptions lo = monte_carlo_limit_options(profile);
  MonteCarloLimits out;
  out.seed = options.seed;
  out.spread = options.spread;
  out.theta0_max = options.theta0_max;
  out.v_max = lo.v_max;
  out.dead_time = lo.dead_time;
  const size_t n = static_cast<size_t>(options.robots);
  out.recovers.resize(n);
  out.beyond.resize(n);
  std::vector<char> upper_bound(n, 0);  // per robot, so that the threads share nothing mutable
  parallel_for(
      options.robots, 4, options.threads,
      [&](long begin, long end) {
        for (long i = begin; i < end; ++i) {
          const FromRestLimit l = monte_carlo_limit(nominal, profile, options, static_cast<std::uint64_t>(i));
          out.recovers[static_cast<size_t>(i)] = l.theta0;
          out.beyond[static_cast<size_t>(i)] = l.capped ? std::numeric_limits<double>::infinity() : l.upper;
          upper_bound[static_cast<size_t>(i)] = l.upper_bound ? 1 : 0;
        }
      },
      options.progress);
  for (const char u : upper_bound) out.upper_bound = out.upper_bound || u != 0;
  return out;
}

bool same_limits(const RobotProfile& a, const RobotProfile& b) {
  const PlantOptions x = plant_options(a), y = plant_options(b);
  const plant::PowerParameters &p = x.power, &q = y.power;
  const bool same_power =
      !x.power_chain ||
      (p.cell_voltage == q.cell_voltage && p.cell_resistance == q.cell_resistance &&
       p.cell_max_current == q.cell_max_current && p.rail_voltage == q.rail_voltage &&
       p.boost_efficiency == q.boost_efficiency &&
       p.boost_input_current_limit == q.boost_input_current_limit &&
       p.driver_current_limit == q.driver_current_limit && p.driver_overcurrent == q.driver_overcurrent &&
       p.driver_retry_time == q.driver_retry_time);
  return x.motor_connected == y.motor_connected && x.clamped_frame == y.clamped_frame &&
         x.viscous_friction == y.viscous_friction && x.coulomb_friction == y.coulomb_friction &&
         x.coulomb_smoothing == y.coulomb_smoothing && x.power_chain == y.power_chain && same_power &&
         a.v_limit() == b.v_limit() && a.computation_delay == b.computation_delay;
}

}  // namespace motobalance::robot
