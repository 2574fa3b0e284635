// One CSV telemetry line per control step, in integers (no printf, no float formatting: the
// Cortex-M0+ build links neither), written into a caller's buffer. Board-independent, C++11.
#ifndef MOTOBALANCE_BALANCE_CORE_TELEMETRY_H
#define MOTOBALANCE_BALANCE_CORE_TELEMETRY_H

#include <stdint.h>

namespace motobalance {
namespace firmware {

/// The columns of a telemetry line (kTelemetryHeader), all integers.
struct TelemetrySample {
  uint32_t t_ms;         ///< ms since the board started
  int32_t theta_mdeg;    ///< measured lean, millidegrees
  int32_t rate_mdps;     ///< measured lean rate, millidegrees per second
  int32_t omega_mrad_s;  ///< measured wheel speed, milliradians per second
  int32_t u_mv;          ///< voltage applied to the motor, millivolts
  int32_t duty;          ///< the duty sent to M3, percent
  int32_t battery_mv;    ///< battery voltage, millivolts
  int32_t state;         ///< RunState (0 wait IMU, 1 disarmed, 2 running, 3 tripped)
  /// TripReason (0 none, 1 lean, 2 estimate, 3 controller, 4 battery, 5 overrun, 6 IMU read, 7 IMU
  /// frozen, 8 carrier read)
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

// Appends the decimal digits of v at out[pos]; false when it does not fit before `size`.
inline bool append_int(char* out, int size, int& pos, int32_t v) {
  char digits[12];
  int n = 0;
  uint32_t m = v < 0 ? uint32_t(0) - uint32_t(v) : uint32_t(v);
  do {
    digits[n++] = char('0' + m % 10u);
    m /= 10u;
  } while (m != 0);
  if (v < 0) digits[n++] = '-';
  if (pos + n >= size) return false;
  while (n > 0) out[pos++] = digits[--n];
  return true;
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

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BALANCE_CORE_TELEMETRY_H
