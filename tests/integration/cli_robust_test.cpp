// robust: the guaranteed margins of the study's designs. The command's numbers are the library's
// (study::robust on the same robot and study); bad options exit 2 and name the option.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "motobalance/plant/robot.hpp"
#include "motobalance/robot/monte_carlo.hpp"
#include "motobalance/robot/robot_limits.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/study/reproduction.hpp"
#include "motobalance/study/robust.hpp"
#include "support/cli_runner.hpp"
#include "support/oracle.hpp"
#include "support/studies.hpp"

namespace {

using namespace motobalance;

TEST(CliRobust, TheJsonHasTheLibrarysMarginsForTheDesign) {
  const auto r =
      motobalance::testing::run_cli("robust --design lqr.case3 --profile ideal --boxes 60 --json", true);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["schema"], "motobalance.robust/1");
  ASSERT_EQ(j["designs"].size(), 1u);
  const nlohmann::json& d = j["designs"][0];
  EXPECT_EQ(d["id"], "lqr.case3");
  study::RobustOptions o;
  o.profile = "ideal";
  o.designs = {"lqr.case3"};
  o.margin.box_budget = 60;
  const study::RobustReport lib =
      study::robust(plant::builtin_robot(), study::builtin_thesis_study(), "built-in thesis study", o);
  ASSERT_EQ(lib.designs.size(), 1u);
  EXPECT_DOUBLE_EQ(d["guaranteed"].get<double>(), lib.designs[0].guaranteed);
  ASSERT_TRUE(lib.designs[0].counterexample.has_value());
  EXPECT_DOUBLE_EQ(d["counterexample"]["spread"].get<double>(), lib.designs[0].counterexample->spread);
  EXPECT_LE(lib.designs[0].guaranteed, lib.designs[0].counterexample->spread);
  EXPECT_EQ(j["scenarios"].size(), 1u);  // ideal: no delay alone
  // The guarantee is for a constant delay, and the boxes the zero exclusion proved are counted.
  EXPECT_EQ(j["delay_variation"], "constant");
  EXPECT_EQ(d["scenarios"][0]["zero_exclusion_boxes"].get<long>(),
            lib.designs[0].scenarios[0].margin.zero_exclusion_boxes);
}

// The Monte Carlo rows carry the physical bound: at ±60 % (ideal profile, leans in ±2°) some robots
// start beyond their own from-rest limit; the count is checked robot by robot with one full push of
// each robot's own plant from its lean (the best input from rest), and the text shows the bound.
TEST(CliRobust, TheMonteCarloCarriesThePhysicalBound) {
  const std::string args =
      "robust --design lqr.case3 --profile ideal --boxes 40 --mc 64 --spread 0.6 --horizon 1 --threads 2";
  const auto r = motobalance::testing::run_cli(args + " --json", true);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& row = j["designs"][0]["monte_carlo"].back();
  ASSERT_EQ(row["spread"].get<double>(), 0.6);
  const nlohmann::json& b = row["bound"];
  robot::MonteCarloOptions o;
  o.robots = 64;
  o.spread = 0.6;
  const plant::RobotParameters nominal = *plant::builtin_robot().robot;
  const robot::RobotProfile ideal = robot::ideal_profile(nominal.V_max, 0.01);
  long beyond = 0;
  for (std::uint64_t i = 0; i < 64; ++i) {
    const robot::MonteCarloDraw d = robot::monte_carlo_draw(nominal, o, i);
    const robot::RobotPlant plant{plant::Motorcycle(d.parameters)};
    robot::LimitOptions lo;
    lo.v_max = ideal.v_limit();
    if (!robot::full_push_from_rest(plant, std::abs(d.theta0), lo).reaches_upright) ++beyond;
  }
  EXPECT_GT(beyond, 0);
  EXPECT_EQ(b["beyond_limit"].get<long>(), beyond);
  EXPECT_EQ(b["within_limit"].get<long>(), 64 - beyond);
  EXPECT_DOUBLE_EQ(b["fraction"].get<double>(), static_cast<double>(64 - beyond) / 64.0);
  EXPECT_LE(row["up_fraction"].get<double>(), b["fraction"].get<double>());
  const auto text = motobalance::testing::run_cli(args, true);
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("Physical bound"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(fmt::format("{} of 64", beyond)), std::string::npos) << text.out;
}

TEST(CliRobust, BadOptionsExitTwoAndNameTheOption) {
  const std::string src = motobalance::testing::kSourceDir;
  const std::pair<std::string, std::string> cases[] = {
      {"robust --design nope", "--design"},
      {"robust --profile moon", "--profile"},
      {"robust --ts 0", "--ts"},
      {"robust --mc -1", "--mc"},
      {"robust --spread 1.5 --mc 1", "--spread"},
      {"robust --boxes 0", "--boxes"},
      {"robust --tolerance 0", "--tolerance"},
      {"robust --horizon 0", "--horizon"},
      {"robust --robot " + src + "/robots/thesis-printed.toml", "[robot]"},
  };
  for (const auto& [args, named] : cases) {
    const auto r = motobalance::testing::run_cli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(named), std::string::npos) << args << "\n" << r.out;
  }
}

}  // namespace
