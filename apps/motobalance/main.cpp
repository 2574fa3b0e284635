// motobalance command line: parse, dispatch, map errors to exit codes (2 for every bad input).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "commands/commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/io/output.hpp"

int main(int argc, char** argv) {
  CLI::App app{"motobalance: model, design and verify the controllers of a self-balancing motorcycle"};
  app.footer("Run 'motobalance <command> --help' for a command's options and examples.");
  app.require_subcommand(1);
  app.set_version_flag("--version", "motobalance 0.1.0");
  motobalance::cli::add_model_command(app);
  motobalance::cli::add_reproduce_command(app);
  motobalance::cli::add_design_command(app);
  motobalance::cli::add_simulate_command(app);
  try {
    app.parse(argc, argv);
    motobalance::io::flush_stdout();
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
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
