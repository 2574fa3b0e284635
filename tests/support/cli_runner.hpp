// Running the motobalance executable from the integration tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace motobalance::testing {

/// Exit status (-1 when the program did not exit normally) and output of one run.
struct CliRun {
  int status;
  std::string out;
};

/// Runs the CLI (MOTOBALANCE_CLI) with `args` followed by the shell redirections `redirect`; `out`
/// is what reaches the pipe (the standard output unless `redirect` moves it).
inline CliRun run_cli_redirected(const std::string& args, const std::string& redirect) {
  const std::string cmd = std::string(MOTOBALANCE_CLI) + " " + args + " " + redirect;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

/// Runs the CLI (MOTOBALANCE_CLI) with `args`; stderr joins stdout unless `stdout_only` (for output
/// that must parse as JSON).
inline CliRun run_cli(const std::string& args, bool stdout_only = false) {
  return run_cli_redirected(args, stdout_only ? "2>/dev/null" : "2>&1");
}

/// The whole content of the file at `p` ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh, empty folder `<tmp>/<prefix>_<name>_<pid>`.
inline std::filesystem::path fresh_temp_dir(const std::string& prefix, const std::string& name) {
  std::filesystem::path d =
      std::filesystem::temp_directory_path() / (prefix + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace motobalance::testing
