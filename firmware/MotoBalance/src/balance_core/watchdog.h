// The watchdog's period for the control rate: the SAMD21's watchdog counts a 1.024 kHz clock
// (generator 2 from the 32.768 kHz ultra-low-power oscillator divided by 32, Samd21.cpp) and
// resets after 8 · 2^code cycles. Board-independent, C++11.
#ifndef MOTOBALANCE_BALANCE_CORE_WATCHDOG_H
#define MOTOBALANCE_BALANCE_CORE_WATCHDOG_H

#include <stdint.h>

namespace motobalance {
namespace firmware {

/// The watchdog clock, Hz.
const uint32_t kWatchdogClockHz = 1024;

/// The period of a watchdog code (0..11), µs: 8 · 2^code cycles at kWatchdogClockHz.
inline uint32_t watchdog_period_us(uint8_t code) {
  if (code > 11) code = 11;
  // 10^6 / 1024 = 15625 / 16, in 32 bits (16384 · 15625 < 2^32).
  return (uint32_t(8) << code) * 15625UL / 16UL;
}

/// The smallest code whose period is at least min_us (11, 16 s, when none is).
inline uint8_t watchdog_code_for(uint32_t min_us) {
  uint8_t code = 0;
  while (code < 11 && watchdog_period_us(code) < min_us) ++code;
  return code;
}

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BALANCE_CORE_WATCHDOG_H
