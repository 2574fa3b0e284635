// `motobalance design <kind>`: one controller or estimator designed on a robot, as in the thesis's
// chapters 3-5, with its closed loop and responses (the machinery of `motobalance reproduce`).
#include <fmt/format.h>

#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "design_options.hpp"
#include "motobalance/report/command_json.hpp"
#include "motobalance/report/design_text.hpp"
#include "motobalance/report/json.hpp"
#include "options.hpp"
#include "output.hpp"

namespace motobalance::cli {

namespace {

struct Options {
  Common common;
  PidOptions pid;
  std::string poles;
  WeightOptions weights;  // lqr, or the controller of observer / lqg
  std::string K, controller_poles;
  std::string factor;
  std::string Qn, Rn, x0, e0;
};

void run_kalman(const Options& o) {
  // No root locus: only the report's figures draw it, and it is one eigenvalue problem per gain,
  // nearly all of the cost for a large [model] (a 200-state one took 90 s).
  const study::ModelAnalysis model =
      study::analyze_model(load_robot(o.common.robot), study::RootLocusPolicy::kSkip);
  const Eigen::Index n = model.sys.nx(), p = model.sys.ny();
  const Vector qn = parse_numbers("--Qn", o.Qn, n);
  const Vector rn = parse_numbers("--Rn", o.Rn, p);
  require_positive("--Qn", qn, false);
  require_positive("--Rn", rn, true);
  const Matrix Qn = diagonal_matrix(qn), Rn = diagonal_matrix(rn);
  const design::LqeResult k =
      in_context("design kalman", [&] { return study::kalman_filter(model.sys, Qn, Rn); });
  const analysis::Stability stability = analysis::classify(k.estimator_poles, model.sys.timebase());
  std::cout << (o.common.json ? report::dump(report::kalman_json(k, Qn, Rn, stability, model.source))
                              : report::kalman_text(k, Qn, Rn, stability, model.source));
}

// The spec of a design subcommand from its options; an observer or LQG also sets the state
// feedback it uses (its `earlier` design), `context` names the failing step.
struct Built {
  study::DesignSpec spec;
  std::optional<study::DesignResult> controller;
  std::string context;
};
using BuildSpec = Built (*)(const Options&, const study::ModelAnalysis&, const Grid&);

Built pid_spec(const Options& o, const study::ModelAnalysis&, const Grid&) {
  Built b{{}, std::nullopt, "design pid"};
  b.spec.id = "pid";
  b.spec.parameters = study::PidSpec{parse_pid(o.pid)};
  return b;
}

Built place_spec(const Options& o, const study::ModelAnalysis& model, const Grid&) {
  Built b{{}, std::nullopt, "design place --poles"};
  b.spec.id = "place";
  b.spec.parameters = study::PlaceSpec{parse_complex_numbers("--poles", o.poles, model.sys.nx())};
  return b;
}

Built lqr_design_spec(const Options& o, const study::ModelAnalysis& model, const Grid&) {
  return Built{lqr_spec(o.weights, model.sys.nx(), model.sys.nu()), std::nullopt, "design lqr"};
}

// The state feedback first, as the `earlier` design the observer or filter refers to.
Built observer_spec(const Options& o, const study::ModelAnalysis& model, const Grid& grid) {
  study::CompensatorSpec observer;
  observer.observer_factor = parse_number("--factor", o.factor);
  require_positive("--factor", observer.observer_factor);
  Built b{{}, state_feedback(o.K, o.controller_poles, o.weights, model, grid), "design observer"};
  observer.controller = b.controller->spec.id;
  b.spec.id = "observer";
  b.spec.parameters = std::move(observer);
  return b;
}

Built lqg_spec(const Options& o, const study::ModelAnalysis& model, const Grid& grid) {
  const Eigen::Index n = model.sys.nx(), p = model.sys.ny();
  study::LqgSpec lqg;
  const Vector qn = parse_numbers("--Qn", o.Qn, n);
  const Vector rn = parse_numbers("--Rn", o.Rn, p);
  require_positive("--Qn", qn, false);
  require_positive("--Rn", rn, true);
  lqg.Qn = diagonal_matrix(qn);
  lqg.Rn = diagonal_matrix(rn);
  lqg.x0 = parse_numbers("--x0", o.x0, n);
  lqg.e0 = parse_numbers("--e0", o.e0, n);
  Built b{{}, state_feedback(o.K, o.controller_poles, o.weights, model, grid), "design lqg"};
  lqg.controller = b.controller->spec.id;
  b.spec.id = "lqg";
  b.spec.parameters = std::move(lqg);
  return b;
}

void run(BuildSpec build, const Options& o) {
  const Grid grid = parse_grid(o.common);
  const std::optional<io::OutputFile> csv = csv_output(o.common);
  const study::ModelAnalysis model =
      study::analyze_model(load_robot(o.common.robot), study::RootLocusPolicy::kSkip);
  Built b = build(o, model, grid);
  b.spec.window = grid.window;
  std::map<std::string, study::DesignResult> earlier;
  const study::DesignResult* controller = nullptr;
  if (b.controller)
    controller = &earlier.emplace(b.controller->spec.id, std::move(*b.controller)).first->second;
  const study::DesignResult d =
      in_context(b.context, [&] { return study::run_design(b.spec, model, earlier, grid.dt); });
  const std::optional<study::DigitalResult> digital = digital_of(o.common, d, controller, model, b.context);
  const std::string out = o.common.json
                              ? report::dump(report::design_command_json(d, digital ? &*digital : nullptr,
                                                                         controller, model.source, grid.dt))
                              : report::design_text(d, controller, model.source, grid.dt) +
                                    (digital ? report::digital_text(*digital) : std::string());
  // Nothing is written before everything has been computed; the CSV is written whole.
  write_results(out, csv, d.responses);
}

void add_poles_option(CLI::App* cmd, Options& o) {
  cmd->add_option("--poles", o.poles,
                  "the n closed-loop poles of A - BK, comma-separated; complex ones in conjugate pairs "
                  "as a+bi,a-bi")
      ->type_name("LIST")
      ->required();
}

// --K, --controller-poles or the weights: the state feedback of an observer or LQG.
void add_controller_options(CLI::App* cmd, Options& o) {
  cmd->add_option("--K", o.K, "the state feedback gain K (1 x n), comma-separated")->type_name("LIST");
  cmd->add_option("--controller-poles", o.controller_poles,
                  "or: place the controller's poles here first (as design place --poles)")
      ->type_name("LIST");
  add_weight_options(cmd, o.weights, "or, for an LQR controller: ");
}

void add_observer_options(CLI::App* cmd, Options& o) {
  add_controller_options(cmd, o);
  cmd->add_option("--factor", o.factor,
                  "observer poles = factor x the controller's closed-loop poles (thesis §4.7: 5, 8, 10)")
      ->type_name("NUMBER")
      ->required();
}

void add_lqg_options(CLI::App* cmd, Options& o) {
  add_controller_options(cmd, o);
  add_noise_options(cmd, o.Qn, o.Rn);
  cmd->add_option("--x0", o.x0, "initial state x(0) = [theta, theta_dot, omega] (eq. (5.19))")
      ->type_name("LIST")
      ->required();
  cmd->add_option("--e0", o.e0, "initial estimation error e(0) = x(0) - x_hat(0)")
      ->type_name("LIST")
      ->required();
}

// One subcommand: its options and what it runs (a design through study::run_design, or the
// Kalman filter alone).
struct Subcommand {
  const char* name;
  const char* description;
  std::string examples;
  bool responses;  // has --window, --dt, --csv, --ts
  void (*add_options)(CLI::App*, Options&);
  std::function<void(const Options&)> run;
};

void add_kind(CLI::App* design, const Subcommand& k) {
  auto* cmd = design->add_subcommand(k.name, k.description);
  cmd->footer("Examples:\n" + k.examples);
  auto o = std::make_shared<Options>();
  add_common(cmd, o->common, k.responses);
  k.add_options(cmd, *o);
  cmd->callback([run = k.run, o] { run(*o); });
}

}  // namespace

void add_design_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("design",
                                 "Design one controller or estimator on a robot: gains, closed-loop poles, "
                                 "stability and response metrics");
  cmd->require_subcommand(1);
  const std::string robot = "--robot robots/thesis-printed.toml";
  cmd->footer(
      "Kinds: pid, place, lqr, observer, kalman, lqg, hinfsyn, mixsyn ('motobalance design <kind> --help' "
      "for "
      "each).\n"
      "Examples:\n"
      "  motobalance design lqr --Q 1,1,1 --R 0.01\n"
      "  motobalance design place --poles -9.67+0.14i,-9.67-0.14i,-350 --json > place.json");
  const auto design = [](BuildSpec build) { return [build](const Options& o) { run(build, o); }; };
  const Subcommand kinds[] = {
      {"pid", "PID (or PD, PI) controller in the thesis's loop feedback(G, C)",
       "  motobalance design pid --Kp -256 --Ki -733 --Kd -22.4           # pidtune's gains, §3.1.3\n"
       "  motobalance design pid --Kp -2209 --Kd -70 --window 3 --csv pd.csv\n",
       true, [](CLI::App* c, Options& o) { add_pid_options(c, o.pid); }, design(pid_spec)},
      {"place", "Pole placement u = -K x (place)",
       "  motobalance design place --poles -9.835,-9.816,-0.6475 " + robot +
           "\n"
           "  motobalance design place --poles -9.67+0.14i,-9.67-0.14i,-347 --json\n",
       true, add_poles_option, design(place_spec)},
      {"lqr", "Linear-quadratic regulator u = -K x (lqr), diagonal weights or Bryson's rule",
       "  motobalance design lqr --Q 1,1,1 --R 0.01 " + robot +
           "   # eq. (4.23)\n"
           "  motobalance design lqr --bryson-x-max 0.1,2,300 --bryson-u-max 12\n"
           "  motobalance design lqr --Q 1,1,1 --R 0.01 --ts 0.01   # as a 100 Hz digital controller\n"
           "  motobalance design lqr --bryson-x-max 0.1,2,300 --R 0.000069 --csv lqr.csv\n",
       true, [](CLI::App* c, Options& o) { add_weight_options(c, o.weights, ""); }, design(lqr_design_spec)},
      {"observer",
       "Luenberger observer N times faster than a state feedback, and the compensator's closed loop",
       "  motobalance design observer --Q 1,1,1 --R 0.01 --factor 5\n"
       "  motobalance design observer --controller-poles -9.835,-9.816,-0.6475 --factor 8\n"
       "  motobalance design observer --K -6758.2,-698,-10 --factor 10 --json\n",
       true, add_observer_options, design(observer_spec)},
      {"kalman", "Steady-state Kalman filter (lqe) with noise on every state",
       "  motobalance design kalman --Qn 1e-5,1e-4,1e-4 --Rn 1e-7      # eq. (5.17)\n"
       "  motobalance design kalman --Qn 1e-2,1e-2,1e-2 --Rn 1e-9 --json\n",
       false, [](CLI::App* c, Options& o) { add_noise_options(c, o.Qn, o.Rn); }, run_kalman},
      {"lqg", "LQG: Kalman filter with a state feedback, initial response of [x; e]",
       "  motobalance design lqg --Q 100,0.25,1e-5 --R 0.000069 --Qn 1e-5,1e-4,1e-4 --Rn 1e-7 \\\n"
       "      --x0 0.05,0.1,0 --e0 0.1,0.1,0.1 --window 4                # Table 5.2\n"
       "  motobalance design lqg --K -6758.2,-698,-10 --Qn 1e-2,1e-2,1e-2 --Rn 1e-9 --x0 0.05,0.1,0 \\\n"
       "      --e0 0.1,0.1,0.1 --csv lqg.csv\n",
       true, add_lqg_options, design(lqg_spec)}};
  for (const Subcommand& k : kinds) add_kind(cmd, k);
  add_hinf_commands(cmd);
}

}  // namespace motobalance::cli
