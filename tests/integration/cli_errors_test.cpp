// Bad input as a user types it: one line "motobalance: error: <where>: <what>", exit status 2,
// nothing written; the diagnosis names the real cause (the word, the pair, the relative test).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_runner.hpp"
#include "support/oracle.hpp"

namespace {

namespace fs = std::filesystem;
using motobalance::testing::CliRun;
using motobalance::testing::kSourceDir;

CliRun run(const std::string& args) { return motobalance::testing::run_cli(args); }

fs::path temp_dir(const std::string& name) {
  return motobalance::testing::fresh_temp_dir("motobalance_cli_errors", name);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Exit status 2 and a single line in the program's style containing `expected`.
void expect_error(const std::string& args, const std::string& expected) {
  const CliRun r = run(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
  EXPECT_EQ(r.out.rfind("motobalance: error: ", 0), 0u) << args << "\n" << r.out;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << args << "\n" << r.out;
  EXPECT_TRUE(has(r.out, expected)) << args << "\n" << r.out;
}

TEST(CliErrors, UnknownOrMissingWordsAreNamed) {
  expect_error("frobnicate",
               "error: unknown command 'frobnicate' (one of: model, reproduce, design, simulate");
  expect_error("design lqq --Q 1,1,1",
               "error: design: unknown kind 'lqq' (one of: pid, place, lqr, observer");
  expect_error("design", "error: design: a kind is required (one of: pid,");
  expect_error("", "error: a command is required");
  // CLI11's own option errors come in the same style, with the command they concern.
  expect_error("design place",
               "error: design place: --poles is required (see 'motobalance design place --help')");
  expect_error("model --robot /nonexistent.toml", "/nonexistent.toml");
}

TEST(CliErrors, NonsenseOptionsAreRefused) {
  const fs::path d = temp_dir("nonsense");
  const std::string csv = (d / "x.csv").string();
  expect_error("simulate --K -6758.2,-698,-10 --dt 0.5 --window 0.1 --csv " + csv,
               "--dt is 0.5 s: it must not exceed --window = 0.1 s");
  expect_error("simulate --K -6758.2,-698,-10 --x0 0.05,0,0 --csv " + csv, "--x0: given without --initial");
  expect_error("simulate --K -6758.2,-698,-10 --csv ''", "--csv");
  expect_error("design lqr --Q 1,1,1 --R 0.01 --csv ''", "--csv");
  expect_error("design lqr --Q 1,1,1 --R 0.01 --ts 2", "--ts is 2 s: it must lie in [1e-06, 1] s");
  EXPECT_FALSE(fs::exists(csv));
  // With --initial, --x0 is what it is for.
  const CliRun ok = run("simulate --K -6758.2,-698,-10 --initial --x0 0.05,0,0 --window 1");
  EXPECT_EQ(ok.status, 0) << ok.out;
}

// An unstable loop whose response overflows: the message says so and where, not "y(7373, 0) is
// -nan". The open loop (K = 0) has the pole ~9.8 rad/s: e^(9.8 t) overflows near t = 72 s.
TEST(CliErrors, ADivergingResponseIsToldAsSuch) {
  const CliRun r = run("simulate --K 0,0,0 --window 100");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(has(r.out, "motobalance: error: simulate: the response impulse.theta diverges: it overflows"))
      << r.out;
  EXPECT_TRUE(has(r.out, " at t = 7")) << r.out;
  EXPECT_FALSE(has(r.out, "nan")) << r.out;
}

// A weight of 1e-20 is as definite as one of 1: no "not positive definite" for it.
TEST(CliErrors, TinyWeightsAreNotCalledIndefinite) {
  const CliRun r = run("design kalman --Qn 1e-5,1e-4,1e-4 --Rn 1e-20");
  EXPECT_FALSE(has(r.out, "positive definite")) << r.out;
  const CliRun neg = run("design lqr --Q 1,1,1 --R -1e-20");
  EXPECT_EQ(neg.status, 2) << neg.out;
  EXPECT_TRUE(has(neg.out, "--R: entry 1 is -1e-20: it must be positive")) << neg.out;
}

// An unobservable robot model: observer and Kalman filter name (A, C), not (A, B).
TEST(CliErrors, UnobservablePairsAreToldAsSuch) {
  const fs::path d = temp_dir("unobservable");
  const std::string robot = (d / "blind.toml").string();
  // Three decoupled modes, controllable from u; the output misses the unstable one (s = 1).
  std::ofstream(robot) << "[model]\nA = [[1, 0, 0], [0, -2, 0], [0, 0, -3]]\nB = [[1], [1], [1]]\n"
                          "C = [[0, 1, 1]]\nD = [[0]]\n";
  expect_error("design observer --robot " + robot + " --controller-poles -5,-6,-7 --factor 5",
               "(A, C) is not observable");
  expect_error("design kalman --robot " + robot + " --Qn 1,1,1 --Rn 1", "(A, C) is not observable");
}

TEST(CliErrors, BadStudiesNameTheFileTheDesignAndTheKey) {
  const fs::path d = temp_dir("studies");
  const auto study = [&](const std::string& name, const std::string& text) {
    std::ofstream(d / name) << text;
    return (d / name).string();
  };
  const std::string out = (d / "report").string();
  const std::string tail = " --no-figures --out " + out;
  std::string s = study("tss.toml", "[study]\ntss = 0.005\n");
  expect_error("reproduce --study " + s + tail, s + ": [study]: unknown key 'tss' (did you mean 'ts'?");
  s = study("stduy.toml", "[stduy]\nts = 0.005\n");
  expect_error("reproduce --study " + s + tail, s + ": unknown table [stduy] (did you mean [study]?");
  s = study(
      "q.toml",
      "[[design]]\nid = \"mine\"\nkind = \"lqr\"\nQ = [[1, 2, 0], [0, 1, 0], [0, 0, 1]]\nR = [[0.01]]\n");
  expect_error("reproduce --study " + s + tail, s + ": design 'mine': Q is not symmetric");
  s = study("window.toml", "[[design]]\nid = \"w\"\nkind = \"pid\"\nKp = -300\nKd = -25\nwindow = 0.001\n");
  expect_error(
      "reproduce --study " + s + tail,
      s + ": design 'w': window is 0.001 s: it must be at least the grid step, [study] grid = 0.01 s");
  EXPECT_FALSE(fs::exists(out));
}

// A hand-written study without printed values: the report renders, without comparison columns.
TEST(CliErrors, AStudyWithoutPrintedValuesRenders) {
  const fs::path d = temp_dir("plain");
  std::ofstream(d / "plain.toml") << "[study]\nname = \"plain\"\n[[design]]\nid = \"mine\"\nkind = \"lqr\"\n"
                                     "Q = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\nR = [[0.01]]\n";
  const CliRun r =
      run("reproduce --study " + (d / "plain.toml").string() + " --no-figures --out " + (d / "r").string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream in(d / "r" / "report.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(has(md, "mine")) << md;
  EXPECT_FALSE(has(md, "### State matrices, eq. (2.14)")) << md.substr(0, 3000);
  EXPECT_FALSE(has(md, "0 of 0")) << "no count of comparisons that do not exist";
  EXPECT_TRUE(has(md, "| none printed |")) << md.substr(0, 3000);
  EXPECT_TRUE(has(md, "the study prints no values to compare with")) << md.substr(0, 3000);
}

TEST(CliErrors, ARobotThatOverflowsTheModelNamesTheKey) {
  const fs::path d = temp_dir("overflow");
  std::string text;
  std::ifstream kit(kSourceDir + "/robots/arduino-kit-rev2.toml");
  for (std::string line; std::getline(kit, line);) {
    if (line.rfind("I_w_C", 0) == 0) line = "I_w_C = 1e308";
    text += line + "\n";
  }
  std::ofstream(d / "big.toml") << text;
  const std::string robot = (d / "big.toml").string();
  expect_error("model --robot " + robot,
               robot + ": [robot]: the model is not finite (A(2, 1) is not finite)");
  expect_error("model --robot " + robot, "I_w_C = 1e+308 makes it non-finite");
}

}  // namespace
