// A digital controller of the library (design::DigitalController) as the embedded controller that
// runs it on the robot, in float: the object the simulated robot closes its loop with.
#pragma once

#include <memory>
#include <string>

#include "motobalance/design/digital_controller.hpp"

namespace motobalance::robot {

/// The embedded controller (float, embedded/include/motobalance/embedded/) of a digital
/// controller for the three-state robot x = [θ, θ̇, ω], one motor:
/// - kStateFeedback: embedded::StateFeedback on y = [θ, θ̇, ω];
/// - kDelayAwareStateFeedback: embedded::DelayAwareStateFeedback;
/// - kPid: embedded::Pid on θ (conditional-integration anti-windup);
/// - kObserverCompensator: embedded::ObserverCompensator on θ (predictor or current estimate);
/// - kEmulation: embedded::StateSpaceLaw on θ (a compensator of up to 3 states emulated by Tustin
///   or ZOH).
/// The shape simulate_robot expects: reset(x̂_0) then step(y) -> u, u already saturated to
/// ±v_max. reset takes the plant-state estimate x̂_0 = [θ_0, 0, 0] (docs/contract.md, "Verdict"):
/// observers start from it, a PID from zero states with θ_0 as the previous measurement (no
/// derivative kick), an emulated compensator from the law's state that corresponds to x̂_0 (for
/// Tustin z_0 = ((I - αA) x̂_0 - α B θ_0) / √(2α), α = Ts/2; for ZOH z_0 = x̂_0). Copies are
/// independent controllers (a Monte Carlo copies one per robot).
/// The initial state of an emulated compensator's law from the plant-state estimate and the
/// first measurement: z_0 = M x̂_0 + N θ_0 (see RobotController). Zero M and N when the emulated
/// controller is not a compensator in x̂ (its order is not 3). Throws InvalidArgument unless
/// c.form is kEmulation.
struct EmulationStart {
  Matrix M;  ///< nc x 3
  Vector N;  ///< nc
};
EmulationStart emulation_start(const design::DigitalController& c);

class RobotController {
 public:
  /// Throws InvalidArgument for a form or size the robot cannot run (a controller for another
  /// number of states, an emulated law with more than 3 states) and for v_max not finite and > 0.
  RobotController(const design::DigitalController& c, double v_max);
  ~RobotController();
  RobotController(const RobotController& other);
  RobotController& operator=(const RobotController& other);
  RobotController(RobotController&&) noexcept;
  RobotController& operator=(RobotController&&) noexcept;

  void reset(const float* x0_estimate);
  float step(const float* y);
  /// The command the motor really received (after the actuator), for the forms that keep it.
  void applied(float u);
  /// True after a non-finite sample or state (the command was 0), until the next reset.
  bool faulted() const;
  /// The number of measured values step() reads: 3 (state feedback) or 1 (θ).
  int inputs() const;
  /// The digital controller's method ("state_feedback_zoh", "dlqr", "pid_backward_euler", ...).
  const std::string& method() const { return method_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string method_;
};

}  // namespace motobalance::robot
