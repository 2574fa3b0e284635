// Helpers shared by the subcommands.
#include "commands.hpp"

namespace motobalance::cli {

plant::RobotSource load_robot(const std::string& path) {
  return path.empty() ? plant::builtin_robot() : plant::load_robot_file(path);
}

}  // namespace motobalance::cli
