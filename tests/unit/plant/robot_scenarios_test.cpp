// The robot file's [scenarios] and [sources], and the provenance of every hardware number.
#include "motobalance/plant/robot_scenarios.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/robot.hpp"
#include "support/robot_file.hpp"

namespace motobalance::plant {
namespace {

const std::string& kRobot = testing::kKitRobotTable;

std::string message_of(const std::string& text) { return testing::robot_file_error(text, "r.toml"); }

TEST(RobotScenarios, AFileWithoutTheTableGetsTheKitsSets) {
  const RobotSource r = parse_robot_file(kRobot, "r.toml");
  ASSERT_EQ(r.scenarios.size(), kit_scenario_sets().size());
  size_t n = 0;
  for (const ScenarioSet& s : r.scenarios) n += s.values.size();
  EXPECT_EQ(expand_scenarios(r.hardware, r.scenarios).size(), n);
  EXPECT_TRUE(parse_robot_file(kRobot + "[scenarios]\n", "r.toml").scenarios.empty());
}

TEST(RobotScenarios, EachScenarioChangesOneKey) {
  const RobotSource r = parse_robot_file(
      kRobot + "[scenarios]\nencoder_cpr = [12, 96]\ncoulomb_friction = [0.002]\n", "r.toml");
  const std::vector<Scenario> s = expand_scenarios(r.hardware, r.scenarios);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].name, "encoder_cpr = 12");
  EXPECT_EQ(s[0].hardware.sensors.encoder_cpr, 12);
  EXPECT_EQ(s[0].hardware.actuator.coulomb_friction, r.hardware.actuator.coulomb_friction);
  EXPECT_EQ(s[1].hardware.sensors.encoder_cpr, 96);
  EXPECT_EQ(s[2].hardware.actuator.coulomb_friction, 0.002);
  EXPECT_EQ(s[2].hardware.sensors.encoder_cpr, r.hardware.sensors.encoder_cpr);
}

TEST(RobotScenarios, BadSetsNameTheFileTheTableTheKeyAndTheValue) {
  EXPECT_NE(message_of(kRobot + "[scenarios]\nno_such_key = [1]\n").find("[scenarios] no_such_key"),
            std::string::npos);
  const std::string rule = message_of(kRobot + "[scenarios]\nencoder_cpr = [48, 12.5]\n");
  EXPECT_NE(rule.find("r.toml"), std::string::npos) << rule;
  EXPECT_NE(rule.find("encoder_cpr[1] is 12.5"), std::string::npos) << rule;
  EXPECT_NE(message_of(kRobot + "[scenarios]\nencoder_cpr = 48\n").find("array"), std::string::npos);
  EXPECT_NE(message_of(kRobot + "[scenarios]\nencoder_cpr = []\n").find("empty"), std::string::npos);
  // A value that breaks a rule between keys: the IMU output's age must stay below its period.
  const std::string age = message_of(kRobot + "[scenarios]\nimu_output_age = [0.01]\n");
  EXPECT_NE(age.find("imu_output_age[0] = 0.01"), std::string::npos) << age;
  EXPECT_NE(age.find("imu_period"), std::string::npos) << age;
}

TEST(RobotScenarios, EveryHardwareKeyHasADefaultSource) {
  for (const HardwareKey& k : hardware_keys()) {
    const Provenance p = default_provenance(k.key);
    EXPECT_NE(std::find(provenance_kinds().begin(), provenance_kinds().end(), p.kind),
              provenance_kinds().end())
        << k.key;
    EXPECT_NE(p.kind, "measured") << k.key << ": nothing of the kit's defaults was measured";
    EXPECT_FALSE(p.note.empty()) << k.key;
  }
  EXPECT_THROW(default_provenance("no_such_key"), InvalidArgument);
}

TEST(RobotScenarios, SourcesSayWhatTheFilesNumbersRestOn) {
  const RobotSource r = parse_robot_file(
      kRobot +
          "[sensors]\nencoder_cpr = 12\ntilt_noise_deg = 0.05\n[sources]\nencoder_cpr = \"measured: 120 "
          "counts over 10 turns\"\n",
      "r.toml");
  const Provenance cpr = provenance(r, "encoder_cpr");
  EXPECT_EQ(cpr.kind, "measured");
  EXPECT_EQ(cpr.note, "120 counts over 10 turns");
  EXPECT_EQ(provenance(r, "tilt_noise_deg").kind, "robot file");  // set, no source given
  EXPECT_EQ(provenance(r, "imu_period").kind, "datasheet");       // the kit's default
  EXPECT_NE(message_of(kRobot + "[sources]\nencoder_cpr = \"guessed\"\n").find("measured"),
            std::string::npos);
  EXPECT_NE(message_of(kRobot + "[sources]\nencoder_cpr = 3\n").find("string"), std::string::npos);
  EXPECT_NE(message_of(kRobot + "[sources]\nnope = \"measured\"\n").find("[sources] nope"),
            std::string::npos);
}

}  // namespace
}  // namespace motobalance::plant
