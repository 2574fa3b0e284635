// Subcommands of the motobalance command line.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "motobalance/plant/robot.hpp"

namespace motobalance::cli {

/// `--robot FILE` or the built-in kit robot.
plant::RobotSource load_robot(const std::string& path);

void add_model_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);

}  // namespace motobalance::cli
