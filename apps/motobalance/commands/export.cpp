// `motobalance export`: one design's digital controller as the firmware's gains header.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/io/output.hpp"
#include "motobalance/robot/firmware_header.hpp"
#include "motobalance/study/reproduction.hpp"
#include "motobalance/study/verdict.hpp"

namespace motobalance::cli {

namespace {

std::string read_text(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw ParseError(fmt::format("{}: cannot open the {} file", path, what));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The robot as a text to hash: the file, or the built-in robot's parameters.
std::string robot_text(const plant::RobotSource& r, const std::string& path) {
  if (!path.empty()) return read_text(path, "robot");
  std::string t = r.name;
  if (r.robot) {
    for (const auto& info : plant::parameter_table())
      t += fmt::format("\n{} = {:.17g}", info.key, (*r.robot).*info.member);
  }
  return t;
}

// The firmware schedules its ticks in whole microseconds (kTsMicros, micros()): a period that is
// not one would run at another rate than the gains were computed for.
void check_whole_microseconds(double ts) {
  const double us = ts * 1e6;
  if (!std::isfinite(us) || std::abs(us - std::round(us)) > 1e-6 * std::max(1.0, us)) {
    throw InvalidArgument(fmt::format(
        "--ts is {} s: the firmware's period is a whole number of microseconds (kTsMicros, counted by "
        "micros()), and {} µs is not one; give e.g. --ts {}",
        ts, us, std::max(1.0, std::round(us)) * 1e-6));
  }
}

// Each tick of the firmware reads the IMU and steps the controller before the next one is due: it
// cannot run with a period shorter than the robot's computation delay.
void check_firmware_period(double ts, const plant::RobotSource& robot) {
  const double delay = robot.hardware.timing.computation_delay;
  if (ts < delay) {
    throw InvalidArgument(fmt::format(
        "--ts is {} s: the firmware cannot run a tick in less than the robot's computation delay, {} s "
        "([timing] computation_delay of the robot file, or the kit's default when it gives none: the "
        "IMU read and the control step); give --ts {} or more",
        ts, delay, delay));
  }
}

// A header whose linear sampled-data loop is unstable would make the robot fall: refused, with what
// to do instead.
// `delay` is the robot's computation delay: a --ts below it is not suggested (check_firmware_period
// would refuse it).
void check_stable(const study::DigitalResult& d, study::Gains gains, double ts, double delay) {
  const study::SampledResult& s = gains == study::Gains::kRedesign ? d.redesign->discrete : d.discrete;
  if (s.spectral_radius < 1.0) return;  // NaN (not realizable) is refused too
  std::string instead;
  if (gains == study::Gains::kContinuous && d.redesign && d.redesign->discrete.spectral_radius < 1.0) {
    instead = fmt::format("--gains redesign (the discrete redesign at this Ts, spectral radius {:.4g})",
                          d.redesign->discrete.spectral_radius);
  }
  if (gains == study::Gains::kContinuous && d.discrete.Ts_max && *d.discrete.Ts_max > delay) {
    instead += fmt::format(
        "{}a --ts in [{}, {:.4g}) s (at least the computation delay, and below the "
        "period where these gains stop being stable)",
        instead.empty() ? "" : ", or ", delay, *d.discrete.Ts_max);
  }
  if (instead.empty()) instead = "a smaller --ts or another design";
  throw InvalidArgument(fmt::format(
      "export: {} ({} gains) at Ts = {} s: the linear sampled-data loop is unstable (spectral radius "
      "{:.4g}, at least 1), so the robot would fall; use {} (--allow-unstable writes it anyway, for "
      "bench experiments)",
      d.id, study::to_string(gains), ts, s.spectral_radius, instead));
}

struct Options {
  std::string robot, study, design, gains, out, profile = "kit";
  double ts = 0.01;
  bool allow_unstable = false;
};

// The controller of the chosen design at --ts (the verdict's recommendation without --design).
void run_export(const Options& o) {
  const io::OutputFile out("--out", o.out);
  check_not_inputs(out, {{"--robot", o.robot}, {"--study", o.study}});
  std::optional<study::Gains> gains;
  if (!o.gains.empty()) gains = study::gains_option(o.gains);
  const auto [text, origin] = load_study(o.study);
  const plant::RobotSource robot = load_robot(o.robot);
  if (!robot.robot) {
    throw InvalidArgument(
        fmt::format("{}: export needs a [robot] table (the firmware's voltage limit and the "
                    "verdict's nonlinear model); this file gives a [model]",
                    robot.origin));
  }
  check_firmware_period(o.ts, robot);
  check_whole_microseconds(o.ts);
  // Without --design the verdict has every design at --ts: the controller is selected there, not
  // computed again. With --design only that design (and the controller it takes K from) is
  // implemented at --ts, not the whole reproduction.
  std::optional<study::DigitalResult> chosen;
  const study::DigitalResult* d = nullptr;
  std::string id = o.design;
  if (id.empty()) {
    study::VerdictOptions vo;
    vo.ts = o.ts;
    vo.profile = o.profile;
    vo.sensitivity = false;  // the recommendation does not read it
    const study::Verdict v = study::verdict(robot, text, origin, vo);
    if (!v.recommended) throw NoSolution(fmt::format("export: the verdict recommends no design ({})", v.why));
    id = v.designs[*v.recommended].id;
    if (!gains) gains = v.designs[*v.recommended].gains;
    for (const auto& x : v.digital)
      if (x.id == id) chosen = x;
  } else {
    study::ReproduceOptions ro;
    ro.ts = o.ts;
    chosen = study::design_digital(study::run_designs(robot, text, origin, ro), id);
  }
  if (!chosen) throw InvalidArgument(fmt::format("export: the verdict has no digital result of {}", id));
  d = &*chosen;
  if (!gains) gains = study::default_gains(*d);
  const design::DigitalController* c = &study::select_controller(*d, *gains);
  if (!o.allow_unstable) check_stable(*d, *gains, o.ts, robot.hardware.timing.computation_delay);
  robot::FirmwareSource s{robot.origin,
                          origin,
                          id,
                          study::to_string(*gains),
                          robot::content_hash(robot_text(robot, o.robot)),
                          robot::content_hash(text)};
  io::PendingFile header = out.stage(robot::firmware_header(*c, robot.robot->V_max, s));
  io::finish(fmt::format("motobalance: wrote {} ({} {} gains, {})\n", o.out, id, study::to_string(*gains),
                         c->method),
             {&header});
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "write one design's gains as a C++11 header for the firmware");
  cmd->footer(
      "Examples:\n"
      "  motobalance export --out gains.h                          # the verdict's recommended design\n"
      "  motobalance export --design lqr.case2 --gains redesign --out "
      "firmware/MotoBalance/examples/Balance/gains.h");
  auto o = std::make_shared<Options>();
  add_robot_study_options(cmd, o->robot, o->study);
  cmd->add_option("--design", o->design, "design id of the study; default: the verdict's recommended design");
  cmd->add_option("--profile", o->profile,
                  "without --design: the profile of the verdict that recommends the design (kit: the real "
                  "robot's sensors, duty steps and delay; ideal)")
      ->capture_default_str();
  cmd->add_option(
      "--gains", o->gains,
      "continuous (the continuous design run digitally) or redesign (the discrete redesign); default: "
      "the redesign when the design has one");
  cmd->add_option("--ts", o->ts,
                  "sampling period of the controller, s: a whole number of microseconds (the firmware's "
                  "scheduler counts micros()), at least the robot's computation delay, at most 1")
      ->capture_default_str();
  cmd->add_flag("--allow-unstable", o->allow_unstable,
                "write the header even when the linear sampled-data loop at --ts is unstable (spectral "
                "radius >= 1): for bench experiments, never to balance the robot");
  cmd->add_option("--out", o->out, "the header to write (e.g. gains.h)")->required();
  cmd->callback([o] { run_export(*o); });
}

}  // namespace motobalance::cli
