// The renderings of `motobalance run` (one variant on the simulated robot): the samples as CSV,
// the outcome as text, the JSON of schema motobalance.run/1. Pure conversion: nothing is computed here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "motobalance/io/output.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/report/plot.hpp"
#include "motobalance/study/verdict.hpp"

namespace motobalance::report {

/// The header "t,theta,theta_dot,omega,u,measured_theta,measured_theta_dot,measured_omega" and one
/// line per sample t_k (SI units, radians; u the voltage the motor receives from the command of
/// t_k), every value with 10 significant digits. The first line is the initial state.
std::string robot_run_csv(const robot::RobotTrajectory& t);

/// The outcome in words ("balanced ...", "fell at t = ... s", "drifting ..."), as the verdict
/// classifies a run.
std::string robot_outcome_text(const study::RunResult& r);

/// What ran and how it ended, for a terminal.
std::string robot_run_text(const study::RunResult& r, const plant::RobotSource& robot,
                           const std::string& study_origin, const study::RunOptions& o);

/// The two panels of a trajectory figure: θ (°) over t, and below it the applied voltage over t
/// (y label `volts_label`), both keyed inside right top; without series, stem or title.
struct TrajectoryPanels {
  Plot theta, volts;
};
TrajectoryPanels trajectory_panels(const std::string& volts_label);

/// Adds the θ (°, lines) and applied-voltage (steps) series of `tr` to `p`, entitled `theta_title`
/// and `volts_title`.
void add_trajectory(TrajectoryPanels& p, const robot::RobotTrajectory& tr, const std::string& theta_title,
                    const std::string& volts_title);

/// θ(t) and u(t) of the run (two panels) drawn by gnuplot (report::render) in a temporary folder
/// that is removed afterwards: the bytes of the figure, `format` "png" or "svg". Throws
/// io::OutputError when gnuplot cannot be run or fails.
std::string robot_run_figure(const study::RunResult& r, const std::string& format);

/// `motobalance run --json`: schema "motobalance.run/1".
nlohmann::json robot_run_json(const study::RunResult& r, const plant::RobotSource& robot,
                              const std::string& study_origin, const study::RunOptions& o);

}  // namespace motobalance::report
