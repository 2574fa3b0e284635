// Volts to the Motor Carrier's duty: setDuty takes whole percent (-100..100) of the motor rail,
// the carrier's 12 V boost supply (config.h kMotorRailV), not of the battery. Board-independent,
// C++11.
#ifndef MOTOBALANCE_BALANCE_CORE_DUTY_H
#define MOTOBALANCE_BALANCE_CORE_DUTY_H

namespace motobalance {
namespace firmware {

/// The voltage a duty of `duty` percent applies on a motor rail of v_rail volts.
inline float duty_volts(int duty, float v_rail) { return float(duty) * v_rail / 100.0f; }

/// The largest duty (0..100) whose voltage at v_rail does not exceed v_limit (V, >= 0); 0 for a
/// rail voltage that is not positive and finite.
inline int max_duty(float v_rail, float v_limit) {
  if (!(v_rail > 0.0f) || !(v_rail < 1e6f) || !(v_limit > 0.0f)) return 0;
  const float d = 100.0f * v_limit / v_rail;
  int n = d >= 100.0f ? 100 : int(d);                    // floor (d >= 0)
  while (n > 0 && duty_volts(n, v_rail) > v_limit) --n;  // float rounding: never above v_limit
  return n;
}

/// The whole-percent duty nearest to the voltage u at v_rail, clamped to ±max_duty(v_rail,
/// v_limit): its voltage duty_volts(duty, v_rail) never exceeds v_limit in magnitude. A non-finite
/// u gives 0.
inline int duty_percent(float u, float v_rail, float v_limit) {
  const int n = max_duty(v_rail, v_limit);
  if (n == 0 || !(u - u == 0.0f)) return 0;
  float d = 100.0f * u / v_rail;
  const float lim = float(n);
  if (d > lim) d = lim;
  if (d < -lim) d = -lim;
  return d >= 0.0f ? int(d + 0.5f) : -int(-d + 0.5f);
}

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BALANCE_CORE_DUTY_H
