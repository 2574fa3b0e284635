// `motobalance simulate-experiment`: the log an identification experiment of the firmware would
// stream on the robot of a robot file, simulated (robot::simulate_experiment).
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/io/output.hpp"
#include "motobalance/robot/experiment_log.hpp"
#include "motobalance/study/digital.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::cli {

namespace {

struct Options {
  std::string robot, study, experiment, out, design, gains;
  double theta0_deg = 0.0;
  std::uint64_t seed = 1;
};

embedded::ExperimentKind kind_option(const std::string& word) {
  for (const auto k : {embedded::ExperimentKind::kWheel, embedded::ExperimentKind::kRelease,
                       embedded::ExperimentKind::kBalance}) {
    if (word == embedded::experiment_name(k)) return k;
  }
  throw InvalidArgument(fmt::format("--experiment is '{}': it must be wheel, release or balance", word));
}

// The balance experiment's controller: design `id` of the study at the robot's sampling period,
// with the gains asked for or its default ones (as `motobalance run` and `export` choose them).
robot::RobotController balance_controller(const plant::RobotSource& robot, const Options& o, double ts) {
  const auto [text, origin] = load_study(o.study);
  study::ReproduceOptions ro;
  ro.ts = ts;
  const study::Reproduction r = study::reproduce(robot, text, origin, ro);
  std::string ids;
  for (const study::DigitalResult& d : r.digital) {
    ids += (ids.empty() ? "" : ", ") + d.id;
    if (d.id != o.design) continue;
    const study::Gains g = o.gains.empty() ? study::default_gains(d) : study::gains_option(o.gains);
    return robot::RobotController(study::select_controller(d, g), robot.robot->V_max);
  }
  throw InvalidArgument(
      fmt::format("--design: '{}' is not a design of {} (one of: {})", o.design, origin, ids));
}

void simulate(const Options& o, bool theta0_given, bool design_given, bool gains_given) {
  const embedded::ExperimentKind kind = kind_option(o.experiment);
  const bool balance = kind == embedded::ExperimentKind::kBalance;
  if (kind == embedded::ExperimentKind::kWheel && theta0_given) {
    throw InvalidArgument(
        "--theta0: the wheel experiment holds the frame upright (a release or balance takes it)");
  }
  if (!balance && (design_given || gains_given)) {
    throw InvalidArgument(fmt::format("{}: only the balance experiment runs a controller",
                                      design_given ? "--design" : "--gains"));
  }
  if (balance && !design_given) {
    throw InvalidArgument(
        "--design: the balance experiment needs the design it balances with (e.g. lqr.case2)");
  }
  if (!std::isfinite(o.theta0_deg) || !(std::abs(o.theta0_deg) < 5.0)) {
    throw InvalidArgument(
        fmt::format("--theta0 is {}°: the firmware arms an experiment only below 5° of lean", o.theta0_deg));
  }
  const io::OutputFile out("--out", o.out);
  check_not_inputs(out, {{"--robot", o.robot}, {"--study", o.study}});
  const plant::RobotSource robot = load_robot(o.robot);
  if (!robot.robot) {
    throw InvalidArgument(
        fmt::format("--robot {}: a simulated experiment needs the physical parameters of a [robot] table; "
                    "this file gives "
                    "only the matrices of a [model]",
                    robot.origin));
  }
  const double ts = robot.hardware.timing.ts;
  const robot::RobotProfile profile = robot::kit_profile(robot.hardware, robot.robot->V_max, ts);
  std::optional<robot::RobotController> controller;
  if (balance) controller.emplace(balance_controller(robot, o, ts));
  robot::ExperimentLogOptions eo;
  eo.kind = kind;
  eo.seed = o.seed;
  eo.theta0 = o.theta0_deg * 0.017453292519943295;
  const robot::ExperimentLog log = robot::simulate_experiment(plant::Motorcycle(*robot.robot), profile, eo,
                                                              controller ? &*controller : nullptr);
  io::PendingFile staged = out.stage(log.text);
  const std::string shown =
      fmt::format("{} experiment on {} (seed {}): {} lines, {} s, ended {}; written to {}\n", o.experiment,
                  robot.name, o.seed, log.ticks, static_cast<double>(log.ticks - 1) * ts, log.end, o.out);
  io::finish(shown, {&staged});
}

}  // namespace

void add_simulate_experiment_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "simulate-experiment",
      "simulate an identification experiment of the firmware on a robot file's robot: its telemetry log");
  cmd->footer(
      "The log is the firmware's raw identification telemetry (docs/firmware.md \"Identification "
      "telemetry\")\n"
      "under the robot file's sensors, duty steps, power chain, friction and delay (the kit profile).\n"
      "Examples:\n"
      "  motobalance simulate-experiment --experiment wheel --seed 1 --out wheel.log\n"
      "  motobalance simulate-experiment --robot my.toml --experiment release --theta0 2 --out release.log\n"
      "  motobalance simulate-experiment --experiment balance --design lqr.case2 --out balance.log");
  auto o = std::make_shared<Options>();
  cmd->add_option("--robot", o->robot, "robot file (TOML) with a [robot] table; default: the kit's robot")
      ->check(CLI::ExistingFile);
  cmd->add_option("--experiment", o->experiment,
                  "wheel (frame held, steps, PRBS, brake-down), release (motor at 0 V until the catch) or "
                  "balance (the design's loop with a PRBS added)")
      ->required();
  cmd->add_option("--seed", o->seed, "seed of the sensor noise and the delay's jitter, a whole number >= 0")
      ->check(non_negative_whole_number())
      ->capture_default_str();
  cmd->add_option("--out", o->out, "the log to write (text)")->required();
  auto* theta0 =
      cmd->add_option("--theta0", o->theta0_deg,
                      "release, balance: the lean at tick 0, degrees, below 5° (release: held there at rest, "
                      "then let go)");
  auto* design =
      cmd->add_option("--design", o->design, "balance: the design id of the study (e.g. lqr.case2)");
  auto* gains = cmd->add_option(
      "--gains", o->gains, "balance: continuous or redesign; default: the redesign when the design has one");
  cmd->add_option("--study", o->study, "balance: study file (TOML); default: the built-in thesis study")
      ->check(CLI::ExistingFile);
  cmd->callback([o, theta0, design, gains] {
    Options v = *o;
    // A release starts from a small lean unless told: from upright it would take long to fall.
    if (theta0->count() == 0 && v.experiment == "release") v.theta0_deg = 2.0;
    simulate(v, theta0->count() > 0, design->count() > 0, gains->count() > 0);
  });
}

}  // namespace motobalance::cli
