// The options `motobalance design` and `motobalance simulate` share (robot, grid, output, PID
// gains, LQR weights, the state feedback an observer or LQG uses) and how they become inputs of
// study::run_design.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/io/output.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/digital.hpp"

namespace motobalance::cli {

/// --robot, --json, and for commands with responses --window, --dt, --csv (kept as text and
/// parsed strictly by parse_grid).
struct Common {
  std::string robot, csv, window = "5", dt = "0.01";
  std::string ts;  ///< --ts: also run the design digitally at this sampling period (s)
  bool json = false;
  const CLI::Option* csv_option = nullptr;  ///< set by add_common when the command has --csv
};
void add_common(CLI::App* cmd, Common& c, bool responses);
/// The --csv output when it was given (an empty path is refused, and so is the --robot file),
/// checked before any work. Throws io::OutputError.
std::optional<io::OutputFile> csv_output(const Common& c);

/// The response grid: window (s) and step (s).
struct Grid {
  double window, dt;
};
/// --window and --dt as numbers, checked by check_grid. Throws InvalidArgument naming the option.
Grid parse_grid(const Common& c);

/// --Kp, --Ki, --Kd, --Tf as given.
struct PidOptions {
  std::string Kp, Ki, Kd, Tf;
};
void add_pid_options(CLI::App* cmd, PidOptions& o);
/// The gains (absent ones 0). Throws InvalidArgument when none of --Kp, --Ki, --Kd is given, for
/// a bad number, or a negative --Tf.
design::Pid parse_pid(const PidOptions& o);

/// --Q, --R (diagonals) and Bryson's --bryson-x-max, --bryson-u-max.
struct WeightOptions {
  std::string Q, R, bryson_x_max, bryson_u_max;
  bool any() const { return !Q.empty() || !R.empty() || !bryson_x_max.empty() || !bryson_u_max.empty(); }
};
/// Adds the four options; `prefix` starts their help texts.
void add_weight_options(CLI::App* cmd, WeightOptions& o, const std::string& prefix);
/// An lqr design (id "lqr") for n states and m inputs: Q from --Q (n values >= 0) or Bryson's
/// rule on --bryson-x-max (n values > 0); R from --R (m values > 0) or --bryson-u-max (m values
/// > 0). Throws InvalidArgument naming the option for a missing, conflicting or bad weight.
study::DesignSpec lqr_spec(const WeightOptions& o, Eigen::Index n, Eigen::Index m);

/// The state feedback that an observer or LQG design uses, from exactly one of: `K_text` (--K,
/// 1 x n, id "given", with eig(A - BK) as its controller poles), `poles_text`
/// (--controller-poles, a place design, id "place") or the weights (an lqr design, id "lqr").
/// Throws InvalidArgument when none or several are given or one is bad; NoSolution from the
/// design.
study::DesignResult state_feedback(const std::string& K_text, const std::string& poles_text,
                                   const WeightOptions& weights, const study::ModelAnalysis& model,
                                   const Grid& grid);

/// --Qn and --Rn, the diagonal noise intensities (required).
void add_noise_options(CLI::App* cmd, std::string& Qn, std::string& Rn);

/// --ts: the design `d` run as a digital controller (study::digital_implementation), its
/// `controller` (observer / LQG) first so that the compensator's redesign can use its redesigned K;
/// nullopt without --ts. Throws InvalidArgument naming --ts for a value outside [1e-6, 1] s, and the
/// design's errors prefixed with `context`.
std::optional<study::DigitalResult> digital_of(const Common& c, const study::DesignResult& d,
                                               const study::DesignResult* controller,
                                               const study::ModelAnalysis& model, const std::string& context);

}  // namespace motobalance::cli
