// Every design of a study through the guaranteed margin over the robot's physical parameters, per
// linear scenario of the robot's timing, and through the nonlinear Monte Carlo at those spreads.
#include "motobalance/study/robust.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/parameter_box.hpp"
#include "motobalance/robot/monte_carlo_limits.hpp"
#include "motobalance/robot/robot_controller.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/robot/robust_margin.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::study {

namespace {

void check_options(const RobustOptions& o) {
  check_sampling_period("--ts", o.ts);
  if (o.profile != "ideal" && o.profile != "kit")
    throw InvalidArgument(fmt::format("--profile is '{}': it must be ideal or kit", o.profile));
  if (o.margin.box_budget < 1 || o.margin.box_budget > 1000000)
    throw InvalidArgument(fmt::format("--boxes is {}: it must lie in [1, 1000000]", o.margin.box_budget));
  if (!(std::isfinite(o.margin.tolerance) && o.margin.tolerance >= 1e-3 && o.margin.tolerance <= 0.5))
    throw InvalidArgument(fmt::format("--tolerance is {}: it must lie in [0.001, 0.5]", o.margin.tolerance));
  if (o.monte_carlo < 0 || o.monte_carlo > robot::kMaxMonteCarloRobots) {
    throw InvalidArgument(fmt::format("--mc is {}: it must lie in [0, {}] robots per spread", o.monte_carlo,
                                      robot::kMaxMonteCarloRobots));
  }
  for (const double s : o.spreads) {
    if (!(s >= 0 && s < 1)) throw InvalidArgument(fmt::format("--spread is {}: it must lie in [0, 1)", s));
  }
  if (!(std::isfinite(o.horizon) && o.horizon > 0 && o.horizon <= 600))
    throw InvalidArgument(fmt::format("--horizon is {} s: it must lie in (0, 600] s", o.horizon));
  if (o.threads < 0) throw InvalidArgument(fmt::format("--threads is {}: it must be >= 0", o.threads));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The margin of one controller under every linear scenario, and the design's summary of them.
void analyse(RobustDesign& out, const plant::RobotParameters& nominal, const design::DigitalController& c,
             const std::vector<LinearScenario>& scenarios, const sim::RobustMarginOptions& margin) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const LinearScenario& s : scenarios) {
    const auto t = std::chrono::steady_clock::now();
    RobustScenarioResult r{s, robot::spread_margin(nominal, c, s.delay, margin), 0.0};
    r.seconds = seconds_since(t);
    out.boxes += r.margin.boxes;
    out.scenarios.push_back(std::move(r));
  }
  for (size_t i = 0; i < out.scenarios.size(); ++i) {
    const sim::RobustMargin& m = out.scenarios[i].margin;
    if (m.guaranteed < out.scenarios[out.worst].margin.guaranteed) out.worst = i;
    if (m.counterexample && (!out.counterexample || m.counterexample->spread < out.counterexample->spread)) {
      out.counterexample = m.counterexample;
      out.counterexample_scenario = i;
    }
  }
  out.guaranteed = out.scenarios.empty() ? 0.0 : out.scenarios[out.worst].margin.guaranteed;
  out.seconds = seconds_since(t0);
}

// The robots' own from-rest limits per spread, computed the first time a spread is asked for: the
// robots of a spread are the same for every design (one seed, one profile).
class LimitsBySpread {
 public:
  LimitsBySpread(const plant::RobotParameters& nominal, const robot::RobotProfile& profile)
      : nominal_(nominal), profile_(profile) {}
  std::shared_ptr<const robot::MonteCarloLimits> at(const robot::MonteCarloOptions& mc) {
    auto& l = limits_[mc.spread];
    if (!l)
      l = std::make_shared<const robot::MonteCarloLimits>(robot::monte_carlo_limits(nominal_, profile_, mc));
    return l;
  }

 private:
  const plant::RobotParameters& nominal_;
  const robot::RobotProfile& profile_;
  std::map<double, std::shared_ptr<const robot::MonteCarloLimits>> limits_;
};

robot::MonteCarloResult monte_carlo_at(const plant::RobotParameters& nominal,
                                       const robot::RobotProfile& profile, const design::DigitalController& c,
                                       double spread, const RobustOptions& o, LimitsBySpread& limits) {
  robot::MonteCarloOptions mc;
  mc.robots = o.monte_carlo;
  mc.spread = spread;
  mc.horizon = o.horizon;
  mc.seed = o.seed;
  mc.threads = o.threads > 0 ? o.threads : thread_count(0);
  mc.limits = limits.at(mc);
  robot::MonteCarloResult r =
      robot::monte_carlo<float>(nominal, profile, robot::RobotController(c, profile.v_max), mc);
  r.runs.clear();  // the table reports the counts; a run's details are the verdict's
  return r;
}

}  // namespace

std::vector<LinearScenario> linear_scenarios(const plant::RobotSource& robot, const std::string& profile,
                                             double ts, std::vector<std::string>& notes) {
  if (profile != "kit") return {{"ideal: no delay", {0.0, 0.0}}};
  const plant::TimingParameters& t = robot.hardware.timing;
  std::vector<LinearScenario> out;
  const auto add = [&](const std::string& name, double delay, double jitter) {
    if (delay + jitter > ts) {
      notes.push_back(fmt::format("{}: delay {} s + jitter {} s exceeds Ts = {} s; not analysed", name, delay,
                                  jitter, ts));
      return;
    }
    out.push_back({name, {delay, delay + jitter}});
  };
  add("nominal", t.computation_delay, t.computation_jitter);
  for (const plant::Scenario& s : plant::expand_scenarios(robot.hardware, robot.scenarios)) {
    if (s.key != "computation_delay" && s.key != "computation_jitter") continue;
    add(s.name, s.hardware.timing.computation_delay, s.hardware.timing.computation_jitter);
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> nonlinear_scenarios(const plant::RobotSource& robot) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const plant::ScenarioSet& s : robot.scenarios) {
    if (s.key == "computation_delay" || s.key == "computation_jitter") continue;
    std::string why = "not part of the linear loop of the exact state (sensor, actuator or friction model)";
    if (s.key == "encoder_cpr") why = "encoder counts: the wheel speed is quantized (nonlinear)";
    if (s.key == "coulomb_friction") why = "Coulomb friction (nonlinear)";
    if (s.key == "driver_current_limit" || s.key == "boost_input_current_limit")
      why = "a current limit (a saturation, nonlinear)";
    if (s.key == "imu_output_age")
      why = "the IMU's age delays the measurement; the linear loop here measures the exact state at t_k";
    out.emplace_back(s.key, why);
  }
  return out;
}

RobustReport robust(const plant::RobotSource& robot, std::string_view study_text, const std::string& origin,
                    const RobustOptions& options) {
  check_options(options);
  if (!robot.robot) {
    throw InvalidArgument(fmt::format(
        "{}: the robust margin moves the physical parameters of a [robot] table; this file gives only the "
        "matrices of a [model]",
        robot.origin));
  }
  RobustReport out{robot, origin, options};
  for (const std::string_view n : plant::spread_parameter_names()) out.parameters.emplace_back(n);
  out.scenarios = linear_scenarios(robot, options.profile, options.ts, out.scenario_notes);
  if (out.scenarios.empty())
    throw InvalidArgument(
        fmt::format("--ts is {} s: no timing scenario of the robot fits in the period", options.ts));
  out.nonlinear = options.profile == "kit" ? nonlinear_scenarios(robot)
                                           : std::vector<std::pair<std::string, std::string>>{};
  ReproduceOptions ro;
  ro.ts = options.ts;
  const Reproduction r = reproduce(robot, study_text, origin, ro);
  for (const std::string& id : options.designs) {
    const bool known =
        std::any_of(r.digital.begin(), r.digital.end(), [&](const auto& d) { return d.id == id; });
    if (!known) throw InvalidArgument(fmt::format("--design: '{}' is not a design of {}", id, origin));
  }
  const robot::RobotProfile profile = options.profile == "kit"
                                          ? robot::kit_profile(robot.hardware, robot.robot->V_max, options.ts)
                                          : robot::ideal_profile(robot.robot->V_max, options.ts);
  LimitsBySpread limits(*robot.robot, profile);
  for (const DigitalResult& d : r.digital) {
    if (!options.designs.empty() &&
        std::find(options.designs.begin(), options.designs.end(), d.id) == options.designs.end())
      continue;
    RobustDesign row;
    row.id = d.id;
    row.gains = default_gains(d);
    const design::DigitalController* c = nullptr;
    try {
      c = &select_controller(d, row.gains);
    } catch (const InvalidArgument& e) {
      out.skipped.emplace_back(d.id, e.what());
      continue;
    }
    row.method = c->method;
    analyse(row, *robot.robot, *c, out.scenarios, options.margin);
    if (options.monte_carlo > 0) {
      row.monte_carlo.push_back({"guaranteed", row.guaranteed,
                                 monte_carlo_at(*robot.robot, profile, *c, row.guaranteed, options, limits)});
      for (const double s : options.spreads)
        row.monte_carlo.push_back(
            {"spread", s, monte_carlo_at(*robot.robot, profile, *c, s, options, limits)});
    }
    out.designs.push_back(std::move(row));
  }
  return out;
}

}  // namespace motobalance::study
