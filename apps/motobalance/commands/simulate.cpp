// `motobalance simulate`: the linear closed-loop response of a given state feedback or PID.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "design_options.hpp"
#include "motobalance/report/command_json.hpp"
#include "motobalance/report/design_text.hpp"
#include "motobalance/report/json.hpp"
#include "motobalance/sim/metrics.hpp"
#include "options.hpp"
#include "output.hpp"

namespace motobalance::cli {

namespace {

struct Options {
  Common common;
  std::string K;
  PidOptions pid;
  std::string x0;
  bool impulse = false, initial = false;
};

void run(const Options& o) {
  const bool pid = !o.pid.Kp.empty() || !o.pid.Ki.empty() || !o.pid.Kd.empty() || !o.pid.Tf.empty();
  if (o.K.empty() == !pid) {
    throw InvalidArgument("--K, --Kp/--Ki/--Kd: give either a state feedback --K or PID gains");
  }
  if (o.impulse && o.initial) throw InvalidArgument("--impulse, --initial: give one of them");
  if (o.impulse && !o.x0.empty()) throw InvalidArgument("--x0: an impulse response starts from x = 0");
  if (o.initial && o.x0.empty()) throw InvalidArgument("--initial: needs --x0");
  if (!o.initial && !o.x0.empty()) {
    throw InvalidArgument(
        "--x0: given without --initial (the response is an impulse unless --initial is given)");
  }
  const bool initial = o.initial;
  if (initial && pid) {
    throw InvalidArgument(
        "--x0: initial responses are for a state feedback --K (the PID loop is G/(1 + G C))");
  }
  const Grid grid = parse_grid(o.common);
  const std::optional<io::OutputFile> csv = csv_output(o.common);
  // No root locus: only the report's figures draw it, and it is one eigenvalue problem per gain,
  // nearly all of the cost for a large [model] (a 200-state one took 90 s).
  const study::ModelAnalysis model =
      study::analyze_model(load_robot(o.common.robot), study::RootLocusPolicy::kSkip);
  const Eigen::Index n = model.sys.nx();
  std::optional<Vector> x0;
  study::DesignSpec spec;
  spec.id = "simulate";
  spec.window = grid.window;
  if (pid) {
    spec.parameters = study::PidSpec{parse_pid(o.pid)};
  } else {
    if (model.sys.nu() != 1) {
      throw InvalidArgument(fmt::format("--K: takes a 1 x n gain, the model has {} inputs", model.sys.nu()));
    }
    const Matrix K = parse_numbers("--K", o.K, n).transpose();
    if (initial) x0 = parse_numbers("--x0", o.x0, n);
    // x' = (A - BK) x + B u, y = x: an impulse at u, or the free response from x0 (u = 0).
    spec.parameters = study::GainSpec{K, x0};
  }
  const study::DesignResult d = in_context(pid ? "simulate pid" : "simulate",
                                           [&] { return study::run_design(spec, model, {}, grid.dt); });
  const std::optional<study::DigitalResult> digital =
      digital_of(o.common, d, nullptr, model, pid ? "simulate pid" : "simulate");
  const std::string out =
      o.common.json
          ? report::dump(report::simulation_json(d, digital ? &*digital : nullptr, x0, model.source, grid.dt))
          : report::simulation_text(d, x0, model.source, grid.window, grid.dt) +
                (digital ? report::digital_text(*digital) : std::string());
  write_results(out, csv, d.responses);
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "simulate", "Linear closed-loop response of a given state feedback K or PID: poles and metrics");
  cmd->footer(
      "Examples:\n"
      "  motobalance simulate --K -6758.2,-698,-10                      # impulse at u\n"
      "  motobalance simulate --K -6758.2,-698,-10 --initial --x0 0.05,0,0 --csv free.csv\n"
      "  motobalance simulate --Kp -256 --Ki -733 --Kd -22.4 --window 3 --json");
  auto o = std::make_shared<Options>();
  add_common(cmd, o->common, true);
  cmd->add_option("--K", o->K, "state feedback gain K (1 x n), u = -K x, comma-separated")->type_name("LIST");
  add_pid_options(cmd, o->pid);
  cmd->add_option("--x0", o->x0, "initial state [theta, theta_dot, omega] for the free response (--initial)")
      ->type_name("LIST");
  cmd->add_flag("--impulse", o->impulse, "impulse at the plant input u (the default)");
  cmd->add_flag("--initial", o->initial, "free response from --x0 (state feedback only)");
  cmd->callback([o] { run(*o); });
}

}  // namespace motobalance::cli
