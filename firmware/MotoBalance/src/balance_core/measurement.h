// The controller's measurement y = [θ, θ̇, ω] from the IMU's raw sample and the wheel encoder's
// count, in the model's units (rad, rad/s, rad/s). Board-independent, C++11.
#ifndef MOTOBALANCE_BALANCE_CORE_MEASUREMENT_H
#define MOTOBALANCE_BALANCE_CORE_MEASUREMENT_H

#include <stdint.h>

#include "balance_core/config.h"
#include "balance_core/imu_frame.h"

namespace motobalance {
namespace firmware {

/// θ = s_θ euler[i] / 16 °, θ̇ = s_r gyro[j] / 16 °/s, ω = s_e (n[k] − n[k−1]) 2π / (cpr Ts):
/// the wheel speed is the count difference over one sampling period (the simulator's encoder
/// model, robot::RobotProfile), 0 on the first sample after reset().
///
/// A failed carrier read returns an arbitrary value (the ArduinoMotorCarrier library returns its
/// uninitialised buffer), so a count whose step from the last accepted count is faster than
/// SensorConfig::encoder_max_rad_s is not used: ω keeps its previous value and assemble() returns
/// false. If the next count is a plausible step from the rejected one, the counter really jumped
/// (e.g. the carrier restarted and cleared it): that count becomes the new baseline.
class MeasurementAssembler {
 public:
  MeasurementAssembler()
      : cfg_(),
        rad_per_count_per_s_(0.0f),
        max_step_(0.0f),
        prev_count_(0),
        candidate_(0),
        prev_omega_(0.0f),
        started_(false),
        have_candidate_(false) {}
  /// The sensor conventions and the sampling period ts (s) the speed is computed over.
  MeasurementAssembler(const SensorConfig& cfg, float ts)
      : cfg_(cfg),
        rad_per_count_per_s_(6.28318531f / (cfg.encoder_cpr * ts)),
        max_step_(cfg.encoder_max_rad_s / rad_per_count_per_s_),
        prev_count_(0),
        candidate_(0),
        prev_omega_(0.0f),
        started_(false),
        have_candidate_(false) {}

  /// Forgets the previous count: the next sample's ω is 0.
  void reset() {
    started_ = false;
    have_candidate_ = false;
    prev_omega_ = 0.0f;
  }

  /// y (3 entries) from one IMU sample and the encoder's count at the same tick; count_ok false
  /// when the board knows the count's read failed. Returns false when the count was not used
  /// (failed or implausible): y[2] is then the previous ω.
  bool assemble(const ImuSample& imu, int32_t count, bool count_ok, float* y) {
    const float lsb_to_rad = 0.0174532925f / bno055::kLsbPerDegree;
    y[0] = float(cfg_.lean_sign * int32_t(imu.euler[cfg_.lean_euler_index])) * lsb_to_rad;
    y[1] = float(cfg_.rate_sign * int32_t(imu.gyro[cfg_.rate_gyro_index])) * lsb_to_rad;
    y[2] = prev_omega_;
    if (!count_ok) return false;
    if (!started_) {
      accept(count, 0);
      y[2] = 0.0f;
      return true;
    }
    // The difference wraps like the counter does (two's complement), so a roll-over is harmless.
    const int32_t d = step(count, prev_count_);
    if (plausible(d)) {
      y[2] = accept(count, d);
      return true;
    }
    if (have_candidate_ && plausible(step(count, candidate_))) {  // the jump persisted
      y[2] = accept(count, step(count, candidate_));
      return true;
    }
    candidate_ = count;
    have_candidate_ = true;
    return false;
  }

 private:
  static int32_t step(int32_t a, int32_t b) { return int32_t(uint32_t(a) - uint32_t(b)); }
  bool plausible(int32_t d) const {
    if (!(max_step_ > 0.0f)) return true;
    const float m = d < 0 ? -float(d) : float(d);
    return m <= max_step_;
  }
  float accept(int32_t count, int32_t d) {
    prev_count_ = count;
    started_ = true;
    have_candidate_ = false;
    prev_omega_ = float(cfg_.encoder_sign * d) * rad_per_count_per_s_;
    return prev_omega_;
  }

  SensorConfig cfg_;
  float rad_per_count_per_s_;
  float max_step_;  // counts per period
  int32_t prev_count_, candidate_;
  float prev_omega_;
  bool started_, have_candidate_;
};

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BALANCE_CORE_MEASUREMENT_H
