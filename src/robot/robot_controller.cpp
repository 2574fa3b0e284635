#include "motobalance/robot/robot_controller.hpp"

#include <fmt/format.h>

#include <cmath>
#include <variant>

#include "motobalance/core/error.hpp"
#include "motobalance/robot/embedded_params.hpp"

namespace motobalance::robot {

namespace {

constexpr int kStates = 3;

// An emulated law of order Nc <= 3 and the map from the plant-state estimate (and the first
// measurement) to its initial state.
template <int Nc>
struct Emulated {
  embedded::StateSpaceLaw<float, Nc, 1> law;
  Matrix M;  // Nc x 3
  Vector N;  // Nc
  void reset(const float* x0) {
    float z[Nc];
    for (int i = 0; i < Nc; ++i) {
      double v = 0.0;
      if (x0 != nullptr) {
        for (int j = 0; j < kStates; ++j) v += M(i, j) * static_cast<double>(x0[j]);
        v += N(i) * static_cast<double>(x0[0]);  // the first measurement θ_0 = x̂_0(0)
      }
      z[i] = static_cast<float>(v);
    }
    law.reset(z);
  }
  float step(const float* y) { return law.step(y); }
  void applied(float u) { law.applied(u); }
  bool faulted() const { return law.faulted(); }
};

// Resets that only take the estimate (or, for the PID, the previous measurement θ_0).
template <class C>
struct Plain {
  C c;
  void reset(const float* x0) { c.reset(x0); }
  float step(const float* y) { return c.step(y); }
  void applied(float u) { c.applied(u); }
  bool faulted() const { return c.faulted(); }
};

using Any = std::variant<Plain<embedded::StateFeedback<float, kStates>>,
                         Plain<embedded::DelayAwareStateFeedback<float, kStates>>,
                         Plain<embedded::Pid<float>>, Plain<embedded::ObserverCompensator<float, kStates, 1>>,
                         Emulated<1>, Emulated<2>, Emulated<3>>;

template <int Nc>
Emulated<Nc> emulated(const design::DigitalController& c, double v_max) {
  EmulationStart s = emulation_start(c);
  return Emulated<Nc>{embedded::StateSpaceLaw<float, Nc, 1>(embedded_state_space_law<float, Nc, 1>(c, v_max)),
                      std::move(s.M), std::move(s.N)};
}

Any make(const design::DigitalController& c, double v_max) {
  switch (c.form) {
    case design::DigitalForm::kStateFeedback:
      return Plain<embedded::StateFeedback<float, kStates>>{
          embedded::StateFeedback<float, kStates>(embedded_state_feedback<float, kStates>(c, v_max))};
    case design::DigitalForm::kDelayAwareStateFeedback:
      return Plain<embedded::DelayAwareStateFeedback<float, kStates>>{
          embedded::DelayAwareStateFeedback<float, kStates>(
              embedded_delay_aware_state_feedback<float, kStates>(c, v_max))};
    case design::DigitalForm::kPid:
      return Plain<embedded::Pid<float>>{embedded::Pid<float>(embedded_pid<float>(c, v_max))};
    case design::DigitalForm::kObserverCompensator:
      return Plain<embedded::ObserverCompensator<float, kStates, 1>>{
          embedded::ObserverCompensator<float, kStates, 1>(
              embedded_observer_compensator<float, kStates, 1>(c, v_max))};
    case design::DigitalForm::kEmulation:
      switch (c.law.nx()) {
        case 1:
          return emulated<1>(c, v_max);
        case 2:
          return emulated<2>(c, v_max);
        case 3:
          return emulated<3>(c, v_max);
        default:
          throw InvalidArgument(fmt::format(
              "{}: the emulated controller has {} states; the robot runs at most 3", c.method, c.law.nx()));
      }
  }
  throw InvalidArgument("RobotController: unknown digital form");
}

}  // namespace

// The initial law state of an emulated compensator whose continuous state is x̂ (design::compensator).
EmulationStart emulation_start(const design::DigitalController& c) {
  if (c.form != design::DigitalForm::kEmulation) {
    throw InvalidArgument(fmt::format("emulation_start: {} is not an emulated controller", c.method));
  }
  const Eigen::Index nc = c.law.nx();
  EmulationStart s{Matrix::Zero(nc, kStates), Vector::Zero(nc)};
  const lti::StateSpace& k = c.continuous;
  if (k.nx() != kStates || nc != kStates || k.nu() != 1) return s;  // not a compensator in x̂: zero
  if (c.emulation == lti::C2dMethod::kTustin) {
    // Trapezoidal rule with z[k] = ((I - αA) x[k] - α B y[k]) / r, r = √(2α) (lti::c2d's Tustin).
    const double alpha = c.Ts() / 2.0, r = std::sqrt(2.0 * alpha);
    s.M = (Matrix::Identity(kStates, kStates) - alpha * k.A()) / r;
    s.N = -alpha * k.B().col(0) / r;
  } else {
    s.M = Matrix::Identity(kStates, kStates);  // ZOH: the state is sampled as it is
  }
  return s;
}

struct RobotController::Impl {
  Any any;
  int inputs;
};

RobotController::RobotController(const design::DigitalController& c, double v_max)
    : impl_(std::make_unique<Impl>(Impl{make(c, v_max), c.full_state ? kStates : 1})), method_(c.method) {}
RobotController::~RobotController() = default;
RobotController::RobotController(const RobotController& other)
    : impl_(std::make_unique<Impl>(*other.impl_)), method_(other.method_) {}
RobotController& RobotController::operator=(const RobotController& other) {
  if (this != &other) {
    impl_ = std::make_unique<Impl>(*other.impl_);
    method_ = other.method_;
  }
  return *this;
}
RobotController::RobotController(RobotController&&) noexcept = default;
RobotController& RobotController::operator=(RobotController&&) noexcept = default;

void RobotController::reset(const float* x0_estimate) {
  std::visit([&](auto& c) { c.reset(x0_estimate); }, impl_->any);
}
float RobotController::step(const float* y) {
  return std::visit([&](auto& c) { return c.step(y); }, impl_->any);
}
void RobotController::applied(float u) {
  std::visit([&](auto& c) { c.applied(u); }, impl_->any);
}
bool RobotController::faulted() const {
  return std::visit([](const auto& c) { return c.faulted(); }, impl_->any);
}
int RobotController::inputs() const { return impl_->inputs; }

}  // namespace motobalance::robot
