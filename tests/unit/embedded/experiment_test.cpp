// The identification experiments' schedule (embedded/experiment.hpp): the PRBS is the maximal-length
// sequence, the wheel's phases come in their order and lengths, the balance excitation is ±level.
#include "motobalance/embedded/experiment.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace {

using motobalance::embedded::ExperimentKind;
using motobalance::embedded::ExperimentPlan;
using motobalance::embedded::ExperimentSchedule;
using motobalance::embedded::Prbs;

TEST(Prbs, HasTheMaximalPeriodAndIsBalanced) {
  // A 16-bit LFSR with primitive feedback visits every non-zero state once: its bit sequence
  // repeats after 2^16 - 1 bits and holds 2^15 ones and 2^15 - 1 zeros in a period.
  Prbs p;
  std::vector<bool> first(200);
  for (std::size_t i = 0; i < first.size(); ++i) first[i] = p.next();
  Prbs q;
  long period_ones = 0;
  for (long i = 0; i < 65535; ++i) period_ones += q.next() ? 1 : 0;
  EXPECT_EQ(period_ones, 32768);
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(q.next(), first[i]) << "bit " << i;
  // A shorter period would repeat earlier: no shift below 65535 reproduces the first 200 bits.
  Prbs r;
  std::vector<bool> seq(65535 + 200);
  for (std::size_t i = 0; i < seq.size(); ++i) seq[i] = r.next();
  for (long shift : {1L, 255L, 4095L, 21845L, 32767L}) {
    bool same = true;
    for (std::size_t i = 0; i < 200 && same; ++i) same = seq[i] == seq[i + static_cast<std::size_t>(shift)];
    EXPECT_FALSE(same) << "period divides " << shift;
  }
}

TEST(ExperimentSchedule, WheelRunsItsPhasesInOrder) {
  ExperimentPlan plan;
  ExperimentSchedule s(ExperimentKind::kWheel, plan, 0.01f);
  const uint32_t step = 100, prbs = 300, coast = 150;  // 1 s, 3 s, 1.5 s at 100 Hz
  ASSERT_EQ(s.ticks(), 4 * step + prbs + coast);
  std::set<float> prbs_levels;
  long switches = 0;
  float prev = 0.0f;
  for (uint32_t k = 0; k < s.ticks() + 5; ++k) {
    const float u = s.command(k);
    if (k < step) {
      EXPECT_EQ(u, 6.0f) << k;
    } else if (k < 2 * step) {
      EXPECT_EQ(u, -6.0f) << k;
    } else if (k < 3 * step) {
      EXPECT_EQ(u, 3.0f) << k;
    } else if (k < 4 * step) {
      EXPECT_EQ(u, 0.0f) << k;
    } else if (k < 4 * step + prbs) {
      prbs_levels.insert(u);
      const uint32_t j = k - 4 * step;
      if (j % 5 != 0) {
        EXPECT_EQ(u, prev) << "a bit lasts 5 ticks, k " << k;
      }
      if (j > 0 && u != prev) {
        ++switches;
      }
    } else {
      EXPECT_EQ(u, 0.0f) << k;
      EXPECT_EQ(s.finished(k), k >= s.ticks());
    }
    prev = u;
  }
  EXPECT_EQ(prbs_levels, (std::set<float>{-4.0f, 4.0f}));
  // 60 bits of a balanced sequence switch level about 30 times.
  EXPECT_GT(switches, 15);
  EXPECT_LT(switches, 45);
}

TEST(ExperimentSchedule, ReleaseIsMotorOffAndBalanceAddsPlusMinusLevel) {
  ExperimentPlan plan;
  ExperimentSchedule release(ExperimentKind::kRelease, plan, 0.01f);
  EXPECT_EQ(release.ticks(), 200u);
  for (uint32_t k = 0; k < 210; ++k) EXPECT_EQ(release.command(k), 0.0f);
  ExperimentSchedule balance(ExperimentKind::kBalance, plan, 0.01f);
  // The default plan: ±2 V, a new bit every tick (10 ms), for 20 s.
  EXPECT_EQ(balance.ticks(), 2000u);
  long positive = 0, changes = 0;
  float last = 0.0f;
  for (uint32_t k = 0; k < 2000; ++k) {
    const float u = balance.command(k);
    EXPECT_TRUE(u == 2.0f || u == -2.0f) << k;
    positive += u > 0 ? 1 : 0;
    changes += k > 0 && u != last ? 1 : 0;
    last = u;
  }
  EXPECT_NEAR(positive, 1000, 100);
  // One bit a tick: the level changes at about half the ticks (20 ms bits: at most a quarter).
  EXPECT_NEAR(changes, 1000, 100);
  EXPECT_EQ(balance.command(2000), 0.0f);
  ExperimentSchedule none(ExperimentKind::kNone, plan, 0.01f);
  EXPECT_EQ(none.ticks(), 0u);
  EXPECT_STREQ(motobalance::embedded::experiment_name(ExperimentKind::kWheel), "wheel");
  EXPECT_STREQ(motobalance::embedded::experiment_name(ExperimentKind::kRelease), "release");
  EXPECT_STREQ(motobalance::embedded::experiment_name(ExperimentKind::kBalance), "balance");
}

}  // namespace
