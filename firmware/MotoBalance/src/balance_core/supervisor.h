// The safety supervisor: when the motor may run, and with which voltage limit (soft start).
// Board-independent, C++11, no heap; time in µs from the board's micros() (wrap-safe).
#ifndef MOTOBALANCE_BALANCE_CORE_SUPERVISOR_H
#define MOTOBALANCE_BALANCE_CORE_SUPERVISOR_H

#include <stdint.h>

#include "balance_core/config.h"
#include "balance_core/imu_frame.h"

namespace motobalance {
namespace firmware {

/// Where the supervisor is. The motor runs only in kRunning.
enum class RunState : uint8_t {
  kWaitImu = 0,   ///< the IMU has not reported its calibration yet
  kDisarmed = 1,  ///< calibrated, waiting to be held near upright
  kRunning = 2,   ///< balancing (soft start during the first ramp_us)
  kTripped = 3,   ///< stopped by a fault; stays off until rearm()
};

/// Why the supervisor tripped (kNone while not tripped).
enum class TripReason : uint8_t {
  kNone = 0,
  kLean = 1,        ///< |θ| beyond the lean limit
  kEstimate = 2,    ///< a non-finite measurement or command
  kController = 3,  ///< the controller reported a fault
  kBattery = 4,     ///< the battery stayed below its minimum
  kOverrun = 5,     ///< the period between two steps was too long
  kImu = 6,         ///< the IMU could not be read
  kImuStale = 7,    ///< the IMU returned the very same sample for imu_stale_us (frozen)
  kCarrier = 8,  ///< the carrier's encoder count failed or was implausible carrier_fail_limit times in a row
};

/// What the supervisor is told every control step.
struct SupervisorInput {
  uint32_t now_us;
  float theta, theta_dot;  ///< rad, rad/s (the measured lean and rate)
  bool finite;             ///< every measurement finite
  bool imu_ok;             ///< the IMU answered this step
  bool imu_repeated;       ///< the IMU's sample is identical to the previous step's (all words)
  uint8_t calib_stat;      ///< the BNO055's CALIB_STAT byte (latest read)
  float battery_v;         ///< V, the latest battery reading (0: none yet)
  bool encoder_ok;         ///< the carrier's encoder count was read and plausible
};

/// The state machine of docs/firmware.md "Safety":
/// kWaitImu → (calibration ≥ the minimum) → kDisarmed → (held near upright for arm_hold_us, battery
/// good) → kRunning → (any fault) → kTripped, which is left only by rearm() (back to kWaitImu).
/// In kRunning it checks, every step: |θ| ≤ lean limit, finite measurements, the IMU read, the
/// period since the previous step ≤ the overrun bound, the battery (low for battery_low_us
/// trips), the carrier's encoder count (carrier_fail_limit unusable counts in a row trip) and the IMU's
/// freshness (the same sample repeated for imu_stale_us trips: a frozen chip or bus answers, but its lean no
/// longer follows the robot). The controller's own fault is reported by the loop with trip().
class Supervisor {
 public:
  Supervisor() : cfg_(), period_us_(10000UL), v_max_(0.0f) { clear(); }
  /// cfg: the limits; period_us: the nominal step period; v_max: the largest voltage (V).
  Supervisor(const SafetyConfig& cfg, uint32_t period_us, float v_max)
      : cfg_(cfg), period_us_(period_us), v_max_(v_max) {
    clear();
  }

  /// One control step. Returns true when the robot armed at this step (the controller must be
  /// reset from the current measurement before it is stepped).
  bool update(const SupervisorInput& in) {
    const uint32_t period = have_last_ ? in.now_us - last_us_ : 0;
    have_last_ = true;
    last_us_ = in.now_us;
    track_battery(in);
    track_stale(in);
    encoder_failures_ = in.encoder_ok ? 0 : encoder_failures_ + 1;
    switch (state_) {
      case RunState::kWaitImu:
        if (in.imu_ok && calibrated(in.calib_stat)) state_ = RunState::kDisarmed;
        return false;
      case RunState::kDisarmed:
        return try_arm(in);
      case RunState::kRunning:
        if (!in.imu_ok) {
          trip(TripReason::kImu);
        } else if (!in.finite) {
          trip(TripReason::kEstimate);
        } else if (in.theta > cfg_.lean_limit_rad || in.theta < -cfg_.lean_limit_rad) {
          trip(TripReason::kLean);
        } else if (period > overrun_bound()) {
          trip(TripReason::kOverrun);
        } else if (battery_low_ && in.now_us - battery_low_since_ >= cfg_.battery_low_us) {
          trip(TripReason::kBattery);
        } else if (stale_ && cfg_.imu_stale_us != 0 && in.now_us - last_fresh_us_ >= cfg_.imu_stale_us) {
          trip(TripReason::kImuStale);
        } else if (encoder_failures_ >= cfg_.carrier_fail_limit) {
          trip(TripReason::kCarrier);
        }
        return false;
      case RunState::kTripped:
        return false;
    }
    return false;
  }

  /// Stops the motor for `why` (latched until rearm()).
  void trip(TripReason why) {
    state_ = RunState::kTripped;
    reason_ = why;
  }
  /// Leaves kTripped (or any state) for kWaitImu: the robot arms again once held upright.
  void rearm() { clear(); }

  /// The voltage limit now (V): 0 unless running; during the soft start V_max (now − t_arm) / ramp.
  float voltage_limit(uint32_t now_us) const {
    if (state_ != RunState::kRunning) return 0.0f;
    const uint32_t since = now_us - armed_us_;
    if (cfg_.ramp_us == 0 || since >= cfg_.ramp_us) return v_max_;
    return v_max_ * (float(since) / float(cfg_.ramp_us));
  }
  bool ramping(uint32_t now_us) const {
    return state_ == RunState::kRunning && now_us - armed_us_ < cfg_.ramp_us;
  }

  RunState state() const { return state_; }
  TripReason reason() const { return reason_; }
  uint32_t overrun_bound() const {
    return cfg_.overrun_us != 0 ? cfg_.overrun_us : period_us_ + period_us_ / 2;
  }
  const SafetyConfig& config() const { return cfg_; }

 private:
  void clear() {
    state_ = RunState::kWaitImu;
    reason_ = TripReason::kNone;
    have_last_ = false;
    holding_ = false;
    battery_low_ = false;
    stale_ = false;
    last_us_ = hold_since_ = armed_us_ = battery_low_since_ = last_fresh_us_ = 0;
    encoder_failures_ = 0;
  }
  bool calibrated(uint8_t s) const {
    return bno055::system_calibration(s) >= cfg_.min_system_calibration &&
           bno055::gyro_calibration(s) >= cfg_.min_gyro_calibration;
  }
  void track_battery(const SupervisorInput& in) {
    const bool low = !(in.battery_v >= cfg_.battery_min_v);
    if (low && !battery_low_) battery_low_since_ = in.now_us;
    battery_low_ = low;
  }
  // Stale: the sample read now is still the one first read at last_fresh_us_.
  void track_stale(const SupervisorInput& in) {
    stale_ = in.imu_ok && in.imu_repeated;
    if (in.imu_ok && !in.imu_repeated) last_fresh_us_ = in.now_us;
  }
  bool try_arm(const SupervisorInput& in) {
    const bool upright = in.imu_ok && in.finite && in.encoder_ok && calibrated(in.calib_stat) &&
                         !battery_low_ && in.theta < cfg_.arm_angle_rad && in.theta > -cfg_.arm_angle_rad &&
                         in.theta_dot < cfg_.arm_rate_rad_s && in.theta_dot > -cfg_.arm_rate_rad_s;
    if (!upright) {
      holding_ = false;
      return false;
    }
    if (!holding_) {
      holding_ = true;
      hold_since_ = in.now_us;
    }
    if (in.now_us - hold_since_ < cfg_.arm_hold_us) return false;
    state_ = RunState::kRunning;
    armed_us_ = in.now_us;
    return true;
  }

  SafetyConfig cfg_;
  uint32_t period_us_;
  float v_max_;
  RunState state_;
  TripReason reason_;
  bool have_last_, holding_, battery_low_, stale_;
  uint32_t last_us_, hold_since_, armed_us_, battery_low_since_, last_fresh_us_;
  uint32_t encoder_failures_;  // consecutive steps without a usable encoder count
};

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BALANCE_CORE_SUPERVISOR_H
