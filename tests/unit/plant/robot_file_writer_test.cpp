// Robot files written by the program: read back by parse_robot_file to the same doubles, bit for
// bit, with their [sources]; bad contents refused before any text is made.
#include "motobalance/plant/robot_file_writer.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/robot.hpp"

namespace motobalance::plant {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

RobotFileContents identified() {
  RobotFileContents c;
  c.robot = kit_rev2();
  c.robot.name = "identified \"kit\" \\ 2026";
  c.robot.K_e = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  c.robot.I_w_C = 8.68e-5 * (1.0 + 1e-13);
  c.robot.g = 9.81;
  c.hardware = kit_hardware();
  c.hardware.actuator.coulomb_friction = 1.0 / 3.0 * 1e-3;
  c.hardware.power.driver_overcurrent = DriverOvercurrent::kShutdown;
  c.hardware.timing.computation_delay = 0.0007000000000000001;
  c.sources = {{"K_e", "measured: identified from wheel.log (sha256 0123abcd)"},
               {"m_r", "prior: kit.toml"},
               {"coulomb_friction", "measured: identified from wheel.log"},
               {"encoder_cpr", "prior"}};
  c.comments = {"An identified robot.", "logs: wheel.log\nrelease.log"};
  c.scenarios = std::vector<ScenarioSet>{{"driver_current_limit", {0.5, 1.0 / 3.0 + 0.5}}};
  return c;
}

void expect_same(const RobotFileContents& c, const RobotSource& r) {
  ASSERT_TRUE(r.robot);
  EXPECT_EQ(r.robot->name, c.robot.name);
  for (const ParameterInfo& info : parameter_table()) {
    EXPECT_EQ(bits((*r.robot).*info.member), bits(c.robot.*info.member)) << info.key;
  }
  RobotHardware want = c.hardware, got = r.hardware;
  for (const HardwareKey& k : hardware_keys()) EXPECT_EQ(bits(*k.field(got)), bits(*k.field(want))) << k.key;
  EXPECT_EQ(got.power.driver_overcurrent, want.power.driver_overcurrent);
}

TEST(RobotFileWriter, ReadsBackBitForBit) {
  const RobotFileContents c = identified();
  const std::string text = robot_file_text(c);
  const RobotSource r = parse_robot_file(text, "identified.toml");
  expect_same(c, r);
  EXPECT_EQ(r.sources, c.sources);
  ASSERT_EQ(r.scenarios.size(), 1u);
  EXPECT_EQ(r.scenarios[0].key, "driver_current_limit");
  EXPECT_EQ(bits(r.scenarios[0].values[1]), bits(1.0 / 3.0 + 0.5));
  EXPECT_EQ(provenance(r, "coulomb_friction").kind, "measured");
  EXPECT_EQ(provenance(r, "encoder_cpr").kind, "prior");
  EXPECT_EQ(text.rfind("# An identified robot.\n# logs: wheel.log\n# release.log\n\n[robot]\n", 0), 0u)
      << text;
  // A whole number is written as a float: no integer the reader would refuse beyond 2^53.
  EXPECT_NE(text.find("V_max = 12.0"), std::string::npos);
  // The text is a fixed function of the contents.
  EXPECT_EQ(robot_file_text(c), text);
}

TEST(RobotFileWriter, RandomNumbersRoundTrip) {
  std::mt19937_64 gen(2026);
  std::uniform_real_distribution<double> exponent(-12.0, 12.0);
  for (int i = 0; i < 200; ++i) {
    RobotFileContents c;
    c.robot = kit_rev2();
    for (const ParameterInfo& info : parameter_table()) c.robot.*info.member = std::pow(10.0, exponent(gen));
    c.robot.V_max = 9007199254740993.0 + 2.0 * i;  // beyond 2^53, whole
    c.hardware = kit_hardware();
    c.hardware.power.cell_resistance = std::pow(10.0, exponent(gen));
    c.hardware.actuator.viscous_friction = std::ldexp(1.0, -1074 + i);  // subnormals
    expect_same(c, parse_robot_file(robot_file_text(c), "random.toml"));
  }
}

TEST(RobotFileWriter, WithoutScenariosTheReaderTakesTheKitsSets) {
  RobotFileContents c = identified();
  c.scenarios.reset();
  c.comments.clear();
  c.sources.clear();
  const std::string text = robot_file_text(c);
  EXPECT_EQ(text.rfind("[robot]\n", 0), 0u);
  EXPECT_EQ(text.find("[sources]"), std::string::npos);
  EXPECT_EQ(parse_robot_file(text, "x.toml").scenarios.size(), kit_scenario_sets().size());
  c.scenarios = std::vector<ScenarioSet>{};
  EXPECT_TRUE(parse_robot_file(robot_file_text(c), "x.toml").scenarios.empty());
}

TEST(RobotFileWriter, RefusesWhatIsNoRobotFile) {
  RobotFileContents c = identified();
  c.robot.R_m = -1;
  EXPECT_THROW(robot_file_text(c), InvalidArgument);
  c = identified();
  c.hardware.sensors.imu_output_age = 0.02;  // not below imu_period
  EXPECT_THROW(robot_file_text(c), InvalidArgument);
  c = identified();
  c.sources["wheel_radius"] = "measured";
  EXPECT_THROW(robot_file_text(c), InvalidArgument);
  c = identified();
  c.sources["K_t"] = "guessed: no";
  EXPECT_THROW(robot_file_text(c), InvalidArgument);
  c = identified();
  c.scenarios = std::vector<ScenarioSet>{{"encoder_cpr", {-3}}};
  EXPECT_THROW(robot_file_text(c), InvalidArgument);
}

TEST(RobotFile, SourcesMayNameTheRobotTable) {
  const std::string head =
      "[robot]\nm_r = 0.3\nm_w = 0.07\nl_AB = 0.065\nl_AC = 0.13\nI_r_B = 4e-4\nI_w_C = 8e-5\n"
      "K_e = 0.02\nK_t = 0.02\nR_m = 6\ng = 9.81\nV_max = 12\n[sources]\n";
  EXPECT_EQ(parse_robot_file(head + "K_e = \"measured: wheel.log\"\n", "f.toml").sources.at("K_e"),
            "measured: wheel.log");
  EXPECT_THROW(parse_robot_file(head + "name = \"prior\"\n", "f.toml"), ParseError);
  EXPECT_THROW(parse_robot_file(head + "K_e = \"estimated\"\n", "f.toml"), ParseError);
}

}  // namespace
}  // namespace motobalance::plant
