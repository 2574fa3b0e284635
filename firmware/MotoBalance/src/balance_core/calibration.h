// The BNO055's calibration offsets as the firmware keeps them in flash: the 22 bytes of
// ACC_OFFSET_X_LSB (0x55) .. MAG_RADIUS_MSB (0x6A) (data sheet BST-BNO055-DS000-14 §3.6.4, §4.3)
// in a record with a marker, a version and a checksum, so that an erased or foreign row is never
// written into the chip. Board-independent, C++11.
#ifndef MOTOBALANCE_BALANCE_CORE_CALIBRATION_H
#define MOTOBALANCE_BALANCE_CORE_CALIBRATION_H

#include <stdint.h>

namespace motobalance {
namespace firmware {

namespace bno055 {
const uint8_t kRegOffsets = 0x55;  ///< ACC_OFFSET_X_LSB, the first calibration register
const int kOffsetBytes = 22;       ///< accel, mag, gyro offsets (3 × 3 int16), accel and mag radius
}  // namespace bno055

/// The record's layout: 'M' 'B' 'C' version, the 22 offset bytes, a Fletcher-16 checksum of the
/// 26 bytes before it.
const int kCalibrationRecordBytes = 28;
const uint8_t kCalibrationRecordVersion = 1;

namespace detail {
inline uint16_t fletcher16(const uint8_t* b, int n) {
  uint16_t s1 = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    s1 = uint16_t((s1 + b[i]) % 255u);
    s2 = uint16_t((s2 + s1) % 255u);
  }
  return uint16_t((s2 << 8) | s1);
}
}  // namespace detail

/// Writes the record of `offsets` (kOffsetBytes) into rec (kCalibrationRecordBytes).
inline void pack_calibration(const uint8_t* offsets, uint8_t* rec) {
  rec[0] = 'M';
  rec[1] = 'B';
  rec[2] = 'C';
  rec[3] = kCalibrationRecordVersion;
  for (int i = 0; i < bno055::kOffsetBytes; ++i) rec[4 + i] = offsets[i];
  const uint16_t c = detail::fletcher16(rec, 4 + bno055::kOffsetBytes);
  rec[4 + bno055::kOffsetBytes] = uint8_t(c & 0xFFu);
  rec[5 + bno055::kOffsetBytes] = uint8_t(c >> 8);
}

/// The offsets of a record (into offsets, kOffsetBytes); false (offsets untouched) when rec is
/// not a record of this version with a right checksum (an erased row reads 0xFF).
inline bool unpack_calibration(const uint8_t* rec, uint8_t* offsets) {
  if (rec[0] != 'M' || rec[1] != 'B' || rec[2] != 'C' || rec[3] != kCalibrationRecordVersion) return false;
  const uint16_t c = detail::fletcher16(rec, 4 + bno055::kOffsetBytes);
  if (rec[4 + bno055::kOffsetBytes] != uint8_t(c & 0xFFu) || rec[5 + bno055::kOffsetBytes] != uint8_t(c >> 8))
    return false;
  for (int i = 0; i < bno055::kOffsetBytes; ++i) offsets[i] = rec[4 + i];
  return true;
}

/// Full calibration of the parts IMU mode uses: gyro and accelerometer at 3 (CALIB_STAT 5:4, 3:2).
inline bool imu_fully_calibrated(uint8_t calib_stat) {
  return ((calib_stat >> 4) & 3u) == 3u && ((calib_stat >> 2) & 3u) == 3u;
}

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_BALANCE_CORE_CALIBRATION_H
