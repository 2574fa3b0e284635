// Subcommands of the motobalance command line.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "motobalance/io/output.hpp"
#include "motobalance/plant/robot.hpp"

namespace motobalance::cli {

/// `--robot FILE` or the built-in kit robot.
plant::RobotSource load_robot(const std::string& path);

/// `--study FILE` or the built-in thesis study: its text and how messages name it.
struct StudyText {
  std::string text, origin;
};
StudyText load_study(const std::string& path);

/// A file a command reads, as the user named it (`path` empty: the built-in default).
struct Input {
  std::string option, path;
};
/// Throws io::OutputError when writing `file` would replace one of `inputs` (io::check_not_input).
void check_not_inputs(const io::OutputFile& file, const std::vector<Input>& inputs);
/// Throws io::OutputError when replacing `folder` would remove one of `inputs`.
void check_not_inputs(const io::OutputFolder& folder, const std::vector<Input>& inputs);

/// The check of an unsigned option such as `--seed` (CLI11 would wrap a negative value around):
/// "'V' is negative: it must be >= 0".
CLI::Validator non_negative_whole_number();

/// `--robot FILE` (a [robot] table) and `--study FILE`, both existing files, into `robot` and `study`:
/// the inputs of the commands that run a study's designs on the simulated robot.
void add_robot_study_options(CLI::App* cmd, std::string& robot, std::string& study);

/// Puts out `shown` and, when `file` is given, the text `render` makes for it, by io::finish (a
/// failing standard output leaves no file). `render` runs before anything is written, so that its
/// errors leave nothing behind.
void finish_with_file(const std::string& shown, const std::optional<io::OutputFile>& file,
                      const std::function<std::string()>& render);

void add_model_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);
/// `motobalance design <pid|place|lqr|observer|kalman|lqg>`: one design on a robot.
void add_design_command(CLI::App& app);
/// `motobalance design hinfsyn` and `design mixsyn` (added to the design command).
void add_hinf_commands(CLI::App* design);
/// `motobalance simulate`: the closed-loop response of a given state feedback or PID.
void add_simulate_command(CLI::App& app);
/// `motobalance verdict`: every design of a study on the simulated robot.
void add_verdict_command(CLI::App& app);
/// `motobalance export`: one design's gains as the firmware's header.
void add_export_command(CLI::App& app);
/// `motobalance run`: one design on the simulated robot from a given state.
void add_run_command(CLI::App& app);
/// `motobalance telemetry`: an identification capture of the firmware, read and converted.
void add_telemetry_command(CLI::App& app);
/// `motobalance simulate-experiment`: the log of an identification experiment, simulated.
void add_simulate_experiment_command(CLI::App& app);
/// `motobalance identify`: a robot identified from its experiments' logs.
void add_identify_command(CLI::App& app);
/// `motobalance robust`: the guaranteed robust margin of a study's designs.
void add_robust_command(CLI::App& app);

}  // namespace motobalance::cli
