// `motobalance verdict --identification`: the chapter "The identified robot" from the committed logs
// of the kit's experiments (identify, then the verdict on the identified robot file), its numbers
// against the identification's own JSON and an independent verdict on the kit; and the bad inputs
// (exit status 2, the file and key named, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "motobalance/identify/groups.hpp"
#include "motobalance/plant/robot.hpp"
#include "support/cli_runner.hpp"
#include "support/oracle.hpp"
#include "support/studies.hpp"

namespace {

namespace fs = std::filesystem;
using motobalance::testing::CliRun;
using motobalance::testing::kSourceDir;
using motobalance::testing::run_cli;
using nlohmann::json;

// Two designs of the thesis study (the LQR of §4.5 with its printed weights and a placement), in
// the suite's folder.
const std::string kStudy = motobalance::testing::lqr_case2_study("identified test") + R"(
[[design]]
id = "place.case1"
kind = "place"
poles = [[-9.6, 0], [-15, 0], [-20, 0]]
)";

json read_json(const fs::path& p) { return json::parse(std::ifstream(p)); }

// The identification of the two committed logs, once for all tests: identify.json and identified.toml.
class CliIdentified : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = motobalance::testing::fresh_temp_dir("motobalance_cli_identified", "suite");
    const CliRun r = motobalance::testing::run_cli_redirected(
        "identify " + kSourceDir + "/tests/schemas/identify_wheel_log.txt " + kSourceDir +
            "/tests/schemas/identify_release_log.txt --out " + (dir_ / "identified.toml").string() +
            " --date 2026-12-24 --json",
        "2>/dev/null");
    ASSERT_EQ(r.status, 0) << r.out;
    std::ofstream(dir_ / "identify.json") << r.out;
    std::ofstream(dir_ / "study.toml") << kStudy;
  }
  // Short runs (the outcome from 2° is judged over the last 2 s: 1 s to settle) under the kit profile.
  static std::string quick(const char* horizon = "3") {
    return " --study " + p("study.toml") + " --profile kit --horizon " + horizon +
           " --seeds 2 --no-scenarios --no-figures";
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string p(const char* name) { return (dir_ / name).string(); }
  static std::string with_identification(const std::string& json_file) {
    return "verdict --robot " + p("identified.toml") + " --identification " + json_file + quick();
  }
  static fs::path dir_;
};
fs::path CliIdentified::dir_;

// The chapter's groups and values are the identification's, beside the kit's (Table 2.1 and its
// groups, computed here from the built-in robot); its ranking on the identified robot is
// verdict.json's, and on the kit that of a separate verdict run on the kit with the same options.
TEST_F(CliIdentified, TheChapterSetsTheIdentificationBesideTheKit) {
  const fs::path out = dir_ / "chapter";
  const CliRun r = run_cli(with_identification(p("identify.json")) + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("The identified robot"), std::string::npos) << r.out;
  const json id = read_json(dir_ / "identify.json");
  const json ch = read_json(out / "identified.json");
  EXPECT_EQ(ch["schema"], "motobalance.identified/1");
  EXPECT_EQ(ch["identification"]["file"], p("identify.json"));
  EXPECT_EQ(ch["identification"]["logs"], id["logs"]);

  const motobalance::plant::RobotSource kit = motobalance::plant::builtin_robot();
  const auto kit_groups = motobalance::identify::groups_of(kit);
  ASSERT_EQ(ch["groups"].size(), id["groups"].size());
  int identified = 0;
  for (size_t k = 0; k < id["groups"].size(); ++k) {
    const json &g = ch["groups"][k], &want = id["groups"][k];
    EXPECT_EQ(g["key"], want["key"]);
    EXPECT_EQ(g["value"].get<double>(), want["value"].get<double>()) << want["key"];
    EXPECT_EQ(g["sigma"], want["sigma"]) << want["key"];
    EXPECT_EQ(g["status"], want["identified"].get<bool>() ? "identified" : "prior");
    EXPECT_DOUBLE_EQ(g["nominal"].get<double>(), kit_groups[k]) << want["key"];
    identified += want["identified"].get<bool>();
  }
  EXPECT_GE(identified, 5);  // a, K_e, c, U from the wheel, alpha from the release

  ASSERT_EQ(ch["parameters"].size(), id["parameters"].size());
  for (size_t i = 0; i < id["parameters"].size(); ++i) {
    const json &p = ch["parameters"][i], &want = id["parameters"][i];
    const std::string key = want["key"];
    EXPECT_EQ(p["key"], want["key"]);
    EXPECT_EQ(p["value"].get<double>(), want["value"].get<double>()) << key;
    EXPECT_EQ(p["status"], want["status"]) << key;
    for (const auto& info : motobalance::plant::parameter_table())
      if (key == info.key) {
        EXPECT_EQ(p["nominal"].get<double>(), (*kit.robot).*info.member) << key;
      }
    // K_e's standard deviation is its group's; I_w_C = K_t / (R_m a) has a's relative one.
    if (key == "K_e") {  // to rounding: the chapter moves the group through robot_with_groups
      EXPECT_NEAR(p["sigma"].get<double>(), id["groups"][1]["sigma"].get<double>(),
                  1e-12 * id["groups"][1]["sigma"].get<double>());
    }
    if (key == "I_w_C") {
      const json& a = id["groups"][0];
      EXPECT_NEAR(p["sigma"].get<double>(),
                  want["value"].get<double>() * a["sigma"].get<double>() / a["value"].get<double>(),
                  1e-12 * want["value"].get<double>());
    }
  }

  // The ranking on the identified robot: verdict.json of the same folder, widest ROA first.
  const json v = read_json(out / "verdict.json");
  std::vector<json> designs(v["designs"].begin(), v["designs"].end());
  std::stable_sort(designs.begin(), designs.end(), [](const json& a, const json& b) {
    return a["roa_deg"].get<double>() > b["roa_deg"].get<double>();
  });
  ASSERT_EQ(ch["ranking"].size(), designs.size());
  for (size_t i = 0; i < designs.size(); ++i) {
    const json& row = ch["ranking"][i];
    EXPECT_EQ(row["id"], designs[i]["id"]);
    EXPECT_EQ(row["gains"], designs[i]["gains"]);
    EXPECT_EQ(row["identified"]["rank"], i + 1);
    EXPECT_EQ(row["identified"]["roa_deg"].get<double>(), designs[i]["roa_deg"].get<double>());
  }
  ASSERT_FALSE(v["recommended"].is_null());  // the kit's logs: the identified robot is near the kit
  EXPECT_EQ(ch["recommended_identified"]["id"], v["recommended"]["id"]);
  EXPECT_EQ(ch["recommended_identified"]["gains"], v["recommended"]["gains"]);

  // The ranking on the kit: an independent verdict with the same options.
  const CliRun n = run_cli("verdict" + quick() + " --json " + p("nominal.json"));
  ASSERT_EQ(n.status, 0) << n.out;
  const json nominal = read_json(dir_ / "nominal.json");
  for (const json& d : nominal["designs"]) {
    const auto row = std::find_if(ch["ranking"].begin(), ch["ranking"].end(), [&](const json& x) {
      return x["id"] == d["id"] && x["gains"] == d["gains"];
    });
    ASSERT_NE(row, ch["ranking"].end()) << d["id"];
    EXPECT_EQ((*row)["nominal"]["roa_deg"].get<double>(), d["roa_deg"].get<double>()) << d["id"];
  }
  ASSERT_FALSE(nominal["recommended"].is_null());
  EXPECT_EQ(ch["recommended_nominal"]["id"], nominal["recommended"]["id"]);
  EXPECT_EQ(ch["recommended_nominal"]["gains"], nominal["recommended"]["gains"]);

  const std::string md = motobalance::testing::read_text(out / "identified.md");
  EXPECT_EQ(md.rfind("# The identified robot\n", 0), 0u);
  for (const json& g : id["groups"])
    EXPECT_NE(md.find("| " + g["key"].get<std::string>() + " |"), std::string::npos);
  EXPECT_NE(md.find("Table 2.1"), std::string::npos);
  EXPECT_NE(motobalance::testing::read_text(out / "verdict.md").find("(identified.md)"), std::string::npos);
}

// Without --identification the folder holds the chapter "The real robot" alone.
TEST_F(CliIdentified, WithoutTheOptionNoChapter) {
  const fs::path out = dir_ / "plain";
  const CliRun r = run_cli("verdict --robot " + p("identified.toml") + quick("1") + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(out / "verdict.md"));
  EXPECT_FALSE(fs::exists(out / "identified.md"));
  EXPECT_EQ(motobalance::testing::read_text(out / "verdict.md").find("identified.md"), std::string::npos);
}

// Each bad input: exit status 2, the message names the file and the key (or the option), nothing written.
TEST_F(CliIdentified, BadInputIsRefusedAndNothingIsWritten) {
  const json id = read_json(dir_ / "identify.json");
  const auto write = [&](const char* name, const json& j) { std::ofstream(dir_ / name) << j.dump(2); };
  json other_schema = id;
  other_schema["schema"] = "motobalance.verdict/1";
  write("other_schema.json", other_schema);
  size_t sigma_group = 0;  // the first identified group: its sigma must be a number
  while (!id["groups"][sigma_group]["identified"].get<bool>()) ++sigma_group;
  json bad_sigma = id;
  bad_sigma["groups"][sigma_group]["sigma"] = "0.1";
  write("bad_sigma.json", bad_sigma);
  json no_parameters = id;
  no_parameters.erase("parameters");
  write("no_parameters.json", no_parameters);
  json other_robot = id;
  for (json& p : other_robot["parameters"])
    if (p["key"] == "K_e") p["value"] = p["value"].get<double>() * 1.01;
  write("other_robot.json", other_robot);
  std::ofstream(dir_ / "not_json.json") << "K_e = 1\n";

  const std::string out = p("refused");
  const std::string kit_file = kSourceDir + "/robots/arduino-kit-rev2.toml";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases{
      {with_identification(p("not_json.json")), {p("not_json.json"), "not a JSON document"}},
      {with_identification(p("other_schema.json")),
       {p("other_schema.json"), "'schema'", "motobalance.identify/1"}},
      {with_identification(p("bad_sigma.json")),
       {p("bad_sigma.json"), "'groups[" + std::to_string(sigma_group) + "].sigma'", "number"}},
      {with_identification(p("no_parameters.json")), {p("no_parameters.json"), "'parameters'", "missing"}},
      {with_identification(p("other_robot.json")), {p("other_robot.json"), "'K_e'", p("identified.toml")}},
      {"verdict --robot " + kit_file + " --identification " + p("identify.json") + quick(),
       {p("identify.json"), kit_file, "not the robot file"}},
      {"verdict --identification " + p("identify.json") + quick(), {"--identification", "--robot"}},
      {"verdict --nominal " + kit_file + quick(), {"--nominal", "--identification"}},
      {with_identification(p("identify.json")) + " --nominal " + kSourceDir + "/robots/thesis-printed.toml",
       {"--nominal", "thesis-printed.toml", "[model]"}},
  };
  for (const auto& [args, words] : cases) {
    const CliRun r = run_cli(args + " --out " + out + " --json " + p("refused.json"));
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("motobalance: error: ", 0), 0u) << r.out;
    for (const std::string& w : words)
      EXPECT_NE(r.out.find(w), std::string::npos) << args << "\n" << r.out << "\n" << w;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_FALSE(fs::exists(p("refused.json"))) << args;
  }
}

}  // namespace
