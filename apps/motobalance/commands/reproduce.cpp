// `motobalance reproduce`: the thesis reproduction report for a robot.
#include <fmt/format.h>

#include <fstream>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/io/output.hpp"
#include "motobalance/report/reproduction_report.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::cli {

void add_reproduce_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("reproduce",
                                 "Recompute the thesis's tables and figures for a robot, beside the "
                                 "printed values, into a report folder");
  cmd->footer(
      "Examples:\n"
      "  motobalance reproduce                                    # kit robot -> report/report.md\n"
      "  motobalance reproduce --robot robots/thesis-printed.toml --out report-printed --json printed.json\n"
      "  motobalance reproduce --ts 0.005 --out report-200hz       # the digital chapter at 200 Hz");
  struct Options {
    std::string robot, study, out = "report", json;
    bool no_figures = false;
    std::optional<double> ts;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--robot", o->robot, "robot file (TOML); default: the kit's robot (Table 2.1)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--study", o->study, "study file (TOML); default: the built-in thesis study")
      ->check(CLI::ExistingFile);
  cmd->add_option(
         "--out", o->out,
         "report folder: a new or empty folder, or an earlier report (replaced whole when the new one "
         "is complete); any other folder is refused")
      ->capture_default_str();
  auto* json_option =
      cmd->add_option("--json", o->json,
                      "also write the JSON (schema motobalance.reproduction/1) to this file (outside --out)");
  cmd->add_option(
      "--ts", o->ts,
      "sampling period of the digital implementation chapter, s, in [1e-6, 1]; default: the study's ts "
      "(0.01 s, the robot's loop)");
  cmd->add_flag("--no-figures", o->no_figures, "skip the gnuplot figures");
  cmd->callback([o, json_option] {
    // The output paths are checked before any work is done.
    const io::OutputFolder out("--out", o->out);
    std::optional<io::OutputFile> json;
    if (json_option->count() > 0) json.emplace("--json", o->json);
    if (json) io::check_apart(out, *json);
    const std::vector<Input> inputs{{"--robot", o->robot}, {"--study", o->study}};
    check_not_inputs(out, inputs);
    if (json) check_not_inputs(*json, inputs);
    const auto [text, origin] = load_study(o->study);
    study::ReproduceOptions ro;
    ro.ts = o->ts;
    ro.curves = !o->no_figures;
    const study::Reproduction r = study::reproduce(load_robot(o->robot), text, origin, ro);
    report::WriteOptions w;
    w.figures = !o->no_figures;
    if (json) w.json = &*json;
    report::StagedReport staged = report::stage_reproduction(r, out, w);
    io::finish(fmt::format("motobalance: wrote {} files to {}/ (open {}/report.md)\n", staged.files.size(),
                           o->out, o->out),
               staged.outputs());
  });
}

}  // namespace motobalance::cli
