// A host shim of the ArduinoMotorCarrier library's objects the firmware uses on the Nano Motor
// Carrier (class and object names as the library declares them), bound to shim_world.h. As in the
// library, controller.begin() calls Wire.begin() (which resets the bus clock to 100 kHz), and a
// failed read of the carrier returns an arbitrary value (the library's uninitialised buffer), with
// no error; battery.getRaw() is the 10-bit ADC reading (0..1023).
#ifndef MOTOBALANCE_SHIM_ARDUINO_MOTOR_CARRIER_H
#define MOTOBALANCE_SHIM_ARDUINO_MOTOR_CARRIER_H

#include "Arduino.h"
#include "Wire.h"

namespace mc {

class MotorController {
 public:
  int begin();
  void reboot();
  void ping();
};

class Encoder {
 public:
  int getRawCount();
  int getCountPerSecond();
  void resetCounter(long value);
};

class Battery {
 public:
  int getRaw();
  int getConverted();
};

}  // namespace mc

namespace d21 {

class DCMotor {
 public:
  void setDuty(int duty);
};

}  // namespace d21

extern mc::MotorController controller;
extern d21::DCMotor M3;
extern d21::DCMotor M4;
extern mc::Encoder encoder1;
extern mc::Encoder encoder2;
extern mc::Battery battery;

#endif  // MOTOBALANCE_SHIM_ARDUINO_MOTOR_CARRIER_H
