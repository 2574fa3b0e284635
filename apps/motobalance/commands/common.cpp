// Helpers shared by the subcommands.
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::cli {

plant::RobotSource load_robot(const std::string& path) {
  return path.empty() ? plant::builtin_robot() : plant::load_robot_file(path);
}

void check_not_inputs(const io::OutputFile& file, const std::vector<Input>& inputs) {
  for (const Input& in : inputs) io::check_not_input(file, in.option, in.path);
}

void check_not_inputs(const io::OutputFolder& folder, const std::vector<Input>& inputs) {
  for (const Input& in : inputs) io::check_not_input(folder, in.option, in.path);
}

StudyText load_study(const std::string& path) {
  if (path.empty()) return {std::string(study::builtin_thesis_study()), "built-in thesis study"};
  std::ifstream in(path);
  if (!in) throw ParseError(fmt::format("{}: cannot open the study file", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return {ss.str(), path};
}

CLI::Validator non_negative_whole_number() {
  return CLI::Validator(
      [](std::string& v) {
        return v.find('-') == std::string::npos ? std::string() : "'" + v + "' is negative: it must be >= 0";
      },
      "UINT");
}

void add_robot_study_options(CLI::App* cmd, std::string& robot, std::string& study) {
  cmd->add_option("--robot", robot, "robot file (TOML) with a [robot] table; default: the kit's robot")
      ->check(CLI::ExistingFile);
  cmd->add_option("--study", study, "study file (TOML); default: the built-in thesis study")
      ->check(CLI::ExistingFile);
}

void finish_with_file(const std::string& shown, const std::optional<io::OutputFile>& file,
                      const std::function<std::string()>& render) {
  std::optional<io::PendingFile> staged;
  if (file) staged.emplace(file->stage(render()));
  std::vector<io::Pending*> outputs;
  if (staged) outputs.push_back(&*staged);
  io::finish(shown, outputs);
}

}  // namespace motobalance::cli
