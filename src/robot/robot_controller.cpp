#include "motobalance/robot/robot_controller.hpp"

namespace motobalance::robot {

RobotController::RobotController(const design::DigitalController& c, double v_max)
    : RobotController(std::visit([&](const auto& law) { return of(c, law, v_max); }, c.form)) {}

void RobotController::start_state(const design::EmulationStart& s, const float* x0, float* z) {
  for (Eigen::Index i = 0; i < s.M.rows(); ++i) {
    double v = 0.0;
    if (x0 != nullptr) {
      for (Eigen::Index j = 0; j < s.M.cols(); ++j) v += s.M(i, j) * static_cast<double>(x0[j]);
      v += s.N(i) * static_cast<double>(x0[0]);  // the first measurement θ_0 = x̂_0(0)
    }
    z[i] = static_cast<float>(v);
  }
}

RobotController::~RobotController() = default;
RobotController::RobotController(const RobotController& other)
    : impl_(other.impl_->clone()), inputs_(other.inputs_), method_(other.method_) {}
RobotController& RobotController::operator=(const RobotController& other) {
  if (this != &other) {
    impl_ = other.impl_->clone();
    inputs_ = other.inputs_;
    method_ = other.method_;
  }
  return *this;
}
RobotController::RobotController(RobotController&&) noexcept = default;
RobotController& RobotController::operator=(RobotController&&) noexcept = default;

void RobotController::reset(const float* x0_estimate) { impl_->reset(x0_estimate); }
float RobotController::step(const float* y) { return impl_->step(y); }
void RobotController::applied(float u) { impl_->applied(u); }
bool RobotController::faulted() const { return impl_->faulted(); }

}  // namespace motobalance::robot
