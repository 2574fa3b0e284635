// `motobalance telemetry`: an identification capture of the firmware's serial output, checked,
// summarized and converted to SI units.
#include "motobalance/plant/telemetry.hpp"

#include <memory>
#include <optional>

#include "commands.hpp"
#include "motobalance/io/output.hpp"
#include "motobalance/report/json.hpp"
#include "motobalance/report/telemetry.hpp"

namespace motobalance::cli {

void add_telemetry_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "telemetry",
      "read an identification telemetry capture of the firmware: its gaps, drops, garbled lines, SI units");
  cmd->footer(
      "The capture is the serial output of the firmware built with MOTOBALANCE_IDENTIFICATION_TELEMETRY=1\n"
      "(docs/firmware.md \"Identification telemetry\"), from before the board starts.\n"
      "Examples:\n"
      "  motobalance telemetry run.txt\n"
      "  motobalance telemetry run.txt --csv run-si.csv --json");
  struct Options {
    std::string file, csv;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("FILE", o->file, "the capture (text: the header lines, then one line per control tick)")
      ->required()
      ->check(CLI::ExistingFile);
  auto* csv_option = cmd->add_option(
      "--csv", o->csv,
      "write the samples in SI units to this file: t, theta, theta_dot, phi, u, battery_v, state, "
      "reason, line (s, rad, rad/s, rad, V, V)");
  cmd->add_flag("--json", o->json, "print JSON (schema motobalance.telemetry/1) instead of text");
  cmd->callback([o, csv_option] {
    std::optional<io::OutputFile> csv;
    if (csv_option->count() > 0) csv.emplace("--csv", o->csv);
    if (csv) check_not_inputs(*csv, {{"FILE", o->file}});
    const plant::TelemetryCapture c = plant::read_telemetry_file(o->file);
    const std::string shown = o->json ? report::dump(report::telemetry_json(c)) : report::telemetry_text(c);
    finish_with_file(shown, csv, [&c] { return report::telemetry_csv(c); });
  });
}

}  // namespace motobalance::cli
