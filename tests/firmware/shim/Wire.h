// A host shim of Arduino's Wire (TwoWire) with a simulated BNO055 at 0x28 behind it (shim_world.h).
// As in ArduinoCore-samd, begin() (re)starts the bus at 100 kHz: a setClock() before it is lost.
#ifndef MOTOBALANCE_SHIM_WIRE_H
#define MOTOBALANCE_SHIM_WIRE_H

#include "Arduino.h"

class TwoWire {
 public:
  void begin();
  void setClock(uint32_t hz);
  void beginTransmission(uint8_t address);
  size_t write(uint8_t data);
  uint8_t endTransmission(bool stop_bit);
  uint8_t endTransmission() { return endTransmission(true); }
  size_t requestFrom(uint8_t address, size_t quantity, bool stop_bit);
  size_t requestFrom(uint8_t address, size_t quantity) { return requestFrom(address, quantity, true); }
  int available();
  int read();

 private:
  uint8_t address_ = 0;
  uint8_t tx_[32] = {};
  size_t tx_n_ = 0;
  uint8_t rx_[32] = {};
  size_t rx_n_ = 0, rx_pos_ = 0;
};
extern TwoWire Wire;

#endif  // MOTOBALANCE_SHIM_WIRE_H
