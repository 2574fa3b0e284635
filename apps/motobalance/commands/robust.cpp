// `motobalance robust`: the guaranteed robust margin of a study's designs over the robot's physical
// parameters, and the Monte Carlo's balanced fractions (docs/robust.md, docs/contract.md "Robust").
#include "motobalance/report/robust.hpp"

#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/io/output.hpp"
#include "motobalance/report/json.hpp"

namespace motobalance::cli {

namespace {

// The command line of `robust`, as CLI11 fills it.
struct Options {
  std::string robot, study, profile = "kit";
  std::vector<std::string> designs;
  std::vector<double> spreads{0.2, 0.4};
  double ts = 0.01, tolerance = 0.05, horizon = 10.0;
  long boxes = 400, monte_carlo = 0;
  std::uint64_t seed = 1;
  int threads = 0;
  bool json = false;
};

void run_robust(const Options& o) {
  study::RobustOptions ro;
  ro.ts = o.ts;
  ro.profile = o.profile;
  ro.designs = o.designs;
  ro.margin.box_budget = o.boxes;
  ro.margin.tolerance = o.tolerance;
  ro.monte_carlo = o.monte_carlo;
  ro.spreads = o.spreads;
  ro.seed = o.seed;
  ro.horizon = o.horizon;
  ro.threads = o.threads;
  const auto [text, origin] = load_study(o.study);
  const plant::RobotSource robot = load_robot(o.robot);
  const study::RobustReport r = study::robust(robot, text, origin, ro);
  const std::string shown = o.json ? report::dump(report::robust_json(r)) : report::robust_text(r);
  io::finish(shown, {});
}

}  // namespace

void add_robust_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("robust",
                                 "the guaranteed robust margin of every design: the largest spread of the "
                                 "robot's physical parameters over "
                                 "which the linear sampled loop is certified stable, the smallest spread "
                                 "with a known unstable robot, and "
                                 "the Monte Carlo's balanced fraction there");
  cmd->footer(
      "Examples:\n"
      "  motobalance robust --design lqr.case3\n"
      "  motobalance robust --profile ideal --mc 1000 --json");
  auto o = std::make_shared<Options>();
  add_robot_study_options(cmd, o->robot, o->study);
  cmd->add_option("--design", o->designs, "design ids of the study to analyse (repeatable; default: all)");
  cmd->add_option("--ts", o->ts, "sampling period of the digital controllers, s")->capture_default_str();
  cmd->add_option("--profile", o->profile,
                  "ideal (the command acts at the sample) or kit (the robot's computation delay, jitter and "
                  "timing scenarios; the Monte Carlo runs the kit robot)")
      ->capture_default_str();
  cmd->add_option("--boxes", o->boxes, "boxes of the branch and bound per level before it is undecided")
      ->capture_default_str();
  cmd->add_option("--tolerance", o->tolerance,
                  "the bisection on the spread stops at this width relative to the spread, in [0.001, 0.5]")
      ->capture_default_str();
  cmd->add_option("--mc", o->monte_carlo,
                  "robots of the Monte Carlo per spread (0: none), at x_guaranteed and each --spread")
      ->capture_default_str();
  cmd->add_option("--spread", o->spreads, "the Monte Carlo's further spreads, in [0, 1)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the Monte Carlo, a whole number >= 0")
      ->check(non_negative_whole_number())
      ->capture_default_str();
  cmd->add_option("--horizon", o->horizon, "length of each Monte Carlo run, s, in (0, 600]")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "threads of the Monte Carlo (0: every core)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print JSON (schema motobalance.robust/1) instead of text");
  cmd->callback([o] { run_robust(*o); });
}

}  // namespace motobalance::cli
