// Chapter 2 reproduction: on the thesis's own matrices everything printed reproduces; on the
// kit's parameters the findings name the provenance and the inconsistencies.
#include "motobalance/study/chapter2.hpp"

#include <gtest/gtest.h>

#include "motobalance/study/reproduction.hpp"
#include "support/oracle.hpp"

namespace motobalance::study {
namespace {

Reproduction run(const plant::RobotSource& robot) {
  return reproduce(robot, builtin_thesis_study(), "built-in");
}

TEST(Chapter2, PrintedMatricesReproduceEveryPrintedValue) {
  const Reproduction r = run(plant::load_robot_file(testing::kSourceDir + "/robots/thesis-printed.toml"));
  size_t total = 0;
  for (const auto& g : r.chapter2.groups) {
    for (const auto& c : g.rows) {
      ++total;
      EXPECT_TRUE(c.within_rounding || c.truncated)
          << g.id << " " << c.quantity << " printed " << c.printed.text << " computed " << c.computed;
    }
  }
  EXPECT_GT(total, 50u);
}

TEST(Chapter2, KitParametersDifferWhereTheThesisUsedOtherParameters) {
  const Reproduction r = run(plant::builtin_robot());
  const auto find = [&](const std::string& id) -> const ComparisonGroup& {
    for (const auto& g : r.chapter2.groups)
      if (g.id == id) return g;
    throw std::runtime_error("no group " + id);
  };
  for (const auto& c : find("table_2_1").rows) EXPECT_TRUE(c.within_rounding) << c.quantity;
  // B(3): Table 2.1 gives 34.803, the thesis printed 34.7743.
  bool b3_differs = false;
  for (const auto& c : find("eq_2_14").rows)
    b3_differs |= c.quantity == "B(3)" && !c.within_rounding && !c.truncated;
  EXPECT_TRUE(b3_differs);
  ASSERT_GE(r.chapter2.findings.size(), 3u);
  // The findings are data: the provenance carries appendix .1's disc inertia m_w R^2 / 2 (R = 0.05 m)
  // and the count of entries off for Table 2.1; the A(3,3) finding the value the printed B implies.
  const auto* provenance = r.chapter2.findings[0].get<finding::PrintedProvenance>();
  ASSERT_NE(provenance, nullptr);
  EXPECT_DOUBLE_EQ(provenance->I_w_C, 0.5 * 0.0695 * 0.05 * 0.05);
  EXPECT_GT(provenance->table_off, 0);
  EXPECT_EQ(provenance->appendix_off, 0);
  ASSERT_TRUE(provenance->table_worst);
  EXPECT_EQ(provenance->table_worst->quantity, "B(3)");
  EXPECT_FALSE(provenance->appendix_worst);  // nothing beyond rounding
  const auto* a33 = r.chapter2.findings[1].get<finding::A33Inconsistent>();
  ASSERT_NE(a33, nullptr);
  EXPECT_EQ(a33->printed_A33, "-0.667");
  // A(3,3) = -(A_1/I_w^C) A(2,3) with A_1/I_w^C = -B(3)/B(2), from the printed appendix .2.
  EXPECT_NEAR(a33->implied_A33, 34.7743 / -1.0235 * 0.0194, 1e-12);
}

TEST(Chapter2, AppendixGeometryReproducesTheMatricesButNotA33) {
  plant::RobotSource s;
  s.robot = plant::appendix_geometry_robot();
  s.name = s.robot->name;
  const Reproduction r = run(s);
  for (const auto& g : r.chapter2.groups) {
    if (g.id != "appendix_2") continue;
    for (const auto& c : g.rows) {
      EXPECT_EQ(c.within_rounding || c.truncated, c.quantity != "A(3,3)") << c.quantity << " " << c.computed;
    }
  }
}

}  // namespace
}  // namespace motobalance::study
