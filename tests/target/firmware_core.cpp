// The firmware's board-independent part (firmware/MotoBalance/src/balance_core/) with the Balance
// example's exported gains, built for the Cortex-M0+ by TargetCrossCompile: the loop the sketch
// runs every tick, its supervisor, duty conversion and telemetry, with nothing but soft float and
// memory routines undefined.
#include "balance_core/balance_core.h"
#include "gains.h"

namespace motobalance {
namespace firmware {

template class BalanceLoop<motobalance_gains::Controller>;

}  // namespace firmware
}  // namespace motobalance

// One tick, so that every path of step() is emitted.
extern "C" int motobalance_firmware_tick(const motobalance::firmware::LoopInput* in) {
  static motobalance::firmware::BalanceLoop<motobalance_gains::Controller> loop(
      MOTOBALANCE_GAINS_INFO(motobalance_gains), motobalance_gains::params(),
      motobalance::firmware::SafetyConfig(), motobalance::firmware::SensorConfig());
  return loop.step(*in).motor_duty;
}

// The identification telemetry's line and scales line, so that their integer formatting is
// emitted for the Cortex-M0+ (no printf, no float formatting linked).
extern "C" int motobalance_firmware_raw_line(const motobalance::firmware::RawTelemetrySample* s, char* out,
                                             int size) {
  return motobalance::firmware::format_raw_telemetry(*s, out, size);
}
extern "C" int motobalance_firmware_raw_scales(char* out, int size) {
  return motobalance::firmware::format_raw_telemetry_meta(motobalance::firmware::SensorConfig(), 10000, out,
                                                          size);
}
// An identification experiment's scales line (the kind and the plan's numbers as integers).
extern "C" int motobalance_firmware_experiment_scales(int kind, char* out, int size) {
  return motobalance::firmware::format_experiment_meta(
      motobalance::firmware::SensorConfig(), 10000, static_cast<motobalance::embedded::ExperimentKind>(kind),
      motobalance::embedded::ExperimentPlan(), out, size);
}
