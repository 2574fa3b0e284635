// A register-level driver of the BNO055 over Arduino's Wire: the few registers the balancing loop
// needs (chip id, operating mode, one burst of gyro and Euler data, the calibration status).
// The project's own code, so the firmware needs no GPL library.
#ifndef MOTOBALANCE_BNO055_H
#define MOTOBALANCE_BNO055_H

#include <Arduino.h>
#include <Wire.h>

#include "balance_core/calibration.h"
#include "balance_core/imu_frame.h"

namespace motobalance {
namespace firmware {

class Bno055 {
 public:
  explicit Bno055(TwoWire& wire, uint8_t address = bno055::kAddress) : wire_(wire), address_(address) {}

  /// Waits up to 1 s for the chip id (0xA0; the chip needs 650 ms after power-on), selects
  /// page 0, normal power, degrees and dps, writes the calibration `offsets` (bno055::kOffsetBytes,
  /// or null for none) in CONFIG mode, then the fusion `mode` (bno055::kModeImu, which leaves the
  /// magnetometer out, or kModeNdof). False when the chip does not answer or refuses a write.
  bool begin(uint8_t mode, const uint8_t* offsets = 0);
  /// One burst of the gyro and Euler registers (12 bytes from GYR_DATA_X_LSB).
  bool read_sample(ImuSample& s);
  /// The CALIB_STAT byte.
  bool read_calibration(uint8_t& calib_stat);
  /// The chip's calibration offsets (bno055::kOffsetBytes): to CONFIG mode (19 ms), the read,
  /// back to `mode` (7 ms). The fusion stops meanwhile: never while balancing.
  bool read_offsets(uint8_t* offsets, uint8_t mode);
  /// Any transaction taking longer than this (µs) counts as failed (0: no bound). The core's
  /// Wire waits without a bound; a bus that hangs for good is the watchdog's.
  void set_timeout_us(uint32_t us) { timeout_us_ = us; }

 private:
  bool set_mode(uint8_t mode);
  bool write_register(uint8_t reg, uint8_t value);
  bool write_registers(uint8_t reg, const uint8_t* values, uint8_t n);
  bool read_registers(uint8_t reg, uint8_t* out, uint8_t n);
  bool in_time(uint32_t start_us) const { return timeout_us_ == 0 || micros() - start_us <= timeout_us_; }

  TwoWire& wire_;
  uint8_t address_;
  uint32_t timeout_us_ = 0;
};

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BNO055_H
