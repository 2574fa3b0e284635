// The strict TOML value helpers shared by robot files and study files: every wrong value gets
// the one wording of docs/conventions.md, naming the key and the entry (1-based).
#include "motobalance/plant/toml_read.hpp"

#include <gtest/gtest.h>

#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/robot.hpp"

namespace motobalance::plant {
namespace {

namespace tr = toml_read;

// The message of the ParseError that `f` throws ("" when it throws none).
template <class F>
std::string message(F&& f) {
  try {
    f();
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

// The node `x` of the one-line TOML document "x = `value`".
struct Doc {
  explicit Doc(const std::string& value) : t(tr::parse("x = " + value + "\n", "t.toml")) {}
  const toml::node& x() const { return *t.get("x"); }
  toml::table t;
};

TEST(TomlRead, NumbersAreFiniteIntegersOrFloats) {
  EXPECT_EQ(tr::number(Doc("12").x(), "x"), 12.0);
  EXPECT_EQ(tr::number(Doc("-2.5e-3").x(), "x"), -2.5e-3);
  EXPECT_EQ(message([] { tr::number(Doc("inf").x(), "Kp"); }), "Kp is inf: it must be finite");
  EXPECT_EQ(message([] { tr::number(Doc("-inf").x(), "Kp"); }), "Kp is -inf: it must be finite");
  EXPECT_EQ(message([] { tr::number(Doc("nan").x(), "[robot] R_m"); }),
            "[robot] R_m is nan: it must be finite");
  EXPECT_EQ(message([] { tr::number(Doc("\"3\"").x(), "x"); }), "x must be a number");
  EXPECT_EQ(message([] { tr::number(Doc("true").x(), "x"); }), "x must be a number");
  EXPECT_EQ(message([] { tr::number(Doc("[1]").x(), "x"); }), "x must be a number");
}

// toml++ will not convert an integer beyond 2^53 to a double (it is not one exactly): that was
// "bad optional access"; every integer up to 2^53 in magnitude is read exactly.
TEST(TomlRead, IntegersBeyondTwoToThe53AreRefusedByName) {
  EXPECT_EQ(tr::number(Doc("9007199254740992").x(), "x"), 9007199254740992.0);
  EXPECT_EQ(tr::number(Doc("-9007199254740992").x(), "x"), -9007199254740992.0);
  EXPECT_EQ(message([] { tr::number(Doc("9007199254740993").x(), "[robot] m_r"); }),
            "[robot] m_r is the integer 9007199254740993: beyond +-2^53 = 9007199254740992 an integer is not "
            "exactly a double; write it as a float (e.g. 9.007199254740992e+15)");
  EXPECT_NE(message([] {
              tr::number(Doc("-9223372036854775808").x(), "x");
            }).find("x is the integer -9223372036854775808"),
            std::string::npos);
  EXPECT_NE(message([] { tr::vector(Doc("[1, 9223372036854775807]").x(), "Q"); }).find("Q[2] is the integer"),
            std::string::npos);
}

TEST(TomlRead, StringsTablesAndRequiredKeys) {
  EXPECT_EQ(tr::string(Doc("\"kit\"").x(), "name"), "kit");
  EXPECT_EQ(message([] { tr::string(Doc("3").x(), "name"); }), "name must be a string");
  const toml::table t = tr::parse("a = 1\n[b]\nc = 2\n", "t.toml");
  EXPECT_EQ(tr::number(tr::required(tr::table(t, "b", "what b is"), "c", "c"), "b.c"), 2.0);
  EXPECT_EQ(message([&] { tr::table(t, "a", "what a is"); }), "a must be a table (what a is)");
  EXPECT_EQ(message([&] { tr::table(t, "z", "what z is"); }), "z must be a table (what z is)");
  EXPECT_EQ(message([&] { tr::required(t, "d", "the d"); }), "missing the required key d (the d)");
}

TEST(TomlRead, MatricesAndVectorsNameTheEntry) {
  const Matrix m = tr::matrix(Doc("[[1, 2], [3, 4.5]]").x(), "A");
  EXPECT_EQ(m.rows(), 2);
  EXPECT_EQ(m(1, 1), 4.5);
  EXPECT_EQ(tr::vector(Doc("[1, 2, 3]").x(), "x_max")(2), 3.0);
  EXPECT_EQ(message([] { tr::matrix(Doc("[[1, 2], [3, nan]]").x(), "A"); }),
            "A[2][2] is nan: it must be finite");
  EXPECT_EQ(message([] { tr::matrix(Doc("[[1, 2], [3]]").x(), "A"); }), "A[2] has 1 entries, A[1] has 2");
  EXPECT_EQ(message([] { tr::matrix(Doc("[[1], \"2\"]").x(), "A"); }),
            "A[2] must be a non-empty array of numbers");
  EXPECT_EQ(message([] { tr::matrix(Doc("[]").x(), "A"); }), "A must be a non-empty array of rows");
  EXPECT_EQ(message([] { tr::matrix(Doc("[[1, \"b\"]]").x(), "A"); }), "A[1][2] must be a number");
  EXPECT_EQ(message([] { tr::vector(Doc("[1, inf]").x(), "v"); }), "v[2] is inf: it must be finite");
  EXPECT_EQ(message([] { tr::vector(Doc("3").x(), "v"); }), "v must be a non-empty array of numbers");
}

TEST(TomlRead, ComplexVectorsTakeNumbersAndPairs) {
  const CVector p = tr::complex_vector(Doc("[-1, [-2, 0.5]]").x(), "poles");
  EXPECT_EQ(p(0), Complex(-1, 0));
  EXPECT_EQ(p(1), Complex(-2, 0.5));
  EXPECT_EQ(message([] { tr::complex_vector(Doc("[[-2, nan]]").x(), "poles"); }),
            "poles[1][2] is nan: it must be finite");
  EXPECT_EQ(message([] { tr::complex_vector(Doc("[[1, 2, 3]]").x(), "poles"); }),
            "poles[1] must be a number or a pair [re, im]");
}

TEST(TomlRead, SyntaxErrorsNameTheFileAndLine) {
  const std::string m = message([] { tr::parse("a = 1\nb = \n", "t.toml"); });
  EXPECT_EQ(m.rfind("t.toml: TOML syntax error at line 2", 0), 0u) << m;
}

// Robot files read their values with these helpers: the file and table are prefixed, and a
// non-finite value is refused wherever it stands (parameters, matrices, hardware tables).
TEST(TomlRead, RobotFilesUseTheSameChecks) {
  const auto robot_error = [](const std::string& text) {
    return message([&] { parse_robot_file(text, "r.toml"); });
  };
  const std::string model = "[model]\nA = [[0, 1], [2, 3]]\nB = [[0], [1]]\nC = [[1, 0]]\nD = [[0]]\n";
  EXPECT_EQ(robot_error("[model]\nA = [[0, inf], [2, 3]]\nB = [[0], [1]]\nC = [[1, 0]]\nD = [[0]]\n"),
            "r.toml: [model] A[1][2] is inf: it must be finite");
  EXPECT_EQ(robot_error(model + "V_max = nan\n"), "r.toml: [model] V_max is nan: it must be finite");
  EXPECT_EQ(robot_error(model + "name = 3\n"), "r.toml: [model] name must be a string");
  EXPECT_EQ(robot_error(model + "[timing]\nts = inf\n"), "r.toml: [timing] ts is inf: it must be finite");
  EXPECT_EQ(robot_error(model + "[timing]\nts = \"fast\"\n"), "r.toml: [timing] ts must be a number");
  EXPECT_EQ(robot_error(model + "G = [[1]]\n").rfind("r.toml: [model]: unknown key 'G'", 0), 0u);
  EXPECT_EQ(robot_error(model + "[sensor]\n").rfind("r.toml: unknown table [sensor]", 0), 0u);
}

}  // namespace
}  // namespace motobalance::plant
