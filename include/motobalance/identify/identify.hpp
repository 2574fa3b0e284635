// The identification of a robot from its experiments' logs: an output-error fit of the robot
// simulator's plant to the logged sensor words, by Levenberg-Marquardt, with the standard
// deviations of the estimates (docs/identification.md).
#pragma once

#include <string>
#include <vector>

#include "motobalance/identify/experiment_log.hpp"
#include "motobalance/identify/groups.hpp"
#include "motobalance/plant/robot.hpp"

namespace motobalance::identify {

/// How the fit runs.
/// - `substeps`: RK4 steps per control period in the model's simulation (each piece between
///   breakpoints, the command's delay and the IMU's outputs, gets its share, at least one);
/// - `max_iterations`: Levenberg-Marquardt iterations per pass;
/// - `max_relative_sigma`: a group whose standard deviation exceeds this fraction of its value (for
///   c: of the prior's scale, max(c_prior, 1 mN m / I_w)) after the fit is declared not identified
///   by these logs and kept from the prior (the fit is then run again without it);
/// - `catch_angle` (rad): a release log is used up to the first sample whose lean reaches it;
/// - `correlated_residuals`: the covariance allows for residuals correlated from tick to tick (the
///   Newey-West sandwich for the encoder, and for an IMU signal whose noise does not dither its
///   quantum or that is read twice; docs/identification.md); false: (JᵀWJ)⁻¹ as if they were white;
/// - `jitter_covariance`: with correlated_residuals, the sandwich's middle also holds the scores'
///   spread that the prior's computation_jitter causes (each command change's instant moved by the
///   jitter, through the model's sensitivity to it).
/// - `balance_window` (s): a balance log is fitted in windows about this long, each from its own
///   initial state (multiple shooting: the closed loop's unstable plant diverges in a longer
///   open-loop simulation); at least 5 control periods.
/// - `held`: groups kept at the prior's value although a log informs them (reported as not
///   identified, the reason saying so): for controlled experiments on the fit, e.g. α's spread from a
///   release with γ known.
struct IdentifyOptions {
  int substeps = 10;
  bool correlated_residuals = true;
  bool jitter_covariance = true;
  int max_iterations = 40;
  double max_relative_sigma = 0.1;
  double catch_angle = 10.0 * 0.017453292519943295;
  double balance_window = 0.3;
  std::vector<Group> held;
};

/// A group's estimate. `identified` false: `value` is the prior's and `reason` says why the logs
/// do not determine it; `sigma` is then 0. `logs`: the names of the logs that inform it.
struct GroupEstimate {
  std::string key, unit;
  double value = 0, sigma = 0, prior = 0;
  bool identified = false;
  std::string reason;
  std::vector<std::string> logs;
};

/// A per-log parameter the fit estimates besides the groups (a release's initial lean and rate,
/// the IMU's offsets, the encoder count's origin, a balance window's initial state), SI units.
/// `t`: for a balance window's state ("window_theta", "window_theta_dot", "window_omega",
/// "window_phi"), the instant it refers to (s from the log's first sample); 0 otherwise.
struct NuisanceEstimate {
  std::string log, key, unit;
  double value = 0, sigma = 0, t = 0;
};

/// How well the model explains one signal of one log: `samples`, the residual's standard deviation
/// `sigma` (measured − predicted, SI units: rad or rad/s), the noise the sensor model expects
/// `expected_sigma` (noise and quantization Δ²/12), the variance explained 1 − var(residual) /
/// var(signal) (percent), and the residuals themselves.
struct SignalFit {
  std::string log, signal, unit;
  std::size_t samples = 0;
  double sigma = 0, expected_sigma = 0, variance_explained = 0, max_abs_residual = 0;
  std::vector<double> t, residuals;
};

/// A robot file parameter or hardware key after the identification: `identified` when it was
/// computed from at least one identified group, else the prior's value.
struct ParameterValue {
  std::string key, unit;
  double value = 0, prior = 0;
  bool identified = false;
};

/// What identify() found.
struct Identification {
  std::vector<GroupEstimate> groups;  ///< the seven groups in Group order
  std::vector<NuisanceEstimate> nuisance;
  std::vector<SignalFit> fits;
  std::vector<ParameterValue> parameters;  ///< the [robot] keys, then coulomb_friction, driver_current_limit
  plant::RobotSource robot;                ///< the prior with the identified groups (robot_with_groups)
  int iterations = 0;                      ///< Levenberg-Marquardt iterations, all passes
  double cost = 0;                         ///< the final weighted sum of squared residuals
};

/// Identifies the groups the logs inform (wheel: a, K_e, c, U; release: alpha, and gamma beside it, reported
/// only when determined to max_relative_sigma; balance: alpha, gamma and the delay) from `logs`, the rest
/// kept from `prior`. Each log is first checked (check_log). The model: robot::RobotPlant of the prior with
/// the groups (robot_with_groups) and its hardware's power chain, friction form and driver limit, driven by
/// each sample's motor voltage from the command's delay on within the tick; a wheel log with the frame held
/// (θ = θ̇ = 0, I_w ω̇ = T); a balance log in windows of options.balance_window, each from its own fitted
/// initial state [θ, θ̇, ω, φ]; the IMU read as its latest output (refreshed every imu_period, imu_output_age
/// old) plus an offset, the encoder's angle plus an origin. Residuals are weighted per signal by the sensor's
/// noise (white noise and quantization Δ²/12), then by the residuals' own standard deviation in a second
/// pass; the covariance at the optimum is the sandwich of IdentifyOptions::correlated_residuals and
/// jitter_covariance (docs/identification.md). Throws ParseError
/// for a log check_log refuses, InvalidArgument for no logs, a log of no experiment, a balance window below 5
/// periods or a prior groups_of refuses, NoSolution when the fit does not converge.
Identification identify(const std::vector<ExperimentLog>& logs, const plant::RobotSource& prior,
                        const IdentifyOptions& options = {});

/// The predicted outputs of one log for given groups and nuisance (the model of identify()),
/// for tests and figures: θ, θ̇ as the IMU reports them and φ as the encoder count gives it (without
/// the offsets), at each used sample.
struct PredictedLog {
  std::vector<double> theta, theta_dot, phi;
};
/// `x0` = [θ0, θ̇0] of a release or a balance log (ignored for the wheel). A balance log is simulated in one
/// piece from [θ0, θ̇0, 0, 0] (it diverges from the log within a second: the fit uses windows). Throws as
/// robot_with_groups.
PredictedLog predict_log(const ExperimentLog& log, const plant::RobotSource& prior, const GroupValues& groups,
                         double theta0, double theta_dot0, const IdentifyOptions& options = {});

}  // namespace motobalance::identify
