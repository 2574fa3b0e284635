// The model of a balance log (private to the identify layer): multiple shooting. The robot balances
// under its controller, an unstable plant in a closed loop, so the logged commands applied to the
// model from one initial state diverge from the log within a second (the unstable pole's e^{√α t});
// the log is cut into short windows, each simulated from its own initial state (a nuisance
// parameter of the fit) with the logged commands (docs/identification.md, "The balance log").
#pragma once

#include <vector>

#include "log_model.hpp"

namespace motobalance::identify::detail {

/// The components of a window's initial state, in robot::RobotState's order: θ (rad), θ̇ (rad/s),
/// ω (rad/s, the wheel's speed relative to the body), φ (rad, its angle).
inline constexpr int kWindowStates = 4;

/// A window of a balance log: its samples [first, first + count) predicted from the state at tick
/// `start` (the window's initial state). The first window starts at tick 0 (the IMU's output before
/// it is the initial state, as in simulate()); the others `lead` ticks before their first sample, so
/// that every IMU output a sample reads was refreshed within the simulated span.
struct Window {
  std::size_t start = 0, first = 0, count = 0;
};

/// The windows of a balance log `d` about `length` seconds long (a last one shorter than half that
/// joins its neighbour). Throws InvalidArgument when `length` is not finite or below 5 periods.
std::vector<Window> balance_windows(const LogData& d, const plant::RobotSource& prior, double length);

/// The model of one robot's balance-log windows: the plant of simulate() (the power chain, the
/// friction form, the driver limit) driven by the logged voltages, each applied from `delay` after
/// its tick, and sampled as the IMU and the encoder are read.
class WindowModel {
 public:
  /// `robot`: the prior with some groups (robot_with_groups); `delay`: the command's delay in the
  /// tick (s); `substeps`: RK4 steps per period (as simulate()).
  WindowModel(const plant::RobotSource& robot, double delay, int substeps);

  /// Writes the IMU's outputs and the wheel's angle predicted at window `w`'s samples from the state
  /// `x0` at its start tick into `out` (sized for the whole log; other samples left alone). `shift`
  /// moves one tick's command instant as in simulate() (the sensitivity to the delay's jitter).
  void predict(const LogData& d, const Window& w, const robot::RobotState& x0, PredictedLog& out,
               std::optional<DelayShift> shift = std::nullopt) const;

 private:
  robot::RobotPlant plant_;
  double ts_, period_, age_, delay_, h_max_;
};

/// A window's initial state from the log itself (the start of the fit): the lean and rate read at
/// its start tick, the wheel's angle half a count above the count's, the wheel's speed from the
/// counts around it.
robot::RobotState window_start_guess(const LogData& d, const Window& w, double count_angle);

}  // namespace motobalance::identify::detail
