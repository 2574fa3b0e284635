// `motobalance run`: one variant of one design on the simulated nonlinear robot from a given state.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/io/output.hpp"
#include "motobalance/report/json.hpp"
#include "motobalance/report/robot_run.hpp"
#include "motobalance/study/verdict.hpp"

namespace motobalance::cli {

namespace {

// The command line of `run`, as CLI11 fills it.
struct Options {
  std::string robot, study, design, gains, profile = "ideal", csv, figure;
  double ts = 0.01, horizon = 10.0;
  double theta_deg = 0.0, theta_dot = 0.0, omega = 0.0;
  std::uint64_t seed = 1;
  bool json = false;
};

// Checks the output paths before any work, runs the variant and writes what was asked for.
void run_one(const Options& o, bool csv_given, bool figure_given) {
  const std::vector<Input> inputs{{"--robot", o.robot}, {"--study", o.study}};
  std::optional<io::OutputFile> csv, figure;
  if (csv_given) csv.emplace("--csv", o.csv);
  if (csv) check_not_inputs(*csv, inputs);
  std::string format;
  if (figure_given) {
    const std::string ext = std::filesystem::path(o.figure).extension().string();
    if (ext != ".png" && ext != ".svg") {
      throw InvalidArgument(
          fmt::format("--figure {}: the file must end in .png or .svg (the format gnuplot draws)", o.figure));
    }
    format = ext.substr(1);
    figure.emplace("--figure", o.figure);
    check_not_inputs(*figure, inputs);
  }
  constexpr double kDeg = 0.017453292519943295;
  study::RunOptions ro;
  ro.design = o.design;
  if (!o.gains.empty()) ro.gains = study::gains_option(o.gains);
  ro.profile = o.profile;
  ro.ts = o.ts;
  ro.horizon = o.horizon;
  ro.seed = o.seed;
  ro.x0 = Eigen::Vector3d(o.theta_deg * kDeg, o.theta_dot * kDeg, o.omega);
  const auto [text, origin] = load_study(o.study);
  const plant::RobotSource robot = load_robot(o.robot);
  const study::RunResult r = study::run_variant(robot, text, origin, ro);
  const std::string shown = o.json ? report::dump(report::robot_run_json(r, robot, origin, ro))
                                   : report::robot_run_text(r, robot, origin, ro);
  std::optional<io::PendingFile> staged;
  if (csv) staged.emplace(csv->stage(report::robot_run_csv(*r.run.trajectory)));
  std::vector<io::Pending*> outputs;
  if (staged) outputs.push_back(&*staged);
  std::optional<io::PendingFile> drawn;
  if (figure) drawn.emplace(figure->stage(report::robot_run_figure(r, format)));
  if (drawn) outputs.push_back(&*drawn);
  io::finish(shown, outputs);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "run one design on the simulated nonlinear robot from a given lean: its trajectory and outcome");
  cmd->footer(
      "Examples:\n"
      "  motobalance run --design lqr.case2 --theta-deg 2 --csv run.csv --figure run.png\n"
      "  motobalance run --design lqr.case2 --gains continuous --profile kit --theta-deg 5 --seed 3 --json");
  auto o = std::make_shared<Options>();
  add_robot_study_options(cmd, o->robot, o->study);
  cmd->add_option("--design", o->design, "design id of the study (e.g. lqr.case2)")->required();
  cmd->add_option(
      "--gains", o->gains,
      "continuous (the continuous design run digitally) or redesign (the discrete redesign); default: "
      "the redesign when the design has one");
  cmd->add_option(
         "--profile", o->profile,
         "ideal (exact state, no delay: docs/contract.md) or kit (sensors, duty steps, delay, battery)")
      ->capture_default_str();
  cmd->add_option("--theta-deg", o->theta_deg, "initial lean θ_0, degrees, below the fall angle (12°)")
      ->required();
  cmd->add_option("--theta-dot", o->theta_dot, "initial lean rate, °/s")->capture_default_str();
  cmd->add_option("--omega", o->omega, "initial wheel speed relative to the body, rad/s")
      ->capture_default_str();
  cmd->add_option("--ts", o->ts,
                  "sampling period of the controller, s, in [0.001, 1] (kit profile: at least the robot's "
                  "computation delay)")
      ->capture_default_str();
  cmd->add_option("--horizon", o->horizon, "length of the run, s, in (0, 600]")->capture_default_str();
  cmd->add_option("--seed", o->seed,
                  "seed of the kit profile's sensor noise, a whole number >= 0 (the stream of the verdict's "
                  "run from 2° with the same --seed)")
      ->check(non_negative_whole_number())
      ->capture_default_str();
  auto* csv_option = cmd->add_option(
      "--csv", o->csv,
      "write the samples to this file: t, theta, theta_dot, omega, u, measured_theta, measured_theta_dot, "
      "measured_omega (SI units, radians)");
  auto* figure_option = cmd->add_option("--figure", o->figure,
                                        "draw θ(t) and u(t) with gnuplot to this file, FILE.png or FILE.svg");
  cmd->add_flag("--json", o->json, "print JSON (schema motobalance.run/1) instead of text");
  cmd->callback(
      [o, csv_option, figure_option] { run_one(*o, csv_option->count() > 0, figure_option->count() > 0); });
}

}  // namespace motobalance::cli
