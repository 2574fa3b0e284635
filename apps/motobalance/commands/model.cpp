// `motobalance model`: the linear model of a robot and its analysis.
#include <iostream>

#include "commands.hpp"
#include "motobalance/report/json.hpp"
#include "motobalance/report/model_text.hpp"
#include "motobalance/study/model_analysis.hpp"

namespace motobalance::cli {

void add_model_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("model",
                                 "Linearize a robot and show its model: matrices, G(s), poles, zeros, ranks");
  cmd->footer(
      "Examples:\n"
      "  motobalance model                                   # the kit's robot (Table 2.1)\n"
      "  motobalance model --robot robots/thesis-printed.toml --json > model.json");
  auto robot = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("--robot", *robot,
                  "robot file (TOML: [robot] parameters or [model] matrices); default: the kit")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", *json, "print JSON (schema motobalance.model/1) instead of text");
  cmd->callback([robot, json] {
    const study::ModelAnalysis m = study::analyze_model(load_robot(*robot), study::RootLocusPolicy::kSkip);
    std::cout << (*json ? report::dump(report::model_json(m)) : report::model_text(m));
  });
}

}  // namespace motobalance::cli
