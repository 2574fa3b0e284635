// motobalance command line: parse, dispatch, map errors to exit codes (2 for every bad input).
// Every error is one line "motobalance: error: <where>: <what>" on stderr.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "motobalance/core/blas_threads.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/lapack_library.hpp"
#include "motobalance/io/output.hpp"

namespace {

// The words before the first option name commands: a word that is no subcommand of the command
// before it is named, with the ones it could have been, and so is a missing one (CLI11 would
// only say "A subcommand is required" or "The following argument was not expected").
// Returns the command path ("design place") for the hint of other errors.
std::string check_command_words(CLI::App& app, int argc, char** argv) {
  CLI::App* cmd = &app;
  std::string path;
  for (int i = 1;; ++i) {
    const std::vector<CLI::App*> subs = cmd->get_subcommands([](CLI::App*) { return true; });
    if (subs.empty()) return path;
    std::vector<std::string> names;
    CLI::App* next = nullptr;
    for (CLI::App* s : subs) {
      names.push_back(s->get_name());
      if (i < argc && s->get_name() == argv[i]) next = s;
    }
    const char* what = cmd == &app ? "command" : "kind";
    const std::string where = path.empty() ? "" : path + ": ";
    const std::string help = path.empty() ? "motobalance --help" : "motobalance " + path + " --help";
    if (i == argc) {
      throw motobalance::InvalidArgument(fmt::format("{}a {} is required (one of: {}; see '{}')", where, what,
                                                     fmt::join(names, ", "), help));
    }
    const std::string word = argv[i];
    if (word.empty() || word.front() == '-') return path;
    if (next == nullptr) {
      throw motobalance::InvalidArgument(fmt::format("{}unknown {} '{}' (one of: {}; see '{}')", where, what,
                                                     word, fmt::join(names, ", "), help));
    }
    cmd = next;
    path += (path.empty() ? "" : " ") + word;
  }
}

}  // namespace

// An exception before the try below is a defect of the command table, not of the input: it
// terminates loudly, as it should.
int main(int argc, char** argv) {    // NOLINT(bugprone-exception-escape)
  motobalance::set_blas_threads(1);  // small matrices: BLAS threads would only spin
  CLI::App app{"motobalance: model, design and verify the controllers of a self-balancing motorcycle"};
  app.footer("Run 'motobalance <command> --help' for a command's options and examples.");
  app.require_subcommand(1);
  // The version and the BLAS/LAPACK this run has loaded (results may differ in their last bits
  // between implementations: docs/conventions.md "Floating point").
  app.set_version_flag("--version", [] {
    return "motobalance 0.1.0\nLAPACK: " + motobalance::lapack_library() +
           "\nBLAS:   " + motobalance::blas_library();
  });
  motobalance::cli::add_model_command(app);
  motobalance::cli::add_reproduce_command(app);
  motobalance::cli::add_design_command(app);
  motobalance::cli::add_simulate_command(app);
  motobalance::cli::add_verdict_command(app);
  motobalance::cli::add_export_command(app);
  motobalance::cli::add_run_command(app);
  motobalance::cli::add_telemetry_command(app);
  motobalance::cli::add_simulate_experiment_command(app);
  motobalance::cli::add_identify_command(app);
  motobalance::cli::add_robust_command(app);
  std::string path;
  try {
    path = check_command_words(app, argc, argv);
    app.parse(argc, argv);
    motobalance::io::flush_stdout();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Option errors of CLI11 (a missing or unknown option, a file that does not exist), in the
    // program's one style.
    std::cerr << "motobalance: error: " << (path.empty() ? "" : path + ": ") << e.what()
              << " (see 'motobalance " << (path.empty() ? "" : path + " ") << "--help')\n";
    return 2;
  } catch (const motobalance::io::Interrupted& e) {
    // Everything begun was removed while the exception unwound; die as the signal would have.
    std::cerr << "motobalance: " << e.what() << "\n";
    motobalance::io::die_of(e.signal());
  } catch (const motobalance::Error& e) {
    std::cerr << "motobalance: error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "motobalance: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "motobalance: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
