// The robot's identification experiments as a schedule of commands, tick by tick: the same code
// runs in the firmware (balance_core) and in the simulator that makes the logs the identification
// is tested on. Header-only, C++11, no heap: compiled for the robot's Cortex-M0+ too.
#pragma once

#include <stdint.h>

namespace motobalance {
namespace embedded {

/// Which experiment the robot runs.
/// - kWheel: the frame held still on its stand; the wheel motor gets voltage steps, then a PRBS,
///   then 0 V (a short-circuit brake-down): the motor's and the wheel's constants and the friction.
/// - kRelease: held near upright, then released with the motor at 0 V until the lean passes the
///   catch angle: the unstable pole.
/// - kBalance: the robot's controller balances, with a PRBS added to its command: the whole loop.
enum class ExperimentKind : uint8_t { kNone = 0, kWheel = 1, kRelease = 2, kBalance = 3 };

/// The word an experiment is named by on the serial link and in a log ("wheel", "release",
/// "balance"; "none").
inline const char* experiment_name(ExperimentKind k) {
  switch (k) {
    case ExperimentKind::kWheel:
      return "wheel";
    case ExperimentKind::kRelease:
      return "release";
    case ExperimentKind::kBalance:
      return "balance";
    case ExperimentKind::kNone:
      break;
  }
  return "none";
}

/// The experiments' numbers (volts, seconds, radians). The defaults are design choices of the
/// experiments, not properties of the robot: the wheel's steps stay at half the 12 V rail so that
/// the power drawn stays within a small boost converter's budget, while the reversal (+6 V to -6 V
/// at speed) drives the motor current past the driver's limit; the PRBS bit is a few times shorter
/// than the wheel's time constant (about 1.5 s for the kit) so that its spectrum covers it. The
/// balance's PRBS changes every tick (10 ms bits: consecutive commands differ, so the share of each
/// change applied late tells the delay) with an amplitude of 2 V for 20 s: weaker or shorter, the
/// sensor noise the controller feeds back leaves the delay undetermined to a few % and biases the
/// loop's gain (docs/identification.md, "The balance log"); at 3 V the command plus the PRBS reached
/// the rail on robots unlike the kit (a clipped log).
struct ExperimentPlan {
  float wheel_step_v = 6.0f;              ///< V, the steps' height: +V, -V, +V/2, then 0
  float wheel_step_s = 1.0f;              ///< s, each step's length
  float wheel_prbs_v = 4.0f;              ///< V, the PRBS's level: ±V
  float wheel_prbs_bit_s = 0.05f;         ///< s, one PRBS bit
  float wheel_prbs_s = 3.0f;              ///< s, the PRBS's length
  float wheel_coast_s = 1.5f;             ///< s, 0 V at the end (the brake-down)
  float release_catch_rad = 0.17453293f;  ///< rad, the lean at which a release ends (10°)
  float release_max_s = 2.0f;             ///< s, a release ends after this at the latest
  float balance_excitation_v = 2.0f;      ///< V, the PRBS added to the controller's command: ±V
  float balance_bit_s = 0.01f;            ///< s, one bit of that PRBS
  float balance_s = 20.0f;                ///< s, the balance experiment's length
};

/// A maximal-length 16-bit Fibonacci LFSR (taps 16, 14, 13, 11: period 65535), one bit a call.
class Prbs {
 public:
  explicit Prbs(uint16_t seed = 0xACE1u) : state_(seed != 0 ? seed : 0xACE1u) {}
  /// The next bit.
  bool next() {
    const uint16_t bit =
        static_cast<uint16_t>(((state_ >> 0) ^ (state_ >> 2) ^ (state_ >> 3) ^ (state_ >> 5)) & 1u);
    state_ = static_cast<uint16_t>((state_ >> 1) | (bit << 15));
    return bit != 0;
  }

 private:
  uint16_t state_;
};

/// An experiment's command at each control tick k = 0, 1, ... from its start (t = k Ts).
/// command(k) must be called once per tick, in order (the PRBS advances with the ticks).
class ExperimentSchedule {
 public:
  /// `ts` > 0, the control period (s).
  ExperimentSchedule(ExperimentKind kind, const ExperimentPlan& plan, float ts)
      : kind_(kind), plan_(plan), prbs_(), level_(false) {
    step_ = ticks_of(plan.wheel_step_s, ts);
    wheel_bit_ = at_least_one(ticks_of(plan.wheel_prbs_bit_s, ts));
    wheel_prbs_ = ticks_of(plan.wheel_prbs_s, ts);
    coast_ = ticks_of(plan.wheel_coast_s, ts);
    release_ = ticks_of(plan.release_max_s, ts);
    balance_bit_ = at_least_one(ticks_of(plan.balance_bit_s, ts));
    balance_ = ticks_of(plan.balance_s, ts);
  }

  ExperimentKind kind() const { return kind_; }
  const ExperimentPlan& plan() const { return plan_; }

  /// The length in ticks: after it the experiment is over (the motor off).
  uint32_t ticks() const {
    switch (kind_) {
      case ExperimentKind::kWheel:
        return 4 * step_ + wheel_prbs_ + coast_;
      case ExperimentKind::kRelease:
        return release_;
      case ExperimentKind::kBalance:
        return balance_;
      case ExperimentKind::kNone:
        break;
    }
    return 0;
  }
  bool finished(uint32_t k) const { return k >= ticks(); }

  /// kWheel, kRelease: the motor voltage at tick k (V); kBalance: the excitation added to the
  /// controller's command (V). 0 once finished.
  float command(uint32_t k) {
    if (finished(k)) return 0.0f;
    if (kind_ == ExperimentKind::kWheel) return wheel(k);
    if (kind_ == ExperimentKind::kBalance) return prbs_level(k, balance_bit_, plan_.balance_excitation_v);
    return 0.0f;  // kRelease: the motor at 0 V throughout
  }

 private:
  static uint32_t ticks_of(float seconds, float ts) {
    if (!(seconds > 0.0f) || !(ts > 0.0f)) return 0;
    // Rounded to the nearest tick without <cmath> (not in every freestanding library): the ratio
    // is positive, so truncation and a look at the remainder round it.
    const float ratio = seconds / ts;
    uint32_t n = static_cast<uint32_t>(ratio);
    if (ratio - static_cast<float>(n) >= 0.5f) ++n;
    return n;
  }
  static uint32_t at_least_one(uint32_t n) { return n > 0 ? n : 1; }

  float wheel(uint32_t k) {
    const float v = plan_.wheel_step_v;
    if (k < step_) return v;
    if (k < 2 * step_) return -v;
    if (k < 3 * step_) return 0.5f * v;
    if (k < 4 * step_) return 0.0f;
    const uint32_t j = k - 4 * step_;
    if (j < wheel_prbs_) return prbs_level(j, wheel_bit_, plan_.wheel_prbs_v);
    return 0.0f;
  }
  // ±level, a new PRBS bit every `bit` ticks from j = 0 on.
  float prbs_level(uint32_t j, uint32_t bit, float level) {
    if (j % bit == 0) level_ = prbs_.next();
    return level_ ? level : -level;
  }

  ExperimentKind kind_;
  ExperimentPlan plan_;
  Prbs prbs_;
  bool level_;
  uint32_t step_ = 0, wheel_bit_ = 1, wheel_prbs_ = 0, coast_ = 0, release_ = 0, balance_bit_ = 1,
           balance_ = 0;
};

}  // namespace embedded
}  // namespace motobalance
