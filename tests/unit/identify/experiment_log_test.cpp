// The logs identify() refuses: a gap, clipping, the wrong units, too short; each named by file and line.
#include "motobalance/identify/experiment_log.hpp"

#include <gtest/gtest.h>

#include <string>

#include "motobalance/core/error.hpp"
#include "simulated_logs.hpp"

namespace motobalance::identify {
namespace {

using embedded::ExperimentKind;

std::string lines_without(const std::string& text, std::size_t drop_line) {
  std::string out;
  std::size_t line = 1, start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (line != drop_line) out += text.substr(start, end - start + 1);
    start = end + 1;
    ++line;
  }
  return out;
}

std::string replace_line(const std::string& text, std::size_t at, const std::string& with) {
  std::string out;
  std::size_t line = 1, start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    out += line == at ? with + "\n" : text.substr(start, end - start + 1);
    start = end + 1;
    ++line;
  }
  return out;
}

// The message check_log throws for `text` read as a wheel log ("" when it accepts it).
std::string refusal(const std::string& text, ExperimentKind kind = ExperimentKind::kWheel) {
  try {
    check_log({plant::read_telemetry(text, "run.txt"), kind}, plant::builtin_robot(), 10 * testing::kDeg);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

class IdentifyLogChecks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    wheel_ = new std::string(testing::simulated_log(plant::builtin_robot(), ExperimentKind::kWheel, 1));
  }
  static void TearDownTestSuite() { delete wheel_; }
  static const std::string& wheel() { return *wheel_; }
  static std::string* wheel_;
};
std::string* IdentifyLogChecks::wheel_ = nullptr;

TEST_F(IdentifyLogChecks, ASimulatedLogPasses) { EXPECT_EQ(refusal(wheel()), ""); }

TEST_F(IdentifyLogChecks, AGapNamesTheLineAfterIt) {
  // Line 3 is the first sample; dropping line 50 leaves a gap before the sample now on line 50.
  EXPECT_EQ(refusal(lines_without(wheel(), 50)).rfind("run.txt: line 50: 1 line(s) missing", 0), 0u)
      << refusal(lines_without(wheel(), 50));
}

TEST_F(IdentifyLogChecks, AClippedDutyNamesItsLine) {
  std::string text = wheel();
  const std::string line = "1100000,0,0,0,100,873,2,0,0";  // tick 10 with duty 100
  text = replace_line(text, 13, line);
  const std::string msg = refusal(text);
  EXPECT_NE(msg.find("run.txt: line 13: duty 100 is at the driver's limit"), std::string::npos) << msg;
}

TEST_F(IdentifyLogChecks, AClippedRateWordNamesItsLine) {
  const std::string msg = refusal(replace_line(wheel(), 20, "1170000,0,32000,0,50,873,2,0,0"));
  EXPECT_NE(msg.find("run.txt: line 20: rate word 32000 is at the gyroscope's limit"), std::string::npos)
      << msg;
}

TEST_F(IdentifyLogChecks, WrongUnitsNameTheScalesLine) {
  std::string text = wheel();
  text.replace(text.find("cpr_milli=48000"), 15, "cpr_milli=12000");
  const std::string msg = refusal(text);
  EXPECT_NE(msg.find("run.txt: line 1: cpr_milli=12000 but the prior robot's [sensors] encoder_cpr is 48"),
            std::string::npos)
      << msg;
  text = wheel();
  text.replace(text.find("ts_us=10000"), 11, "ts_us=5000");
  EXPECT_NE(refusal(text).find("line 1: ts_us=5000"), std::string::npos) << refusal(text);
}

TEST_F(IdentifyLogChecks, ATooShortLogNamesItsLastLine) {
  std::string text;
  std::size_t line = 1, start = 0;
  while (line <= 2 + 150) {  // the two header lines and 150 samples
    const std::size_t end = wheel().find('\n', start);
    text += wheel().substr(start, end - start + 1);
    start = end + 1;
    ++line;
  }
  const std::string msg = refusal(text);
  EXPECT_NE(msg.find("run.txt: line 152: the wheel log ends after 150 sample(s): it needs at least 200"),
            std::string::npos)
      << msg;
  // A release that ends after 5 samples, before the catch, is too short too.
  const std::string full = testing::simulated_log(plant::builtin_robot(), ExperimentKind::kRelease, 2);
  std::string release;
  start = 0;
  for (int l = 0; l < 2 + 5; ++l) {
    const std::size_t end = full.find('\n', start);
    release += full.substr(start, end - start + 1);
    start = end + 1;
  }
  EXPECT_NE(
      refusal(release, ExperimentKind::kRelease)
          .find("line 7: the release log ends after 5 sample(s) before the catch: it needs at least 10"),
      std::string::npos)
      << refusal(release, ExperimentKind::kRelease);
}

TEST(IdentifyExperiment, KindsByName) {
  EXPECT_EQ(parse_experiment("wheel", "--experiment"), ExperimentKind::kWheel);
  EXPECT_EQ(parse_experiment("release", "--experiment"), ExperimentKind::kRelease);
  EXPECT_EQ(parse_experiment("balance", "--experiment"), ExperimentKind::kBalance);
  EXPECT_THROW(parse_experiment("none", "--experiment"), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::identify
