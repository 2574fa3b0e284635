// plant::read_telemetry on hand-made captures: every count and SI value below is worked out by
// hand from the lines (docs/firmware.md "Identification telemetry").
#include "motobalance/plant/telemetry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "motobalance/core/error.hpp"

namespace {

using motobalance::ParseError;
using motobalance::plant::read_telemetry;
using motobalance::plant::TelemetryCapture;

constexpr double kPi = std::numbers::pi;
const std::string kScales =
    "# motobalance-telemetry raw 1 ts_us=10000 lsb_per_deg=16 tilt_euler=1 tilt_sign=-1 rate_gyro=1 "
    "rate_sign=1 "
    "cpr_milli=48000 encoder_sign=1 motor_sign=-1 rail_mv=12000 battery_lsb_per_v=236\r\n";
const std::string kColumns = "t_us,tilt_lsb,rate_lsb,count,duty,battery_raw,state,reason,drops\r\n";

// Line 1 is noise before the header; 4.. the samples, with a garbled line (6), a gap of one tick
// hiding it (before 7), a gap of three ticks of which the board dropped two (before 8), a line with
// a tenth column (9) inside a one-tick gap (before 10), and a last line cut short (12).
const std::string kCapture = "garbage from before the board started\r\n" + kScales + kColumns +
                             "1000000,48,-32,0,0,-1,1,0,0\r\n"     // 4
                             "1010000,16,16,12,-50,873,2,0,0\r\n"  // 5
                             "1020000,16,1x,12,-50,873,2,0,0\r\n"  // 6: garbled
                             "1030000,0,0,24,10,873,2,0,0\r\n"     // 7
                             "1070000,0,0,24,10,873,2,0,2\r\n"     // 8
                             "1080000,0,0,24,10,873,2,0,2,9\r\n"   // 9: garbled
                             "1090000,0,0,-48,0,873,3,1,2\r\n"     // 10
                             "1100000,0,0,-48,0,873,3,1,2\r\n"     // 11
                             "1110000,0,0";                        // 12: partial

TEST(Telemetry, CountsGapsDropsAndGarbledLines) {
  const TelemetryCapture c = read_telemetry(kCapture, "cap.txt");
  EXPECT_EQ(c.name, "cap.txt");
  EXPECT_EQ(c.before_header, 1u);
  ASSERT_EQ(c.samples.size(), 6u);
  const std::size_t lines[] = {4, 5, 7, 8, 10, 11};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(c.samples[i].line, lines[i]);
  EXPECT_EQ(c.garbled, (std::vector<std::size_t>{6, 9, 12}));
  EXPECT_EQ(c.garbled_between, 2u);  // 12 is after the last sample
  ASSERT_EQ(c.gaps.size(), 3u);
  EXPECT_EQ(c.gaps[0].line, 7u);
  EXPECT_EQ(c.gaps[0].missing, 1);  // 20 ms: one tick
  EXPECT_EQ(c.gaps[0].dropped, 0);
  EXPECT_DOUBLE_EQ(c.gaps[0].t, 1.03);
  EXPECT_EQ(c.gaps[1].line, 8u);
  EXPECT_EQ(c.gaps[1].missing, 3);  // 40 ms: three ticks
  EXPECT_EQ(c.gaps[1].dropped, 2);
  EXPECT_EQ(c.gaps[2].line, 10u);
  EXPECT_EQ(c.gaps[2].missing, 1);
  EXPECT_EQ(c.missing_lines, 5);
  EXPECT_EQ(c.dropped_lines, 2);
  EXPECT_EQ(c.unexplained_missing, 1);  // 5 missing - 2 dropped - 2 garbled
  EXPECT_NEAR(c.duration, 0.1, 1e-12);
  EXPECT_EQ(c.scales.ts_us, 10000);
  EXPECT_EQ(c.scales.encoder_cpr, 48.0);
  EXPECT_EQ(c.scales.rail_v, 12.0);
}

TEST(Telemetry, ConvertsToSiUnits) {
  const TelemetryCapture c = read_telemetry(kCapture, "cap.txt");
  const auto& a = c.samples[0];
  EXPECT_EQ(a.t_us, 1000000);
  EXPECT_DOUBLE_EQ(a.t, 1.0);
  EXPECT_DOUBLE_EQ(a.theta, -3.0 * kPi / 180.0);  // tilt_sign -1: -48 / 16 °
  EXPECT_DOUBLE_EQ(a.theta_dot, -2.0 * kPi / 180.0);
  EXPECT_EQ(a.phi, 0.0);
  EXPECT_TRUE(std::isnan(a.battery_v));  // -1: no reading yet
  EXPECT_EQ(a.state, 1);
  const auto& b = c.samples[1];
  EXPECT_DOUBLE_EQ(b.theta, -kPi / 180.0);
  EXPECT_DOUBLE_EQ(b.theta_dot, kPi / 180.0);
  EXPECT_DOUBLE_EQ(b.phi, kPi / 2.0);  // 12 of 48 counts
  EXPECT_DOUBLE_EQ(b.u, 6.0);          // motor_sign -1: -(-50) % of 12 V
  EXPECT_DOUBLE_EQ(b.battery_v, 873.0 / 236.0);
  EXPECT_EQ(b.duty, -50);
  EXPECT_EQ(b.count, 12);
  const auto& e = c.samples[4];
  EXPECT_DOUBLE_EQ(e.phi, -2.0 * kPi);
  EXPECT_EQ(e.state, 3);
  EXPECT_EQ(e.reason, 1);
  EXPECT_EQ(e.drops, 2u);
}

TEST(Telemetry, TimeWrapsModulo2To32) {
  const std::string text = kScales + kColumns + "4294960000,0,0,0,0,873,2,0,0\n2704,0,0,0,0,873,2,0,0\n";
  const TelemetryCapture c = read_telemetry(text, "wrap.txt");
  ASSERT_EQ(c.samples.size(), 2u);
  EXPECT_EQ(c.samples[1].t_us, 4294970000);  // 2^32 + 2704
  EXPECT_TRUE(c.gaps.empty());
  EXPECT_NEAR(c.duration, 0.01, 1e-9);
}

// The message names the capture, the line and the reason.
void expect_error(const std::string& text, const std::string& part) {
  try {
    read_telemetry(text, "bad.txt");
    ADD_FAILURE() << "no error, expected: " << part;
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Telemetry, RejectsWhatIsNotAWholeCapture) {
  const std::string head = kScales + kColumns;
  expect_error("1000,0,0,0,0,873,2,0,0\n", "bad.txt: no header line");
  expect_error(head, "bad.txt: no sample after the header");
  expect_error(kScales, "bad.txt: line 1: the scales line is not followed by the column line");
  expect_error(kScales + "t_ms,theta\n1,2\n", "bad.txt: line 2: expected the column line");
  expect_error(head + "20000,0,0,0,0,873,2,0,0\n10000,0,0,0,0,873,2,0,0\n",
               "bad.txt: line 4: t_us 10000 does not come after 20000 (line 3): time must increase");
  expect_error(head + "20000,0,0,0,0,873,2,0,0\n20000,0,0,0,0,873,2,0,0\n", "bad.txt: line 4: t_us 20000");
  expect_error(head + "20000,0,0,0,0,873,2,0,3\n30000,0,0,0,0,873,2,0,1\n",
               "bad.txt: line 4: drops 1 is below 3 (line 3)");
  expect_error(head + "20000,0,0,0,0,873,2,0,0\n" + head + "30000,0,0,0,0,873,2,0,0\n",
               "bad.txt: line 4: a second header (the first at line 1): the board restarted");
  std::string no_cpr = kScales;
  no_cpr.replace(no_cpr.find("cpr_milli=48000 "), 16, "");
  expect_error(no_cpr + kColumns + "0,0,0,0,0,0,0,0,0\n",
               "bad.txt: line 1: the scales line has no cpr_milli");
  std::string zero_sign = kScales;
  zero_sign.replace(zero_sign.find("tilt_sign=-1"), 12, "tilt_sign=0");
  expect_error(zero_sign + kColumns, "bad.txt: line 1: tilt_sign=0: a sign must be 1 or -1");
  std::string not_int = kScales;
  not_int.replace(not_int.find("ts_us=10000"), 11, "ts_us=0.01");
  expect_error(not_int + kColumns, "bad.txt: line 1: 'ts_us=0.01' in the scales line is not key=integer");
}

// A value the firmware cannot write is a garbled line, not a sample.
TEST(Telemetry, OutOfRangeColumnsAreGarbled) {
  const std::string text = kScales + kColumns +
                           "10000,0,0,0,0,873,2,0,0\n"
                           "20000,32768,0,0,0,873,2,0,0\n"   // tilt beyond int16
                           "30000,0,0,0,101,873,2,0,0\n"     // duty beyond 100 %
                           "40000,0,0,0,0,1024,2,0,0\n"      // battery beyond 10 bits
                           "50000,0,0,0,0,873,5,0,0\n"       // no such state (4: finished)
                           "60000,0,0,0,0,873,2,10,0\n"      // no such reason (9: frame moved)
                           "4294967296,0,0,0,0,873,2,0,0\n"  // beyond uint32
                           "\n"                              // empty
                           "70000,0,0,0,0,873,2,0,0\n";
  const TelemetryCapture c = read_telemetry(text, "range.txt");
  EXPECT_EQ(c.samples.size(), 2u);
  EXPECT_EQ(c.garbled.size(), 7u);
  EXPECT_EQ(c.garbled_between, 7u);
  EXPECT_EQ(c.missing_lines, 5);  // 60 ms between the two samples
  EXPECT_EQ(c.unexplained_missing, 0);
}

// The experiments' codes: 4 finished (the motor off as planned), reason 9 the frame moved.
TEST(Telemetry, AcceptsTheExperimentsStateAndReason) {
  const std::string text = kScales + kColumns +
                           "10000,0,0,0,0,873,4,0,0\n"
                           "20000,0,0,0,0,873,3,9,0\n";
  const TelemetryCapture c = read_telemetry(text, "codes.txt");
  ASSERT_EQ(c.samples.size(), 2u);
  EXPECT_TRUE(c.garbled.empty());
  EXPECT_EQ(c.samples[0].state, 4);
  EXPECT_EQ(c.samples[1].state, 3);
  EXPECT_EQ(c.samples[1].reason, 9);
}

// The scales line of the firmware's wheel experiment with its plan (docs/firmware.md
// "Identification experiments"), without its line end.
std::string experiment_scales(const std::string& keys) {
  return kScales.substr(0, kScales.size() - 2) + " " + keys + "\r\n";
}
const std::string kWheelKeys =
    "experiment=wheel step_mv=6000 step_ms=1000 prbs_mv=4000 prbs_bit_ms=50 prbs_ms=3000 coast_ms=1500";

TEST(Telemetry, PlainCaptureHasNoExperiment) {
  const TelemetryCapture c = read_telemetry(kCapture, "cap.txt");
  EXPECT_EQ(c.scales.experiment, "none");
  EXPECT_EQ(c.scales.plan.step_mv, 0);
  EXPECT_EQ(c.scales.plan.catch_mdeg, 0);
  const TelemetryCapture n = read_telemetry(
      experiment_scales("experiment=none") + kColumns + "10000,0,0,0,0,873,2,0,0\n", "none.txt");
  EXPECT_EQ(n.scales.experiment, "none");
}

TEST(Telemetry, ReadsEachExperimentsPlan) {
  const std::string line = "10000,0,0,0,50,873,2,0,0\n";
  const TelemetryCapture w = read_telemetry(experiment_scales(kWheelKeys) + kColumns + line, "wheel.txt");
  EXPECT_EQ(w.scales.experiment, "wheel");
  EXPECT_EQ(w.scales.plan.step_mv, 6000);
  EXPECT_EQ(w.scales.plan.step_ms, 1000);
  EXPECT_EQ(w.scales.plan.prbs_mv, 4000);
  EXPECT_EQ(w.scales.plan.prbs_bit_ms, 50);
  EXPECT_EQ(w.scales.plan.prbs_ms, 3000);
  EXPECT_EQ(w.scales.plan.coast_ms, 1500);
  EXPECT_EQ(w.scales.plan.catch_mdeg, 0);  // not the wheel's
  EXPECT_EQ(w.scales.ts_us, 10000);        // the plain keys as before
  EXPECT_EQ(w.scales.motor_sign, -1);
  // Another experiment's key in the line is an unknown key: ignored, as any other.
  const TelemetryCapture r = read_telemetry(
      experiment_scales("experiment=release catch_mdeg=10000 max_ms=2000 step_mv=1") + kColumns + line,
      "r.txt");
  EXPECT_EQ(r.scales.experiment, "release");
  EXPECT_EQ(r.scales.plan.catch_mdeg, 10000);
  EXPECT_EQ(r.scales.plan.max_ms, 2000);
  EXPECT_EQ(r.scales.plan.step_mv, 0);
  const TelemetryCapture b = read_telemetry(
      experiment_scales("experiment=balance excitation_mv=500 bit_ms=20 length_ms=10000") + kColumns + line,
      "b.txt");
  EXPECT_EQ(b.scales.experiment, "balance");
  EXPECT_EQ(b.scales.plan.excitation_mv, 500);
  EXPECT_EQ(b.scales.plan.bit_ms, 20);
  EXPECT_EQ(b.scales.plan.length_ms, 10000);
}

// The board's start header, the lines of waiting (one garbled), then the experiment's header: the
// capture is the experiment's, from its tick 0; everything before its header is skipped and counted.
TEST(Telemetry, ExperimentHeaderStartsTheCaptureAgain) {
  const std::string text = "noise\n" + kScales + kColumns +
                           "5000000,0,0,0,0,873,1,0,0\n"  // 4
                           "5010000,0,0,0\n"              // 5: garbled
                           "5040000,0,0,0,0,873,1,0,0\n"  // 6: after a gap
                           + experiment_scales(kWheelKeys) + kColumns +
                           "7000000,0,0,0,50,873,2,0,3\n"  // 9: tick 0
                           "7010000,0,0,2,50,873,2,0,3\n"  // 10
                           "7020000,0,0,4,0,873,4,0,3\n";  // 11: finished
  const TelemetryCapture c = read_telemetry(text, "exp.txt");
  EXPECT_EQ(c.scales.experiment, "wheel");
  EXPECT_EQ(c.before_header, 6u);
  ASSERT_EQ(c.samples.size(), 3u);
  EXPECT_EQ(c.samples[0].line, 9u);
  EXPECT_EQ(c.samples[0].t_us, 7000000);
  EXPECT_DOUBLE_EQ(c.samples[0].u, -6.0);  // motor_sign -1: -(50 % of 12 V)
  EXPECT_TRUE(c.garbled.empty());
  EXPECT_TRUE(c.gaps.empty());
  EXPECT_EQ(c.dropped_lines, 0);  // drops 3 throughout: from before the experiment
  EXPECT_NEAR(c.duration, 0.02, 1e-12);
}

TEST(Telemetry, RejectsABadExperimentHeader) {
  const std::string line = "10000,0,0,0,0,873,2,0,0\n";
  expect_error(
      experiment_scales("experiment=coast") + kColumns + line,
      "bad.txt: line 1: experiment=coast is not an experiment: it must be wheel, release, balance or none");
  expect_error(experiment_scales("experiment=release max_ms=2000") + kColumns + line,
               "bad.txt: line 1: the scales line has no catch_mdeg");
  expect_error(experiment_scales("experiment=release catch_mdeg=0 max_ms=2000") + kColumns + line,
               "bad.txt: line 1: catch_mdeg=0 is out of range: it must be in [1, 90000]");
  expect_error(
      experiment_scales("experiment=balance excitation_mv=-5 bit_ms=20 length_ms=10000") + kColumns + line,
      "excitation_mv=-5 is out of range");
  expect_error(experiment_scales("experiment=wheel experiment=wheel") + kColumns + line,
               "bad.txt: line 1: the scales line has experiment= twice");
  const std::string wheel = experiment_scales(kWheelKeys) + kColumns;
  // A second experiment, or the plain header after an experiment: the capture must be split.
  expect_error(
      wheel + line + wheel + "20000,0,0,0,0,873,2,0,0\n",
      "bad.txt: line 4: a second header (the first at line 1): the board restarted or left the experiment");
  expect_error(wheel + line + kScales + kColumns + "20000,0,0,0,0,873,2,0,0\n",
               "bad.txt: line 4: a second header (the first at line 1)");
}

}  // namespace
