// MotoBalance: the balancing firmware of the Arduino Engineering Kit Rev2 motorcycle on a Nano 33
// IoT with the Nano Motor Carrier. The board part: the BNO055 on Wire, the reaction-wheel motor on
// M3 and its encoder on encoder1 (ArduinoMotorCarrier), the micros() scheduler, the carrier's
// keep-alive, the watchdog, the calibration offsets in flash, the serial telemetry (readable, or
// the raw words for identification: BoardConfig::telemetry) and the identification experiments'
// serial commands (BoardConfig::wheel_command ...). Everything else is the board-independent
// balance_core/.
//
//   #include <MotoBalance.h>
//   #include "gains.h"  // motobalance export --out gains.h
//   motobalance::firmware::Robot<motobalance_gains::Controller> robot(
//       MOTOBALANCE_GAINS_INFO(motobalance_gains), motobalance_gains::params());
//   void setup() { Serial.begin(115200); robot.begin(); }
//   void loop() { robot.update(); }
#ifndef MOTOBALANCE_H
#define MOTOBALANCE_H

#include <Arduino.h>
#include <ArduinoMotorCarrier.h>
#include <Wire.h>

#include "Bno055.h"
#include "Samd21.h"
#include "balance_core/balance_core.h"

namespace motobalance {
namespace firmware {

/// The board's settings besides the safety and sensor conventions.
struct BoardConfig {
  /// The BNO055's fusion mode: IMU (0x08, gyro and accelerometer) by default, because NDOF's
  /// magnetometer sits next to the reaction-wheel motor and its calibration cannot settle there.
  uint8_t imu_mode = bno055::kModeImu;
  uint32_t i2c_clock_hz = 400000UL;  ///< the BNO055 and the carrier both allow 400 kHz
  /// An I2C transaction (IMU burst, encoder or battery read) taking longer than this (µs) counts
  /// as failed. An assumption: the 12-byte burst takes about 0.4 ms at 400 kHz (1.5 ms at
  /// 100 kHz); half a 10 ms period leaves room for the BNO055's clock stretching. 0: no bound.
  uint32_t i2c_timeout_us = 5000UL;
  /// The watchdog's period is at least this many control periods (3 at 100 Hz: 31.25 ms, the
  /// SAMD21 watchdog's nearest period); a loop that stops (a bus that hangs for good, a fault
  /// handler) resets the board, which stops the motor. 0: no watchdog.
  uint8_t watchdog_ticks = 3;
  /// Keep the BNO055's calibration offsets in the reserved flash row once gyro and accelerometer
  /// are fully calibrated (while the motor is off), and restore them at begin().
  bool keep_calibration = true;
  uint32_t battery_period_us = 100000UL;  ///< battery reading every 0.1 s
  uint32_t ping_period_us = 500000UL;     ///< controller.ping() every 0.5 s (the carrier reboots without)
  uint16_t telemetry_every = 1;           ///< a telemetry line every n control steps (0: none)
  /// The line written every telemetry_every steps: the readable one (m°, mV, ...) or the raw words
  /// for identification (docs/firmware.md "Identification telemetry"); Robot::set_telemetry_format.
  TelemetryFormat telemetry = TelemetryFormat::kReadable;
  char rearm_command = 'r';  ///< this character on Serial rearms after a trip (or repeats the experiment)
  /// The identification experiments' commands on Serial (docs/firmware.md "Identification
  /// experiments"): each switches the motor off, prints the header of the stream that follows and
  /// waits for the arming conditions; normal_command goes back to balancing.
  char wheel_command = 'w';
  char release_command = 'l';
  char balance_command = 'b';
  char normal_command = 'n';
  /// The experiments' numbers (embedded::ExperimentPlan's defaults: the design choices of
  /// motobalance/embedded/experiment.hpp); printed in each experiment's scales line.
  embedded::ExperimentPlan experiment_plan = embedded::ExperimentPlan();
};

/// The balancing robot around `Controller` (gains.h's motobalance_gains::Controller).
template <class Controller>
class Robot {
 public:
  Robot(const GainsInfo& gains, const typename Controller::Params& params,
        const SafetyConfig& safety = SafetyConfig(), const SensorConfig& sensors = SensorConfig(),
        const BoardConfig& board = BoardConfig())
      : loop_(gains, params, safety, sensors), board_(board), imu_(Wire) {}

  /// Starts the I2C bus, the Motor Carrier (motor off) and the IMU (with the offsets kept in
  /// flash), prints the telemetry header, starts the watchdog and the schedule. Serial must be
  /// begun by the sketch. Returns false when the carrier or the IMU does not answer (the motor
  /// then stays off: the loop waits for the IMU).
  bool begin() {
    Wire.begin();
    const bool carrier = controller.begin() != 0;
    // The carrier's begin() calls Wire.begin(), which sets the bus back to 100 kHz: the clock is
    // set after it (the SIL test checks the clock of every transaction).
    Wire.setClock(board_.i2c_clock_hz);
    M3.setDuty(0);
    imu_.set_timeout_us(board_.i2c_timeout_us);
    have_offsets_ = false;
    if (board_.keep_calibration) {
      uint8_t rec[kCalibrationRecordBytes];
      samd21::flash_read(rec, uint32_t(sizeof rec));
      have_offsets_ = unpack_calibration(rec, offsets_);
    }
    const bool imu = imu_.begin(board_.imu_mode, have_offsets_ ? offsets_ : 0);
    calibration_done_ = !board_.keep_calibration;
    loop_.reset();
    battery_v_ = 0.0f;
    battery_raw_ = -1;
    calib_stat_ = 0;
    ticks_ = 0;
    drops_ = 0;
    // The header once, before the watchdog: it may wait for the host.
    format_ = board_.telemetry;
    header_len_ = header_pos_ = 0;
    if (format_ == TelemetryFormat::kIdentification) {
      char meta[kExperimentMetaMaxBytes];
      format_raw_telemetry_meta(loop_.sensors(), loop_.gains().ts_us, meta, int(sizeof meta));
      Serial.println(meta);
      Serial.println(raw_telemetry_header());
    } else {
      Serial.println(telemetry_header());
    }
    start_watchdog();
    const uint32_t now = micros();
    next_us_ = now;
    last_battery_us_ = now - board_.battery_period_us;
    last_ping_us_ = now;
    return carrier && imu;
  }

  /// Chooses the telemetry line (BoardConfig::telemetry); takes effect at the next begin(), which
  /// prints the header of that format, so call it before begin().
  void set_telemetry_format(TelemetryFormat f) { board_.telemetry = f; }
  TelemetryFormat telemetry_format() const { return format_; }

  /// Call from loop(): runs one control step when it is due (every gains.ts_us), keeps the
  /// carrier alive, handles the serial commands (rearm, the experiments) and sends a pending header.
  void update() {
    const uint32_t now = micros();
    if (now - last_ping_us_ >= board_.ping_period_us) {
      controller.ping();
      last_ping_us_ = now;
    }
    while (Serial.available() > 0) command(Serial.read());
    send_header();
    if (int32_t(now - next_us_) < 0) return;  // wrap-safe fixed-rate schedule
    next_us_ += loop_.gains().ts_us;
    // More than a period late: start a new schedule (the supervisor has seen the long period).
    if (int32_t(now - next_us_) >= 0) next_us_ = now + loop_.gains().ts_us;
    tick(now);
  }

  /// Selects what the next arming runs (what the serial commands do): an experiment of
  /// BoardConfig::experiment_plan, or kNone for normal balancing. The motor goes off at once; the
  /// header of the stream that follows is queued (sent as the serial buffer has room, never
  /// blocking), and an experiment cannot arm before its header has gone out whole.
  void select_experiment(embedded::ExperimentKind kind) {
    loop_.select_experiment(kind, board_.experiment_plan);
    M3.setDuty(0);
    format_ = kind != embedded::ExperimentKind::kNone ? TelemetryFormat::kIdentification : board_.telemetry;
    int n = 0;
    if (format_ == TelemetryFormat::kIdentification) {
      n = format_experiment_meta(loop_.sensors(), loop_.gains().ts_us, kind, board_.experiment_plan, header_,
                                 kExperimentMetaMaxBytes);
      n = append_header_line(end_header_line(n), raw_telemetry_header());
    } else {
      n = append_header_line(0, telemetry_header());
    }
    header_len_ = n > 0 ? n : 0;
    header_pos_ = 0;
    // An experiment whose header did not fit (never with kHeaderBytes) does not run at all.
    loop_.allow_arming(kind == embedded::ExperimentKind::kNone);
    ticks_ = 0;
  }

  const BalanceLoop<Controller>& balance_loop() const { return loop_; }
  /// Telemetry lines dropped since begin() because the serial buffer had no room.
  uint32_t telemetry_drops() const { return drops_; }

 private:
  // One character from Serial: the rearm command (in an experiment: that experiment again, with a
  // fresh header) or an experiment's.
  void command(int c) {
    const embedded::ExperimentKind now = loop_.experiment();
    if (c == board_.rearm_command) {
      if (now == embedded::ExperimentKind::kNone) {
        loop_.rearm();
      } else {
        select_experiment(now);
      }
    } else if (c == board_.wheel_command) {
      select_experiment(embedded::ExperimentKind::kWheel);
    } else if (c == board_.release_command) {
      select_experiment(embedded::ExperimentKind::kRelease);
    } else if (c == board_.balance_command) {
      select_experiment(embedded::ExperimentKind::kBalance);
    } else if (c == board_.normal_command) {
      select_experiment(embedded::ExperimentKind::kNone);
    }
  }

  // The queued header (header_[header_pos_, header_len_)), as much of it as the serial buffer
  // takes now: a write never waits for the host. Once it is out whole an experiment may arm.
  void send_header() {
    if (header_pos_ >= header_len_) return;
    int room = Serial.availableForWrite();
    if (room > header_len_ - header_pos_) room = header_len_ - header_pos_;
    if (room <= 0) return;
    Serial.write(reinterpret_cast<const uint8_t*>(header_ + header_pos_), size_t(room));
    header_pos_ += room;
    if (header_pos_ >= header_len_) loop_.allow_arming(true);
  }
  // Ends the header's line of n characters with "\r\n" (println's line end): the new length, or -1
  // when n is not positive (nothing fitted) or the line end does not fit.
  int end_header_line(int n) {
    if (n <= 0 || n + 2 > kHeaderBytes) return -1;
    header_[n] = '\r';
    header_[n + 1] = '\n';
    return n + 2;
  }
  // Appends the line `text` and its line end after the header's n characters (n = 0: the first
  // line); the new length, or -1 when it does not fit or the line before it did not.
  int append_header_line(int n, const char* text) {
    if (n < 0) return -1;
    for (int i = 0; text[i] != '\0'; ++i) {
      if (n >= kHeaderBytes) return -1;
      header_[n++] = text[i];
    }
    return end_header_line(n);
  }

  void start_watchdog() {
    if (board_.watchdog_ticks == 0) return;
    samd21::watchdog_enable(watchdog_code_for(uint32_t(board_.watchdog_ticks) * loop_.gains().ts_us));
  }
  bool in_time(uint32_t start_us) const {
    return board_.i2c_timeout_us == 0 || micros() - start_us <= board_.i2c_timeout_us;
  }

  void tick(uint32_t now) {
    // Fed once per control step: ticks that stop for watchdog_ticks periods reset the board.
    if (board_.watchdog_ticks != 0) samd21::watchdog_feed();
    LoopInput in;
    in.now_us = now;
    in.imu_ok = imu_.read_sample(in.imu);
    const bool running = loop_.supervisor().state() == RunState::kRunning;
    if (!running) {
      uint8_t c = 0;
      if (imu_.read_calibration(c)) calib_stat_ = c;
    }
    in.calib_stat = calib_stat_;
    // A failed carrier read returns an arbitrary value; the loop rejects implausible counts, a
    // late read is not used either.
    uint32_t t0 = micros();
    in.encoder_count = int32_t(encoder1.getRawCount());
    in.encoder_ok = in_time(t0);
    if (now - last_battery_us_ >= board_.battery_period_us) {
      t0 = micros();
      const int raw = battery.getRaw();
      // A 10-bit reading; anything else (or a late one) is a failed read: the previous reading stays.
      if (raw >= 0 && raw <= 1023 && in_time(t0)) {
        battery_v_ = float(raw) / float(kBatteryLsbPerVolt);  // the carrier's divider
        battery_raw_ = int32_t(raw);
      }
      last_battery_us_ = now;
    }
    in.battery_v = battery_v_;
    const LoopOutput out = loop_.step(in);
    M3.setDuty(out.motor_duty);
    telemetry_of_tick();
    if (!running && !calibration_done_ && loop_.supervisor().state() != RunState::kRunning &&
        imu_fully_calibrated(calib_stat_))
      keep_calibration();
  }

  // The tick's line. An experiment's stream is its header, then every tick from its tick 0 on (the
  // ticks of waiting to arm have no line); normal balancing's is every telemetry_every-th tick. A
  // line due while the header is still being sent is dropped and counted.
  void telemetry_of_tick() {
    if (loop_.experiment() != embedded::ExperimentKind::kNone) {
      if (loop_.experiment_started()) send_telemetry();
      return;
    }
    if (board_.telemetry_every == 0 || ++ticks_ < board_.telemetry_every) return;
    ticks_ = 0;
    if (header_pos_ < header_len_) {
      ++drops_;
    } else {
      send_telemetry();
    }
  }

  // USB serial blocks for about 70 ms once the host stops reading: a line is written only when it
  // fits into the free buffer, otherwise it is dropped and counted.
  void send_telemetry() {
    char line[128];
    int n = 0;
    if (format_ == TelemetryFormat::kIdentification) {
      RawTelemetrySample t = loop_.raw_telemetry();
      t.battery_raw = battery_raw_;
      t.drops = drops_;
      n = format_raw_telemetry(t, line, int(sizeof line));
    } else {
      TelemetrySample t = loop_.telemetry();
      t.drops = int32_t(drops_);
      n = format_telemetry(t, line, int(sizeof line));
    }
    if (n <= 0) return;
    if (Serial.availableForWrite() < n) {
      ++drops_;
      return;
    }
    Serial.write(reinterpret_cast<const uint8_t*>(line), size_t(n));
  }

  // Once per boot, with the motor off: the chip's offsets into flash when they differ from the
  // kept ones. Reading them stops the fusion for about 30 ms and the flash write stalls the
  // processor: the watchdog is off meanwhile (the motor is off too).
  void keep_calibration() {
    calibration_done_ = true;
    uint8_t now_offsets[bno055::kOffsetBytes];
    if (board_.watchdog_ticks != 0) samd21::watchdog_disable();
    if (imu_.read_offsets(now_offsets, board_.imu_mode)) {
      bool same = have_offsets_;
      for (int i = 0; same && i < bno055::kOffsetBytes; ++i) same = now_offsets[i] == offsets_[i];
      if (!same) {
        uint8_t rec[kCalibrationRecordBytes];
        pack_calibration(now_offsets, rec);
        if (samd21::flash_write(rec, uint32_t(sizeof rec))) {
          for (int i = 0; i < bno055::kOffsetBytes; ++i) offsets_[i] = now_offsets[i];
          have_offsets_ = true;
        }
      }
    }
    start_watchdog();
  }

  // The queued header: the scales line (at most kExperimentMetaMaxBytes - 1), the column line and
  // their line ends.
  static const int kHeaderBytes = kExperimentMetaMaxBytes + 80;

  BalanceLoop<Controller> loop_;
  BoardConfig board_;
  Bno055 imu_;
  float battery_v_ = 0.0f;
  int32_t battery_raw_ = -1;                             // the latest usable battery.getRaw() (-1: none yet)
  TelemetryFormat format_ = TelemetryFormat::kReadable;  // the format begin() printed the header of
  uint8_t calib_stat_ = 0;
  uint16_t ticks_ = 0;
  uint32_t drops_ = 0;
  uint8_t offsets_[bno055::kOffsetBytes] = {};
  bool have_offsets_ = false, calibration_done_ = false;
  uint32_t next_us_ = 0, last_battery_us_ = 0, last_ping_us_ = 0;
  char header_[kHeaderBytes] = {};
  int header_len_ = 0, header_pos_ = 0;  // the queued header's length and how much of it is sent
};

}  // namespace firmware
}  // namespace motobalance

#endif  // MOTOBALANCE_H
