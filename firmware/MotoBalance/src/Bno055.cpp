// The BNO055 driver (Bno055.h). Timings from the data sheet (BST-BNO055-DS000-14): power-on to
// normal operation 650 ms (Table 0-2), CONFIG to any fusion mode 7 ms, any mode to CONFIG 19 ms
// (Table 3-6); the calibration profile is read and written in CONFIG mode (§3.6.4).
#include "Bno055.h"

namespace motobalance {
namespace firmware {

bool Bno055::write_register(uint8_t reg, uint8_t value) { return write_registers(reg, &value, 1); }

bool Bno055::write_registers(uint8_t reg, const uint8_t* values, uint8_t n) {
  const uint32_t start = micros();
  wire_.beginTransmission(address_);
  wire_.write(reg);
  for (uint8_t i = 0; i < n; ++i) wire_.write(values[i]);
  return wire_.endTransmission() == 0 && in_time(start);
}

bool Bno055::read_registers(uint8_t reg, uint8_t* out, uint8_t n) {
  const uint32_t start = micros();
  wire_.beginTransmission(address_);
  wire_.write(reg);
  if (wire_.endTransmission(false) != 0) return false;  // repeated start
  if (wire_.requestFrom(address_, n) != n) return false;
  for (uint8_t i = 0; i < n; ++i) {
    if (!wire_.available()) return false;
    out[i] = uint8_t(wire_.read());
  }
  // Late bytes are stale for a 100 Hz loop (and a slow bus is a failing one): not used.
  return in_time(start);
}

bool Bno055::set_mode(uint8_t mode) {
  if (!write_register(bno055::kRegOprMode, mode)) return false;
  delay(mode == bno055::kModeConfig ? 20 : 10);
  return true;
}

bool Bno055::read_offsets(uint8_t* offsets, uint8_t mode) {
  if (!set_mode(bno055::kModeConfig)) return false;
  const bool ok = read_registers(bno055::kRegOffsets, offsets, uint8_t(bno055::kOffsetBytes));
  return set_mode(mode) && ok;
}

bool Bno055::begin(uint8_t mode, const uint8_t* offsets) {
  uint8_t id = 0;
  const unsigned long start = millis();
  while (!read_registers(bno055::kRegChipId, &id, 1) || id != bno055::kChipIdValue) {
    if (millis() - start > 1000UL) return false;
    delay(10);
  }
  if (!set_mode(bno055::kModeConfig)) return false;
  if (!write_register(bno055::kRegPageId, 0)) return false;
  if (!write_register(bno055::kRegPwrMode, 0x00)) return false;  // normal
  if (!write_register(bno055::kRegUnitSel, bno055::kUnitSelDefault)) return false;
  // The offsets are taken in CONFIG mode only (§3.6.4).
  if (offsets != 0 && !write_registers(bno055::kRegOffsets, offsets, uint8_t(bno055::kOffsetBytes)))
    return false;
  return set_mode(mode);
}

bool Bno055::read_sample(ImuSample& s) {
  uint8_t b[bno055::kBurstBytes];
  if (!read_registers(bno055::kRegGyrData, b, uint8_t(bno055::kBurstBytes))) return false;
  s = decode_burst(b);
  return true;
}

bool Bno055::read_calibration(uint8_t& calib_stat) {
  return read_registers(bno055::kRegCalibStat, &calib_stat, 1);
}

}  // namespace firmware
}  // namespace motobalance
