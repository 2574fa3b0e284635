// The shim's implementation (Arduino.h, Wire.h, ArduinoMotorCarrier.h) on shim::World.
#include <stdlib.h>

#include "Arduino.h"
#include "ArduinoMotorCarrier.h"
#include "Samd21.h"
#include "Wire.h"
#include "balance_core/watchdog.h"
#include "shim_world.h"

namespace shim {

World& world() {
  static World w;
  return w;
}

void reset_world() { world() = World(); }

uint8_t* flash_row() {
  static uint8_t row[motobalance::firmware::samd21::kFlashRowBytes];
  static bool erased = false;
  if (!erased) {
    memset(row, 0xFF, sizeof row);
    erased = true;
  }
  return row;
}
void erase_flash() { memset(flash_row(), 0xFF, motobalance::firmware::samd21::kFlashRowBytes); }

bool watchdog_check() {
  World& w = world();
  if (w.watchdog_enabled && w.now_us - w.watchdog_fed_us > w.watchdog_period_us) {
    w.watchdog_enabled = false;
    w.in_reset = true;
    w.duty_at_reset = w.m3_duty;
    w.m3_duty = 0;  // the Nano's pins float: no PWM on M3
    ++w.watchdog_resets;
    w.watchdog_reset_us = w.watchdog_fed_us + w.watchdog_period_us;
  }
  return w.in_reset;
}

void corrupt_measurement(float* y) {
  World& w = world();
  if (w.measurement_nan == 0) return;
  if (w.measurement_nan > 0) --w.measurement_nan;
  y[0] = nanf("");
}

}  // namespace shim

extern "C" {
unsigned long millis(void) { return shim::world().now_us / 1000UL; }
unsigned long micros(void) { return shim::world().now_us; }
void delay(unsigned long ms) {
  shim::world().now_us += uint32_t(ms * 1000UL);
  shim::watchdog_check();
}
void delayMicroseconds(unsigned int us) { shim::world().now_us += us; }
}

ShimSerial Serial;
void ShimSerial::begin(unsigned long) {}
int ShimSerial::available() { return int(shim::world().serial_in.size()); }
int ShimSerial::read() {
  std::string& in = shim::world().serial_in;
  if (in.empty()) return -1;
  const int c = static_cast<unsigned char>(in[0]);
  in.erase(0, 1);
  return c;
}
namespace {
// A new USB frame (1 ms) sends what is pending while the host reads.
void serial_drain() {
  shim::World& w = shim::world();
  const uint32_t frame = w.now_us / 1000UL;
  if (w.serial_host_reading && frame != w.serial_frame_ms) w.serial_tx_pending = 0;
}
}  // namespace
int ShimSerial::availableForWrite() {
  serial_drain();
  return shim::world().serial_tx_capacity - shim::world().serial_tx_pending;
}
size_t ShimSerial::write(const uint8_t* buffer, size_t size) {
  shim::World& w = shim::world();
  if (w.in_reset) return 0;
  size_t done = 0;
  while (done < size) {
    serial_drain();
    const size_t space = size_t(w.serial_tx_capacity - w.serial_tx_pending);
    const size_t take = size - done < space ? size - done : space;
    w.serial_out.append(reinterpret_cast<const char*>(buffer) + done, take);
    w.serial_tx_pending += int(take);
    w.serial_frame_ms = w.now_us / 1000UL;
    done += take;
    if (done == size) break;
    if (w.serial_host_reading) {  // wait for the next frame
      w.now_us = (w.now_us / 1000UL + 1) * 1000UL;
    } else {  // the core's send times out after about 70 ms and the rest is lost
      w.now_us += 70000UL;
      ++w.serial_blocked;
      shim::watchdog_check();
      break;
    }
  }
  return done;
}
size_t ShimSerial::print(const char* s) { return write(reinterpret_cast<const uint8_t*>(s), strlen(s)); }
size_t ShimSerial::println(const char* s) { return print(s) + println(); }
size_t ShimSerial::println(void) { return print("\r\n"); }

TwoWire Wire;
namespace {
const uint8_t kBno = 0x28;
// A transaction that takes `us`: a hang past the watchdog's deadline ends in the reset.
void take(uint32_t& us) {
  shim::World& w = shim::world();
  if (w.watchdog_enabled && us > 0) {
    const uint32_t deadline = w.watchdog_fed_us + w.watchdog_period_us + 1;
    if (int32_t(deadline - w.now_us) < int32_t(us)) {
      w.now_us = deadline;
      us = 0;
      shim::watchdog_check();
      return;
    }
  }
  w.now_us += us;
  us = 0;
}
void stall() {
  shim::World& w = shim::world();
  take(w.i2c_stall_us);
  if (w.i2c_slowest_hz == 0 || w.i2c_clock_hz < w.i2c_slowest_hz) w.i2c_slowest_hz = w.i2c_clock_hz;
}
uint32_t garbage() {  // xorshift32: what an uninitialised buffer happens to hold
  uint32_t& x = shim::world().garbage_state;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return x;
}
// A carrier read: false (and the caller returns garbage) when it fails.
bool carrier_read() {
  shim::World& w = shim::world();
  take(w.carrier_stall_us);
  if (w.i2c_slowest_hz == 0 || w.i2c_clock_hz < w.i2c_slowest_hz) w.i2c_slowest_hz = w.i2c_clock_hz;
  if (w.in_reset) return false;
  if (w.carrier_fail_reads == 0) return true;
  if (w.carrier_fail_reads > 0) --w.carrier_fail_reads;
  return false;
}
}  // namespace

void TwoWire::begin() { shim::world().i2c_clock_hz = 100000UL; }  // the SAMD core's default clock
void TwoWire::setClock(uint32_t hz) { shim::world().i2c_clock_hz = hz; }
void TwoWire::beginTransmission(uint8_t address) {
  address_ = address;
  tx_n_ = 0;
}
size_t TwoWire::write(uint8_t data) {
  if (tx_n_ >= sizeof tx_) return 0;
  tx_[tx_n_++] = data;
  return 1;
}
uint8_t TwoWire::endTransmission(bool) {
  shim::World& w = shim::world();
  stall();
  if (address_ != kBno || !w.bno_present || w.in_reset) return 2;  // address NACK
  if (w.i2c_fail_tx != 0) {                                        // e.g. a bus timeout
    if (w.i2c_fail_tx > 0) --w.i2c_fail_tx;
    return 4;
  }
  if (tx_n_ == 0) return 0;
  w.bno_pointer = uint8_t(tx_[0] & 0x7F);
  for (size_t i = 1; i < tx_n_; ++i) {
    const uint8_t reg = w.bno_pointer;
    // The chip id is read-only; the calibration offsets are taken in CONFIG mode only.
    const bool offset = reg >= 0x55 && reg <= 0x6A;
    if (reg != 0x00 && (!offset || w.bno_regs[0x3D] == 0x00)) w.bno_regs[reg] = tx_[i];
    w.bno_pointer = uint8_t((reg + 1) & 0x7F);
  }
  return 0;
}
size_t TwoWire::requestFrom(uint8_t address, size_t quantity, bool) {
  shim::World& w = shim::world();
  stall();
  rx_n_ = rx_pos_ = 0;
  if (address != kBno || !w.bno_present || w.in_reset || quantity > sizeof rx_) return 0;
  if (w.i2c_fail_reads != 0) {
    if (w.i2c_fail_reads > 0) --w.i2c_fail_reads;
    return 0;
  }
  for (size_t i = 0; i < quantity; ++i) {
    rx_[i] = w.bno_pointer == 0x00 ? 0xA0 : w.bno_regs[w.bno_pointer];
    w.bno_pointer = uint8_t((w.bno_pointer + 1) & 0x7F);
  }
  rx_n_ = quantity;
  return quantity;
}
int TwoWire::available() { return int(rx_n_ - rx_pos_); }
int TwoWire::read() { return rx_pos_ < rx_n_ ? rx_[rx_pos_++] : -1; }

mc::MotorController controller;
d21::DCMotor M3, M4;
mc::Encoder encoder1, encoder2;
mc::Battery battery;

int mc::MotorController::begin() {
  Wire.begin();  // as the library's MotorController::begin() does
  return shim::world().carrier_present ? 1 : 0;
}
void mc::MotorController::reboot() {}
void mc::MotorController::ping() {
  shim::World& w = shim::world();
  const uint32_t gap = w.now_us - w.last_ping_us;
  if (gap > w.max_ping_gap_us) w.max_ping_gap_us = gap;
  w.last_ping_us = w.now_us;
  ++w.pings;
}
int mc::Encoder::getRawCount() {
  if (!carrier_read()) return int(garbage());
  return this == &encoder1 ? int(shim::world().encoder_count) : 0;
}
int mc::Encoder::getCountPerSecond() { return 0; }
void mc::Encoder::resetCounter(long value) {
  if (this == &encoder1) shim::world().encoder_count = int32_t(value);
}
int mc::Battery::getRaw() {
  if (!carrier_read()) return int(garbage());
  const int raw = shim::world().battery_raw;
  return raw < 0 ? 0 : raw > 1023 ? 1023 : raw;  // 10 bits: at most 1023 / 236 = 4.33 V
}
int mc::Battery::getConverted() { return getRaw() * 100 / 236; }
void d21::DCMotor::setDuty(int duty) {
  if (this != &M3) return;
  shim::World& w = shim::world();
  if (w.in_reset) return;
  w.m3_duty = duty;
  if (abs(duty) > w.max_abs_duty) w.max_abs_duty = abs(duty);
  ++w.duty_writes;
}

// The SAMD21 watchdog and flash row as a model (the board's are Samd21.cpp).
namespace motobalance {
namespace firmware {
namespace samd21 {
void watchdog_enable(uint8_t period_code) {
  shim::World& w = shim::world();
  w.watchdog_enabled = true;
  w.watchdog_period_us = watchdog_period_us(period_code);
  w.watchdog_fed_us = w.now_us;
}
void watchdog_feed() {
  shim::World& w = shim::world();
  if (!shim::watchdog_check()) w.watchdog_fed_us = w.now_us;
}
void watchdog_disable() { shim::world().watchdog_enabled = false; }
void flash_read(uint8_t* out, uint32_t n) {
  if (n > kFlashRowBytes) n = kFlashRowBytes;
  memcpy(out, shim::flash_row(), n);
}
bool flash_write(const uint8_t* data, uint32_t n) {
  if (n > kFlashRowBytes) return false;
  shim::erase_flash();
  memcpy(shim::flash_row(), data, n);
  ++shim::world().flash_writes;
  return true;
}
}  // namespace samd21
}  // namespace firmware
}  // namespace motobalance
