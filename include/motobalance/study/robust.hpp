// The verdict's robustness question for every design of a study (docs/robust.md): the largest
// spread of the robot's physical parameters over which the linear sampled loop is guaranteed
// stable, the smallest spread with a known unstable robot, and the balanced fraction of the
// nonlinear robot at those spreads (Monte Carlo).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motobalance/plant/robot.hpp"
#include "motobalance/robot/monte_carlo.hpp"
#include "motobalance/sim/robust_margin.hpp"
#include "motobalance/study/digital.hpp"

namespace motobalance::study {

/// The options of `motobalance robust`.
/// - `ts`: the sampling period of the designs' digital controllers (s), as the verdict's --ts.
/// - `profile`: "ideal" (the command acts at the sample, no delay) or "kit" (the robot file's
///   computation delay and jitter, and its timing scenarios; the Monte Carlo runs the kit profile).
/// - `designs`: the design ids to analyse (empty: every design of the study).
/// - `margin`: the branch and bound's settings (sim::RobustMarginOptions).
/// - `monte_carlo`: robots per spread of the Monte Carlo (0: none), at x_guaranteed and at each of
///   `spreads`, with the robots' own from-rest limits (robot::monte_carlo_limits, once per spread:
///   MonteCarloResult::bound); `seed`, `horizon`, `threads` as robot::MonteCarloOptions.
struct RobustOptions {
  double ts = 0.01;
  std::string profile = "kit";
  std::vector<std::string> designs{};
  sim::RobustMarginOptions margin{};
  long monte_carlo = 0;
  std::vector<double> spreads{0.2, 0.4};
  std::uint64_t seed = 1;
  double horizon = 10.0;
  int threads = 0;
};

/// One linear scenario: its name and the command delay interval the linear loop has under it.
struct LinearScenario {
  std::string name;
  sim::CommandDelay delay;
};

/// The linear scenarios of a robot under a profile: "ideal" is one, no delay; "kit" is the
/// nominal timing ([computation_delay, computation_delay + computation_jitter] of [timing]) and
/// one per value of the robot's computation_delay and computation_jitter scenario sets (a value
/// beyond the period is left out with a note). The other scenario keys are not linear (listed by
/// nonlinear_scenarios).
std::vector<LinearScenario> linear_scenarios(const plant::RobotSource& robot, const std::string& profile,
                                             double ts, std::vector<std::string>& notes);

/// The robot's scenario keys the linear analysis leaves to the Monte Carlo, each with why.
std::vector<std::pair<std::string, std::string>> nonlinear_scenarios(const plant::RobotSource& robot);

/// One design's margin under one linear scenario, and what it cost (s of one core).
struct RobustScenarioResult {
  LinearScenario scenario;
  sim::RobustMargin margin;
  double seconds = 0.0;
};

/// The Monte Carlo of a design at one spread (runs dropped: the counts, fractions and intervals).
struct RobustMonteCarlo {
  std::string at;  ///< "guaranteed" or "spread"
  double spread = 0.0;
  robot::MonteCarloResult result;
};

/// One design: the controller analysed (its default gains, as `export`), per scenario its margin,
/// the worst scenario (the smallest x_guaranteed; ties to the smaller counterexample) and the
/// design's margin `guaranteed` (their minimum) and `counterexample` (the smallest counterexample
/// over the scenarios, with its scenario), and the Monte Carlo rows.
struct RobustDesign {
  std::string id;
  Gains gains = Gains::kContinuous;
  std::string method;
  std::vector<RobustScenarioResult> scenarios{};
  size_t worst = 0;
  double guaranteed = 0.0;
  std::optional<sim::Counterexample> counterexample{};
  std::optional<size_t> counterexample_scenario{};
  long boxes = 0;
  double seconds = 0.0;
  std::vector<RobustMonteCarlo> monte_carlo{};
};

/// The whole answer.
struct RobustReport {
  plant::RobotSource robot;
  std::string study_origin;
  RobustOptions options;
  std::vector<std::string> parameters{};  ///< the spread parameters, in the order of q
  std::vector<LinearScenario> scenarios{};
  std::vector<std::string> scenario_notes{};
  std::vector<std::pair<std::string, std::string>> nonlinear{};
  std::vector<RobustDesign> designs{};
  std::vector<std::pair<std::string, std::string>> skipped{};  ///< designs without a controller, why
};

/// Runs the analysis. Throws InvalidArgument naming the option for bad options (--ts, --profile,
/// --design, --mc, --boxes, --tolerance), a robot without a [robot] table, and as study::reproduce.
RobustReport robust(const plant::RobotSource& robot, std::string_view study_text, const std::string& origin,
                    const RobustOptions& options = {});

}  // namespace motobalance::study
