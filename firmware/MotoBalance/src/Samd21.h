// The two SAMD21 (Nano 33 IoT) peripherals the firmware drives at register level, without the
// core's or CMSIS headers: the watchdog (WDT) and one reserved flash row (NVMCTRL) for the
// BNO055's calibration offsets. Samd21.cpp implements them for the board (ARDUINO_ARCH_SAMD);
// the host tests' shim implements the same functions as a model.
#ifndef MOTOBALANCE_SAMD21_H
#define MOTOBALANCE_SAMD21_H

#include <stdint.h>

namespace motobalance {
namespace firmware {
namespace samd21 {

/// Starts the watchdog with a period of 8 · 2^period_code cycles of its 1.024 kHz clock
/// (period_code 0..11: 7.8 ms .. 16 s; balance_core/watchdog.h picks it). A board that is not fed
/// within the period resets: the Nano's pins float and M3's PWM stops, the motor is off.
void watchdog_enable(uint8_t period_code);
/// Restarts the watchdog's period (call once per control step).
void watchdog_feed();
/// Stops the watchdog.
void watchdog_disable();

/// The reserved flash row's size, bytes (one SAMD21 row: 4 pages of 64 bytes).
const uint32_t kFlashRowBytes = 256;
/// Copies the first n (≤ kFlashRowBytes) bytes of the reserved row into out.
void flash_read(uint8_t* out, uint32_t n);
/// Erases the reserved row and writes n (≤ kFlashRowBytes) bytes into it. The processor stalls
/// while the row is erased and written (a few ms): never while the motor runs. False when n is
/// too large or the controller reports an error.
bool flash_write(const uint8_t* data, uint32_t n);

}  // namespace samd21
}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_SAMD21_H
