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
  kRunning = 2,   ///< balancing, or running an experiment (soft start during the first ramp_us)
  kTripped = 3,   ///< stopped by a fault; stays off until rearm()
  /// An identification experiment ended as planned (its schedule's end, or a release's catch lean):
  /// the motor off, no fault (reason kNone), latched like kTripped until rearm().
  kFinished = 4,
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
  /// The frame moved while it must stay still (the wheel experiment, on its stand): |θ̇| beyond
  /// SafetyConfig::still_rate_rad_s or θ beyond still_lean_rad from its lean at arming.
  kFrameMoved = 9,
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
/// longer follows the robot) and, when require_still() is on, that the frame stays still. The
/// controller's own fault is reported by the loop with trip(); an experiment's planned end by finish()
/// (kRunning → kFinished, left only by rearm() too).
class Supervisor {
 public:
  Supervisor() : cfg_(), period_us_(10000UL), v_max_(0.0f), keep_still_(false), may_arm_(true) { clear(); }
  /// cfg: the limits; period_us: the nominal step period; v_max: the largest voltage (V).
  Supervisor(const SafetyConfig& cfg, uint32_t period_us, float v_max)
      : cfg_(cfg), period_us_(period_us), v_max_(v_max), keep_still_(false), may_arm_(true) {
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
        } else if (keep_still_ && moved(in)) {
          trip(TripReason::kFrameMoved);
        }
        return false;
      case RunState::kTripped:
      case RunState::kFinished:
        return false;
    }
    return false;
  }

  /// Stops the motor for `why` (latched until rearm()).
  void trip(TripReason why) {
    state_ = RunState::kTripped;
    reason_ = why;
  }
  /// Ends a run that went as planned (an experiment's end): the motor off, latched until rearm().
  /// Does nothing unless running (a trip stays a trip).
  void finish() {
    if (state_ == RunState::kRunning) state_ = RunState::kFinished;
  }
  /// Leaves kTripped, kFinished (or any state) for kWaitImu: the robot arms again once held upright.
  void rearm() { clear(); }
  /// While running, the frame must stay still (the wheel experiment on its stand): |θ̇| at most
  /// still_rate_rad_s and |θ − θ at arming| at most still_lean_rad, otherwise trip kFrameMoved.
  /// Kept across rearm(); the loop sets it with the experiment.
  void require_still(bool on) { keep_still_ = on; }
  bool requires_still() const { return keep_still_; }
  /// Whether the robot may arm at all (kept across rearm()): the board withholds it until an
  /// experiment's header has gone out, so that no experiment runs unlogged. While withheld, the
  /// hold time does not count.
  void allow_arming(bool on) { may_arm_ = on; }
  bool arming_allowed() const { return may_arm_; }
  /// The measured lean at the step it armed (rad).
  float armed_theta() const { return armed_theta_; }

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
    armed_theta_ = 0.0f;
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
    const bool upright = may_arm_ && in.imu_ok && in.finite && in.encoder_ok && calibrated(in.calib_stat) &&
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
    armed_theta_ = in.theta;
    return true;
  }
  bool moved(const SupervisorInput& in) const {
    const float d = in.theta - armed_theta_;
    return in.theta_dot > cfg_.still_rate_rad_s || in.theta_dot < -cfg_.still_rate_rad_s ||
           d > cfg_.still_lean_rad || d < -cfg_.still_lean_rad;
  }

  SafetyConfig cfg_;
  uint32_t period_us_;
  float v_max_;
  RunState state_;
  TripReason reason_;
  bool have_last_, holding_, battery_low_, stale_, keep_still_, may_arm_;
  float armed_theta_;  // rad, the lean measured at arming (the still frame's reference)
  uint32_t last_us_, hold_since_, armed_us_, battery_low_since_, last_fresh_us_;
  uint32_t encoder_failures_;  // consecutive steps without a usable encoder count
};

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BALANCE_CORE_SUPERVISOR_H
