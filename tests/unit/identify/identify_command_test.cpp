// `motobalance identify` end to end: logs written by the robot simulator, the robot file it writes
// read back, and a bad log refused with exit status 2, the file and line named, nothing written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "motobalance/identify/groups.hpp"
#include "simulated_logs.hpp"

namespace motobalance::identify {
namespace {

namespace fs = std::filesystem;
using embedded::ExperimentKind;

struct Result {
  int status = -1;
  std::string out, err;
};

Result run(const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string(MOTOBALANCE_CLI) + " identify " + args + " > " +
                          (dir / "stdout").string() + " 2> " + (dir / "stderr").string();
  const int rc = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  const auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  };
  r.out = slurp(dir / "stdout");
  r.err = slurp(dir / "stderr");
  return r;
}

class IdentifyCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("motobalance_identify_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    truth_ = testing::random_robot(42);
    std::ofstream(dir_ / "wheel.txt") << testing::simulated_log(truth_, ExperimentKind::kWheel, 3);
    std::ofstream(dir_ / "release.txt") << testing::simulated_log(truth_, ExperimentKind::kRelease, 4);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string p(const char* name) const { return (dir_ / name).string(); }
  fs::path dir_;
  plant::RobotSource truth_;
};

TEST_F(IdentifyCommand, WritesARobotFileWithTheIdentifiedGroups) {
  const Result r =
      run(p("wheel.txt") + " " + p("release.txt") + " --out " + p("out.toml") + " --date 2026-12-24 --json",
          dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["schema"], "motobalance.identify/1");
  EXPECT_EQ(j["groups"].size(), kGroups);
  const plant::RobotSource got = plant::load_robot_file(dir_ / "out.toml");
  const GroupValues want = groups_of(truth_);
  const GroupValues have = groups_of(got);
  for (const Group k : {Group::kA, Group::kKe, Group::kU, Group::kAlpha}) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_NEAR(have[i], want[i], 0.02 * want[i]) << group_table()[i].key;
    EXPECT_NEAR(have[i], j["groups"][i]["value"].get<double>(), 1e-12 * want[i]);
  }
  std::ifstream in(dir_ / "out.toml");
  std::ostringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("# Identified by motobalance identify, 2026-12-24, from:"), std::string::npos);
  EXPECT_NE(s.str().find("wheel.txt (sha256:"), std::string::npos);
  EXPECT_NE(s.str().find("K_e = "), std::string::npos);
  EXPECT_EQ(got.sources.at("driver_current_limit").rfind("measured: identified from", 0), 0u);
  EXPECT_EQ(got.sources.at("K_t").rfind("prior: built-in", 0), 0u);
}

TEST_F(IdentifyCommand, ABalanceLogGivesGammaAndTheDelay) {
  const plant::RobotSource truth = testing::random_robot_with_delay(42);
  std::ofstream(dir_ / "wheel.txt") << testing::simulated_log(truth, ExperimentKind::kWheel, 3);
  std::ofstream(dir_ / "balance.txt")
      << testing::simulated_log(truth, ExperimentKind::kBalance, 5, 1.0 * testing::kDeg);
  const Result r =
      run(p("wheel.txt") + " " + p("balance.txt") + " --out " + p("out.toml") + " --date 2026-12-24 --json",
          dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const GroupValues want = groups_of(truth);
  for (const Group k : {Group::kGamma, Group::kDelay}) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_TRUE(j["groups"][i]["identified"].get<bool>()) << group_table()[i].key;
    EXPECT_NEAR(j["groups"][i]["value"].get<double>(), want[i], 0.02 * want[i]) << group_table()[i].key;
  }
  // Each window's state with the instant it refers to, in increasing time.
  double last_t = -1;
  std::size_t windows = 0;
  for (const auto& n : j["nuisance"]) {
    if (n["key"] != "window_theta") continue;
    EXPECT_GT(n["t"].get<double>(), last_t);
    last_t = n["t"].get<double>();
    ++windows;
  }
  EXPECT_GT(windows, 60u);
  // The robot file's delay is the identified one less half the prior's jitter.
  const plant::RobotSource got = plant::load_robot_file(dir_ / "out.toml");
  EXPECT_NEAR(got.hardware.timing.computation_delay,
              j["groups"][6]["value"].get<double>() - 0.5 * got.hardware.timing.computation_jitter, 1e-12);
  EXPECT_EQ(got.sources.at("computation_delay").rfind("measured: identified from", 0), 0u);
}

TEST_F(IdentifyCommand, AClippedLogIsRefusedAndNothingWritten) {
  std::string text = testing::simulated_log(truth_, ExperimentKind::kWheel, 3);
  const std::size_t at = text.find(",50,850,");  // the first sample of the +6 V step (battery_raw 850: 3.6 V)
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 8, ",100,850,");
  std::ofstream(dir_ / "clipped.txt") << text;
  const Result r = run(p("clipped.txt") + " --out " + p("out.toml"), dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("clipped.txt: line 3: duty 100 is at the driver's limit"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.toml"));
}

TEST_F(IdentifyCommand, ExperimentsMustMatchTheLogs) {
  const Result r = run(p("wheel.txt") + " " + p("release.txt") +
                           " --experiment wheel --experiment release "
                           "--experiment wheel --out " +
                           p("out.toml"),
                       dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--experiment: given 3 times for 2 logs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.toml"));
}

TEST_F(IdentifyCommand, AnExperimentOptionMustAgreeWithTheLogsScalesLine) {
  // The logs name their experiments (experiment=wheel, experiment=release): --experiment release for
  // the wheel's log is a contradiction, named with the file.
  const Result r =
      run(p("wheel.txt") + " " + p("release.txt") + " --experiment release --out " + p("out.toml"), dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("wheel.txt: its scales line says experiment=wheel, --experiment says release"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.toml"));
  // A plain capture (no experiment on its scales line) needs --experiment.
  std::string text = testing::simulated_log(truth_, ExperimentKind::kWheel, 3);
  const std::size_t at = text.find(" experiment=wheel");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n') - at);
  std::ofstream(dir_ / "plain.txt") << text;
  const Result plain = run(p("plain.txt") + " --out " + p("out.toml"), dir_);
  EXPECT_EQ(plain.status, 2);
  EXPECT_NE(plain.err.find("plain.txt: its scales line names no experiment"), std::string::npos) << plain.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.toml"));
}

// The committed logs of the kit's experiments (tests/schemas/identify_*_log.txt) are what
// `motobalance simulate-experiment` writes today with the commands docs/identification.md gives:
// a change of the firmware's plan or of the simulator shows here until they are made again.
TEST_F(IdentifyCommand, TheCommittedLogsAreTheSimulatorsOwn) {
  const std::string schemas = std::string(MOTOBALANCE_SOURCE_DIR) + "/tests/schemas/";
  const auto slurp = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  };
  for (const auto& [name, args] :
       {std::pair<const char*, const char*>{"wheel", "--experiment wheel --seed 1"},
        {"release", "--experiment release --theta0 1 --seed 2"},
        {"balance", "--experiment balance --design lqr.case2 --theta0 1 --seed 3"}}) {
    const fs::path out = dir_ / (std::string(name) + ".log");
    const std::string cmd = std::string(MOTOBALANCE_CLI) + " simulate-experiment " + args + " --out " +
                            out.string() + " > " + (dir_ / "stdout").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_EQ(slurp(out), slurp(schemas + "identify_" + name + "_log.txt")) << name;
  }
}

// With the firmware's balance plan the kit's committed logs identify the delay too (a weaker plan
// left it to the prior, the logs determining it to no better than the 10 % rule): its estimate
// within 3 sigma of the kit's, the kit's computation delay plus half its jitter, and gamma within
// 1 % of the kit's.
TEST_F(IdentifyCommand, TheKitsCommittedLogsGiveTheDelay) {
  const std::string schemas = std::string(MOTOBALANCE_SOURCE_DIR) + "/tests/schemas/";
  const Result r = run(schemas + "identify_wheel_log.txt " + schemas + "identify_release_log.txt " + schemas +
                           "identify_balance_log.txt --out " + p("out.toml") + " --date 2026-12-24 --json",
                       dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const plant::RobotSource kit = plant::builtin_robot();
  const GroupValues want = groups_of(kit);
  const double tau = kit.hardware.timing.computation_delay + 0.5 * kit.hardware.timing.computation_jitter;
  ASSERT_NEAR(want[static_cast<std::size_t>(Group::kDelay)], tau, 1e-15);
  const nlohmann::json& delay = j["groups"][static_cast<std::size_t>(Group::kDelay)];
  ASSERT_TRUE(delay["identified"].get<bool>()) << delay.dump();
  const double sigma = delay["sigma"].get<double>();
  EXPECT_LT(sigma, 0.05 * tau);
  EXPECT_NEAR(delay["value"].get<double>(), tau, 3.0 * sigma);
  const nlohmann::json& gamma = j["groups"][static_cast<std::size_t>(Group::kGamma)];
  EXPECT_TRUE(gamma["identified"].get<bool>());
  EXPECT_NEAR(gamma["value"].get<double>(), want[static_cast<std::size_t>(Group::kGamma)],
              0.01 * want[static_cast<std::size_t>(Group::kGamma)]);
}

}  // namespace
}  // namespace motobalance::identify
