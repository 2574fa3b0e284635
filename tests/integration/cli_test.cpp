// The command line as a user runs it: outputs, JSON shape, exit codes, no partial output.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_runner.hpp"
#include "support/oracle.hpp"

namespace {

namespace fs = std::filesystem;

using motobalance::testing::CliRun;

CliRun run(const std::string& args) { return motobalance::testing::run_cli(args); }

fs::path temp_dir(const std::string& name) {
  return motobalance::testing::fresh_temp_dir("motobalance_cli", name);
}

TEST(Cli, ModelJsonHasTheContractShape) {
  const CliRun r = run("model --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["schema"], "motobalance.model/1");
  EXPECT_EQ(j["robot"]["m_r"].template get<double>(), 0.2948);
  EXPECT_EQ(j["A"].size(), 3u);
  EXPECT_EQ(j["B"][2].size(), 1u);
  EXPECT_EQ(j["tf"]["den"][0].template get<double>(), 1.0);
  EXPECT_EQ(j["zpk"]["poles"][0].size(), 2u);  // [re, im]
  EXPECT_EQ(j["ctrb_rank"], 3);
  EXPECT_EQ(j["obsv_rank"], 3);
  EXPECT_TRUE(j.contains("F"));
}

TEST(Cli, ModelTextShowsTheTransferFunction) {
  const CliRun r = run("model --robot " + motobalance::testing::kSourceDir + "/robots/thesis-printed.toml");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("G(s) = (-1.0235 s - 0.0080531)"), std::string::npos) << r.out;
}

TEST(Cli, BadRobotFileExitsTwoNamingTheKey) {
  const fs::path d = temp_dir("bad");
  std::ofstream(d / "bad.toml") << "[robot]\nm_r = -1\n";
  const CliRun r = run("model --robot " + (d / "bad.toml").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("m_r"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bad.toml"), std::string::npos) << r.out;
  const CliRun missing = run("model --robot /nonexistent.toml");
  EXPECT_EQ(missing.status, 2) << missing.out;
  const CliRun unknown = run("frobnicate");
  EXPECT_EQ(unknown.status, 2) << unknown.out;
}

TEST(Cli, ReproduceWritesTheReportAndNothingOnFailure) {
  const fs::path d = temp_dir("repro");
  const CliRun ok =
      run("reproduce --no-figures --out " + (d / "rep").string() + " --json " + (d / "r.json").string());
  ASSERT_EQ(ok.status, 0) << ok.out;
  EXPECT_TRUE(fs::exists(d / "rep" / "report.md"));
  const auto j = nlohmann::json::parse(std::ifstream(d / "r.json"));
  EXPECT_EQ(j["schema"], "motobalance.reproduction/1");
  EXPECT_TRUE(j["model"].contains("tf"));
  // A failing run (bad robot) leaves no output folder and no temporary folders behind.
  std::ofstream(d / "bad.toml") << "[robot]\nm_r = 1\n";
  const CliRun bad =
      run("reproduce --no-figures --robot " + (d / "bad.toml").string() + " --out " + (d / "rep2").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_FALSE(fs::exists(d / "rep2"));
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".rep"), std::string::npos);
}

// studies/robust.toml, the robust_sf designs' own study (docs/robust.md): its lqr.case2 is the
// built-in thesis study's, and each robust gain keeps every one of its 514 scenario loops (2^8
// corners and the nominal robot, at both ends of the kit's delay) stable at a worst cost below the
// nominal dlqr's (infinite at ±40 %: the dlqr loses some corners there).
TEST(Cli, TheRobustStudyTunesItsGainsBesideLqrCase2) {
  const fs::path d = temp_dir("robust_study");
  const fs::path study = fs::path(MOTOBALANCE_SOURCE_DIR) / "studies" / "robust.toml";
  const CliRun ok = run("reproduce --no-figures --study '" + study.string() + "' --out " +
                        (d / "rep").string() + " --json " + (d / "r.json").string());
  ASSERT_EQ(ok.status, 0) << ok.out;
  const CliRun thesis =
      run("reproduce --no-figures --out " + (d / "thesis").string() + " --json " + (d / "t.json").string());
  ASSERT_EQ(thesis.status, 0) << thesis.out;
  const auto j = nlohmann::json::parse(std::ifstream(d / "r.json"));
  const auto t = nlohmann::json::parse(std::ifstream(d / "t.json"));
  ASSERT_EQ(j["designs"].size(), 3u);
  const auto& lqr = j["designs"][0];
  EXPECT_EQ(lqr["id"], "lqr.case2");
  bool found = false;
  for (const auto& x : t["designs"]) {
    if (x["id"] != "lqr.case2") continue;
    found = true;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(lqr["K"][0][i].get<double>(), x["K"][0][i].get<double>()) << i;
  }
  EXPECT_TRUE(found);
  for (int k = 1; k <= 2; ++k) {
    const auto& r = j["designs"][static_cast<size_t>(k)];
    EXPECT_EQ(r["kind"], "robust_sf");
    EXPECT_EQ(r["scenarios"], 514);
    EXPECT_LT(r["spectral_radius"].get<double>(), 1.0) << r["id"];
    if (!r["objective_start"].is_null()) {
      EXPECT_LT(r["objective"].get<double>(), r["objective_start"].get<double>());
    }
  }
  EXPECT_TRUE(j["designs"][2]["objective_start"].is_null());  // the dlqr is unstable on a ±40 % corner
}

// The digital chapter: the `discrete` object (docs/contract.md, "Digital implementation") on every design,
// the redesign, §3.2's thesis_c2d on pd.tuned and pid.trial, and --ts as a parameter (a bad one: exit 2,
// nothing written).
TEST(Cli, ReproduceDigitalJsonAndTsOption) {
  const fs::path d = temp_dir("digital");
  const CliRun ok = run("reproduce --no-figures --ts 0.005 --out " + (d / "rep").string() + " --json " +
                        (d / "r.json").string());
  ASSERT_EQ(ok.status, 0) << ok.out;
  const auto j = nlohmann::json::parse(std::ifstream(d / "r.json"));
  EXPECT_EQ(j["ts"], 0.005);
  ASSERT_EQ(j["designs"].size(), 36u);  // 34 of the thesis, 2 hinf beyond it
  int c2d = 0;
  for (const auto& x : j["designs"]) {
    for (const char* key : {"discrete", "discrete_delay1"}) {
      const auto& s = x[key];
      EXPECT_EQ(s["Ts"], 0.005) << x["id"];
      EXPECT_TRUE(s["spectral_radius"].is_number()) << x["id"];
      EXPECT_TRUE(s["Ts_max"].is_number() || s["Ts_max"].is_null()) << x["id"];
      EXPECT_TRUE(s["stability"] == "stable" || s["stability"] == "marginal" || s["stability"] == "unstable");
      EXPECT_FALSE(s["method"].get<std::string>().empty());
    }
    if (x["kind"] == "pid" || x["kind"] == "hinf" || x["kind"] == "robust_sf") {  // no discrete redesign rule
      EXPECT_TRUE(x["redesign"].is_null());
    } else {
      ASSERT_TRUE(x["redesign"].is_object()) << x["id"];
      for (const char* key :
           {"K", "closed_loop_poles", "stability", "responses", "discrete", "discrete_delay1"})
        EXPECT_TRUE(x["redesign"].contains(key)) << x["id"] << " " << key;
    }
    if (x.contains("thesis_c2d")) {
      ++c2d;
      const auto& t = x["thesis_c2d"];
      EXPECT_TRUE(x["id"] == "pd.tuned" || x["id"] == "pid.trial");
      EXPECT_EQ(t["den"].size(), t["pole_magnitudes"].size() + 1);
      EXPECT_EQ(t["Ts"], 0.01);  // the thesis's computation, at the thesis's Ts
    }
  }
  EXPECT_EQ(c2d, 2);
  const std::string md = [&] {
    std::ifstream in(d / "rep" / "report.md");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_NE(md.find("## Digital implementation at Ts = 0.005 s"), std::string::npos);
  // The longest accepted Ts: fast placements cannot be redesigned there (z = e^{-60 s}), which the
  // report states per design; the run itself succeeds.
  const CliRun slow = run("reproduce --no-figures --ts 1 --out " + (d / "slow").string() + " --json " +
                          (d / "slow.json").string());
  ASSERT_EQ(slow.status, 0) << slow.out;
  const auto js = nlohmann::json::parse(std::ifstream(d / "slow.json"));
  int refused = 0;
  for (const auto& x : js["designs"]) {
    if (x["kind"] != "pid" && x["redesign"].is_null()) {
      ++refused;
      EXPECT_FALSE(x["redesign_note"].get<std::string>().empty()) << x["id"];
    }
  }
  EXPECT_GT(refused, 0);
  for (const char* bad : {"0", "-1", "nan", "x"}) {
    const CliRun r =
        run(std::string("reproduce --no-figures --ts ") + bad + " --out " + (d / "bad").string());
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.out.find("--ts"), std::string::npos) << bad << ": " << r.out;
    EXPECT_FALSE(fs::exists(d / "bad"));
  }
}

TEST(Cli, EveryCommandHasHelpWithAnExample) {
  for (const char* cmd : {"model", "reproduce"}) {
    const CliRun r = run(std::string(cmd) + " --help");
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("Examples"), std::string::npos) << cmd;
  }
}

}  // namespace
