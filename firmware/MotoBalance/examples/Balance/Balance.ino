// Balances the Arduino Engineering Kit Rev2 motorcycle with the design exported into gains.h
// (`motobalance export --out gains.h`; the one here is the verdict's recommended design).
// Hardware: Nano 33 IoT on the Nano Motor Carrier, reaction-wheel motor on M3, its encoder on
// encoder1, BNO055 at I2C 0x28. Hold the robot upright until it arms; send 'r' on the serial
// monitor to arm again after a trip. The identification experiments: 'w' the wheel (the frame on
// its stand), 'l' a release with the motor off, 'b' balancing with an excitation, 'n' back to
// normal balancing (docs/firmware.md "Identification experiments"). docs/firmware.md explains the
// settings and the telemetry.
//
// Written prototype-safe (everything defined before use), so that the host tests compile this
// very file as C++ against their shim of the Arduino API.
#include <MotoBalance.h>

#include "gains.h"

// 1 streams the identification telemetry (the raw sensor words, the count and the duty of every
// tick, for `motobalance telemetry`); 0 the readable line. docs/firmware.md "Telemetry".
#ifndef MOTOBALANCE_IDENTIFICATION_TELEMETRY
#define MOTOBALANCE_IDENTIFICATION_TELEMETRY 0
#endif

namespace {

motobalance::firmware::SafetyConfig safety_config() {
  motobalance::firmware::SafetyConfig s;
  s.lean_limit_rad = motobalance::firmware::deg_to_rad(12.0f);
  // The kit's one Li-ion cell (Samsung INR18650-25R, thesis §1.3.6): 3.3 V under load, an assumed
  // cutoff (3.0 to 3.4 V; the cell's data sheet allows 2.5 V). The motor runs from the carrier's
  // 12 V boost rail, so the duty does not depend on this reading.
  s.battery_min_v = motobalance::firmware::kOneCellCutoffV;
  return s;
}

motobalance::firmware::SensorConfig sensor_config() {
  motobalance::firmware::SensorConfig s;
  s.lean_euler_index = 1;  // Euler roll is the lean: check on your robot (docs/firmware.md)
  s.rate_gyro_index = 1;   // with the gyroscope's Y axis
  s.encoder_cpr = 48.0f;
  return s;
}

motobalance::firmware::BoardConfig board_config() {
  motobalance::firmware::BoardConfig b;
  b.telemetry = MOTOBALANCE_IDENTIFICATION_TELEMETRY ? motobalance::firmware::TelemetryFormat::kIdentification
                                                     : motobalance::firmware::TelemetryFormat::kReadable;
  return b;
}

motobalance::firmware::Robot<motobalance_gains::Controller> robot(MOTOBALANCE_GAINS_INFO(motobalance_gains),
                                                                  motobalance_gains::params(),
                                                                  safety_config(), sensor_config(),
                                                                  board_config());

}  // namespace

void setup() {
  Serial.begin(115200);
  robot.begin();
}

void loop() { robot.update(); }
