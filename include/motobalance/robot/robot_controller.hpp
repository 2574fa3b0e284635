// A digital controller of the library (design::DigitalController) as the embedded controller that
// runs it on the robot, in float: the object the simulated robot closes its loop with.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "motobalance/design/digital_controller.hpp"
#include "motobalance/robot/controller_binding.hpp"

namespace motobalance::robot {

/// The embedded controller (float, embedded/include/motobalance/embedded/) of a digital
/// controller for the robot (x = [θ, θ̇, ω], one motor), the class its law's binding names
/// (robot::Binding, controller_binding.hpp):
/// - a state feedback: embedded::StateFeedback on y = x;
/// - a delay-aware state feedback: embedded::DelayAwareStateFeedback;
/// - a PID: embedded::Pid on θ (conditional-integration anti-windup);
/// - an observer compensator: embedded::ObserverCompensator on θ (predictor or current estimate);
/// - an emulation: embedded::StateSpaceLaw on θ (a law of up to kRobotStates states emulated by
///   Tustin or ZOH).
/// The shape simulate_robot expects: reset(x̂_0) then step(y) -> u, u already saturated to
/// ±v_max. reset takes the plant-state estimate x̂_0 = [θ_0, 0, 0] (docs/contract.md, "Verdict"):
/// observers start from it, a PID from zero states with θ_0 as the previous measurement (no
/// derivative kick), an emulated compensator from the law's state that corresponds to x̂_0
/// (design::EmulatedCompensator::start). Copies are independent controllers (a Monte Carlo
/// copies one per robot).
class RobotController {
 public:
  /// Throws InvalidArgument for a form or size the robot cannot run (a controller for another
  /// number of states, an emulated law with more states than the robot) and for v_max not finite and > 0.
  RobotController(const design::DigitalController& c, double v_max);
  /// The embedded controller of a law bound as Binding<Law> binds it (any law with a binding; the
  /// constructor above is this for the law of c).
  template <class Law>
  static RobotController of(const design::DigitalCommon& c, const Law& law, double v_max) {
    return Binding<Law>::template bind<float>(
        c, law, v_max, [&](auto b) { return RobotController(c.method, measured<Law>(), std::move(b)); });
  }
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
  /// The number of measured values step() reads: the robot's states (state feedback) or its
  /// outputs (θ).
  int inputs() const { return inputs_; }
  /// The digital controller's method ("state_feedback_zoh", "dlqr", "pid_backward_euler", ...).
  const std::string& method() const { return method_; }

 private:
  // The embedded controller behind a virtual interface, so that any bound class plugs in.
  struct Runner {
    virtual ~Runner() = default;
    virtual std::unique_ptr<Runner> clone() const = 0;
    virtual void reset(const float* x0) = 0;
    virtual float step(const float* y) = 0;
    virtual void applied(float u) = 0;
    virtual bool faulted() const = 0;
  };
  template <class C>
  struct Model final : Runner {
    explicit Model(Bound<C> b) : c(b.params), start(std::move(b.start)) {}
    std::unique_ptr<Runner> clone() const override { return std::make_unique<Model>(*this); }
    void reset(const float* x0) override {
      if (!start) return c.reset(x0);
      float z[kMaxState];
      start_state(*start, x0, z);
      c.reset(z);
    }
    float step(const float* y) override { return c.step(y); }
    void applied(float u) override { c.applied(u); }
    bool faulted() const override { return c.faulted(); }
    C c;
    std::optional<design::EmulationStart> start;
  };
  // The largest law state a start map writes (an emulated law has at most the robot's states).
  static constexpr int kMaxState = kRobotStates;
  // z = M x̂_0 + N x̂_0(0), in double, rounded to float; zero for no estimate.
  static void start_state(const design::EmulationStart& s, const float* x0, float* z);

  template <class C>
  RobotController(std::string method, int inputs, Bound<C> b)
      : impl_(std::make_unique<Model<C>>(std::move(b))), inputs_(inputs), method_(std::move(method)) {}

  std::unique_ptr<Runner> impl_;
  int inputs_ = 0;
  std::string method_;
};

}  // namespace motobalance::robot
