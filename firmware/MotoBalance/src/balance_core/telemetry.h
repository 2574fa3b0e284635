// One CSV telemetry line per control step, in integers (no printf, no float formatting: the
// Cortex-M0+ build links neither), written into a caller's buffer: the readable line (SI-like
// integers: millidegrees, millivolts) or the identification line (the raw sensor words, the count
// and the duty as the board handled them). Board-independent, C++11.
#ifndef MOTOBALANCE_BALANCE_CORE_TELEMETRY_H
#define MOTOBALANCE_BALANCE_CORE_TELEMETRY_H

#include <stdint.h>

#include "balance_core/config.h"
#include "balance_core/imu_frame.h"
#include "motobalance/embedded/experiment.hpp"

namespace motobalance {
namespace firmware {

/// Which line the board writes every control step (BoardConfig::telemetry, docs/firmware.md
/// "Telemetry").
enum class TelemetryFormat : uint8_t {
  kReadable = 0,        ///< format_telemetry: lean in m°, voltage in mV, ... (telemetry_header())
  kIdentification = 1,  ///< format_raw_telemetry: the raw words for identification (raw_telemetry_header())
};

/// The columns of a telemetry line (kTelemetryHeader), all integers.
struct TelemetrySample {
  uint32_t t_ms;         ///< ms since the board started
  int32_t theta_mdeg;    ///< measured lean, millidegrees
  int32_t rate_mdps;     ///< measured lean rate, millidegrees per second
  int32_t omega_mrad_s;  ///< measured wheel speed, milliradians per second
  int32_t u_mv;          ///< voltage applied to the motor, millivolts
  int32_t duty;          ///< the duty sent to M3, percent
  int32_t battery_mv;    ///< battery voltage, millivolts
  int32_t state;         ///< RunState (0 wait IMU, 1 disarmed, 2 running, 3 tripped, 4 experiment finished)
  /// TripReason (0 none, 1 lean, 2 estimate, 3 controller, 4 battery, 5 overrun, 6 IMU read, 7 IMU
  /// frozen, 8 carrier read, 9 frame moved)
  int32_t reason;
  /// Telemetry lines dropped so far because the serial buffer had no room (the board's count;
  /// a host that stops reading never blocks the loop).
  int32_t drops;
};

/// The header line (without the newline) that names the columns of format_telemetry's lines.
inline const char* telemetry_header() {
  return "t_ms,theta_mdeg,rate_mdps,omega_mrad_s,u_mV,duty,battery_mV,state,reason,drops";
}

/// round(x) as an integer, saturated to ±2e9; 0 for NaN.
inline int32_t round_to_int(float x) {
  if (!(x == x)) return 0;
  if (x > 2.0e9f) return 2000000000;
  if (x < -2.0e9f) return -2000000000;
  return x >= 0.0f ? int32_t(x + 0.5f) : -int32_t(-x + 0.5f);
}

namespace detail {

// Appends "-" (when negative) and the decimal digits of the magnitude m at out[pos]; false when
// it does not fit before `size` (one byte is kept for the terminating NUL).
inline bool append_digits(char* out, int size, int& pos, uint32_t m, bool negative) {
  char digits[12];
  int n = 0;
  do {
    digits[n++] = char('0' + m % 10u);
    m /= 10u;
  } while (m != 0);
  if (negative) digits[n++] = '-';
  if (pos + n >= size) return false;
  while (n > 0) out[pos++] = digits[--n];
  return true;
}

// Appends the decimal digits of v at out[pos]; false when it does not fit before `size`.
inline bool append_int(char* out, int size, int& pos, int32_t v) {
  return append_digits(out, size, pos, v < 0 ? uint32_t(0) - uint32_t(v) : uint32_t(v), v < 0);
}

// Appends the text t at out[pos]; false when it does not fit before `size`.
inline bool append_text(char* out, int size, int& pos, const char* t) {
  int n = 0;
  while (t[n] != '\0') ++n;
  if (pos + n >= size) return false;
  for (int i = 0; i < n; ++i) out[pos++] = t[i];
  return true;
}

// Appends " key=v" (v an integer).
inline bool append_key(char* out, int size, int& pos, const char* key, int32_t v) {
  return append_text(out, size, pos, " ") && append_text(out, size, pos, key) &&
         append_text(out, size, pos, "=") && append_int(out, size, pos, v);
}

}  // namespace detail

/// Writes the sample as "t_ms,theta_mdeg,...,drops\n" into out (size bytes, NUL-terminated) and
/// returns its length, or 0 (out = "") when it does not fit. 120 bytes always suffice.
inline int format_telemetry(const TelemetrySample& s, char* out, int size) {
  if (size <= 0) return 0;
  const int kColumns = 10;
  const int32_t v[kColumns] = {int32_t(s.t_ms), s.theta_mdeg, s.rate_mdps, s.omega_mrad_s, s.u_mv,
                               s.duty,          s.battery_mv, s.state,     s.reason,       s.drops};
  int pos = 0;
  for (int i = 0; i < kColumns; ++i) {
    if (i > 0) {
      if (pos + 1 >= size) break;
      out[pos++] = ',';
    }
    if (!detail::append_int(out, size, pos, v[i])) {
      out[0] = '\0';
      return 0;
    }
    if (i == kColumns - 1) {
      if (pos + 1 >= size) break;
      out[pos++] = '\n';
      out[pos] = '\0';
      return pos;
    }
  }
  out[0] = '\0';
  return 0;
}

/// One line of the identification telemetry (TelemetryFormat::kIdentification): what the board read
/// and wrote at one control step, before any conversion, so that a host can fit a model to the
/// very numbers the sensors gave (docs/firmware.md "Identification telemetry").
struct RawTelemetrySample {
  uint32_t t_us;  ///< micros() at the tick (wraps after 2^32 µs, 71.6 min)
  /// The BNO055's lean word, EUL_DATA[SensorConfig::lean_euler_index] of the latest burst read
  /// (16 LSB = 1°, data sheet Table 3-29), before lean_sign; the previous burst's when this tick's
  /// read failed (the loop trips on it while running).
  int16_t tilt;
  /// The lean rate word, GYR_DATA[SensorConfig::rate_gyro_index] (16 LSB = 1 °/s, Table 3-22),
  /// before rate_sign; of the same burst as tilt.
  int16_t rate;
  /// encoder1.getRawCount() at this tick as the carrier returned it (cumulative; a failed read's
  /// garbage too), before encoder_sign.
  int32_t count;
  int32_t duty;  ///< what M3.setDuty() got at this tick: whole percent of the 12 V rail, motor_sign applied
  int32_t battery_raw;  ///< the latest usable battery.getRaw() (10 bits, 236 LSB per V); -1 before the first
  int32_t state;        ///< RunState (0 wait IMU, 1 disarmed, 2 running, 3 tripped, 4 finished)
  int32_t reason;       ///< TripReason (0 none ... 9 frame moved), as in the readable line
  uint32_t drops;       ///< telemetry lines dropped so far because the serial buffer had no room
};

/// The column line of the identification telemetry (without the newline): names and units are in
/// docs/firmware.md; the line before it (format_raw_telemetry_meta) gives the scales.
inline const char* raw_telemetry_header() {
  return "t_us,tilt_lsb,rate_lsb,count,duty,battery_raw,state,reason,drops";
}

/// The longest identification line, newline included: 10 + 6 + 6 + 11 + 4 + 4 + 1 + 1 + 10 digits and
/// signs, 8 commas, "\n" (t_us 4294967295, tilt and rate -32768, count -2147483648, duty -100,
/// battery_raw 1023, drops 4294967295). It fits the USB CDC's 63-byte transmit buffer whole.
const int kRawTelemetryMaxBytes = 62;

/// Writes the sample as "t_us,tilt_lsb,...,drops\n" into out (size bytes, NUL-terminated) and returns
/// its length, or 0 (out = "") when it does not fit: kRawTelemetryMaxBytes + 1 bytes always suffice.
inline int format_raw_telemetry(const RawTelemetrySample& s, char* out, int size) {
  if (size <= 0) return 0;
  int pos = 0;
  const bool ok =
      detail::append_digits(out, size, pos, s.t_us, false) && detail::append_text(out, size, pos, ",") &&
      detail::append_int(out, size, pos, s.tilt) && detail::append_text(out, size, pos, ",") &&
      detail::append_int(out, size, pos, s.rate) && detail::append_text(out, size, pos, ",") &&
      detail::append_int(out, size, pos, s.count) && detail::append_text(out, size, pos, ",") &&
      detail::append_int(out, size, pos, s.duty) && detail::append_text(out, size, pos, ",") &&
      detail::append_int(out, size, pos, s.battery_raw) && detail::append_text(out, size, pos, ",") &&
      detail::append_int(out, size, pos, s.state) && detail::append_text(out, size, pos, ",") &&
      detail::append_int(out, size, pos, s.reason) && detail::append_text(out, size, pos, ",") &&
      detail::append_digits(out, size, pos, s.drops, false) && detail::append_text(out, size, pos, "\n");
  if (!ok) pos = 0;
  out[pos] = '\0';
  return pos;
}

/// The first line of an identification capture (without the newline): what the host needs to turn
/// the raw columns into the model's units, all integers,
///   "# motobalance-telemetry raw 1 ts_us=10000 lsb_per_deg=16 tilt_euler=1 tilt_sign=1 rate_gyro=1
///    rate_sign=1 cpr_milli=48000 encoder_sign=1 motor_sign=1 rail_mv=12000 battery_lsb_per_v=236"
/// (one line; ts_us the control period, cpr_milli the encoder's counts per wheel revolution × 1000,
/// rail_mv the motor rail a duty of 100 % applies). Returns its length, or 0 (out = "") when it
/// does not fit: kExperimentMetaMaxBytes always suffice (281 at the widest integers, 190 for the kit).
inline int format_raw_telemetry_meta(const SensorConfig& c, uint32_t ts_us, char* out, int size) {
  if (size <= 0) return 0;
  int pos = 0;
  const int32_t cpr_milli = round_to_int(c.encoder_cpr * 1000.0f);
  const int32_t rail_mv = round_to_int(c.motor_rail_v * 1000.0f);
  const bool ok = detail::append_text(out, size, pos, "# motobalance-telemetry raw 1") &&
                  detail::append_key(out, size, pos, "ts_us", int32_t(ts_us)) &&
                  detail::append_key(out, size, pos, "lsb_per_deg", int32_t(bno055::kLsbPerDegree)) &&
                  detail::append_key(out, size, pos, "tilt_euler", c.lean_euler_index) &&
                  detail::append_key(out, size, pos, "tilt_sign", c.lean_sign) &&
                  detail::append_key(out, size, pos, "rate_gyro", c.rate_gyro_index) &&
                  detail::append_key(out, size, pos, "rate_sign", c.rate_sign) &&
                  detail::append_key(out, size, pos, "cpr_milli", cpr_milli) &&
                  detail::append_key(out, size, pos, "encoder_sign", c.encoder_sign) &&
                  detail::append_key(out, size, pos, "motor_sign", c.motor_sign) &&
                  detail::append_key(out, size, pos, "rail_mv", rail_mv) &&
                  detail::append_key(out, size, pos, "battery_lsb_per_v", int32_t(kBatteryLsbPerVolt));
  if (!ok) pos = 0;
  out[pos] = '\0';
  return pos;
}

/// The scales line of an identification experiment's capture: format_raw_telemetry_meta's line, then
/// " experiment=<kind>" (embedded::experiment_name) and the plan's numbers of that kind only, as
/// integers (mV, ms, millidegrees):
///   wheel:   step_mv step_ms prbs_mv prbs_bit_ms prbs_ms coast_ms
///   release: catch_mdeg max_ms
///   balance: excitation_mv bit_ms length_ms
/// (docs/firmware.md "Identification experiments"). kNone gives format_raw_telemetry_meta's line
/// unchanged. Returns its length, or 0 (out = "") when it does not fit: kExperimentMetaMaxBytes
/// always suffice.
inline int format_experiment_meta(const SensorConfig& c, uint32_t ts_us, embedded::ExperimentKind kind,
                                  const embedded::ExperimentPlan& p, char* out, int size) {
  int pos = format_raw_telemetry_meta(c, ts_us, out, size);
  if (pos == 0 || kind == embedded::ExperimentKind::kNone) return pos;
  const float k = 1000.0f;         // V → mV, s → ms
  const float mdeg = 57295.7795f;  // rad → millidegrees
  bool ok = detail::append_text(out, size, pos, " experiment=") &&
            detail::append_text(out, size, pos, embedded::experiment_name(kind));
  switch (kind) {
    case embedded::ExperimentKind::kWheel:
      ok = ok && detail::append_key(out, size, pos, "step_mv", round_to_int(p.wheel_step_v * k)) &&
           detail::append_key(out, size, pos, "step_ms", round_to_int(p.wheel_step_s * k)) &&
           detail::append_key(out, size, pos, "prbs_mv", round_to_int(p.wheel_prbs_v * k)) &&
           detail::append_key(out, size, pos, "prbs_bit_ms", round_to_int(p.wheel_prbs_bit_s * k)) &&
           detail::append_key(out, size, pos, "prbs_ms", round_to_int(p.wheel_prbs_s * k)) &&
           detail::append_key(out, size, pos, "coast_ms", round_to_int(p.wheel_coast_s * k));
      break;
    case embedded::ExperimentKind::kRelease:
      ok = ok && detail::append_key(out, size, pos, "catch_mdeg", round_to_int(p.release_catch_rad * mdeg)) &&
           detail::append_key(out, size, pos, "max_ms", round_to_int(p.release_max_s * k));
      break;
    case embedded::ExperimentKind::kBalance:
      ok = ok &&
           detail::append_key(out, size, pos, "excitation_mv", round_to_int(p.balance_excitation_v * k)) &&
           detail::append_key(out, size, pos, "bit_ms", round_to_int(p.balance_bit_s * k)) &&
           detail::append_key(out, size, pos, "length_ms", round_to_int(p.balance_s * k));
      break;
    case embedded::ExperimentKind::kNone:
      break;
  }
  if (!ok) pos = 0;
  out[pos] = '\0';
  return pos;
}

/// Room for the longest scales line format_experiment_meta can write, NUL included: the base line
/// with every integer at its widest (29 + 11 keys' 108 letters, 22 spaces and '=', 11 × 11
/// characters: 280), " experiment=release" (19) and the wheel's six keys (47 letters, 12, 6 × 11:
/// 125), 424 characters.
const int kExperimentMetaMaxBytes = 425;

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BALANCE_CORE_TELEMETRY_H
