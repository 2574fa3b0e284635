// The firmware's board-independent part (firmware/MotoBalance/src/balance_core/): duty conversion,
// telemetry formatting, measurement assembly, the safety supervisor and the loop around an
// embedded controller, against values worked out by hand.
#include "balance_core/balance_core.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "motobalance/embedded/state_feedback.hpp"

namespace motobalance::firmware {
namespace {

TEST(FirmwareDuty, WholePercentNeverAboveTheLimit) {
  // The conversion for any supply voltage (the firmware uses the 12 V rail, below): an 11.1 V
  // supply with a 12 V limit may reach 100 %.
  EXPECT_EQ(max_duty(11.1f, 12.0f), 100);
  // 12.6 V battery (full 3S), 12 V limit: floor(95.238) = 95.
  EXPECT_EQ(max_duty(12.6f, 12.0f), 95);
  EXPECT_EQ(duty_percent(5.0f, 11.1f, 12.0f), 45);  // 45.045 %
  EXPECT_EQ(duty_percent(-5.0f, 11.1f, 12.0f), -45);
  EXPECT_EQ(duty_percent(0.06f, 12.0f, 12.0f), 1);  // 0.5 % rounds away from zero
  EXPECT_EQ(duty_percent(50.0f, 12.6f, 12.0f), 95);
  EXPECT_EQ(duty_percent(-50.0f, 12.6f, 12.0f), -95);
  EXPECT_EQ(duty_percent(5.0f, 11.1f, 1.0f), 9);  // soft start: 1 V → floor(9.009)
  EXPECT_EQ(duty_percent(NAN, 11.1f, 12.0f), 0);
  EXPECT_EQ(duty_percent(5.0f, 0.0f, 12.0f), 0);  // no battery reading
  EXPECT_EQ(duty_percent(5.0f, 11.1f, 0.0f), 0);
  // On the carrier's 12 V rail: 5 V is 41.67 % → 42 %, whose 5.04 V exceeds no 12 V limit.
  EXPECT_EQ(duty_percent(5.0f, kMotorRailV, 12.0f), 42);
  EXPECT_EQ(duty_percent(12.5f, kMotorRailV, 12.0f), 100);
  EXPECT_EQ(duty_percent(5.0f, kMotorRailV, 4.5f), 37);  // soft start at 4.5 V: floor(37.5)
  EXPECT_FLOAT_EQ(SensorConfig().motor_rail_v, 12.0f);
  for (float vb = 9.0f; vb < 13.0f; vb += 0.013f)
    for (float lim = 0.05f; lim <= 12.0f; lim += 0.37f) {
      const int d = duty_percent(100.0f, vb, lim);
      EXPECT_LE(duty_volts(d, vb), lim) << vb << " " << lim;
      if (d < 100) {  // and the largest such duty
        EXPECT_GT(duty_volts(d + 1, vb), lim) << vb << " " << lim;
      }
    }
}

// The identification line: every column as the board had it, integers, no float formatting.
TEST(FirmwareTelemetry, RawIdentificationLine) {
  RawTelemetrySample s{12340000u, 48, -20, -1234, -33, 873, 2, 0, 5};
  char buf[64];
  const int n = format_raw_telemetry(s, buf, sizeof buf);
  EXPECT_STREQ(buf, "12340000,48,-20,-1234,-33,873,2,0,5\n");
  EXPECT_EQ(n, static_cast<int>(std::strlen(buf)));
  // Every column at its longest: 62 bytes, within the USB CDC's 63-byte transmit buffer.
  RawTelemetrySample longest{4294967295u, -32768, -32768, -2147483647 - 1, -100, 1023, 3, 8, 4294967295u};
  EXPECT_EQ(format_raw_telemetry(longest, buf, kRawTelemetryMaxBytes + 1), kRawTelemetryMaxBytes);
  EXPECT_STREQ(buf, "4294967295,-32768,-32768,-2147483648,-100,1023,3,8,4294967295\n");
  EXPECT_EQ(format_raw_telemetry(longest, buf, kRawTelemetryMaxBytes), 0);  // does not fit: empty
  EXPECT_STREQ(buf, "");
  EXPECT_LT(kRawTelemetryMaxBytes, 63);
  // The header has as many columns as a line.
  const std::string header = raw_telemetry_header();
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 8);
}

TEST(FirmwareTelemetry, RawScalesLine) {
  SensorConfig c;
  c.rate_sign = -1;
  c.encoder_cpr = 47.5f;
  char buf[256];
  const int n = format_raw_telemetry_meta(c, 10000, buf, sizeof buf);
  EXPECT_STREQ(
      buf,
      "# motobalance-telemetry raw 1 ts_us=10000 lsb_per_deg=16 tilt_euler=1 tilt_sign=1 rate_gyro=1 "
      "rate_sign=-1 cpr_milli=47500 encoder_sign=1 motor_sign=1 rail_mv=12000 battery_lsb_per_v=236");
  EXPECT_EQ(n, static_cast<int>(std::strlen(buf)));
  EXPECT_EQ(format_raw_telemetry_meta(c, 10000, buf, 40), 0);
  EXPECT_STREQ(buf, "");
}

TEST(FirmwareTelemetry, IntegerCsvLine) {
  TelemetrySample s{123456, -2999, 15, 0, -12000, -100, 3699, 2, 0, 17};
  char buf[128];
  const int n = format_telemetry(s, buf, sizeof buf);
  EXPECT_STREQ(buf, "123456,-2999,15,0,-12000,-100,3699,2,0,17\n");
  EXPECT_EQ(n, static_cast<int>(std::strlen(buf)));
  TelemetrySample big{4000000000u, -2147483647 - 1, 2147483647, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_GT(format_telemetry(big, buf, 80), 0);
  EXPECT_STREQ(buf, "-294967296,-2147483648,2147483647,0,0,0,0,0,0,0\n");
  const int32_t m = -2147483647 - 1;  // every column at its longest: 10 × 11 + 9 commas + newline
  TelemetrySample longest{2147483648u, m, m, m, m, m, m, m, m, m};
  EXPECT_EQ(format_telemetry(longest, buf, 121), 120);
  EXPECT_EQ(format_telemetry(longest, buf, 120), 0);
  EXPECT_EQ(format_telemetry(s, buf, 10), 0);  // does not fit: empty, never overflows
  EXPECT_STREQ(buf, "");
  EXPECT_EQ(round_to_int(2.5f), 3);
  EXPECT_EQ(round_to_int(-2.5f), -3);
  EXPECT_EQ(round_to_int(NAN), 0);
  EXPECT_EQ(round_to_int(1e20f), 2000000000);
}

TEST(FirmwareMeasurement, LsbToModelUnits) {
  SensorConfig c;
  c.lean_euler_index = 2;
  c.lean_sign = -1;
  c.rate_gyro_index = 0;
  c.encoder_cpr = 48;
  MeasurementAssembler a(c, 0.01f);
  const uint8_t burst[12] = {0x20, 0x00, 0, 0, 0, 0, 0, 0, 0, 0, 0x30, 0x00};  // gyro X 32, pitch 48
  const ImuSample s = decode_burst(burst);
  EXPECT_EQ(s.gyro[0], 32);
  EXPECT_EQ(s.euler[2], 48);
  uint8_t again[12];
  encode_burst(s, again);
  EXPECT_EQ(std::memcmp(burst, again, 12), 0);
  float y[3];
  EXPECT_TRUE(a.assemble(s, 100, true, y));
  EXPECT_FLOAT_EQ(y[0], -3.0f * 0.0174532925f);  // -48/16 °
  EXPECT_FLOAT_EQ(y[1], 2.0f * 0.0174532925f);   // 32/16 °/s
  EXPECT_EQ(y[2], 0.0f);                         // first sample
  EXPECT_TRUE(a.assemble(s, 112, true, y));      // 12 counts = a quarter turn in 10 ms
  EXPECT_NEAR(y[2], 0.25 * 2 * M_PI / 0.01, 1e-3);
  // The largest plausible step: 1263 rad/s · 48 / (2π) · 0.01 s = 96.5 counts a period.
  EXPECT_TRUE(a.assemble(s, 112 + 96, true, y));
  EXPECT_NEAR(y[2], 96 * 2 * M_PI / 48 / 0.01, 1e-2);
  const float held = y[2];
  EXPECT_FALSE(a.assemble(s, 208 + 97, true, y));  // 97 counts: a failed read's garbage
  EXPECT_EQ(y[2], held);                           // ω held
  EXPECT_TRUE(a.assemble(s, 208 + 2, true, y));    // back near the last good count: the garbage was one read
  EXPECT_NEAR(y[2], 2 * 2 * M_PI / 48 / 0.01, 1e-3);
  EXPECT_FALSE(a.assemble(s, 210, false, y));  // the board saw the read fail
  EXPECT_NEAR(y[2], 2 * 2 * M_PI / 48 / 0.01, 1e-3);
  EXPECT_FALSE(a.assemble(s, 1000000, true, y));  // the counter jumped (a carrier restart) ...
  EXPECT_TRUE(a.assemble(s, 1000003, true, y));   // ... and stays there: the new baseline
  EXPECT_NEAR(y[2], 3 * 2 * M_PI / 48 / 0.01, 1e-3);
  const uint8_t neg[12] = {0xF0, 0xFF, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};  // -16
  EXPECT_EQ(decode_burst(neg).gyro[0], -16);
}

SupervisorInput upright(uint32_t t, float theta = 0.0f) {
  return SupervisorInput{t, theta, 0.0f, true, true, false, 0xFF, 3.7f, true};
}

TEST(FirmwareSupervisor, ArmsAfterTheHoldAndRampsTheLimit) {
  SafetyConfig c;
  c.ramp_us = 500000;
  Supervisor s(c, 10000, 12.0f);
  SupervisorInput in = upright(0);
  in.calib_stat = 0x0F;  // not calibrated
  EXPECT_FALSE(s.update(in));
  EXPECT_EQ(s.state(), RunState::kWaitImu);
  uint32_t t = 10000;
  EXPECT_FALSE(s.update(upright(t)));
  EXPECT_EQ(s.state(), RunState::kDisarmed);
  // Held upright from t = 20 ms: arms 0.5 s later.
  bool armed = false;
  for (t = 20000; !armed && t < 2000000; t += 10000) armed = s.update(upright(t));
  EXPECT_TRUE(armed);
  const uint32_t t_arm = t - 10000;
  EXPECT_EQ(t_arm, 520000u);
  EXPECT_EQ(s.voltage_limit(t_arm), 0.0f);
  EXPECT_FLOAT_EQ(s.voltage_limit(t_arm + 250000), 6.0f);
  EXPECT_FLOAT_EQ(s.voltage_limit(t_arm + 600000), 12.0f);
  // Beyond 12°: tripped, latched.
  s.update(upright(t, 0.21f));
  EXPECT_EQ(s.state(), RunState::kTripped);
  EXPECT_EQ(s.reason(), TripReason::kLean);
  EXPECT_EQ(s.voltage_limit(t), 0.0f);
  s.update(upright(t + 10000));
  EXPECT_EQ(s.state(), RunState::kTripped);
  s.rearm();
  EXPECT_EQ(s.state(), RunState::kWaitImu);
  EXPECT_EQ(s.reason(), TripReason::kNone);
}

// A running supervisor (armed at t = 1 s).
Supervisor running(const SafetyConfig& c, uint32_t& t) {
  Supervisor s(c, 10000, 12.0f);
  for (t = 0; s.state() != RunState::kRunning; t += 10000) s.update(upright(t));
  return s;
}

TEST(FirmwareSupervisor, TripsOnEachFault) {
  SafetyConfig c;
  uint32_t t;
  {
    Supervisor s = running(c, t);
    s.update(upright(t + 5001));  // 15.001 ms after the arming step: > 1.5 Ts
    EXPECT_EQ(s.reason(), TripReason::kOverrun);
  }
  {
    Supervisor s = running(c, t);
    s.update(upright(t + 5000));  // exactly 1.5 Ts is fine
    EXPECT_EQ(s.state(), RunState::kRunning);
  }
  {
    Supervisor s = running(c, t);
    SupervisorInput in = upright(t);
    in.finite = false;
    s.update(in);
    EXPECT_EQ(s.reason(), TripReason::kEstimate);
  }
  {
    Supervisor s = running(c, t);
    SupervisorInput in = upright(t);
    in.imu_ok = false;
    s.update(in);
    EXPECT_EQ(s.reason(), TripReason::kImu);
  }
  {
    Supervisor s = running(c, t);
    for (uint32_t k = 0; k < 30; ++k) {  // 3.25 V (below the 3.3 V cutoff) for 0.29 s: still running
      SupervisorInput in = upright(t + k * 10000);
      in.battery_v = 3.25f;
      s.update(in);
    }
    EXPECT_EQ(s.state(), RunState::kRunning);
    SupervisorInput in = upright(t + 300000);
    in.battery_v = 3.25f;
    s.update(in);
    EXPECT_EQ(s.reason(), TripReason::kBattery);
  }
  {
    Supervisor s(c, 10000, 12.0f);  // a low battery prevents arming
    for (t = 0; t < 2000000; t += 10000) {
      SupervisorInput in = upright(t);
      in.battery_v = 3.0f;
      s.update(in);
    }
    EXPECT_EQ(s.state(), RunState::kDisarmed);
  }
  {
    // The default cutoff arms on any charge of the kit's one Li-ion cell: 3.3 V (the cutoff) up to
    // 4.2 V (full), and a battery.getRaw() reading of 1023 (4.33 V, the 10-bit ADC's largest).
    for (float v : {3.3f, 3.7f, 4.2f, 1023.0f / 236.0f}) {
      Supervisor s(c, 10000, 12.0f);
      for (t = 0; t < 1000000 && s.state() != RunState::kRunning; t += 10000) {
        SupervisorInput in = upright(t);
        in.battery_v = v;
        s.update(in);
      }
      EXPECT_EQ(s.state(), RunState::kRunning) << v;
    }
    EXPECT_FLOAT_EQ(c.battery_min_v, 3.3f);
  }
  {
    // Carrier reads: two unusable encoder counts in a row are ridden, the third trips.
    Supervisor s = running(c, t);
    t -= 10000;  // the arming step
    for (uint32_t k = 1; k <= 2; ++k) {
      SupervisorInput in = upright(t + k * 10000);
      in.encoder_ok = false;
      s.update(in);
    }
    EXPECT_EQ(s.state(), RunState::kRunning);
    s.update(upright(t + 30000));  // a good one resets the count
    for (uint32_t k = 4; k <= 6; ++k) {
      SupervisorInput in = upright(t + k * 10000);
      in.encoder_ok = false;
      s.update(in);
    }
    EXPECT_EQ(s.reason(), TripReason::kCarrier);
  }
}

TEST(FirmwareSupervisor, TripsOnAFrozenImu) {
  SafetyConfig c;  // imu_stale_us = 0.1 s
  uint32_t t;
  {
    Supervisor s = running(c, t);
    t -= 10000;  // the arming step's sample was fresh; 9 repeats after it (90 ms): running
    for (uint32_t k = 1; k <= 9; ++k) {
      SupervisorInput in = upright(t + k * 10000);
      in.imu_repeated = true;
      s.update(in);
    }
    EXPECT_EQ(s.state(), RunState::kRunning);
    SupervisorInput in = upright(t + 100000);  // the 10th: the sample is 100 ms old
    in.imu_repeated = true;
    s.update(in);
    EXPECT_EQ(s.reason(), TripReason::kImuStale);
  }
  {
    Supervisor s = running(c, t);
    t -= 10000;
    for (uint32_t k = 1; k <= 30; ++k) {  // a fresh sample every 5th step: never 0.1 s stale
      SupervisorInput in = upright(t + k * 10000);
      in.imu_repeated = k % 5 != 0;
      s.update(in);
    }
    EXPECT_EQ(s.state(), RunState::kRunning);
  }
  {
    c.imu_stale_us = 0;  // disabled
    Supervisor s = running(c, t);
    t -= 10000;
    for (uint32_t k = 1; k <= 100; ++k) {
      SupervisorInput in = upright(t + k * 10000);
      in.imu_repeated = true;
      s.update(in);
    }
    EXPECT_EQ(s.state(), RunState::kRunning);
  }
}

typedef embedded::StateFeedback<float, 3> Sf;
void copy_start(const float x0[3], float z0[3]) {
  for (int i = 0; i < 3; ++i) z0[i] = x0[i];
}

LoopInput tick(uint32_t t, int16_t roll_lsb, int32_t count = 0, float vb = 3.7f) {
  LoopInput in{};
  in.now_us = t;
  in.imu.euler[1] = roll_lsb;
  in.imu.gyro[0] = int16_t((t / 10000) % 2);  // unused by the loop: keeps the samples fresh, as noise does
  in.imu_ok = true;
  in.calib_stat = 0xFF;
  in.encoder_count = count;
  in.battery_v = vb;
  in.encoder_ok = true;
  return in;
}

// The loop of the tests below: u = 1000 θ (saturates at once) on the kit's 10 ms tick and 12 V
// limit, the start copied from the measurement; `ramp_us` 0 is no soft start.
BalanceLoop<Sf> saturating_loop(const SensorConfig& sc, uint32_t ramp_us = 0, bool delay_aware = false) {
  const GainsInfo g{0.01f, 10000, 12.0f, 3, delay_aware, &copy_start};
  const Sf::Params p{{-1000.0f, 0.0f, 0.0f}, 12.0f};
  SafetyConfig c;
  c.ramp_us = ramp_us;
  return BalanceLoop<Sf>(g, p, c, sc);
}

TEST(FirmwareBalanceLoop, SoftStartSaturationAndDuty) {
  SensorConfig sc;
  sc.motor_sign = -1;
  BalanceLoop<Sf> loop = saturating_loop(sc, 500000);
  uint32_t t = 0;
  LoopOutput out{};
  for (; !out.armed; t += 10000) out = loop.step(tick(t, 16));  // θ = 1°
  EXPECT_EQ(out.motor_duty, 0);                                 // limit 0 at the arming tick
  // 0.25 s into the ramp the limit is 6 V: 100 · 6 / 12 = 50 % of the 12 V motor rail (whatever the
  // cell's 3.7 V), sign flipped for the motor.
  for (; t <= 510000 + 250000; t += 10000) out = loop.step(tick(t, 16));
  EXPECT_EQ(t - 10000, 760000u);
  EXPECT_EQ(out.motor_duty, -50);
  EXPECT_NEAR(out.u_applied, 6.0f, 1e-5);
  EXPECT_EQ(loop.telemetry().duty, 50);
  EXPECT_EQ(loop.telemetry().u_mv, 6000);
  EXPECT_EQ(loop.telemetry().theta_mdeg, 1000);
  for (; t < 2000000; t += 10000) out = loop.step(tick(t, 16));
  EXPECT_EQ(out.motor_duty, -100);  // 12 V limit on the 12 V rail: full duty
  EXPECT_FLOAT_EQ(out.u_applied, 12.0f);
  out = loop.step(tick(t, 16, 0, 4.2f));
  EXPECT_EQ(out.motor_duty, -100);  // a full cell changes nothing: the duty is of the rail
  EXPECT_FLOAT_EQ(out.u_applied, 12.0f);
  out = loop.step(tick(t + 10000, 16 * 13));  // 13°: tripped
  EXPECT_EQ(out.motor_duty, 0);
  EXPECT_EQ(loop.telemetry().state, 3);
  EXPECT_EQ(loop.telemetry().reason, 1);
}

// The identification telemetry carries the words as read (the configured axes, before the signs),
// the count as the carrier returned it and the duty as M3 got it (motor_sign applied); a failed
// burst keeps the previous burst's words.
TEST(FirmwareBalanceLoop, RawTelemetryIsWhatTheBoardReadAndWrote) {
  SensorConfig sc;
  sc.lean_euler_index = 2;  // pitch
  sc.lean_sign = -1;
  sc.rate_gyro_index = 0;  // X
  sc.motor_sign = -1;
  BalanceLoop<Sf> loop = saturating_loop(sc);
  uint32_t t = 0;
  LoopOutput out{};
  auto in_at = [](uint32_t t, int16_t pitch, int16_t gyro_x, int32_t count) {
    LoopInput in = tick(t, 999, count);
    in.imu.euler[2] = pitch;
    in.imu.gyro[0] = gyro_x;
    in.imu.gyro[1] = int16_t(t / 10000);  // another axis: not the rate word, keeps the samples fresh
    return in;
  };
  for (; !out.armed; t += 10000) out = loop.step(in_at(t, -16, 0, 7));
  EXPECT_EQ(loop.raw_telemetry().state, 2);
  // θ = -(-16)/16 ° = +1°: u = 1000 θ = 17.45 V, saturated at 12 V: duty 100 % (model), -100 for M3.
  out = loop.step(in_at(t, -16, 5, 123456));
  EXPECT_EQ(out.motor_duty, -100);
  const RawTelemetrySample& r = loop.raw_telemetry();
  EXPECT_EQ(r.t_us, t);
  EXPECT_EQ(r.tilt, -16);
  EXPECT_EQ(r.rate, 5);
  EXPECT_EQ(r.count, 123456);
  EXPECT_EQ(r.duty, -100);
  EXPECT_EQ(r.state, 2);
  EXPECT_EQ(loop.telemetry().duty, 100);  // the readable line's duty is before motor_sign
  LoopInput failed = in_at(t + 10000, 500, 500, 123457);
  failed.imu_ok = false;  // the board read nothing: the loop trips (6), the words stay the last burst's
  loop.step(failed);
  EXPECT_EQ(loop.raw_telemetry().tilt, -16);
  EXPECT_EQ(loop.raw_telemetry().rate, 5);
  EXPECT_EQ(loop.raw_telemetry().count, 123457);
  EXPECT_EQ(loop.raw_telemetry().duty, 0);
  EXPECT_EQ(loop.raw_telemetry().state, 3);
  EXPECT_EQ(loop.raw_telemetry().reason, 6);
}

TEST(FirmwareBalanceLoop, DelayAwareCommandGoesOutAtTheNextTick) {
  BalanceLoop<Sf> loop = saturating_loop(SensorConfig(), 0, /*delay_aware=*/true);
  uint32_t t = 0;
  LoopOutput out{};
  for (; !out.armed; t += 10000) out = loop.step(tick(t, 0));
  EXPECT_EQ(out.motor_duty, 0);
  out = loop.step(tick(t, 8));  // θ = 0.5° → u = 8.73 V, held for the next tick
  EXPECT_EQ(out.motor_duty, 0);
  out = loop.step(tick(t + 10000, 0));
  EXPECT_EQ(out.motor_duty, 73);  // round(100 · 8.7266 / 12) = 73 % of the 12 V rail
  out = loop.step(tick(t + 20000, 0));
  EXPECT_EQ(out.motor_duty, 0);
}

// The same 12 bytes every tick (tick() without its toggling word): the loop tells the supervisor,
// which stops the motor when the sample read at the first running step is still read 0.1 s later.
TEST(FirmwareBalanceLoop, FrozenImuSampleTrips) {
  BalanceLoop<Sf> loop = saturating_loop(SensorConfig());
  uint32_t t = 0;
  LoopOutput out{};
  for (; !out.armed; t += 10000) out = loop.step(tick(t, 16));
  LoopInput frozen = tick(t, 16);
  int running_steps = 0;
  for (; loop.telemetry().state == 2 && t < 1000000; t += 10000) {
    frozen.now_us = t;
    out = loop.step(frozen);
    if (loop.telemetry().state == 2) {
      ++running_steps;
      EXPECT_EQ(out.motor_duty, 100);  // u = 17.5 V saturated at 12 V: full duty of the 12 V rail
    }
  }
  // Fresh at the first running step (its toggling word differs from the arming step's), the same for
  // 9 more (90 ms): running; the 11th reads a sample 0.1 s old.
  EXPECT_EQ(running_steps, 10);
  EXPECT_EQ(loop.telemetry().reason, 7);
  EXPECT_EQ(out.motor_duty, 0);
}

// The identification experiments through the loop (docs/firmware.md "Identification experiments").
// A short wheel plan: steps of 5 ticks, a PRBS of 10 ticks with 2-tick bits, 3 ticks of coast.
embedded::ExperimentPlan short_plan() {
  embedded::ExperimentPlan p;
  p.wheel_step_s = 0.05f;
  p.wheel_prbs_bit_s = 0.02f;
  p.wheel_prbs_s = 0.1f;
  p.wheel_coast_s = 0.03f;
  p.release_max_s = 0.2f;
  p.balance_s = 0.1f;
  return p;
}

// Steps the loop from t until it arms (held at roll_lsb); returns the arming step's output.
LoopOutput arm(BalanceLoop<Sf>& loop, uint32_t& t, int16_t roll_lsb = 0) {
  LoopOutput out{};
  for (int i = 0; !out.armed && i < 1000; ++i, t += 10000) out = loop.step(tick(t, roll_lsb));
  return out;
}

TEST(FirmwareExperiment, ScalesLineOfEachExperiment) {
  const SensorConfig c;
  const embedded::ExperimentPlan p;
  char buf[kExperimentMetaMaxBytes];
  const std::string base =
      "# motobalance-telemetry raw 1 ts_us=10000 lsb_per_deg=16 tilt_euler=1 tilt_sign=1 rate_gyro=1 "
      "rate_sign=1 cpr_milli=48000 encoder_sign=1 motor_sign=1 rail_mv=12000 battery_lsb_per_v=236";
  EXPECT_EQ(format_experiment_meta(c, 10000, embedded::ExperimentKind::kNone, p, buf, sizeof buf),
            static_cast<int>(base.size()));
  EXPECT_EQ(buf, base);
  format_experiment_meta(c, 10000, embedded::ExperimentKind::kWheel, p, buf, sizeof buf);
  EXPECT_EQ(buf, base +
                     " experiment=wheel step_mv=6000 step_ms=1000 prbs_mv=4000 prbs_bit_ms=50 prbs_ms=3000 "
                     "coast_ms=1500");
  format_experiment_meta(c, 10000, embedded::ExperimentKind::kRelease, p, buf, sizeof buf);
  EXPECT_EQ(buf, base + " experiment=release catch_mdeg=10000 max_ms=2000");
  const int n = format_experiment_meta(c, 10000, embedded::ExperimentKind::kBalance, p, buf, sizeof buf);
  EXPECT_EQ(buf, base + " experiment=balance excitation_mv=2000 bit_ms=10 length_ms=20000");
  EXPECT_EQ(n, static_cast<int>(std::strlen(buf)));
  EXPECT_EQ(format_experiment_meta(c, 10000, embedded::ExperimentKind::kBalance, p, buf, n), 0);  // no room
  EXPECT_STREQ(buf, "");
  // Every integer at its widest still fits.
  SensorConfig wide;
  wide.lean_euler_index = wide.rate_gyro_index = -2000000000;
  wide.lean_sign = wide.rate_sign = wide.encoder_sign = wide.motor_sign = -2000000000;
  wide.encoder_cpr = wide.motor_rail_v = -1e30f;
  embedded::ExperimentPlan big;
  big.wheel_step_v = big.wheel_step_s = big.wheel_prbs_v = big.wheel_prbs_bit_s = big.wheel_prbs_s =
      big.wheel_coast_s = -1e30f;
  const int w =
      format_experiment_meta(wide, 2147483648u, embedded::ExperimentKind::kWheel, big, buf, sizeof buf);
  EXPECT_GT(w, 0);
  EXPECT_LT(w, kExperimentMetaMaxBytes);
}

// The wheel's schedule at its own tick (no one-tick shift for a delay-aware controller, no soft
// start): 6 V is 50 % of the 12 V rail, -6 V, 3 V 25 %, 0, the PRBS ±4 V 33 %, 0; then finished.
TEST(FirmwareExperiment, WheelVoltagesAtTheirTickThenFinished) {
  for (bool delay_aware : {false, true}) {
    SensorConfig sc;
    sc.motor_sign = -1;
    BalanceLoop<Sf> loop = saturating_loop(sc, 100000, delay_aware);
    loop.select_experiment(embedded::ExperimentKind::kWheel, short_plan());
    uint32_t t = 0;
    LoopOutput out = arm(loop, t);
    ASSERT_TRUE(out.armed);
    EXPECT_TRUE(loop.experiment_started());
    std::vector<int> duties{-out.motor_duty};
    for (int k = 1; k < 40; ++k, t += 10000) duties.push_back(-loop.step(tick(t, 0)).motor_duty);
    for (int k = 0; k < 33; ++k) {
      const int d = duties[static_cast<std::size_t>(k)];
      if (k >= 20 && k < 30) {
        EXPECT_TRUE(d == 33 || d == -33) << k;
        if (k % 2 == 1) {
          EXPECT_EQ(d, duties[static_cast<std::size_t>(k - 1)]) << k;  // 2-tick bits
        }
      } else {
        const int expected = k < 5 ? 50 : k < 10 ? -50 : k < 15 ? 25 : 0;
        EXPECT_EQ(d, expected) << k;
      }
    }
    for (int k = 33; k < 40; ++k) EXPECT_EQ(duties[static_cast<std::size_t>(k)], 0) << k;
    EXPECT_EQ(loop.supervisor().state(), RunState::kFinished);
    EXPECT_EQ(loop.raw_telemetry().state, 4);
    EXPECT_EQ(loop.raw_telemetry().reason, 0);
    // Re-armed: the same experiment from its tick 0 again.
    loop.rearm();
    EXPECT_FALSE(loop.experiment_started());
    out = arm(loop, t);
    EXPECT_EQ(-out.motor_duty, 50);
  }
}

// The wheel's voltage goes through the V_max clamp: a 20 V step is 100 % at V_max 12 V, and 50 %
// at V_max 6 V.
TEST(FirmwareExperiment, WheelStepsClampedToVmax) {
  embedded::ExperimentPlan p = short_plan();
  p.wheel_step_v = 20.0f;
  for (float v_max : {12.0f, 6.0f}) {
    const GainsInfo g{0.01f, 10000, v_max, 3, false, &copy_start};
    BalanceLoop<Sf> loop(g, Sf::Params{{0.0f, 0.0f, 0.0f}, v_max}, SafetyConfig(), SensorConfig());
    loop.select_experiment(embedded::ExperimentKind::kWheel, p);
    uint32_t t = 0;
    const LoopOutput out = arm(loop, t);
    EXPECT_EQ(out.motor_duty, v_max > 10.0f ? 100 : 50);
    EXPECT_LE(out.u_applied, v_max);
    EXPECT_EQ(loop.step(tick(t, 0)).motor_duty, v_max > 10.0f ? 100 : 50);
  }
}

// The wheel's frame must stay still: 159 LSB (9.94 °/s) is within the 10 °/s, 161 LSB trips (9); so
// does a lean 33 LSB (2.06°) from the arming lean, while 31 LSB (1.94°) does not.
TEST(FirmwareExperiment, WheelTripsWhenTheFrameMoves) {
  for (int which = 0; which < 2; ++which) {
    BalanceLoop<Sf> loop = saturating_loop(SensorConfig());
    loop.select_experiment(embedded::ExperimentKind::kWheel, short_plan());
    uint32_t t = 0;
    ASSERT_TRUE(arm(loop, t, 16).armed);  // armed at 1°
    LoopInput within = tick(t, which == 0 ? 16 : 16 + 31);
    within.imu.gyro[1] = which == 0 ? 159 : 0;
    EXPECT_NE(loop.step(within).motor_duty, 0);
    EXPECT_EQ(loop.supervisor().state(), RunState::kRunning);
    LoopInput beyond = tick(t + 10000, which == 0 ? 16 : 16 + 33);
    beyond.imu.gyro[1] = which == 0 ? 161 : 0;
    EXPECT_EQ(loop.step(beyond).motor_duty, 0);
    EXPECT_EQ(loop.raw_telemetry().state, 3);
    EXPECT_EQ(loop.raw_telemetry().reason, 9);
  }
  // Balancing (normal or the balance experiment) has no such check: the frame moves as it balances.
  BalanceLoop<Sf> loop = saturating_loop(SensorConfig());
  uint32_t t = 0;
  arm(loop, t);
  LoopInput fast = tick(t, 0);
  fast.imu.gyro[1] = 1600;  // 100 °/s
  loop.step(fast);
  EXPECT_EQ(loop.supervisor().state(), RunState::kRunning);
}

// A release: the motor at 0 V until the measured lean reaches the catch (10°, 160 LSB), then
// finished; past the 12° lean limit it stays finished, not tripped. Held, it ends at its time limit.
TEST(FirmwareExperiment, ReleaseEndsAtTheCatchOrItsTimeLimit) {
  BalanceLoop<Sf> loop = saturating_loop(SensorConfig());
  loop.select_experiment(embedded::ExperimentKind::kRelease, short_plan());
  uint32_t t = 0;
  ASSERT_TRUE(arm(loop, t).armed);
  EXPECT_EQ(loop.step(tick(t, 159)).motor_duty, 0);  // 9.94°: running, motor off
  t += 10000;
  EXPECT_EQ(loop.supervisor().state(), RunState::kRunning);
  loop.step(tick(t, -160));  // -10°: 160 LSB, the catch
  t += 10000;
  EXPECT_EQ(loop.raw_telemetry().state, 4);
  EXPECT_EQ(loop.raw_telemetry().reason, 0);
  loop.step(tick(t, 16 * 13));
  EXPECT_EQ(loop.supervisor().state(), RunState::kFinished);
  // Held still: the 0.2 s limit (20 ticks), tick 0 included.
  loop.rearm();
  ASSERT_TRUE(arm(loop, t).armed);
  int running = 1;
  for (; loop.supervisor().state() == RunState::kRunning && running < 100; t += 10000) {
    EXPECT_EQ(loop.step(tick(t, 0)).motor_duty, 0);
    if (loop.supervisor().state() == RunState::kRunning) ++running;
  }
  EXPECT_EQ(running, 20);
  EXPECT_EQ(loop.supervisor().state(), RunState::kFinished);
}

// The balance experiment: the controller's command plus the PRBS (±2 V: duty ±17 % with the
// controller at 0), through the delay-aware shift, for 10 ticks; then finished: the commands of
// ticks 0..8 go out at ticks 1..9, tick 9's never (the motor is off at tick 10). Withheld arming
// keeps it from starting at all.
TEST(FirmwareExperiment, BalanceAddsTheExcitationThenFinishes) {
  const GainsInfo g{0.01f, 10000, 12.0f, 3, true, &copy_start};
  SafetyConfig no_ramp;
  no_ramp.ramp_us = 0;
  BalanceLoop<Sf> loop(g, Sf::Params{{0.0f, 0.0f, 0.0f}, 12.0f}, no_ramp, SensorConfig());
  loop.select_experiment(embedded::ExperimentKind::kBalance, short_plan());
  loop.allow_arming(false);
  uint32_t t = 0;
  EXPECT_FALSE(arm(loop, t).armed);
  EXPECT_EQ(loop.supervisor().state(), RunState::kDisarmed);
  loop.allow_arming(true);
  LoopOutput out = arm(loop, t);
  ASSERT_TRUE(out.armed);
  EXPECT_EQ(out.motor_duty, 0);  // the delay-aware shift: tick 0's command goes out at tick 1
  std::vector<int> duties;
  for (int k = 1; k < 14; ++k, t += 10000) duties.push_back(loop.step(tick(t, 0)).motor_duty);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(std::abs(duties[static_cast<std::size_t>(k)]), 17) << k;  // 2.04 V
  for (int k = 9; k < 13; ++k) EXPECT_EQ(duties[static_cast<std::size_t>(k)], 0) << k;
  EXPECT_EQ(loop.supervisor().state(), RunState::kFinished);
}

}  // namespace
}  // namespace motobalance::firmware

namespace motobalance::firmware {
namespace {

TEST(FirmwareWatchdog, PeriodOfAFewTicks) {
  EXPECT_EQ(watchdog_period_us(0), 7812u);  // 8 cycles of 1.024 kHz
  EXPECT_EQ(watchdog_period_us(2), 31250u);
  EXPECT_EQ(watchdog_period_us(11), 16000000u);
  EXPECT_EQ(watchdog_code_for(30000), 2);  // 3 ticks of 10 ms: 31.25 ms
  EXPECT_EQ(watchdog_code_for(31250), 2);
  EXPECT_EQ(watchdog_code_for(31251), 3);
  EXPECT_EQ(watchdog_code_for(100000000), 11);
}

TEST(FirmwareCalibration, RecordRoundTripAndRejectsOthers) {
  uint8_t offsets[bno055::kOffsetBytes], rec[kCalibrationRecordBytes], back[bno055::kOffsetBytes] = {};
  for (int i = 0; i < bno055::kOffsetBytes; ++i) offsets[i] = static_cast<uint8_t>(3 * i + 1);
  pack_calibration(offsets, rec);
  ASSERT_TRUE(unpack_calibration(rec, back));
  EXPECT_EQ(std::memcmp(offsets, back, sizeof offsets), 0);
  // Fletcher-16 of the 26 bytes, worked out independently.
  uint32_t s1 = 0, s2 = 0;
  for (int i = 0; i < 26; ++i) {
    s1 = (s1 + rec[i]) % 255;
    s2 = (s2 + s1) % 255;
  }
  EXPECT_EQ(rec[26], s1);
  EXPECT_EQ(rec[27], s2);
  uint8_t erased[kCalibrationRecordBytes];
  std::memset(erased, 0xFF, sizeof erased);
  EXPECT_FALSE(unpack_calibration(erased, back));
  rec[10] ^= 1;  // one flipped bit
  EXPECT_FALSE(unpack_calibration(rec, back));
  EXPECT_TRUE(imu_fully_calibrated(0x3C));
  EXPECT_FALSE(imu_fully_calibrated(0x38));  // accel 2
  EXPECT_FALSE(imu_fully_calibrated(0xEF));  // gyro 2
}

}  // namespace
}  // namespace motobalance::firmware
