// Reading an input file (a robot file, a telemetry capture) whole, with errors that name it.
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "motobalance/core/error.hpp"

namespace motobalance::plant::detail {

/// The file at `path`, opened to be read as bytes; ParseError "<path>: cannot open the <what>"
/// when it cannot be opened.
inline std::ifstream open_input(const std::filesystem::path& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(fmt::format("{}: cannot open the {}", path.string(), what));
  return in;
}

/// What is left to read in `in`.
inline std::string rest_of(std::istream& in) {
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace motobalance::plant::detail
