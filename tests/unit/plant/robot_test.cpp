// Robot files: the shipped files parse, and every kind of bad file gets an error naming the key.
#include "motobalance/plant/robot.hpp"

#include <gtest/gtest.h>

#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/motorcycle.hpp"

namespace motobalance::plant {
namespace {

const std::string kRoot = MOTOBALANCE_SOURCE_DIR;

std::string message_of(const std::string& text) {
  try {
    parse_robot_file(text, "test.toml");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

const char* kGood = R"([robot]
m_r = 0.2948
m_w = 0.0695
l_AB = 0.065
l_AC = 0.13
I_r_B = 4.46e-4
I_w_C = 8.68e-5
K_e = 0.019
K_t = 0.019
R_m = 6.48
g = 9.81
V_max = 12
)";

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
  EXPECT_NE(message_of("[model]\nA = [[0, 1], [2]]\nB = [[0],[1]]\nC = [[1, 0]]\nD = [[0]]\n").find("row 2"),
            std::string::npos);
  EXPECT_NE(
      message_of("[model]\nA = [[0, 1], [2, 3]]\nB = [[0],[1],[2]]\nC = [[1, 0]]\nD = [[0]]\n").find("B"),
      std::string::npos);
  EXPECT_NE(message_of("[model]\nA = [[0, 1], [2, 3]]\nB = [[0],[1]]\nC = [[1, 0]]\n").find("D"),
            std::string::npos);
  EXPECT_THROW(load_robot_file("/nonexistent/robot.toml"), ParseError);
}

}  // namespace
}  // namespace motobalance::plant
