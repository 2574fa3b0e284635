// `motobalance simulate-experiment`: the log it writes, and its errors (exit status 2, the option
// named, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_runner.hpp"
#include "support/temp_dir_test.hpp"

namespace motobalance {
namespace {

using testing::run_cli;

class CliSimulateExperiment : public testing::TempDirTest {
 protected:
  CliSimulateExperiment() : TempDirTest("motobalance_simexp") {}
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_F(CliSimulateExperiment, WritesTheReleaseLog) {
  const std::string out = (dir_ / "release.log").string();
  const auto r = run_cli("simulate-experiment --experiment release --theta0 2 --seed 5 --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string text = slurp(out);
  EXPECT_EQ(text.rfind("# motobalance-telemetry raw 1 ts_us=10000 ", 0), 0u);
  EXPECT_NE(text.find(" experiment=release catch_mdeg=10000 max_ms=2000\n"), std::string::npos);
  EXPECT_NE(r.out.find("ended finished"), std::string::npos) << r.out;
  // The same seed, the same bytes.
  const std::string again = (dir_ / "again.log").string();
  ASSERT_EQ(run_cli("simulate-experiment --experiment release --theta0 2 --seed 5 --out " + again).status, 0);
  EXPECT_EQ(slurp(again), text);
}

TEST_F(CliSimulateExperiment, ErrorsNameTheOption) {
  const std::filesystem::path out = dir_ / "x.log";
  const std::string o = " --out " + out.string();
  for (const auto& [args, option] : std::initializer_list<std::pair<std::string, std::string>>{
           {"--experiment spin" + o, "--experiment"},
           {"--experiment wheel --theta0 1" + o, "--theta0"},
           {"--experiment release --theta0 7" + o, "--theta0"},
           {"--experiment release --design lqr.case2" + o, "--design"},
           {"--experiment balance" + o, "--design"},
           {"--experiment balance --design nope" + o, "--design"},
           {"--experiment wheel --seed -1" + o, "--seed"},
           {"--experiment wheel --out " + dir_.string(), "--out"},
       }) {
    const auto r = run_cli("simulate-experiment " + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.out.find(option), std::string::npos) << args << ": " << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
}

}  // namespace
}  // namespace motobalance
