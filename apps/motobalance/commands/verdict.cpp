// `motobalance verdict`: every design of a study on the simulated robot (docs/contract.md, "Verdict").
#include "motobalance/report/verdict.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/identify/groups.hpp"
#include "motobalance/io/output.hpp"
#include "motobalance/report/identified.hpp"
#include "motobalance/report/json.hpp"
#include "motobalance/study/reproduction.hpp"
#include "motobalance/study/verdict.hpp"

namespace motobalance::cli {

namespace {

// The command line of `verdict`, as CLI11 fills it.
struct Options {
  std::string robot, study, json, out;
  bool no_figures = false;
  std::string profile = "ideal";
  double ts = 0.01, horizon = 10.0;
  int substeps = 20;
  std::uint64_t seed = 1;
  int seeds = study::VerdictOptions{}.seeds;
  long monte_carlo = 0;
  double spread = 0.2;
  int threads = 0;
  bool no_scenarios = false, all_scenarios = false;
  std::string identification, nominal;
};

// The document of --identification, read and checked against --robot before any run.
study::IdentificationRecord read_identification_option(const Options& o, const plant::RobotSource& robot) {
  if (o.robot.empty()) {
    throw InvalidArgument(
        "--identification: needs --robot, the robot file the identification wrote (motobalance identify "
        "--out)");
  }
  std::ifstream in(o.identification, std::ios::binary);
  if (!in) throw ParseError(fmt::format("{}: cannot be read (--identification)", o.identification));
  std::ostringstream text;
  text << in.rdbuf();
  study::IdentificationRecord record = report::read_identification(text.str(), o.identification);
  study::check_identified_robot(record, robot);
  return record;
}

study::VerdictOptions verdict_options(const Options& o) {
  study::VerdictOptions vo;
  vo.ts = o.ts;
  vo.profile = o.profile;
  vo.horizon = o.horizon;
  vo.substeps = o.substeps;
  vo.seed = o.seed;
  vo.seeds = o.seeds;
  vo.monte_carlo = o.monte_carlo;
  vo.spread = o.spread;
  vo.scenarios = !o.no_scenarios;
  vo.all_scenarios = o.all_scenarios;
  vo.threads = o.threads;
  return vo;
}

// Checks the output paths and the identification before any work, runs the verdict (and, with
// --identification, the same on the nominal robot) and writes what was asked for.
void run_verdict(const Options& o, bool json_given, bool out_given) {
  std::optional<io::OutputFolder> out;
  if (out_given) out.emplace("--out", o.out);
  std::optional<io::OutputFile> json;
  if (json_given) json.emplace("--json", o.json);
  if (out && json) io::check_apart(*out, *json);
  const bool identified = !o.identification.empty();
  if (!o.nominal.empty() && !identified)
    throw InvalidArgument(
        "--nominal: only with --identification (the robot the identified one is set beside)");
  std::vector<Input> inputs{{"--robot", o.robot}, {"--study", o.study}};
  if (identified)
    inputs.insert(inputs.end(), {{"--identification", o.identification}, {"--nominal", o.nominal}});
  if (out) check_not_inputs(*out, inputs);
  if (json) check_not_inputs(*json, inputs);
  const auto [text, origin] = load_study(o.study);
  const plant::RobotSource robot = load_robot(o.robot);
  std::optional<study::IdentificationRecord> record;
  std::optional<plant::RobotSource> nominal;
  if (identified) {
    record = read_identification_option(o, robot);
    nominal = load_robot(o.nominal);
    // The comparison needs the nominal robot's groups: refuse a robot without them before any run.
    if (!nominal->robot) {
      throw InvalidArgument(
          fmt::format("--nominal: {}: a [model] file; the verdict and the groups need the physical "
                      "parameters of a [robot] "
                      "table",
                      nominal->origin));
    }
    (void)identify::groups_of(*nominal);
  }
  study::VerdictOptions vo = verdict_options(o);
  if (isatty(STDERR_FILENO)) {
    vo.progress = [](size_t done, size_t total) {
      std::cerr << fmt::format("\rverdict: {}/{} variants", done, total) << (done == total ? "\n" : "")
                << std::flush;
    };
  }
  const study::Verdict v = study::verdict(robot, text, origin, vo);
  std::string shown = report::verdict_text(v);
  std::optional<study::IdentifiedComparison> comparison;
  if (identified) {
    const study::Verdict n = study::verdict(*nominal, text, origin, vo);
    comparison = study::compare_identified(*record, v, n);
    shown += report::identified_text(*comparison);
  }
  if (out) {
    report::WriteOptions w;
    w.figures = !o.no_figures;
    if (json) w.json = &*json;
    report::StagedReport staged =
        comparison ? report::stage_verdict(v, *out, w, *comparison) : report::stage_verdict(v, *out, w);
    shown += fmt::format("motobalance: wrote {}/verdict.md\n", o.out);
    if (comparison) shown += fmt::format("motobalance: wrote {}/identified.md\n", o.out);
    io::finish(shown, staged.outputs());
  } else if (json) {
    io::PendingFile staged = json->stage(report::dump(report::verdict_json(v)));
    io::finish(shown, {&staged});
  } else {
    io::finish(shown, {});
  }
}

}  // namespace

void add_verdict_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "verdict",
      "run every design of a study on the simulated nonlinear robot (saturation, sampling) and rank them");
  cmd->footer(
      "Examples:\n"
      "  motobalance verdict                          # the thesis designs on the kit robot, ideal profile\n"
      "  motobalance verdict --profile kit --json verdict.json\n"
      "  motobalance verdict --ts 0.005 --horizon 5\n"
      "  motobalance verdict --robot kit-identified.toml --identification identify.json --profile kit \\\n"
      "      --out report/identified-robot     # the identified robot beside the kit's");
  auto o = std::make_shared<Options>();
  add_robot_study_options(cmd, o->robot, o->study);
  cmd->add_option("--ts", o->ts,
                  "sampling period of the controllers, s, in [0.001, 1] (at most 60000 samples per run; "
                  "kit profile and Monte Carlo: at least the robot's computation delay)")
      ->capture_default_str();
  cmd->add_option(
         "--profile", o->profile,
         "ideal (exact state, no delay: docs/contract.md) or kit (sensors, duty steps, delay, battery)")
      ->capture_default_str();
  cmd->add_option("--horizon", o->horizon, "length of every run, s, in (0, 600]")->capture_default_str();
  cmd->add_option("--substeps", o->substeps,
                  "RK4 steps per sample, in [1, 10000] (the step must be fine enough that halving it moves "
                  "the region of attraction by less than 0.005°)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the kit profile's sensor noise, a whole number >= 0")
      ->check(non_negative_whole_number())
      ->capture_default_str();
  cmd->add_option(
         "--seeds", o->seeds,
         "kit profile: the noise streams that confirm the region of attraction's edge, and the pooled "
         "runs below it (299: a failure rate < 1 % at 95 % confidence)")
      ->capture_default_str();
  cmd->add_option("--monte-carlo", o->monte_carlo,
                  "robots of the Monte Carlo robustness run per variant (kit profile, parameters within "
                  "±spread, a lean within ±2°), at most 100000; 0: none")
      ->capture_default_str();
  cmd->add_option("--spread", o->spread,
                  "Monte Carlo: relative spread of every physical parameter, in [0, 1)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "threads (0: every core)")->capture_default_str();
  auto* no_scenarios = cmd->add_flag("--no-scenarios", o->no_scenarios,
                                     "kit profile: run the nominal robot only, not the robot file's "
                                     "[scenarios] (the kit's sets by default)");
  cmd->add_flag("--all-scenarios", o->all_scenarios,
                "kit profile: run every eligible variant under every scenario (by default the search stops "
                "where a variant's nominal ROA cannot beat the best worst case)")
      ->excludes(no_scenarios);
  auto* out_option = cmd->add_option(
      "--out", o->out,
      "also write the chapter \"The real robot\" (verdict.md, verdict.json, figures/) into this report "
      "folder: a new or empty folder, or an earlier report");
  cmd->add_flag("--no-figures", o->no_figures, "with --out: skip the gnuplot figures");
  cmd->add_option("--identification", o->identification,
                  "the JSON of the identification (motobalance identify --json) that wrote the --robot file: "
                  "also run the verdict on the nominal robot and write the chapter \"The identified robot\" "
                  "(identified.md, identified.json) beside verdict.md")
      ->check(CLI::ExistingFile);
  cmd->add_option("--nominal", o->nominal,
                  "with --identification: the robot the identified one is set beside (default: the built-in "
                  "kit robot, Table 2.1)")
      ->check(CLI::ExistingFile);
  auto* json_option =
      cmd->add_option("--json", o->json, "also write the JSON (schema motobalance.verdict/1) to this file");
  cmd->callback(
      [o, json_option, out_option] { run_verdict(*o, json_option->count() > 0, out_option->count() > 0); });
}

}  // namespace motobalance::cli
