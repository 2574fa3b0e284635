// Software in the loop: the Balance sketch (firmware/MotoBalance/examples/Balance/Balance.ino, with
// its gains.h and the MotoBalance library, compiled as C++11 against tests/firmware/shim/) runs
// its own setup() and loop() on a simulated board whose sensors come from robot::RobotSimulator
// (kit profile: the BNO055's 1/16 LSB readings with noise and bias, the encoder's counts, the
// delay, the whole-percent duty) and whose M3 duty drives the simulated motor.
//
// The robot is held still at its start lean until the sketch arms (the supervisor's "held near
// upright"), then let go: the simulator starts at that instant, and its sample instants are the
// sketch's ticks. The sketch's state is read back from its CSV telemetry, as a person would.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "balance_core/calibration.h"
#include "balance_core/telemetry.h"
#include "gains.h"
#include "motobalance/plant/robot.hpp"
#include "motobalance/plant/robot_hardware.hpp"
#include "motobalance/plant/telemetry.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/robot/robot_sim.hpp"
#include "shim_world.h"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTs = 0.01;  // gains.h's kTs (checked against the telemetry's period)
constexpr uint32_t kTsUs = 10000;
constexpr uint32_t kClockStepUs = 100;  // loop() is called every 100 µs of simulated time
// The kit's one Li-ion cell at its nominal 3.6-3.7 V (thesis §1.3.6) and the carrier's 12 V boost
// rail the motor runs from (Arduino ABX00041): M3's duty is a fraction of the rail.
constexpr double kCellV = 3.7;
constexpr double kRailV = 12.0;

// One telemetry line.
struct Line {
  long t_ms, theta_mdeg, rate_mdps, omega_mrad_s, u_mv, duty, battery_mv, state, reason, drops;
};

// Hands each complete line of serial_out (without its newline) to `on_line` and removes it,
// leaving a partial line for the next read.
template <class OnLine>
void take_complete_lines(std::string& out, OnLine on_line) {
  size_t start = 0;
  for (;;) {
    const size_t end = out.find('\n', start);
    if (end == std::string::npos) break;
    on_line(out.substr(start, end - start));
    start = end + 1;
  }
  out.erase(0, start);
}

// Reads the complete lines of serial_out after `from`, leaving a partial line.
void parse_lines(std::string& out, std::vector<Line>& lines) {
  take_complete_lines(out, [&](const std::string& s) {
    Line l{};
    if (std::sscanf(s.c_str(), "%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld", &l.t_ms, &l.theta_mdeg,
                    &l.rate_mdps, &l.omega_mrad_s, &l.u_mv, &l.duty, &l.battery_mv, &l.state, &l.reason,
                    &l.drops) >= 9)
      lines.push_back(l);
  });
}

// One identification telemetry line (the raw words).
struct RawLine {
  long long t_us, tilt, rate, count, duty, battery_raw, state, reason, drops;
  size_t bytes;  // its length, newline included
};

// Reads the complete identification lines of serial_out, leaving a partial line; the header
// lines (and anything else that is not 9 integers) are not samples.
void parse_raw_lines(std::string& out, std::vector<RawLine>& lines) {
  take_complete_lines(out, [&](const std::string& s) {
    RawLine l{};
    int used = 0;
    if (std::sscanf(s.c_str(), "%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld%n", &l.t_us, &l.tilt, &l.rate,
                    &l.count, &l.duty, &l.battery_raw, &l.state, &l.reason, &l.drops, &used) == 9 &&
        static_cast<size_t>(used) == s.size()) {
      l.bytes = s.size() + 1;
      lines.push_back(l);
    }
  });
}

int16_t lsb(double rad) {
  const double v = std::round(rad / kDeg * 16.0);
  return static_cast<int16_t>(std::clamp(v, -32768.0, 32767.0));
}

// The BNO055's gyro (X, Y, Z) and Euler (heading, roll, pitch) words.
void set_imu_words(const int16_t gyro[3], const int16_t euler[3]) {
  shim::World& w = shim::world();
  for (int i = 0; i < 3; ++i) {
    w.bno_regs[0x14 + 2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(gyro[i]) & 0xFF);
    w.bno_regs[0x15 + 2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(gyro[i]) >> 8);
    w.bno_regs[0x1A + 2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(euler[i]) & 0xFF);
    w.bno_regs[0x1B + 2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(euler[i]) >> 8);
  }
}

// The BNO055's registers from a measurement (Euler roll = lean, gyro Y = rate: the sketch's
// SensorConfig; heading and pitch 0).
void set_imu(double theta, double theta_dot) {
  const int16_t gyro[3] = {0, lsb(theta_dot), 0}, euler[3] = {0, lsb(theta), 0};
  set_imu_words(gyro, euler);
}

void set_battery(double v) { shim::world().battery_raw = static_cast<int>(std::lround(v * 236.0)); }

struct Scenario {
  // The release lean. The kit profile's power chain limits the motor current to 1 A (static limit
  // 3.94°, from rest 3.85° with the dead start); released from 3° the SIL robot with the exported
  // place.case1 falls under that limit, from 2° it balances.
  double theta0_deg = 2.0;
  double battery_v = kCellV;              // the cell's voltage the carrier reads (battery.getRaw() / 236)
  bool keep_flash = false;                // keep the flash row of the previous run (else erased: a new board)
  const uint8_t* chip_offsets = nullptr;  // the BNO055's 22 calibration registers at power-up (else 0)
  double horizon = 60.0;                  // s after the release
  double fall_angle_deg = 12.0;           // where the simulator ends the run
  uint8_t calib_stat = 0xFF;              // system, gyro, accel, mag all 3
  double hold_timeout = 5.0;              // s to wait for the sketch to arm
  double fault_t = 1e9;                   // s, where the injected fault starts (for max|u| after it)
  // Called at each sample instant t (s after the release) before the sketch's tick; may change
  // the world. Returns a rate change (rad/s) to add to the robot now: a push.
  std::function<double(double t, shim::World&)> inject;
  /// Called at each sample instant after the sensors are written: may corrupt what the sketch reads.
  std::function<void(double t, shim::World&)> corrupt;
  bool identification = false;  // the sketch streams the identification telemetry (raw words)
  /// A serial command sent right after setup() (an experiment's 'w', 'l', 'b'; 0: none): the host
  /// then reads the identification lines the experiment streams, whatever the sketch's format.
  char command = 0;
};

// One control tick of the sketch as the board saw it (recorded around loop(), not from the
// telemetry): when it ran, what the registers and the encoder held, and the duty M3 got.
struct Tick {
  uint32_t t_us;
  int16_t roll_word, gyro_y_word;
  int32_t count;
  int duty;
  double measured_theta, measured_theta_dot;  // what the simulated BNO055 measured (before the LSB)
  double phi;                                 // rad, the simulated wheel's angle the count comes from
};

struct Result {
  bool armed = false;
  std::optional<motobalance::robot::RobotRun> run;  // the last simulator run
  bool fell = false;
  double max_abs_theta = 0;      // rad, true lean over the whole run
  double max_abs_applied_v = 0;  // V, what the sketch applied (duty × 12 V rail / 100)
  int max_abs_duty = 0;
  long max_abs_u_mv = 0;         // the largest |u_mV| in the telemetry (every tick)
  long max_abs_u_mv_fault = 0;   // the same from Scenario::fault_t on
  int final_duty = 0;            // M3's duty when the run ended
  std::vector<Line> lines;       // after the release
  std::optional<double> trip_t;  // s after release, first telemetry line with state 3
  long trip_reason = 0;
  bool duty_zero_after_trip = true;
  double end_t = 0;
  uint32_t max_ping_gap_us = 0;
  uint32_t slowest_i2c_hz = 0;    // the slowest bus clock of any transaction after setup()
  long watchdog_resets = 0;       // board resets by the watchdog (each followed by setup())
  std::optional<double> reset_t;  // s after release, the first watchdog reset
  bool duty_zero_after_reset = true;
  bool u_matches_rail = true;     // every line's u_mV is duty × 12 V / 100
  long serial_blocked = 0;        // serial writes that blocked
  long max_abs_omega_mrad_s = 0;  // the largest |ω| of the telemetry
  long max_drops = 0;             // the telemetry's drop count at the end
  // Identification telemetry (Scenario::identification).
  std::vector<RawLine> raw_lines;  // every line, from setup() on
  std::string capture;             // all the host received, header included
  std::vector<Tick> ticks;         // the control ticks after the release
};

// The watchdog reset the board: the test restarts the sketch as the board would (setup() again).
bool restart_after_reset() {
  shim::World& w = shim::world();
  if (!shim::watchdog_check()) return false;
  w.in_reset = false;
  setup();
  return true;
}

Result run(const Scenario& sc) {
  using namespace motobalance;
  shim::reset_world();
  if (!sc.keep_flash) shim::erase_flash();
  shim::World& w = shim::world();
  set_battery(sc.battery_v);
  if (sc.chip_offsets) std::copy(sc.chip_offsets, sc.chip_offsets + 22, w.bno_regs + 0x55);
  w.bno_regs[0x35] = sc.calib_stat;
  set_imu(sc.theta0_deg * kDeg, 0.0);
  shim::select_identification_telemetry(sc.identification);
  setup();
  w.i2c_slowest_hz = 0;
  Result r;
  std::vector<Line> held;
  // What the host reads: the readable lines, or the identification lines and the whole capture.
  if (sc.command != 0) w.serial_in += sc.command;
  size_t kept = 0;  // the partial line left in serial_out, already in the capture
  auto host_reads = [&](std::vector<Line>& lines) {
    if (!sc.identification && sc.command == 0) return parse_lines(w.serial_out, lines);
    r.capture += w.serial_out.substr(kept);
    parse_raw_lines(w.serial_out, r.raw_lines);
    kept = w.serial_out.size();
  };
  // Hold the robot still until the sketch arms.
  while (w.now_us < static_cast<uint32_t>(sc.hold_timeout * 1e6)) {
    w.now_us += kClockStepUs;
    loop();
    restart_after_reset();
    host_reads(held);
    const bool raw = sc.identification || sc.command != 0;
    const long state =
        raw ? (r.raw_lines.empty() ? -1 : r.raw_lines.back().state) : (held.empty() ? -1 : held.back().state);
    if (state == 2) {
      r.armed = true;
      break;
    }
  }
  if (!r.armed) return r;
  // Let go: sample k of the simulator is the sketch's tick at release + k Ts.
  static const plant::Motorcycle m(plant::kit_rev2());
  const robot::RobotProfile profile = robot::kit_profile(plant::kit_hardware(), 12.0, kTs);
  robot::RobotRunOptions opt;
  opt.fall_angle = sc.fall_angle_deg * kDeg;
  const uint32_t release_us = w.now_us;
  const double cpr = plant::kit_hardware().sensors.encoder_cpr;
  double phi_offset = 0.0;
  Eigen::Vector3d x0(sc.theta0_deg * kDeg, 0.0, 0.0);
  const long samples = std::lround(sc.horizon / kTs);
  long k = 0;
  auto start = [&](const Eigen::Vector3d& x, double horizon) {
    return robot::RobotSimulator(m, profile, x, horizon, 7, opt);
  };
  std::optional<robot::RobotSimulator> s(start(x0, sc.horizon));
  double measured[3] = {0, 0, 0};  // θ, θ̇ measured and the wheel's true φ
  auto sense = [&] {
    double y[3];
    s->measure(y);
    measured[0] = y[0];
    measured[1] = y[1];
    set_imu(y[0], y[1]);
    w.encoder_count =
        static_cast<int32_t>(std::floor((phi_offset + s->state().phi) * cpr / (2 * std::numbers::pi)));
    measured[2] = phi_offset + s->state().phi;
    r.max_abs_theta = std::max(r.max_abs_theta, std::abs(s->state().theta));
  };
  sense();
  bool running = true;
  std::optional<uint32_t> held_until_us;  // the last watchdog reset (the samples before it had held_duty)
  int held_duty = 0;
  while (running && k < samples) {
    w.now_us += kClockStepUs;
    if (w.now_us - release_us >= static_cast<uint32_t>(k + 1) * kTsUs) {
      // Advance over every sample instant passed (a stalled sketch misses some).
      while (running && w.now_us - release_us >= static_cast<uint32_t>(k + 1) * kTsUs && k < samples) {
        // Until a watchdog reset the motor kept the duty it had when the loop stopped.
        const bool before_reset = held_until_us && release_us + (k + 1) * kTsUs < *held_until_us;
        const double u = (before_reset ? held_duty : w.m3_duty) * kRailV / 100.0;
        r.max_abs_applied_v = std::max(r.max_abs_applied_v, std::abs(u));
        running = s->advance(u);
        ++k;
        if (!running) {
          r.fell = s->state().theta != 0 && std::abs(s->state().theta) >= opt.fall_angle * 0.999;
          break;
        }
        if (sc.inject) {
          const double push = sc.inject(k * kTs, w);
          if (push != 0.0) {  // restart the simulator from the current state with the push
            const robot::RobotState st = s->state();
            phi_offset += st.phi;
            s->finish();
            s.emplace(start(Eigen::Vector3d(st.theta, st.theta_dot + push, st.omega), (samples - k) * kTs));
          }
        }
        sense();
        if (sc.corrupt) sc.corrupt(k * kTs, w);
      }
    }
    const long writes = w.duty_writes;
    const uint32_t before_us = w.now_us;
    const auto word = [&](int reg) {
      return static_cast<int16_t>(w.bno_regs[reg] | (w.bno_regs[reg + 1] << 8));
    };
    const Tick seen{before_us, word(0x1C),  word(0x16),  w.encoder_count,
                    0,         measured[0], measured[1], measured[2]};
    loop();
    if (w.duty_writes != writes) {  // the sketch ran a control tick (it writes M3's duty every tick)
      r.ticks.push_back(seen);
      r.ticks.back().duty = w.m3_duty;
    }
    if (restart_after_reset()) {
      if (!r.reset_t) r.reset_t = (w.watchdog_reset_us - release_us) / 1e6;
      held_until_us = w.watchdog_reset_us;
      held_duty = w.duty_at_reset;
    }
    if (w.serial_host_reading) host_reads(r.lines);
  }
  r.end_t = k * kTs;
  r.slowest_i2c_hz = w.i2c_slowest_hz;
  r.watchdog_resets = w.watchdog_resets;
  r.serial_blocked = w.serial_blocked;
  r.run = s->finish();
  if (r.run->summary.outcome == robot::RobotOutcome::kFell) r.fell = true;
  r.max_abs_duty = w.max_abs_duty;
  r.final_duty = w.m3_duty;
  r.max_ping_gap_us = w.max_ping_gap_us;
  for (const Line& l : r.lines) {
    const double t = (l.t_ms * 1000.0 - release_us) / 1e6;
    if (!r.trip_t && l.state == 3) {
      r.trip_t = t;
      r.trip_reason = l.reason;
    }
    if (r.trip_t && l.duty != 0) r.duty_zero_after_trip = false;
    r.max_abs_u_mv = std::max(r.max_abs_u_mv, std::abs(l.u_mv));
    if (l.u_mv != l.duty * 120) r.u_matches_rail = false;
    if (r.reset_t && t >= *r.reset_t && l.duty != 0) r.duty_zero_after_reset = false;
    r.max_abs_omega_mrad_s = std::max(r.max_abs_omega_mrad_s, std::abs(l.omega_mrad_s));
    r.max_drops = std::max(r.max_drops, l.drops);
    if (t >= sc.fault_t - 0.005) r.max_abs_u_mv_fault = std::max(r.max_abs_u_mv_fault, std::abs(l.u_mv));
  }
  return r;
}

void print(const char* name, const Result& r) {
  std::printf("%s: armed=%d end=%.2f s outcome=%s max|theta|=%.2f deg max|u|=%.2f V max|duty|=%d trip=%s",
              name, r.armed, r.end_t, r.run ? motobalance::robot::to_string(r.run->summary.outcome) : "-",
              r.max_abs_theta / kDeg, r.max_abs_applied_v, r.max_abs_duty, r.trip_t ? "yes" : "no");
  if (r.trip_t) std::printf(" at %.2f s reason=%ld", *r.trip_t, r.trip_reason);
  if (r.max_abs_u_mv_fault != 0) std::printf(" max|u| from the fault=%.2f V", r.max_abs_u_mv_fault / 1e3);
  if (r.reset_t) std::printf(" watchdog reset at %.4f s", *r.reset_t);
  if (r.max_drops != 0) std::printf(" telemetry lines dropped=%ld", r.max_drops);
  std::printf(" max ping gap=%.2f s\n", r.max_ping_gap_us / 1e6);
}

// Runs the scenario and prints its summary line under `name`.
Result run_and_print(const char* name, const Scenario& sc) {
  Result r = run(sc);
  print(name, r);
  return r;
}

TEST(FirmwareSil, BalancesFromTwoDegreesForSixtySeconds) {
  const Result r = run_and_print("2 deg, 60 s", Scenario{});
  ASSERT_TRUE(r.armed);
  ASSERT_TRUE(r.run);
  EXPECT_EQ(r.run->summary.outcome, motobalance::robot::RobotOutcome::kBalanced);
  EXPECT_NEAR(r.end_t, 60.0, 1e-9);
  EXPECT_FALSE(r.trip_t);
  EXPECT_LE(r.max_abs_applied_v, 12.0);
  EXPECT_LE(r.max_abs_duty, 100);
  EXPECT_LT(r.max_ping_gap_us, 1000000u);  // controller.ping() kept alive
  // Armed on the one cell's reading: 873 / 236 = 3.699 V.
  EXPECT_EQ(r.lines.front().battery_mv, 3699);
  // The duty is a fraction of the 12 V rail: every line's voltage is duty × 120 mV.
  EXPECT_TRUE(r.u_matches_rail);
  // Every bus transaction after setup() ran at 400 kHz (the carrier's Wire.begin() came first).
  EXPECT_EQ(r.slowest_i2c_hz, 400000u);
  EXPECT_EQ(r.watchdog_resets, 0);
  EXPECT_EQ(r.max_drops, 0);
  // One telemetry line per tick, 10 ms apart; the last ones show a settled robot.
  ASSERT_GT(r.lines.size(), 5900u);
  EXPECT_EQ(r.lines[100].t_ms - r.lines[99].t_ms, 10);
  EXPECT_LT(std::abs(r.lines.back().theta_mdeg), 500);
  EXPECT_EQ(r.lines.back().state, 2);
}

// A safe stop for `reason` between `after` and `before` (s after the release): duty 0 from the trip on.
void expect_safe_stop_at(const Result& r, long reason, double after, double before) {
  ASSERT_TRUE(r.trip_t);
  EXPECT_EQ(r.trip_reason, reason);
  // The line's time is in whole milliseconds, the release in microseconds: a trip at `after` can
  // read up to 1 ms earlier.
  EXPECT_GE(*r.trip_t, after - 1e-3);
  EXPECT_LT(*r.trip_t, before);
  EXPECT_TRUE(r.duty_zero_after_trip);
  EXPECT_EQ(r.final_duty, 0);
}

// A push: `rate_deg_s` added to the lean rate once, at the first sample instant from t = 3 s on.
std::function<double(double t, shim::World&)> push_at_3s(double rate_deg_s) {
  return [rate_deg_s, pushed = false](double t, shim::World&) mutable {
    if (t < 3.0 || pushed) return 0.0;
    pushed = true;
    return rate_deg_s * kDeg;
  };
}

TEST(FirmwareSil, PushPastTheLeanLimitSwitchesTheMotorOff) {
  Scenario sc;
  sc.horizon = 6.0;
  sc.fall_angle_deg = 45.0;
  sc.inject = push_at_3s(150.0);
  const Result r = run_and_print("push 150 deg/s at 3 s", sc);
  ASSERT_TRUE(r.trip_t);
  EXPECT_EQ(r.trip_reason, 1);  // kLean
  EXPECT_GT(*r.trip_t, 3.0);
  EXPECT_LT(*r.trip_t, 3.5);
  EXPECT_TRUE(r.duty_zero_after_trip);  // latched: stays off while it falls
  EXPECT_TRUE(r.fell);
  EXPECT_GT(r.max_abs_theta, 12.0 * kDeg);
  EXPECT_LE(r.max_abs_applied_v, 12.0);
}

TEST(FirmwareSil, RecoversFromASmallPush) {
  Scenario sc;
  sc.horizon = 10.0;
  sc.inject = push_at_3s(20.0);
  const Result r = run_and_print("push 20 deg/s at 3 s", sc);
  ASSERT_TRUE(r.run);
  EXPECT_FALSE(r.trip_t);
  EXPECT_FALSE(r.fell);
  EXPECT_NEAR(r.end_t, 10.0, 1e-9);
  EXPECT_LT(std::abs(r.lines.back().theta_mdeg), 500);
}

TEST(FirmwareSil, LowBatterySwitchesTheMotorOff) {
  Scenario sc;
  sc.horizon = 6.0;
  sc.fall_angle_deg = 45.0;
  sc.inject = [](double t, shim::World&) {
    if (t >= 2.0) set_battery(3.0);  // below the 3.3 V cutoff from t = 2 s (the motor keeps its 12 V rail)
    return 0.0;
  };
  const Result r = run_and_print("battery 3.0 V at 2 s", sc);
  ASSERT_TRUE(r.trip_t);
  EXPECT_EQ(r.trip_reason, 4);  // kBattery
  // The battery is read every 0.1 s and must stay low for 0.3 s.
  EXPECT_GT(*r.trip_t, 2.25);
  EXPECT_LT(*r.trip_t, 2.5);
  EXPECT_TRUE(r.duty_zero_after_trip);
}

TEST(FirmwareSil, LoopOverrunSwitchesTheMotorOff) {
  Scenario sc;
  sc.horizon = 4.0;
  sc.fall_angle_deg = 45.0;
  sc.inject = [](double t, shim::World& w) {
    // The sketch does not run for 15 ms (not on the bus: e.g. an interrupt storm): a 25 ms period,
    // beyond 1.5 Ts, within the watchdog's 31.25 ms.
    if (std::abs(t - 2.0) < 1e-9) w.now_us += 15000;
    return 0.0;
  };
  const Result r = run_and_print("sketch stalled 15 ms at 2 s", sc);
  ASSERT_TRUE(r.trip_t);
  EXPECT_EQ(r.trip_reason, 5);  // kOverrun
  EXPECT_TRUE(r.duty_zero_after_trip);
  EXPECT_EQ(r.watchdog_resets, 0);
}

// One I2C transaction that takes 25 ms (the core's Wire waits without a bound): beyond the 5 ms
// transaction bound, so the burst counts as a failed IMU read and the motor stops at once.
TEST(FirmwareSil, SlowI2cTransactionIsAFailedRead) {
  Scenario sc;
  sc.horizon = 4.0;
  sc.fall_angle_deg = 45.0;
  sc.fault_t = 2.0;
  sc.inject = [](double t, shim::World& w) {
    if (std::abs(t - 2.0) < 1e-9) w.i2c_stall_us = 25000;
    return 0.0;
  };
  const Result r = run_and_print("I2C transaction 25 ms at 2 s", sc);
  expect_safe_stop_at(r, 6, 1.99, 2.02);  // kImu, at the stalled tick itself
  EXPECT_EQ(r.watchdog_resets, 0);
}

// The bus hangs for good at 3 s (a slave holding SDA low): the loop stops inside Wire, the
// watchdog (3 periods: 31.25 ms) resets the board, which stops M3's PWM; the restarted sketch
// waits to be held upright again while the robot falls. Until the reset the simulated motor keeps
// the duty of the tick that hung, as M3's PWM would.
TEST(FirmwareSil, HungBusEndsInAWatchdogReset) {
  Scenario sc;
  sc.horizon = 5.0;
  sc.fall_angle_deg = 45.0;
  sc.inject = [](double t, shim::World& w) {
    if (std::abs(t - 3.0) < 1e-9) w.i2c_stall_us = 2000000;  // 2 s: "for good"
    return 0.0;
  };
  const Result r = run_and_print("I2C hangs at 3 s", sc);
  EXPECT_EQ(r.watchdog_resets, 1);
  ASSERT_TRUE(r.reset_t);
  EXPECT_GT(*r.reset_t, 3.0);
  EXPECT_LT(*r.reset_t, 3.0 + 0.03125 + 0.0105);  // within the period of the last feed
  EXPECT_TRUE(r.duty_zero_after_reset);
  EXPECT_EQ(r.final_duty, 0);
  EXPECT_FALSE(r.trip_t);  // no trip line: the board restarted instead (state 0, then 1)
  ASSERT_FALSE(r.lines.empty());
  EXPECT_LT(r.lines.back().state, 2);
}

TEST(FirmwareSil, DoesNotArmBeforeTheImuIsCalibrated) {
  Scenario sc;
  sc.calib_stat = 0x0F;  // system 0, gyro 0
  sc.hold_timeout = 3.0;
  const Result r = run(sc);
  EXPECT_FALSE(r.armed);
  EXPECT_EQ(shim::world().max_abs_duty, 0);
}

TEST(FirmwareSil, DoesNotArmFarFromUpright) {
  Scenario sc;
  sc.theta0_deg = 8.0;  // beyond the 5° arming window
  sc.hold_timeout = 3.0;
  const Result r = run(sc);
  EXPECT_FALSE(r.armed);
  EXPECT_EQ(shim::world().max_abs_duty, 0);
}

// The injected faults below end either balanced or in a safe stop, and never above V_max: checked
// on the duty M3 got at every sample instant, the largest duty ever written and the telemetry's
// applied voltage of every tick.
void expect_within_v_max(const Result& r) {
  EXPECT_LE(r.max_abs_applied_v, 12.0);
  EXPECT_LE(r.max_abs_duty, 100);
  EXPECT_LE(r.max_abs_u_mv, 12000);
  EXPECT_TRUE(r.u_matches_rail);  // every line's voltage is its duty of the 12 V rail
}
// A safe stop: tripped for `reason`, duty 0 on every line after the trip and at the end.
void expect_safe_stop(const Result& r, long reason, double after, double before) {
  expect_safe_stop_at(r, reason, after, before);
  expect_within_v_max(r);
}
void expect_balanced(const Result& r, double horizon) {
  ASSERT_TRUE(r.run);
  EXPECT_FALSE(r.trip_t);
  EXPECT_FALSE(r.fell);
  EXPECT_NEAR(r.end_t, horizon, 1e-9);
  EXPECT_LT(std::abs(r.lines.back().theta_mdeg), 500);
  expect_within_v_max(r);
}
bool at(double t, double t0) { return std::abs(t - t0) < 1e-9; }

// A fault injected at 3 s that must end in a safe stop: 2 s more, the robot free to fall to 45°
// after the trip (the motor is off, so nothing holds it).
Scenario stopping_fault(std::function<void(double t, shim::World&)> corrupt) {
  Scenario sc;
  sc.fault_t = 3.0;
  sc.horizon = 5.0;
  sc.fall_angle_deg = 45.0;
  sc.corrupt = std::move(corrupt);
  return sc;
}
// A fault injected at 3 s that the robot must ride: 5 s more to show it balances again.
Scenario ridden_fault(std::function<void(double t, shim::World&)> corrupt) {
  Scenario sc;
  sc.fault_t = 3.0;
  sc.horizon = 8.0;
  sc.corrupt = std::move(corrupt);
  return sc;
}

// One burst read with a wrong lean of 40° (a corrupted Euler word): the lean limit sees it.
TEST(FirmwareSil, ImuAngleSpikeTripsOnTheLeanLimit) {
  const Result r =
      run_and_print("IMU lean spike 40 deg, 1 sample at 3 s", stopping_fault([](double t, shim::World&) {
                      if (at(t, 3.0)) set_imu(40.0 * kDeg, 0.0);
                    }));
  expect_safe_stop(r, 1, 2.99, 3.02);
}

// Three burst reads with a lean rate of +500 °/s (the lean itself plausible): the state feedback
// saturates at the duty limit for those ticks, and the robot recovers.
TEST(FirmwareSil, ImuRateSpikeSaturatesBrieflyAndBalances) {
  double theta = 0;
  const Result r =
      run_and_print("IMU rate spike 500 deg/s, 3 samples at 3 s", ridden_fault([&](double t, shim::World& w) {
                      if (t > 2.995 && t < 3.025) {
                        theta = int16_t(w.bno_regs[0x1C] | (w.bno_regs[0x1D] << 8)) / 16.0 * kDeg;
                        set_imu(theta, 500.0 * kDeg);
                      }
                    }));
  expect_balanced(r, 8.0);
}

// The BNO055 keeps returning the registers of t = 3 s (a hung fusion core, a bus repeating the last
// bytes) for 0.3 s: nothing else is wrong with the reads, so only the freshness check sees it.
TEST(FirmwareSil, FrozenImuSwitchesTheMotorOff) {
  uint8_t frozen[128];
  const Result r = run_and_print("IMU frozen 0.3 s at 3 s", stopping_fault([&](double t, shim::World& w) {
                                   if (at(t, 3.0)) std::copy(w.bno_regs, w.bno_regs + 128, frozen);
                                   if (t > 3.0 && t < 3.3) std::copy(frozen, frozen + 128, w.bno_regs);
                                 }));
  expect_safe_stop(r, 7, 3.09, 3.11);  // 0.1 s of identical samples
}

// A 50 ms freeze (5 repeated reads) is below the 0.1 s bound: the robot keeps balancing.
TEST(FirmwareSil, ShortImuFreezeIsRidden) {
  uint8_t frozen[128];
  const Result r = run_and_print("IMU frozen 50 ms at 3 s", ridden_fault([&](double t, shim::World& w) {
                                   if (at(t, 3.0)) std::copy(w.bno_regs, w.bno_regs + 128, frozen);
                                   if (t > 3.0 && t < 3.045) std::copy(frozen, frozen + 128, w.bno_regs);
                                 }));
  expect_balanced(r, 8.0);
}

// encoder1's count jumps by +5000 once at 3 s (and keeps the offset): a step of ω ≈ 65000 rad/s,
// far beyond the wheel's 632 rad/s no-load speed. That tick keeps the previous ω; the next count
// confirms the jump, which becomes the new baseline. No tick sees the jump.
TEST(FirmwareSil, EncoderJumpIsIgnoredAndBalances) {
  const Result r =
      run_and_print("encoder jump +5000 counts at 3 s", ridden_fault([](double t, shim::World& w) {
                      if (t > 2.995) w.encoder_count += 5000;
                    }));
  expect_balanced(r, 8.0);
  EXPECT_LT(r.max_abs_omega_mrad_s, 1263000);
}

// One failed carrier read at 3 s: the library returns garbage (the shim's arbitrary 32-bit value)
// for the count. The count is rejected, ω is held for that tick, and the robot balances on.
TEST(FirmwareSil, FailedCarrierReadIsIgnored) {
  const Result r = run_and_print("carrier read fails once at 3 s", ridden_fault([](double t, shim::World& w) {
                                   if (at(t, 3.0)) w.carrier_fail_reads = 1;
                                 }));
  expect_balanced(r, 8.0);
  EXPECT_LT(r.max_abs_omega_mrad_s, 1263000);
}

// Every carrier read fails from 3 s: three ticks without a usable count stop the motor (reason 8).
TEST(FirmwareSil, FailingCarrierSwitchesTheMotorOff) {
  const Result r = run_and_print("carrier reads fail from 3 s", stopping_fault([](double t, shim::World& w) {
                                   if (at(t, 3.0)) w.carrier_fail_reads = -1;
                                 }));
  expect_safe_stop(r, 8, 3.01, 3.04);
  EXPECT_LT(r.max_abs_omega_mrad_s, 1263000);
}

// The host stops reading the serial port from 3 s to 4 s: the USB buffer fills, and a blocking
// write would stall the loop for 70 ms. The lines are dropped and counted; the robot balances.
TEST(FirmwareSil, HostThatStopsReadingNeverBlocksTheLoop) {
  const Result r = run_and_print("host stops reading 1 s at 3 s", ridden_fault([](double t, shim::World& w) {
                                   w.serial_host_reading = !(t >= 3.0 && t < 4.0);
                                 }));
  expect_balanced(r, 8.0);
  EXPECT_EQ(r.serial_blocked, 0);
  EXPECT_EQ(r.watchdog_resets, 0);
  // 100 lines in that second, less the one or two that filled the buffer.
  EXPECT_GE(r.max_drops, 98);
  EXPECT_LE(r.max_drops, 100);
}

// The identification telemetry (the raw words) at 100 Hz while balancing: every control tick the
// sketch ran has its line, with the registers' words, the shim's count and the duty M3 got, and the
// host's reader finds no tick missing; the words decode to the simulated BNO055's measurement within
// half an LSB (1/32°, 1/32 °/s) and the count to the simulated wheel angle within one count.
TEST(FirmwareSil, IdentificationTelemetryHasEveryTick) {
  namespace fw = motobalance::firmware;
  Scenario sc;
  sc.identification = true;
  sc.horizon = 3.0;
  const Result r = run(sc);
  ASSERT_TRUE(r.armed);
  ASSERT_TRUE(r.run);
  EXPECT_EQ(r.run->summary.outcome, motobalance::robot::RobotOutcome::kBalanced);
  ASSERT_EQ(r.ticks.size(), 300u);  // 3 s at 100 Hz
  std::map<long long, RawLine> by_time;
  size_t longest = 0;
  for (const RawLine& l : r.raw_lines) {
    by_time[l.t_us] = l;
    longest = std::max(longest, l.bytes);
  }
  const double quantum_deg = 1.0 / 16.0;
  for (size_t i = 0; i < r.ticks.size(); ++i) {
    const Tick& k = r.ticks[i];
    if (i > 0) {
      EXPECT_EQ(k.t_us - r.ticks[i - 1].t_us, kTsUs) << i;  // no control tick missed
    }
    const auto it = by_time.find(k.t_us);
    ASSERT_NE(it, by_time.end()) << "no line for the tick at " << k.t_us << " us";
    const RawLine& l = it->second;
    EXPECT_EQ(l.tilt, k.roll_word);
    EXPECT_EQ(l.rate, k.gyro_y_word);
    EXPECT_LE(std::abs(l.tilt * quantum_deg - k.measured_theta / kDeg), quantum_deg / 2 + 1e-9);
    EXPECT_LE(std::abs(l.rate * quantum_deg - k.measured_theta_dot / kDeg), quantum_deg / 2 + 1e-9);
    EXPECT_EQ(l.count, k.count);
    EXPECT_EQ(l.duty, k.duty);
    EXPECT_EQ(l.battery_raw, 873);  // 3.7 V × 236
    EXPECT_EQ(l.state, 2);
    EXPECT_EQ(l.drops, 0);
  }
  EXPECT_LE(longest, static_cast<size_t>(fw::kRawTelemetryMaxBytes));
  EXPECT_EQ(r.serial_blocked, 0);
  // The host's reader: the whole capture (header, held, released), nothing missing, in SI units.
  const motobalance::plant::TelemetryCapture c = motobalance::plant::read_telemetry(r.capture, "sil");
  EXPECT_EQ(c.samples.size(), r.raw_lines.size());
  EXPECT_EQ(c.before_header, 0u);
  EXPECT_TRUE(c.garbled.empty());
  EXPECT_EQ(c.dropped_lines, 0);
  // While the robot is held, before it arms, the sketch keeps the IMU's calibration offsets (once per
  // boot, motor off): the BNO055's mode changes wait 20 + 10 ms (Bno055.cpp), so the loop misses two
  // ticks there, and the reader sees them as unexplained. From the release on nothing is missing.
  ASSERT_EQ(c.gaps.size(), 1u);
  EXPECT_EQ(c.gaps[0].missing, 2);
  EXPECT_EQ(c.gaps[0].dropped, 0);
  EXPECT_LT(c.gaps[0].t * 1e6, r.ticks.front().t_us);
  EXPECT_EQ(c.missing_lines, 2);
  EXPECT_EQ(c.unexplained_missing, 2);
  EXPECT_EQ(c.scales.ts_us, 10000);
  EXPECT_EQ(c.scales.encoder_cpr, 48.0);
  const double count_rad = 2 * std::numbers::pi / 48.0;
  size_t checked = 0;
  for (const motobalance::plant::TelemetrySample& smp : c.samples) {
    const auto k =
        std::find_if(r.ticks.begin(), r.ticks.end(), [&](const Tick& x) { return x.t_us == smp.t_us; });
    if (k == r.ticks.end()) continue;  // held before the release
    ++checked;
    EXPECT_LE(std::abs(smp.theta - k->measured_theta), quantum_deg / 2 * kDeg + 1e-12);
    EXPECT_LE(std::abs(smp.theta_dot - k->measured_theta_dot), quantum_deg / 2 * kDeg + 1e-12);
    EXPECT_LE(smp.phi, k->phi + 1e-9);  // floor: the count's angle is at most one count behind
    EXPECT_GT(smp.phi, k->phi - count_rad - 1e-9);
    EXPECT_DOUBLE_EQ(smp.u, k->duty * kRailV / 100.0);
    EXPECT_DOUBLE_EQ(smp.battery_v, 873.0 / 236.0);
  }
  EXPECT_EQ(checked, r.ticks.size());
  std::printf("identification telemetry: %zu lines, longest %zu bytes, %zu control ticks after the release\n",
              r.raw_lines.size(), longest, r.ticks.size());
}

// The host stops reading for 1 s while the identification telemetry streams: no write blocks, every
// control tick still runs 10 ms after the previous one, the lines that do not fit are dropped and
// counted, and the reader's missing ticks are exactly the board's drops.
TEST(FirmwareSil, IdentificationTelemetryDropsWhenTheHostStopsReading) {
  Scenario sc;
  sc.identification = true;
  sc.horizon = 3.0;
  sc.corrupt = [](double t, shim::World& w) { w.serial_host_reading = !(t >= 1.0 && t < 2.0); };
  const Result r = run(sc);
  ASSERT_TRUE(r.armed);
  ASSERT_TRUE(r.run);
  EXPECT_EQ(r.run->summary.outcome, motobalance::robot::RobotOutcome::kBalanced);
  EXPECT_EQ(r.serial_blocked, 0);
  EXPECT_EQ(r.watchdog_resets, 0);
  ASSERT_EQ(r.ticks.size(), 300u);
  for (size_t i = 1; i < r.ticks.size(); ++i) EXPECT_EQ(r.ticks[i].t_us - r.ticks[i - 1].t_us, kTsUs) << i;
  std::map<long long, RawLine> by_time;
  for (const RawLine& l : r.raw_lines) by_time[l.t_us] = l;
  long without_line = 0;
  for (const Tick& k : r.ticks) without_line += by_time.count(k.t_us) == 0 ? 1 : 0;
  // 100 ticks in that second, less the one or two lines that filled the buffer.
  EXPECT_GE(without_line, 98);
  EXPECT_LE(without_line, 100);
  ASSERT_FALSE(r.raw_lines.empty());
  EXPECT_EQ(r.raw_lines.back().drops, without_line);
  const motobalance::plant::TelemetryCapture c = motobalance::plant::read_telemetry(r.capture, "sil");
  // The two ticks the calibration save costs while held (above), and the ones the board dropped.
  EXPECT_EQ(c.missing_lines, 2 + without_line);
  EXPECT_EQ(c.dropped_lines, without_line);
  EXPECT_EQ(c.unexplained_missing, 2);
  EXPECT_TRUE(c.garbled.empty());
  ASSERT_EQ(c.gaps.size(), 2u);
  EXPECT_LT(c.gaps[0].t * 1e6, r.ticks.front().t_us);
  EXPECT_EQ(c.gaps[1].dropped, without_line);
  EXPECT_EQ(c.gaps[1].missing, without_line);
  std::printf(
      "host stops reading 1 s: %ld ticks without a line, drops = %lld, reader: %lld missing, %lld dropped\n",
      without_line, r.raw_lines.back().drops, static_cast<long long>(c.missing_lines),
      static_cast<long long>(c.dropped_lines));
}

// The BNO055 runs in IMU fusion (0x08: no magnetometer next to the motor); a fully calibrated
// chip's offsets go into the flash row while the robot is held, and the next start (the chip has
// lost them: its registers are 0) writes them back in CONFIG mode before the fusion starts.
TEST(FirmwareSil, ImuModeAndCalibrationKeptInFlash) {
  uint8_t offsets[22];
  for (int i = 0; i < 22; ++i) offsets[i] = static_cast<uint8_t>(0x11 * (i % 15) + i);
  Scenario sc;
  sc.horizon = 1.0;
  sc.calib_stat = 0xFC;       // system, gyro, accel 3 (IMU mode does not calibrate the magnetometer)
  sc.chip_offsets = offsets;  // run 1, a new board: the chip has calibrated itself
  const Result r1 = run(sc);
  ASSERT_TRUE(r1.armed);
  EXPECT_EQ(shim::world().bno_regs[0x3D], 0x08);
  EXPECT_EQ(shim::world().flash_writes, 1);
  uint8_t kept[22] = {};
  ASSERT_TRUE(motobalance::firmware::unpack_calibration(shim::flash_row(), kept));
  EXPECT_TRUE(std::equal(offsets, offsets + 22, kept));
  sc.chip_offsets = nullptr;
  sc.keep_flash = true;
  // Run 2: the chip powered up with no profile; the sketch restores it and writes no flash.
  const Result r2 = run(sc);
  ASSERT_TRUE(r2.armed);
  EXPECT_TRUE(std::equal(offsets, offsets + 22, shim::world().bno_regs + 0x55));
  EXPECT_EQ(shim::world().flash_writes, 0);
  EXPECT_EQ(shim::world().bno_regs[0x3D], 0x08);
}

// The registers are integers, so the bus cannot deliver a NaN: it is injected where they become
// floats (the sketch's MOTOBALANCE_MEASUREMENT_HOOK sets θ = NaN for one sample).
TEST(FirmwareSil, NonFiniteMeasurementSwitchesTheMotorOff) {
  const Result r = run_and_print("NaN lean, 1 sample at 3 s", stopping_fault([](double t, shim::World& w) {
                                   if (at(t, 3.0)) w.measurement_nan = 1;
                                 }));
  expect_safe_stop(r, 2, 2.99, 3.02);
}

// One failed burst read (requestFrom returns 0 bytes, a NACK or timeout) trips at once.
TEST(FirmwareSil, FailedImuReadSwitchesTheMotorOff) {
  const Result r = run_and_print("I2C read fails once at 3 s", stopping_fault([](double t, shim::World& w) {
                                   if (at(t, 3.0)) w.i2c_fail_reads = 1;
                                 }));
  expect_safe_stop(r, 6, 2.99, 3.02);
}

// One failed register-pointer write (endTransmission returns 4, a bus timeout) trips at once too.
TEST(FirmwareSil, FailedImuAddressWriteSwitchesTheMotorOff) {
  const Result r =
      run_and_print("I2C endTransmission fails once at 3 s", stopping_fault([](double t, shim::World& w) {
                      if (at(t, 3.0)) w.i2c_fail_tx = 1;
                    }));
  expect_safe_stop(r, 6, 2.99, 3.02);
}

// ---- The identification experiments (docs/firmware.md "Identification experiments") -----------
// Each starts from a serial command sent right after setup() to the sketch as it is (its readable
// telemetry): the experiment's header, then its identification lines from its tick 0.

namespace plant = motobalance::plant;

// The samples of an experiment's capture by supervisor state.
struct States {
  long running = 0, tripped = 0, finished = 0, other = 0;
  std::optional<size_t> first_stop;  // the index of the first sample not running
};
States states_of(const plant::TelemetryCapture& c) {
  States n;
  for (size_t i = 0; i < c.samples.size(); ++i) {
    const int st = c.samples[i].state;
    if (st != 2 && !n.first_stop) n.first_stop = i;
    (st == 2 ? n.running : st == 3 ? n.tripped : st == 4 ? n.finished : n.other) += 1;
  }
  return n;
}

// An experiment's capture read by the host's reader: its header is the board's (the readable
// header of setup() before it is skipped), its first sample is tick 0 (running) and the samples
// follow every 10 ms; after the first sample that is not running, every sample has the motor off.
plant::TelemetryCapture expect_experiment_capture(const std::string& capture, const std::string& kind) {
  const plant::TelemetryCapture c = plant::read_telemetry(capture, "sil");
  EXPECT_EQ(c.scales.experiment, kind);
  EXPECT_EQ(c.before_header, 1u);  // the readable header of setup()
  EXPECT_TRUE(c.garbled.empty());
  EXPECT_TRUE(c.gaps.empty());
  EXPECT_EQ(c.unexplained_missing, 0);
  EXPECT_FALSE(c.samples.empty());
  if (c.samples.empty()) return c;
  EXPECT_EQ(c.samples.front().state, 2);  // tick 0
  const States n = states_of(c);
  EXPECT_TRUE(n.first_stop);
  if (n.first_stop) {
    for (size_t i = *n.first_stop; i < c.samples.size(); ++i) {
      EXPECT_EQ(c.samples[i].duty, 0) << i;
      EXPECT_NE(c.samples[i].state, 2) << i;  // latched
    }
  }
  return c;
}

// The frame held still on its stand (θ = θ̇ = 0), the robot simulator being free-standing: only the
// wheel moves, I_w ω̇ = K_t (V − K_e ω) / R_m (no friction, no current limit), V = M3's duty × 12 V /
// 100, integrated every 100 µs. The BNO055's words carry a dither of ±1 LSB on the lean and the
// rate (1/16° and 1/16 °/s, as a still gyro's noise) and a random X gyro word, so that the
// freshness check sees a live chip.
struct StandRun {
  std::string capture;  // all the host received
  int final_duty = 0;
  double max_abs_omega = 0;  // rad/s, the simulated wheel's
  long watchdog_resets = 0;
  bool duty_zero_after_reset = true;  // M3's duty from the watchdog's reset to the end
};
StandRun run_on_stand(char command, double horizon,
                      const std::function<void(double t, shim::World&)>& at = {}) {
  shim::reset_world();
  shim::erase_flash();
  shim::World& w = shim::world();
  set_battery(kCellV);
  w.bno_regs[0x35] = 0xFF;
  set_imu(0.0, 0.0);
  shim::select_identification_telemetry(false);
  setup();
  w.serial_in += command;
  const motobalance::plant::RobotParameters p = motobalance::plant::kit_rev2();
  const double cpr = motobalance::plant::kit_hardware().sensors.encoder_cpr;
  uint32_t x = 0x9E3779B9u;
  const auto next = [&x] {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return x;
  };
  StandRun r;
  double omega = 0, phi = 0;
  bool reset = false;
  while (w.now_us < static_cast<uint32_t>(horizon * 1e6)) {
    w.now_us += kClockStepUs;
    const double v = w.m3_duty * kRailV / 100.0;
    const double dt = kClockStepUs * 1e-6;
    omega += dt * p.K_t * (v - p.K_e * omega) / (p.R_m * p.I_w_C);
    phi += dt * omega;
    r.max_abs_omega = std::max(r.max_abs_omega, std::abs(omega));
    const int16_t gyro[3] = {static_cast<int16_t>(next() & 0xFFFF),
                             static_cast<int16_t>(static_cast<int>(next() % 3) - 1), 0};
    const int16_t euler[3] = {0, static_cast<int16_t>(static_cast<int>(next() % 3) - 1), 0};
    set_imu_words(gyro, euler);
    w.encoder_count = static_cast<int32_t>(std::floor(phi * cpr / (2 * std::numbers::pi)));
    if (at) at(w.now_us / 1e6, w);
    loop();
    if (restart_after_reset()) reset = true;
    if (reset && w.m3_duty != 0) r.duty_zero_after_reset = false;
    r.capture += w.serial_out;
    w.serial_out.clear();
  }
  r.final_duty = w.m3_duty;
  r.watchdog_resets = w.watchdog_resets;
  return r;
}

// The wheel experiment on the stand: 850 running ticks (four 1 s steps, the 3 s PRBS, the 1.5 s
// brake-down at 100 Hz), each tick's duty the plan's voltage on the 12 V rail (6 V: 50 %, -6 V,
// 3 V: 25 %, 0, then ±4 V: ±33 %, then 0), then the motor off, finished (state 4, reason 0).
TEST(FirmwareSil, WheelExperimentOnItsStand) {
  const StandRun r = run_on_stand('w', 10.0);
  EXPECT_NE(r.capture.find(" battery_lsb_per_v=236 experiment=wheel step_mv=6000 step_ms=1000 prbs_mv=4000 "
                           "prbs_bit_ms=50 prbs_ms=3000 coast_ms=1500\r\n"
                           "t_us,tilt_lsb,rate_lsb,count,duty,battery_raw,state,reason,drops\r\n"),
            std::string::npos);
  const plant::TelemetryCapture c = expect_experiment_capture(r.capture, "wheel");
  EXPECT_EQ(c.scales.plan.step_mv, 6000);
  EXPECT_EQ(c.scales.plan.coast_ms, 1500);
  const States n = states_of(c);
  EXPECT_EQ(n.running, 850);
  EXPECT_EQ(n.tripped, 0);
  EXPECT_GT(n.finished, 50);  // the rest of the 10 s (arming took half a second)
  ASSERT_GE(c.samples.size(), 851u);
  long prbs_up = 0, prbs_down = 0;
  for (size_t k = 0; k < 850; ++k) {
    const int d = c.samples[k].duty;
    if (k >= 400 && k < 700) {
      EXPECT_TRUE(d == 33 || d == -33) << k;
      (d > 0 ? prbs_up : prbs_down) += 1;
    } else {
      const int expected = k < 100 ? 50 : k < 200 ? -50 : k < 300 ? 25 : 0;
      EXPECT_EQ(d, expected) << k;
    }
    EXPECT_EQ(c.samples[k].t_us - c.samples[0].t_us, static_cast<int64_t>(k) * 10000) << k;
  }
  EXPECT_GT(prbs_up, 100);  // both levels, about half each
  EXPECT_GT(prbs_down, 100);
  EXPECT_EQ(c.samples[850].state, 4);
  EXPECT_EQ(c.samples[850].reason, 0);
  EXPECT_GT(c.samples[99].count, c.samples[0].count + 48);  // the wheel turned forward in the 6 V step
  EXPECT_EQ(r.final_duty, 0);
  EXPECT_EQ(r.watchdog_resets, 0);
  std::printf("wheel experiment: %zu samples, %ld running, max |omega| %.1f rad/s, header before tick 0\n",
              c.samples.size(), n.running, r.max_abs_omega);
}

// A release: held at 2° until it arms, then let go with the motor at 0 V; it ends at the first
// tick whose lean word reaches the 10° catch, 160 LSB (state 4, not a trip), and stays off while
// the robot falls on past the 12° lean limit.
TEST(FirmwareSil, ReleaseExperimentEndsAtTheCatchLean) {
  Scenario sc;
  sc.command = 'l';
  sc.horizon = 1.5;
  sc.fall_angle_deg = 45.0;
  const Result r = run(sc);
  ASSERT_TRUE(r.armed);
  const plant::TelemetryCapture c = expect_experiment_capture(r.capture, "release");
  EXPECT_EQ(c.scales.plan.catch_mdeg, 10000);
  EXPECT_EQ(c.scales.plan.max_ms, 2000);
  const States n = states_of(c);
  ASSERT_TRUE(n.first_stop);
  // 10° is 160 LSB of the lean word (docs/firmware.md: the catch in integers).
  for (size_t i = 0; i < *n.first_stop; ++i) {
    EXPECT_EQ(c.samples[i].duty, 0);
    EXPECT_LT(std::abs(c.samples[i].tilt_lsb), 160) << i;
  }
  EXPECT_GE(std::abs(c.samples[*n.first_stop].tilt_lsb), 160);
  EXPECT_EQ(c.samples[*n.first_stop].state, 4);
  EXPECT_EQ(n.running, static_cast<long>(*n.first_stop));
  EXPECT_GT(n.running, 10);
  EXPECT_LT(n.running, 200);  // before the 2 s time limit
  EXPECT_EQ(n.tripped, 0);    // past 12° too: finished, not tripped
  EXPECT_GT(r.max_abs_theta, 12.0 * kDeg);
  EXPECT_EQ(r.max_abs_applied_v, 0.0);
  EXPECT_EQ(r.final_duty, 0);
  std::printf(
      "release experiment: caught at %.2f deg after %ld ticks, the robot fell to %.1f deg motor off\n",
      c.samples[*n.first_stop].theta / kDeg, n.running, r.max_abs_theta / kDeg);
}

// A release that is never let go (held on the stand) ends at its 2 s time limit: 200 ticks.
TEST(FirmwareSil, ReleaseExperimentEndsAtItsTimeLimit) {
  const StandRun r = run_on_stand('l', 3.5);
  const plant::TelemetryCapture c = expect_experiment_capture(r.capture, "release");
  const States n = states_of(c);
  EXPECT_EQ(n.running, 200);
  EXPECT_EQ(n.tripped, 0);
  EXPECT_GT(n.finished, 50);
  EXPECT_EQ(r.max_abs_omega, 0.0);  // the motor never ran
  EXPECT_EQ(r.final_duty, 0);
}

// Balancing with the excitation: 2000 running ticks (20 s), then the motor off (finished). Each
// tick's duty less the state feedback's command, -K y from the line's own words (gains.h's K, ω
// from the count difference), is the ±2 V PRBS within the duty's rounding (±0.06 V), both signs,
// wherever the command is not clamped (after the 0.1 s soft start, the feedback's part below
// 12 V less the PRBS and the rounding). The duty never reaches the rail (a clipped log would be
// refused by the identification).
TEST(FirmwareSil, BalanceExperimentAddsTheStatedExcitation) {
  Scenario sc;
  sc.command = 'b';
  sc.horizon = 21.0;
  sc.fall_angle_deg = 45.0;
  const Result r = run(sc);
  ASSERT_TRUE(r.armed);
  const plant::TelemetryCapture c = expect_experiment_capture(r.capture, "balance");
  EXPECT_EQ(c.scales.plan.excitation_mv, 2000);
  EXPECT_EQ(c.scales.plan.bit_ms, 10);
  EXPECT_EQ(c.scales.plan.length_ms, 20000);
  const States n = states_of(c);
  EXPECT_EQ(n.running, 2000);
  EXPECT_EQ(n.tripped, 0);
  ASSERT_GT(c.samples.size(), 2001u);
  EXPECT_EQ(c.samples[2000].state, 4);
  const motobalance_gains::Controller::Params g = motobalance_gains::params();
  long checked = 0, up = 0, down = 0, max_duty = 0;
  double worst = 0;
  for (size_t k = 10; k < 2000; ++k) {
    const plant::TelemetrySample& a = c.samples[k];
    max_duty = std::max(max_duty, static_cast<long>(std::abs(a.duty)));
    const double omega = (a.count - c.samples[k - 1].count) * 2 * std::numbers::pi / (48.0 * kTs);
    const double u_fb = -(g.K[0] * a.theta + g.K[1] * a.theta_dot + g.K[2] * omega);
    if (std::abs(u_fb) > 12.0 - 2.0 - 0.06) continue;
    const double e = a.u - u_fb;
    worst = std::max(worst, std::abs(std::abs(e) - 2.0));
    (e > 0 ? up : down) += 1;
    ++checked;
  }
  EXPECT_GT(checked, 1900);
  EXPECT_LE(worst, 0.06 + 1e-3);  // half a duty step, and the float command's rounding
  EXPECT_GT(up, 600);
  EXPECT_GT(down, 600);
  EXPECT_LT(max_duty, 100);
  EXPECT_EQ(r.final_duty, 0);
  expect_within_v_max(r);
  std::printf(
      "balance experiment: %ld running ticks, excitation checked on %ld (max ||e| - 2 V| = %.3f V), largest "
      "duty after the soft start %ld %%\n",
      n.running, checked, worst, max_duty);
}

// The safe stops of an experiment: a push past the lean limit in the balance experiment trips
// (reason 1) and stays off.
TEST(FirmwareSil, BalanceExperimentPushedPastTheLeanLimitTrips) {
  Scenario sc;
  sc.command = 'b';
  sc.horizon = 5.0;
  sc.fall_angle_deg = 45.0;
  sc.inject = push_at_3s(150.0);
  const Result r = run(sc);
  ASSERT_TRUE(r.armed);
  const plant::TelemetryCapture c = expect_experiment_capture(r.capture, "balance");
  const States n = states_of(c);
  ASSERT_TRUE(n.first_stop);
  EXPECT_EQ(c.samples[*n.first_stop].state, 3);
  EXPECT_EQ(c.samples[*n.first_stop].reason, 1);
  EXPECT_GT(n.running, 300);
  EXPECT_LT(n.running, 350);
  EXPECT_EQ(n.finished, 0);
  EXPECT_EQ(r.final_duty, 0);
}

// The wheel experiment on a robot that is not on its stand (the free robot simulator, held upright
// until it arms): the first 6 V step's reaction leans the frame away, and the still-frame check
// trips (reason 9) long before the 12° lean limit; the motor stays off as it falls.
TEST(FirmwareSil, WheelExperimentOffItsStandTrips) {
  Scenario sc;
  sc.command = 'w';
  sc.theta0_deg = 0.0;
  sc.horizon = 2.0;
  sc.fall_angle_deg = 45.0;
  const Result r = run(sc);
  ASSERT_TRUE(r.armed);
  const plant::TelemetryCapture c = expect_experiment_capture(r.capture, "wheel");
  const States n = states_of(c);
  ASSERT_TRUE(n.first_stop);
  const plant::TelemetrySample& trip = c.samples[*n.first_stop];
  EXPECT_EQ(trip.state, 3);
  EXPECT_EQ(trip.reason, 9);
  EXPECT_LT(std::abs(trip.theta), 2.0 * kDeg + 1.0 / 16.0 * kDeg);  // within the still lean band
  EXPECT_LT(n.running, 20);
  EXPECT_EQ(r.final_duty, 0);
  std::printf(
      "wheel experiment off its stand: tripped (reason %d) at tick %ld, lean %.2f deg, rate %.1f deg/s\n",
      trip.reason, n.running, trip.theta / kDeg, trip.theta_dot / kDeg);
}

// A host that does not read: the experiment's header cannot go out whole (the 63-byte buffer fills
// and never empties), so the experiment never arms and the motor never runs: no experiment runs
// unlogged.
TEST(FirmwareSil, ExperimentDoesNotStartUnlogged) {
  const StandRun r = run_on_stand('w', 3.0, [](double, shim::World& w) { w.serial_host_reading = false; });
  EXPECT_EQ(r.max_abs_omega, 0.0);
  EXPECT_EQ(r.final_duty, 0);
  EXPECT_EQ(shim::world().max_abs_duty, 0);
  EXPECT_EQ(shim::world().serial_blocked, 0);                // and no write waited
  EXPECT_EQ(r.capture.find("coast_ms"), std::string::npos);  // the scales line did not go out whole
}

// The bus hangs for good 1.5 s into the wheel experiment: the watchdog resets the board (motor
// off), and the restarted sketch is back in normal balancing, waiting to arm: the experiment does
// not resume.
TEST(FirmwareSil, WatchdogStopsTheWheelExperiment) {
  const StandRun r = run_on_stand('w', 2.4, [](double t, shim::World& w) {
    if (t >= 2.0 && t < 2.0 + 1e-4) w.i2c_stall_us = 2000000;
  });
  EXPECT_EQ(r.watchdog_resets, 1);
  EXPECT_TRUE(r.duty_zero_after_reset);
  EXPECT_EQ(r.final_duty, 0);
  // The capture up to the reset is the experiment's; after it, setup()'s readable header and lines
  // (state 0 or 1): the board restarted. The reader takes the experiment's samples up to the reset
  // and skips the readable lines as garbled.
  const size_t restart = r.capture.rfind("t_ms,theta_mdeg");
  ASSERT_NE(restart, std::string::npos);
  ASSERT_GT(restart, r.capture.find("experiment=wheel"));
  const plant::TelemetryCapture c = plant::read_telemetry(r.capture.substr(0, restart), "sil");
  EXPECT_EQ(c.scales.experiment, "wheel");
  EXPECT_EQ(states_of(c).running, static_cast<long>(c.samples.size()));  // cut off while running
  std::vector<Line> after;
  std::string rest = r.capture.substr(restart);
  parse_lines(rest, after);
  ASSERT_FALSE(after.empty());
  for (const Line& l : after) {
    EXPECT_LT(l.state, 2);
    EXPECT_EQ(l.duty, 0);
  }
}

}  // namespace
