// Robot files: the shipped files parse, and every kind of bad file gets an error naming the key.
#include "motobalance/plant/robot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "support/robot_file.hpp"

namespace motobalance::plant {
namespace {

const std::string kRoot = MOTOBALANCE_SOURCE_DIR;

std::string message_of(const std::string& text) { return testing::robot_file_error(text, "test.toml"); }

const std::string& kGood = testing::kKitRobotTable;

TEST(RobotFile, ShippedKitFileEqualsBuiltIn) {
  const RobotSource s = load_robot_file(kRoot + "/robots/arduino-kit-rev2.toml");
  ASSERT_TRUE(s.robot);
  const RobotParameters k = kit_rev2();
  for (const auto& info : parameter_table()) EXPECT_EQ((*s.robot).*info.member, k.*info.member) << info.key;
  EXPECT_EQ(s.robot->name, k.name);
}

TEST(RobotFile, AppendixGeometryInertiasFollowFromTheGeometry) {
  const RobotSource s = load_robot_file(kRoot + "/robots/appendix-geometry.toml");
  ASSERT_TRUE(s.robot);
  const double R = 0.05, r = 0.02, l = 0.13;
  EXPECT_DOUBLE_EQ(s.robot->I_w_C, 0.5 * s.robot->m_w * R * R);
  EXPECT_NEAR(s.robot->I_r_B, s.robot->m_r * (3 * r * r + l * l) / 12.0, 1e-18);
  EXPECT_DOUBLE_EQ(s.robot->l_AB, l / 2);
  EXPECT_DOUBLE_EQ(s.robot->g, 9.80665);
}

TEST(RobotFile, PrintedModelFileHasTheAppendixMatrices) {
  const RobotSource s = load_robot_file(kRoot + "/robots/thesis-printed.toml");
  ASSERT_TRUE(s.matrices);
  EXPECT_EQ(s.matrices->A(1, 0), 96.524);
  EXPECT_EQ(s.matrices->B(2, 0), 34.7743);
  EXPECT_EQ(s.matrices->F(1, 0), 349.0);
  EXPECT_EQ(linear_matrices(s).A, s.matrices->A);
}

TEST(RobotFile, IntegersAreNumbers) { EXPECT_EQ(parse_robot_file(kGood, "x").robot->V_max, 12.0); }

TEST(RobotFile, MissingKeyIsNamed) {
  std::string t = kGood;
  t.erase(t.find("K_t"), std::string("K_t = 0.019\n").size());
  const std::string m = message_of(t);
  EXPECT_NE(m.find("test.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("K_t"), std::string::npos) << m;
}

TEST(RobotFile, NegativeNanAndUnknownKeysAreErrors) {
  std::string neg = kGood;
  neg.replace(neg.find("0.2948"), 6, "-0.29");
  EXPECT_NE(message_of(neg).find("m_r"), std::string::npos);
  std::string nan = kGood;
  nan.replace(nan.find("6.48"), 4, "nan");
  EXPECT_NE(message_of(nan).find("R_m"), std::string::npos);
  std::string zero = kGood;
  zero.replace(zero.find("9.81"), 4, "0.0");
  EXPECT_NE(message_of(zero).find("positive"), std::string::npos);
  EXPECT_NE(message_of(std::string(kGood) + "mass = 3\n").find("unknown key 'mass'"), std::string::npos);
  EXPECT_NE(message_of(std::string(kGood) + "[extra]\nx = 1\n").find("extra"), std::string::npos);
  std::string str = kGood;
  str.replace(str.find("0.065"), 5, "\"a\"");
  EXPECT_NE(message_of(str).find("l_AB must be a number"), std::string::npos);
}

TEST(RobotFile, SyntaxErrorsAndShapeErrors) {
  EXPECT_NE(message_of("[robot\nm_r = 1").find("syntax"), std::string::npos);
  EXPECT_NE(message_of("").find("exactly one"), std::string::npos);
  EXPECT_NE(message_of("[model]\nA = [[0, 1], [2]]\nB = [[0],[1]]\nC = [[1, 0]]\nD = [[0]]\n")
                .find("test.toml: [model] A[2] has 1 entries, [model] A[1] has 2"),
            std::string::npos);
  EXPECT_NE(
      message_of("[model]\nA = [[0, 1], [2, 3]]\nB = [[0],[1],[2]]\nC = [[1, 0]]\nD = [[0]]\n").find("B"),
      std::string::npos);
  EXPECT_NE(message_of("[model]\nA = [[0, 1], [2, 3]]\nB = [[0],[1]]\nC = [[1, 0]]\n").find("D"),
            std::string::npos);
  EXPECT_THROW(load_robot_file("/nonexistent/robot.toml"), ParseError);
}

// The hardware tables: optional, partial (the kit's defaults fill the rest), strict.
TEST(RobotFile, HardwareTablesDefaultToTheKit) {
  const RobotSource s = parse_robot_file(kGood, "x");
  EXPECT_EQ(s.hardware.sensors.encoder_cpr, kit_hardware().sensors.encoder_cpr);
  EXPECT_EQ(s.hardware.timing.computation_delay, 0.0007);
  EXPECT_EQ(s.hardware.timing.computation_jitter, 0.0004);
  EXPECT_EQ(s.hardware.sensors.tilt_resolution_deg, 0.0625);
  EXPECT_EQ(s.hardware.actuator.duty_steps, 100);
  // The shipped files keep the kit's power chain: one 3.6 V cell, the carrier's 12 V rail.
  for (const char* file : {"arduino-kit-rev2", "appendix-geometry", "heavy-wheel", "thesis-printed",
                           "kit-rev2-datasheet-motor"}) {
    const PowerParameters pw = load_robot_file(kRoot + "/robots/" + file + ".toml").hardware.power;
    EXPECT_EQ(pw.rail_voltage, 12.0) << file;
    EXPECT_EQ(pw.cell_voltage, 3.6) << file;
    EXPECT_EQ(pw.cell_max_current, 20.0) << file;
    EXPECT_EQ(pw.driver_current_limit, 1.0) << file;
    EXPECT_EQ(pw.driver_overcurrent, DriverOvercurrent::kLimit) << file;
  }
  const RobotSource t =
      parse_robot_file(std::string(kGood) +
                           "[sensors]\nencoder_cpr = 1024\ntilt_noise_deg = 0\n"
                           "[actuator]\nviscous_friction = 1e-6\n"
                           "[power]\ncell_voltage = 4.2\ncell_resistance = 0.1\n"
                           "cell_max_current = 10\nrail_voltage = 11\nboost_efficiency = 0.8\n"
                           "boost_input_current_limit = 3\ndriver_current_limit = 0.5\n"
                           "driver_overcurrent = \"shutdown\"\ndriver_retry_time = 0.002\n"
                           "[timing]\nts = 0.005\ncomputation_delay = 0.0007\n",
                       "x");
  EXPECT_EQ(t.hardware.sensors.encoder_cpr, 1024);
  EXPECT_EQ(t.hardware.sensors.tilt_noise_deg, 0.0);
  EXPECT_EQ(t.hardware.sensors.rate_bandwidth_hz, 32.0);  // not given: the default
  EXPECT_EQ(t.hardware.actuator.viscous_friction, 1e-6);
  EXPECT_EQ(t.hardware.power.cell_voltage, 4.2);
  EXPECT_EQ(t.hardware.power.cell_resistance, 0.1);
  EXPECT_EQ(t.hardware.power.cell_max_current, 10.0);
  EXPECT_EQ(t.hardware.power.rail_voltage, 11.0);
  EXPECT_EQ(t.hardware.power.boost_efficiency, 0.8);
  EXPECT_EQ(t.hardware.power.boost_input_current_limit, 3.0);
  EXPECT_EQ(t.hardware.power.driver_current_limit, 0.5);
  EXPECT_EQ(t.hardware.power.driver_overcurrent, DriverOvercurrent::kShutdown);
  EXPECT_STREQ(to_string(t.hardware.power.driver_overcurrent), "shutdown");
  EXPECT_EQ(t.hardware.power.driver_retry_time, 0.002);
  EXPECT_EQ(parse_robot_file(std::string(kGood) + "[power]\ndriver_overcurrent = \"limit\"\n", "x")
                .hardware.power.driver_overcurrent,
            DriverOvercurrent::kLimit);
  EXPECT_EQ(t.hardware.timing.ts, 0.005);
  EXPECT_EQ(t.hardware.timing.computation_delay, 0.0007);
  // A [model] file may carry them too.
  EXPECT_EQ(parse_robot_file(
                "[model]\nA = [[0]]\nB = [[1]]\nC = [[1]]\nD = [[0]]\n[actuator]\nduty_steps = 255\n", "m")
                .hardware.actuator.duty_steps,
            255);
}

TEST(RobotFile, BadHardwareKeysAreNamed) {
  const auto message = [](const std::string& tables) { return message_of(std::string(kGood) + tables); };
  const auto expect = [&](const std::string& tables, const std::string& part) {
    const std::string m = message(tables);
    EXPECT_NE(m.find("test.toml"), std::string::npos) << m;
    EXPECT_NE(m.find(part), std::string::npos) << tables << " -> " << m;
  };
  expect("[sensors]\ntilt_noise = 0.1\n", "unknown key 'tilt_noise'");
  expect("[sensors]\ntilt_noise_deg = -0.1\n", "tilt_noise_deg is -0.1");
  expect("[sensors]\nrate_bias_dps = nan\n", "rate_bias_dps");
  expect("[sensors]\nencoder_cpr = 0\n", "encoder_cpr is 0: it must be a whole number");
  expect("[sensors]\nencoder_cpr = 47.5\n", "encoder_cpr");
  expect("[sensors]\nimu_period = 0\n", "imu_period");
  expect("[sensors]\nimu_output_age = 0.01\n", "imu_output_age is 0.01");
  expect("[sensors]\nencoder_cpr = \"many\"\n", "[sensors] encoder_cpr must be a number");
  expect("[actuator]\nduty_steps = 0\n", "duty_steps is 0");
  expect("[actuator]\nduty_steps = -100\n", "duty_steps");
  expect("[power]\ncell_voltage = 0\n", "[power] cell_voltage is 0");
  expect("[power]\ncell_resistance = -0.1\n", "[power] cell_resistance is -0.1");
  expect("[power]\nboost_efficiency = 1.1\n", "[power] boost_efficiency is 1.1: it must be in (0, 1]");
  expect("[power]\nboost_efficiency = 0\n", "boost_efficiency is 0");
  expect("[power]\ndriver_current_limit = 0\n", "driver_current_limit is 0");
  expect("[power]\nrail_voltage = inf\n", "rail_voltage is inf");
  expect("[power]\ndriver_overcurrent = \"chop\"\n",
         "[power] driver_overcurrent is \"chop\": it must be one of \"limit\", \"shutdown\"");
  expect("[power]\ndriver_overcurrent = 1\n", "[power] driver_overcurrent must be a string");
  expect("[power]\nbattery = 3.7\n", "[power]: unknown key 'battery'");
  expect("[actuator]\ncoulomb_friction = -1\n", "coulomb_friction");
  expect("[actuator]\ncoulomb_smoothing = 0\n", "coulomb_smoothing");
  expect("[timing]\ncomputation_delay = 0.011\n", "computation_delay is 0.011");
  expect("[timing]\ncomputation_delay = -0.001\n", "computation_delay");
  expect("[timing]\nts = 0.001\n", "computation_delay");  // the default delay no longer fits
  expect("[timing]\ndelay = 0\n", "[timing]: unknown key 'delay'");
  expect("sensors = 3\n", "");  // a key after [robot] is a [robot] key: unknown
  expect("[sensor]\nx = 1\n", "sensor");
}

// The 3-cell battery key of the first robot files: an error that says what replaced it.
TEST(RobotFile, BatteryVoltageKeyIsReplacedByThePowerTable) {
  for (const char* tables : {"[actuator]\nbattery_voltage = 11.1\n",
                             "[actuator]\nduty_steps = 100\nbattery_voltage = 12.6\nnot_a_key = 1\n"}) {
    const std::string m = message_of(std::string(kGood) + tables);
    for (const char* part : {"test.toml", "[actuator] battery_voltage is no longer a key", "12 V rail",
                             "[power] rail_voltage", "[power] cell_voltage"}) {
      EXPECT_NE(m.find(part), std::string::npos) << part << " in: " << m;
    }
  }
}

TEST(RobotHardware, EveryKeyIsInTheTableOnce) {
  RobotHardware hw;
  std::vector<const double*> fields;
  for (const auto& k : hardware_keys()) fields.push_back(k.field(hw));
  std::sort(fields.begin(), fields.end());
  EXPECT_EQ(std::adjacent_find(fields.begin(), fields.end()), fields.end());
  EXPECT_EQ(fields.size(), 25u);
  ASSERT_EQ(hardware_choice_keys().size(), 1u);
  EXPECT_STREQ(hardware_choice_keys()[0].key, "driver_overcurrent");
  for (const auto& k : hardware_keys()) EXPECT_STRNE(k.key, "battery_voltage");
  EXPECT_NO_THROW(validate(kit_hardware()));
}

}  // namespace
}  // namespace motobalance::plant
