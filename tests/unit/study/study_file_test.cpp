// Study files as users write them: unknown keys and tables are errors (with the nearest known
// key), value errors name the file, the design and the key as written (1-based), printed values
// are optional, and a robot whose model overflows is told which values do it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::study {
namespace {

// The message of the error that reproducing `text` (as s.toml, on the kit) raises, "" for none.
template <class E = ParseError>
std::string error_of(const std::string& text) {
  try {
    reproduce(plant::builtin_robot(), text, "s.toml");
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

const std::string kLqr = "[[design]]\nid = \"q\"\nkind = \"lqr\"\nwindow = 0.05\n";

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(StudyFile, UnknownKeysAndTablesAreErrorsWithTheNearestKnownOne) {
  std::string m = error_of("[study]\ntss = 0.005\n");
  EXPECT_TRUE(has(m, "s.toml: [study]: unknown key 'tss' (did you mean 'ts'?")) << m;
  m = error_of("[stduy]\nts = 0.005\n");
  EXPECT_TRUE(has(m, "s.toml: unknown table [stduy] (did you mean [study]?")) << m;
  m = error_of("[printed.\"eq_2_41\"]\nA = \"1\"\n");
  EXPECT_TRUE(has(m, "s.toml: [printed]: unknown table [eq_2_41]")) << m;
  m = error_of("[printed.\"eq_2_14\"]\nAA = \"1\"\n");
  EXPECT_TRUE(has(m, "s.toml: [printed.eq_2_14]: unknown key 'AA' (did you mean 'A'?")) << m;
  // Nothing near: no suggestion, but the known keys.
  m = error_of("[study]\nfrobnicate = 1\n");
  EXPECT_TRUE(has(m, "unknown key 'frobnicate' (known: name, grid, ts)")) << m;
  m = error_of(kLqr + "Q = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\nR = [[1]]\nbryson = { xmax = [1, 2, 3] }\n");
  EXPECT_TRUE(has(m, "s.toml: design 'q': bryson: unknown key 'xmax' (did you mean 'x_max'?")) << m;
  m = error_of(
      kLqr +
      "Q = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\nR = [[1]]\n[design.printed]\n\"impulse.theta.mni\" = \"1\"\n");
  EXPECT_TRUE(has(
      m, "s.toml: design 'q': printed: unknown key 'impulse.theta.mni' (did you mean 'impulse.theta.min'?"))
      << m;
  m = error_of("[[design]]\nid = \"p\"\nkind = \"pid\"\nKp = -1\npidtune = { wc = 20, pm = 60 }\n");
  EXPECT_TRUE(has(m, "s.toml: design 'p': pidtune: unknown key 'pm'")) << m;
  m = error_of("[[design]]\nid = \"p\"\nkind = \"pid\"\nthesis = 3\n");
  EXPECT_TRUE(has(m, "s.toml: design 'p': thesis must be a string")) << m;
}

TEST(StudyFile, ValueErrorsNameTheFileTheDesignAndTheKey) {
  const std::string I3 = "Q = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n";
  const std::pair<std::string, std::string> cases[] = {
      {kLqr + "Q = [[1, 2, 0], [0, 1, 0], [0, 0, 1]]\nR = [[1]]\n", "s.toml: design 'q': Q is not symmetric"},
      {kLqr + "Q = [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]\nR = [[1]]\n",
       "s.toml: design 'q': Q is not positive semidefinite: its smallest eigenvalue -1"},
      {kLqr + I3 + "R = [[0]]\n", "s.toml: design 'q': R is not positive definite"},
      {kLqr + I3 + "R = [[nan]]\n", "s.toml: design 'q': R[1][1] is nan: it must be finite"},
      {kLqr + "bryson = { x_max = [0.1, -2, 300], u_max = [12] }\n",
       "s.toml: design 'q': bryson.x_max[2] is -2: it must be positive"},
      {"[[design]]\nid = \"pl\"\nkind = \"place\"\npoles = [-1, nan, -3]\n",
       "s.toml: design 'pl': poles[2] is nan: it must be finite"},
      {"[[design]]\nid = \"pl\"\nkind = \"place\"\npoles = [-1, [-2, 1], [-2, -1, 0]]\n",
       "s.toml: design 'pl': poles[3] must be a number or a pair [re, im]"},
      {"[[design]]\nid = \"p\"\nkind = \"pid\"\nKp = inf\n",
       "s.toml: design 'p': Kp is inf: it must be finite"},
      {"[[design]]\nid = \"p\"\nkind = \"pid\"\nKp = -1\nwindow = 0\n",
       "s.toml: design 'p': window is 0: it must be positive"},
      {"[[design]]\nid = \"p\"\nkind = \"pid\"\nKp = -1\npidtune = { wc = -20, pm_deg = 60 }\n",
       "s.toml: design 'p': pidtune.wc is -20: it must be positive"},
      {"[[design]]\nid = \"p\"\nkind = \"pid\"\nKp = -1\n[design.printed]\n\"impulse.theta.min\" = \"1,5\"\n",
       "s.toml: design 'p': printed.impulse.theta.min: printed value '1,5' is not a number"},
      {"[study]\ngrid = -0.01\n", "s.toml: [study]: grid is -0.01: it must be positive"},
      {"[printed.\"eq_2_14\"]\nA = [[\"1\", \"2\"], [\"3\"]]\n",
       "s.toml: [printed.eq_2_14]: A[2] has 1 entries, A[1] has 2"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string m = error_of(text);
    EXPECT_TRUE(has(m, expected)) << text << "\n" << m;
  }
}

TEST(StudyFile, SizesThatDoNotFitTheModelNameTheKey) {
  std::string m = error_of<DimensionError>(kLqr + "Q = [[1, 0], [0, 1]]\nR = [[1]]\n");
  EXPECT_TRUE(has(m, "s.toml: design 'q': Q is 2x2: one row and column per state, so it must be 3x3")) << m;
  m = error_of<DimensionError>("[[design]]\nid = \"pl\"\nkind = \"place\"\npoles = [-1, -2]\n");
  EXPECT_TRUE(has(m, "s.toml: design 'pl': poles has 2 entries: one per state of the model, so it needs 3"))
      << m;
  m = error_of<DimensionError>(kLqr + "bryson = { x_max = [0.1, 2], u_max = [12] }\n");
  EXPECT_TRUE(has(m, "s.toml: design 'q': bryson.x_max has 2 entries")) << m;
}

TEST(StudyFile, ErrorsOfTheDesignStepNameTheDesign) {
  // Two poles at one place with a single input: no placement exists.
  const std::string m = error_of<NoSolution>(
      "[[design]]\nid = \"twice\"\nkind = \"place\"\nwindow = 0.05\npoles = [-1, -1, -2]\n");
  EXPECT_TRUE(has(m, "s.toml: design 'twice': place:")) << m;
}

TEST(StudyFile, AWindowBelowTheGridStepIsAnError) {
  const std::string m = error_of(
      "[study]\ngrid = 0.01\n[[design]]\nid = \"p\"\nkind = \"pid\"\nKp = -300\n"
      "Kd = -25\nwindow = 0.005\n");
  EXPECT_TRUE(has(m, "s.toml: design 'p': window is 0.005 s: it must be at least the grid step")) << m;
}

// A hand-written study without a single printed value: no comparison groups, nothing compared,
// the designs and their findings computed as usual.
TEST(StudyFile, PrintedValuesAreOptional) {
  const Reproduction r =
      reproduce(plant::builtin_robot(),
                "[study]\nname = \"mine\"\n[[design]]\nid = \"q\"\nkind = \"lqr\"\nwindow = 1\n"
                "Q = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\nR = [[0.01]]\n",
                "mine.toml");
  EXPECT_EQ(r.study_name, "mine");
  EXPECT_TRUE(r.chapter2.groups.empty());
  EXPECT_TRUE(r.zn_comparisons.empty());
  ASSERT_EQ(r.designs.size(), 1u);
  EXPECT_TRUE(r.designs[0].comparisons.empty());
  EXPECT_EQ(r.designs[0].summary().K.cols(), 3);
  EXPECT_EQ(r.designs[0].summary().stability, analysis::Stability::kStable);
}

// Values that pass the positivity check but overflow the model: the message names them. I_w_C =
// 1e308 makes J = A_1 - I_w_C cancel to 0 (A(2, 1) = inf); R_m = 1e-300 and K_e = 1e300 make B or
// A(3, 3) near 1e300, and the controllability matrix overflows.
TEST(StudyFile, ARobotThatOverflowsTheModelNamesTheValues) {
  for (const auto& [key, value] :
       {std::pair<const char*, double>{"I_w_C", 1e308}, {"R_m", 1e-300}, {"K_e", 1e300}}) {
    plant::RobotSource s = plant::builtin_robot();
    s.origin = "big.toml";
    for (const auto& info : plant::parameter_table())
      if (std::string(info.key) == key) (*s.robot).*info.member = value;
    std::string m;
    try {
      analyze_model(s);
    } catch (const InvalidArgument& e) {
      m = e.what();
    }
    EXPECT_TRUE(has(m, "big.toml: [robot]: the model is not finite (")) << key << ": " << m;
    EXPECT_TRUE(has(m, fmt::format("{} = {} makes it non-finite", key, value))) << key << ": " << m;
  }
}

}  // namespace
}  // namespace motobalance::study
