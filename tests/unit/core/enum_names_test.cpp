#include "motobalance/core/enum_names.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

namespace motobalance {
namespace {

// A table in an order other than the enumerators' so that a lookup by position would fail.
enum class Fruit { kApple, kPear, kPlum, kFig };
constexpr EnumNames<Fruit, 3> kFruitNames{
    {{Fruit::kPlum, "plum"}, {Fruit::kApple, "apple"}, {Fruit::kPear, "pear"}}};

TEST(EnumNames, EveryValueRoundTripsThroughItsWord) {
  for (const Fruit f : {Fruit::kApple, Fruit::kPear, Fruit::kPlum}) {
    const std::optional<Fruit> back = parse_as(kFruitNames, name_of(kFruitNames, f));
    ASSERT_TRUE(back.has_value()) << static_cast<int>(f);
    EXPECT_EQ(*back, f);
  }
  EXPECT_STREQ(name_of(kFruitNames, Fruit::kApple), "apple");
  EXPECT_STREQ(name_of(kFruitNames, Fruit::kPlum), "plum");
  EXPECT_EQ(parse_as(kFruitNames, "pear"), Fruit::kPear);
}

TEST(EnumNames, WorksAtCompileTime) {
  static_assert(parse_as(kFruitNames, "apple") == Fruit::kApple);
  static_assert(std::string_view(name_of(kFruitNames, Fruit::kPear)) == "pear");
  static_assert(index_of(kFruitNames, Fruit::kApple) == 1);
  SUCCEED();
}

TEST(EnumNames, AnUnknownWordIsNullopt) {
  EXPECT_EQ(parse_as(kFruitNames, "fig"), std::nullopt);
  EXPECT_EQ(parse_as(kFruitNames, ""), std::nullopt);
  EXPECT_EQ(parse_as(kFruitNames, "Apple"), std::nullopt);   // exact: case counts
  EXPECT_EQ(parse_as(kFruitNames, "apples"), std::nullopt);  // no prefix match
  EXPECT_EQ(parse_as(kFruitNames, "appl"), std::nullopt);
}

TEST(EnumNames, AValueOutsideTheTableIsNamedQuestionMarkAndHasNoIndex) {
  EXPECT_STREQ(name_of(kFruitNames, Fruit::kFig), "?");
  EXPECT_EQ(index_of(kFruitNames, Fruit::kFig), 3U);
  EXPECT_EQ(index_of(kFruitNames, Fruit::kPlum), 0U);
  EXPECT_EQ(index_of(kFruitNames, Fruit::kPear), 2U);
}

TEST(EnumNames, ListsTheAcceptedWordsInTheTablesOrder) {
  EXPECT_EQ(words_of(kFruitNames), (std::vector<std::string>{"plum", "apple", "pear"}));
  EXPECT_EQ(alternatives(kFruitNames), "plum, apple or pear");
  EXPECT_EQ(alternatives(std::vector<std::string>{}), "");
  EXPECT_EQ(alternatives(std::vector<std::string>{"a"}), "a");
  EXPECT_EQ(alternatives(std::vector<std::string>{"a", "b"}), "a or b");
  EXPECT_EQ(alternatives(std::vector<std::string>{"a", "b", "c", "d"}), "a, b, c or d");
}

}  // namespace
}  // namespace motobalance
