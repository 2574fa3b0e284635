// A host shim of the few Arduino core calls the MotoBalance library and its Balance sketch use,
// with the signatures of ArduinoCore-API as the SAMD core (1.8.x) declares them. A name the
// firmware uses and the shim lacks fails the host build, on purpose. Bound to shim_world.h.
#ifndef MOTOBALANCE_SHIM_ARDUINO_H
#define MOTOBALANCE_SHIM_ARDUINO_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

extern "C" {
unsigned long millis(void);
unsigned long micros(void);
void delay(unsigned long ms);
void delayMicroseconds(unsigned int us);
void setup(void);
void loop(void);
}

/// Serial (the Nano 33 IoT's USB serial): what is printed goes to shim::World::serial_out, what
/// the test puts into serial_in can be read. Like the board's USB CDC it has a small transmit
/// buffer (World::serial_tx_capacity) that empties once per 1 ms USB frame while the host reads;
/// once the host stops reading, a write that does not fit blocks for 70 ms and is lost.
class ShimSerial {
 public:
  void begin(unsigned long baud);
  explicit operator bool() const { return true; }
  int available();
  int read();
  int availableForWrite();
  size_t write(const uint8_t* buffer, size_t size);
  size_t print(const char* s);
  size_t println(const char* s);
  size_t println(void);
};
extern ShimSerial Serial;

#endif  // MOTOBALANCE_SHIM_ARDUINO_H
