// Printed values: rounding, truncation and root matching.
#include "motobalance/study/printed.hpp"

#include <gtest/gtest.h>

#include "motobalance/core/error.hpp"

namespace motobalance::study {
namespace {

TEST(Printed, HalfUnitOfTheLastDigit) {
  EXPECT_DOUBLE_EQ(parse_printed("96.52").half_unit, 0.005);
  EXPECT_DOUBLE_EQ(parse_printed("-1.0235").half_unit, 0.00005);
  EXPECT_DOUBLE_EQ(parse_printed("4.46e-4").half_unit, 0.5e-6);
  // Trailing zeros of an integer are placeholders (MATLAB's 1.6899e+05 written as 168990).
  EXPECT_DOUBLE_EQ(parse_printed("130000").half_unit, 5000);
  EXPECT_DOUBLE_EQ(parse_printed("168990").half_unit, 5);
  EXPECT_EQ(parse_printed("168990").decimals, -1);
  EXPECT_DOUBLE_EQ(parse_printed("-7760").half_unit, 5);
  EXPECT_DOUBLE_EQ(parse_printed("549").half_unit, 0.5);
  EXPECT_DOUBLE_EQ(parse_printed("0").half_unit, 0.5);
  EXPECT_DOUBLE_EQ(parse_printed("190.0").half_unit, 0.05);
  EXPECT_TRUE(compare("L(2)", parse_printed("168990"), 168988.0).within_rounding);
  EXPECT_FALSE(compare("L(2)", parse_printed("168990"), 169524.0).within_rounding);
  EXPECT_DOUBLE_EQ(parse_printed("4.46e-4").value, 4.46e-4);
  EXPECT_THROW(parse_printed("1,5"), ParseError);
  EXPECT_THROW(parse_printed(""), ParseError);
}

TEST(Printed, RoundingAndTruncation) {
  const auto p = parse_printed("96.524");
  EXPECT_TRUE(compare("x", p, 96.5244).within_rounding);
  const Comparison c = compare("x", p, 96.5248);  // rounds to 96.525, truncates to 96.524
  EXPECT_FALSE(c.within_rounding);
  EXPECT_TRUE(c.truncated);
  EXPECT_FALSE(compare("x", p, 96.5252).truncated);
  const Comparison n = compare("x", parse_printed("-0.0078"), -0.00786818);
  EXPECT_TRUE(n.truncated);
  EXPECT_NEAR(n.deviation, -0.00006818, 1e-12);
}

// Table 4.7: "160" is not 169 cut off (its zero is a placeholder, only rounding applies), and
// "190" is 193 rounded to the tens.
TEST(Printed, PlaceholderZerosAreRoundedNotTruncated) {
  const Comparison c = compare("x", parse_printed("160"), 169.0);
  EXPECT_FALSE(c.within_rounding);
  EXPECT_FALSE(c.truncated);
  EXPECT_TRUE(compare("x", parse_printed("190"), 193.1).within_rounding);
  EXPECT_TRUE(compare("x", parse_printed("199"), 199.96).truncated);
}

TEST(Printed, RootsAreMatchedToTheNearest) {
  PrintedMatrix printed{{parse_printed("9.816")}, {parse_printed("-9.835")}, {parse_printed("-0.6475")}};
  CVector roots(3);
  roots << Complex(-0.64752, 0), Complex(9.81557, 0), Complex(-9.83505, 0);
  const auto rows = compare_roots("pole", printed, roots);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) EXPECT_TRUE(r.within_rounding) << r.quantity << " " << r.computed;
  CVector complex_roots(3);
  complex_roots << Complex(9.816, 0.3), Complex(-9.835, 0), Complex(-0.6475, 0);
  EXPECT_FALSE(compare_roots("pole", printed, complex_roots)[0].within_rounding);
}

TEST(Printed, StudyTablesParse) {
  const auto v = PrintedValues::parse(
      "[printed.\"eq\"]\nA = [[\"1\", \"2\"], [\"3\", \"4.5\"]]\nv = [\"1\", \"2\"]\ns = \"7\"\n", "t");
  EXPECT_EQ(v.at("eq.A").size(), 2u);
  EXPECT_EQ(v.at("eq.v").size(), 2u);
  EXPECT_EQ(v.at("eq.v")[0].size(), 1u);
  EXPECT_EQ(v.at("eq.s")[0][0].value, 7.0);
  EXPECT_THROW(v.at("eq.missing"), InvalidArgument);
  EXPECT_THROW(PrintedValues::parse("[printed.\"eq\"]\nA = [1, 2]\n", "t"), ParseError);
}

}  // namespace
}  // namespace motobalance::study
