// The renderings of one run of a variant on the simulated robot.
#include "motobalance/report/robot_run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "motobalance/report/json.hpp"
#include "motobalance/report/plot.hpp"
#include "motobalance/report/verdict.hpp"

namespace motobalance::report {

namespace {

constexpr double kDeg = 0.017453292519943295;

}  // namespace

std::string robot_run_csv(const robot::RobotTrajectory& t) {
  std::string out = "t,theta,theta_dot,omega,u,measured_theta,measured_theta_dot,measured_omega\n";
  for (size_t k = 0; k < t.t.size(); ++k) {
    out += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", t.t[k],
                       t.theta[k], t.theta_dot[k], t.omega[k], t.command[k], t.measured_theta[k],
                       t.measured_theta_dot[k], t.measured_omega[k]);
  }
  return out;
}

std::string robot_outcome_text(const study::RunResult& r) {
  const robot::RobotSummary& s = r.run.summary;
  switch (s.outcome) {
    case robot::RobotOutcome::kBalanced:
      return fmt::format(
          "balanced: never fell, and settled over the last {:.4g} s up to t = {:.4g} s (|theta| < {:.4g}°, "
          "|theta_dot| < {:.4g}°/s; at most {:.3g}° and {:.3g}°/s)",
          r.run_options.settle_window, s.duration, r.run_options.settled_angle / kDeg,
          r.run_options.settled_rate / kDeg, s.window_max_theta / kDeg, s.window_max_theta_dot / kDeg);
    case robot::RobotOutcome::kFell:
      return fmt::format("fell at t = {:.4g} s (|theta| reached {:.4g}°)", s.fell_at.value_or(s.duration),
                         r.fall_angle / kDeg);
    case robot::RobotOutcome::kLimitCycle:
      return fmt::format(
          "limit_cycle: never fell and stayed within {:.4g}° of upright over the last {:.4g} s, but did not "
          "settle (at most {:.3g}° and {:.3g}°/s there)",
          r.run_options.upright_angle / kDeg, r.run_options.settle_window, s.window_max_theta / kDeg,
          s.window_max_theta_dot / kDeg);
    case robot::RobotOutcome::kDrifting:
      break;
  }
  return fmt::format(
      "drifting: still up at t = {:.4g} s but left {:.4g}° of upright in the last {:.4g} s (at most {:.3g}° "
      "and {:.3g}°/s there; at the end theta = {:.4g}°, theta_dot = {:.4g}°/s)",
      s.duration, r.run_options.upright_angle / kDeg, r.run_options.settle_window, s.window_max_theta / kDeg,
      s.window_max_theta_dot / kDeg, s.final_state.theta / kDeg, s.final_state.theta_dot / kDeg);
}

std::string robot_run_text(const study::RunResult& r, const plant::RobotSource& robot,
                           const std::string& study_origin, const study::RunOptions& o) {
  const robot::RobotSummary& s = r.run.summary;
  std::string out = fmt::format("run: {} ({} gains, {}) of {} on {} ({}), {} profile, Ts = {} s", r.id,
                                study::to_string(r.gains), r.method, study_origin, robot.name, robot.origin,
                                r.profile.name, r.profile.ts);
  if (!r.profile.exact_state || r.profile.quantize_duty) out += fmt::format(", seed {}", o.seed);
  out += fmt::format("\nfrom theta = {:.6g}°, theta_dot = {:.6g}°/s, omega = {:.6g} rad/s, horizon {} s\n",
                     o.x0(0) / kDeg, o.x0(1) / kDeg, o.x0(2), o.horizon);
  out += "outcome: " + robot_outcome_text(r) + "\n";
  out += fmt::format(
      "max |theta| {:.4g}°, peak |u| {:.4g} V, RMS u {:.4g} V, saturated {:.1f} % of the time, peak |omega| "
      "{:.4g} rad/s\n",
      s.max_abs_theta / kDeg, s.peak_voltage, s.rms_voltage, 100.0 * s.saturated_fraction,
      s.peak_wheel_speed);
  return out;
}

TrajectoryPanels trajectory_panels(const std::string& volts_label) {
  TrajectoryPanels p;
  p.theta.xlabel = p.volts.xlabel = "t (s)";
  p.theta.ylabel = "θ (°)";
  p.volts.ylabel = volts_label;
  p.theta.key = p.volts.key = "inside right top";
  return p;
}

void add_trajectory(TrajectoryPanels& p, const robot::RobotTrajectory& tr, const std::string& theta_title,
                    const std::string& volts_title) {
  const Eigen::Index n = static_cast<Eigen::Index>(tr.t.size());
  Matrix a(n, 2), b(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    a(i, 0) = b(i, 0) = tr.t[size_t(i)];
    a(i, 1) = tr.theta[size_t(i)] / kDeg;
    b(i, 1) = tr.command[size_t(i)];
  }
  p.theta.series.push_back({theta_title, a, "lines lw 2", {}});
  p.volts.series.push_back({volts_title, b, "steps lw 1.5", {}});
}

std::string robot_run_figure(const study::RunResult& r, const std::string& format) {
  const robot::RobotTrajectory& tr = *r.run.trajectory;
  TrajectoryPanels panels = trajectory_panels("u (V)");
  Plot& theta = panels.theta;
  theta.stem = "run";
  theta.title = fmt::format("{} ({}) from θ_0 = {:.4g}° ({} profile, Ts = {} s): {}", r.id,
                            study::to_string(r.gains), tr.theta.front() / kDeg, r.profile.name, r.profile.ts,
                            robot::to_string(r.run.summary.outcome));
  add_trajectory(panels, tr, "θ", "u applied");
  theta.below.push_back(panels.volts);
  // gnuplot writes beside its script: a private folder in the temporary directory, never committed,
  // so it is removed with everything in it when `staging` goes.
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / fmt::format("motobalance-run-figure-{}", ::getpid());
  const io::OutputFolder folder("figure", scratch);
  const io::OutputFolder::Staging staging = folder.stage();
  render(theta, staging, ".");
  const std::filesystem::path file = staging.dir() / ("run." + format);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::OutputError(fmt::format("--figure: gnuplot wrote no {}", file.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json robot_run_json(const study::RunResult& r, const plant::RobotSource& robot,
                              const std::string& study_origin, const study::RunOptions& o) {
  const robot::RobotSummary& s = r.run.summary;
  nlohmann::json summary = robot_summary_json(s);
  summary["duration"] = s.duration;
  summary["final_state"] = {{"theta_deg", s.final_state.theta / kDeg},
                            {"theta_dot_deg_s", s.final_state.theta_dot / kDeg},
                            {"omega", s.final_state.omega},
                            {"phi", s.final_state.phi}};
  return {{"schema", "motobalance.run/1"},
          {"robot", robot_json(robot)},
          {"study", study_origin},
          {"design", r.id},
          {"gains", study::to_string(r.gains)},
          {"method", r.method},
          {"profile", r.profile.name},
          {"ts", r.profile.ts},
          {"horizon", o.horizon},
          {"seed", o.seed},
          {"fall_angle_deg", r.fall_angle / kDeg},
          {"initial_state",
           {{"theta_deg", o.x0(0) / kDeg}, {"theta_dot_deg_s", o.x0(1) / kDeg}, {"omega", o.x0(2)}}},
          {"outcome", robot::to_string(s.outcome)},
          {"outcome_text", robot_outcome_text(r)},
          {"summary", summary}};
}

}  // namespace motobalance::report
