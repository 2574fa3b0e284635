// The accuracy and the coverage of identify() over seeded runs of eight robots unlike the kit
// (testing::random_robot: ±20 % per Table 2.1 parameter, Coulomb friction 0-3 mN m, driver limit
// 0.5-1 A), each run a wheel log and a release log the robot simulator made with the kit's sensor
// noise, quantization, IMU age, duty steps, delay and jitter, with the kit as the prior:
// - accuracy: each identified group within 2 % of the truth in at least 90 % of the runs (for c,
//   2 % of max(c, 1 mN m / I_w^kit): a friction near 0 has no relative accuracy);
// - coverage: the reported 1σ interval covers the truth in 68 % ± 7 % of the runs.
// 25 runs per robot (200 identifications) run in the suite; 200 per robot (1600) is a disabled test
// (--gtest_also_run_disabled_tests; several minutes).
// DISABLED_EightRobotsWithBalanceReducedCount adds a balance log (gamma and the delay too, the
// robots' delays unlike the kit's): docs/identification.md has its table. It is disabled for its
// cost alone (200 identifications of about 3.5 s each, some 12 minutes of one core, more than the
// whole suite's budget); it passes (--gtest_also_run_disabled_tests). It failed on alpha's coverage
// (53 %) until the release's IMU signals entered the covariance with their own information instead
// of the residuals' Newey-West estimate (ReleaseAlphaSigmaWithGammaKnownIsItsSpread, in the suite).
// The runs are tests/support/identify_runs.hpp's; `motobalance_identify_validation accuracy RUNS
// [--balance]` (bench/validation/) prints the same tables for any count, with the mean and RMS of
// the errors in units of the reported sigma.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/identify/identify.hpp"
#include "support/identify_runs.hpp"

namespace motobalance::identify {
namespace {

using embedded::ExperimentKind;

using testing::Tally;

// A balance log of `truth` (the firmware's plan). One whose command reached the rail (at
// the soft start's end, from the larger leans) is refused as clipped (check_log); it is run again,
// as on the robot, with another seed, and counted in `clipped`.
ExperimentLog balance_log(const plant::RobotSource& truth, std::uint64_t seed, double theta0,
                          const plant::RobotSource& prior, const IdentifyOptions& options, int& clipped) {
  for (std::uint64_t attempt = 0; attempt < 5; ++attempt) {
    ExperimentLog log{plant::read_telemetry(testing::simulated_log(truth, ExperimentKind::kBalance,
                                                                   seed + 1000 * attempt, theta0),
                                            "balance.txt"),
                      ExperimentKind::kBalance};
    try {
      check_log(log, prior, options.catch_angle);
      return log;
    } catch (const ParseError&) {
      ++clipped;
    }
  }
  throw std::runtime_error("five balance logs in a row clipped");
}

// With `balance`: each run a balance log too (seed + 13, from the release's lean with the sign
// flipped, the firmware's plan), the robots' delays unlike the kit's
// (testing::random_robot_with_delay).
std::array<Tally, kGroups> run_robots(int runs_per_robot, const IdentifyOptions& options = {},
                                      bool balance = false) {
  std::array<Tally, kGroups> tally{};
  const plant::RobotSource prior = plant::builtin_robot();
  const double c_floor = 1e-3 / prior.robot->I_w_C;
  double ms = 0;
  int n = 0, clipped = 0;
  for (std::uint64_t robot = 1; robot <= 8; ++robot) {
    const plant::RobotSource truth =
        balance ? testing::random_robot_with_delay(100 + robot) : testing::validation_robot(robot);
    const GroupValues want = groups_of(truth);
    for (int run = 0; run < runs_per_robot; ++run) {
      std::vector<ExperimentLog> logs = testing::validation_logs(truth, robot, run);
      if (balance) {
        const std::uint64_t seed = robot * 100000 + static_cast<std::uint64_t>(run);
        const double theta0 =
            (0.5 + 1.5 * static_cast<double>(run % 7) / 6.0) * testing::kDeg * (run % 2 ? 1 : -1);
        logs.push_back(balance_log(truth, seed + 13, -0.5 * theta0, prior, options, clipped));
      }
      const auto t0 = std::chrono::steady_clock::now();
      const Identification id = identify(logs, prior, options);
      ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ++n;
      testing::count_run(id, want, c_floor, tally);
    }
  }
  std::printf(
      "%d identifications, %.1f ms each on average (%d balance logs refused as clipped and run again)\n", n,
      ms / n, clipped);
  std::printf("%-6s %9s %11s %14s %10s\n", "group", "runs", "identified", "within 2 %", "1σ covers");
  for (std::size_t k = 0; k < kGroups; ++k) {
    const Tally& t = tally[k];
    if (t.identified == 0) {
      std::printf("%-6s %9d %11d %14s %10s\n", group_table()[k].key, t.runs, 0, "-", "-");
      continue;
    }
    std::printf("%-6s %9d %11d %13.1f%% %9.1f%%\n", group_table()[k].key, t.runs, t.identified,
                100.0 * t.within / t.identified, 100.0 * t.covered / t.identified);
  }
  return tally;
}

void check(const std::array<Tally, kGroups>& tally, bool balance = false) {
  std::vector<Group> groups{Group::kA, Group::kKe, Group::kC, Group::kU, Group::kAlpha};
  if (balance) {
    groups.push_back(Group::kGamma);
    groups.push_back(Group::kDelay);
  }
  for (const Group k : groups) {
    const Tally& t = tally[static_cast<std::size_t>(k)];
    const char* key = group_table()[static_cast<std::size_t>(k)].key;
    ASSERT_GT(t.identified, 0) << key;
    EXPECT_GE(static_cast<double>(t.within) / t.identified, 0.90) << key;
    const double coverage = static_cast<double>(t.covered) / t.identified;
    EXPECT_GE(coverage, 0.61) << key;
    EXPECT_LE(coverage, 0.75) << key;
  }
  // The delay no wheel or release log informs stays the prior's (gamma is fitted beside alpha in a
  // release and identified only when the release determines it to 10 %).
  if (!balance) {
    EXPECT_EQ(tally[static_cast<std::size_t>(Group::kDelay)].identified, 0);
  }
}

TEST(IdentifyAccuracy, EightRobots200Runs) { check(run_robots(25)); }

TEST(IdentifyAccuracy, DISABLED_EightRobotsFullCount) { check(run_robots(200)); }

// Without the jitter's share in the covariance the wheel's groups' intervals are far too short: the
// late and early command changes' slow effect on φ is what spreads their estimates.
TEST(IdentifyAccuracy, WithoutTheJitterShareTheWheelUndercovers) {
  IdentifyOptions o;
  o.jitter_covariance = false;
  const std::array<Tally, kGroups> t = run_robots(3, o);
  for (const Group g : {Group::kA, Group::kKe, Group::kU}) {
    const Tally& k = t[static_cast<std::size_t>(g)];
    EXPECT_LT(static_cast<double>(k.covered) / k.identified, 0.55)
        << group_table()[static_cast<std::size_t>(g)].key;
  }
}

// The same robots with a balance log beside the wheel's and the release's (and delays unlike the
// kit's): gamma and the delay too.
TEST(IdentifyAccuracy, DISABLED_EightRobotsWithBalanceReducedCount) { check(run_robots(25, {}, true), true); }

// A release alone with gamma held at the truth and the wheel's groups exact (the prior: the kit with
// the truth's groups): alpha's reported σ against its error over 8 robots × 24 runs. The release is
// 20-50 ticks long; the residuals' Newey-West estimate over 10 ticks of it fell short of the scores'
// spread (the initial state and the offsets, fitted, make the residuals orthogonal to the smooth
// responses that carry alpha): RMS error 1.9 σ, 43 % covered. The IMU's residuals are the sensor's
// independent draws, so their block of the sandwich is their own information (docs/identification.md,
// "alpha's σ with a balance log").
TEST(IdentifyAccuracy, ReleaseAlphaSigmaWithGammaKnownIsItsSpread) {
  IdentifyOptions o;
  o.held = {Group::kGamma};
  const plant::RobotSource kit = plant::builtin_robot();
  const auto ka = static_cast<std::size_t>(Group::kAlpha);
  double z2 = 0;
  int n = 0, covered = 0;
  for (std::uint64_t robot = 1; robot <= 8; ++robot) {
    const plant::RobotSource truth = testing::validation_robot(robot);
    const GroupValues want = groups_of(truth);
    const plant::RobotSource prior = robot_with_groups(kit, want);
    for (int run = 0; run < 24; ++run) {
      const Identification id = identify({testing::validation_logs(truth, robot, run)[1]}, prior, o);
      const GroupEstimate& g = id.groups[ka];
      ASSERT_TRUE(g.identified);
      const GroupEstimate& gamma = id.groups[static_cast<std::size_t>(Group::kGamma)];
      ASSERT_FALSE(gamma.identified);  // IdentifyOptions::held: kept at the prior (the truth's)
      ASSERT_EQ(gamma.value, gamma.prior);
      ASSERT_NE(gamma.reason.find("held"), std::string::npos) << gamma.reason;
      const double z = (g.value - want[ka]) / g.sigma;
      z2 += z * z;
      covered += std::abs(z) <= 1.0 ? 1 : 0;
      ++n;
    }
  }
  const double rms = std::sqrt(z2 / n);
  std::printf("alpha from a release with gamma known: RMS error %.2f σ, %d of %d covered\n", rms, covered, n);
  EXPECT_LT(rms, 1.3);
  EXPECT_GT(rms, 0.8);
  EXPECT_GE(static_cast<double>(covered) / n, 0.55);
  EXPECT_LE(static_cast<double>(covered) / n, 0.80);
}

// The coverage with the covariance of white residuals, (JᵀWJ)⁻¹: far below 68 % (the residuals are
// correlated from tick to tick), which is why identify() uses the Newey-West sandwich.
TEST(IdentifyAccuracy, WhiteResidualCovarianceUndercovers) {
  IdentifyOptions o;
  o.correlated_residuals = false;
  const std::array<Tally, kGroups> t = run_robots(3, o);
  const Tally& a = t[static_cast<std::size_t>(Group::kA)];
  EXPECT_LT(static_cast<double>(a.covered) / a.identified, 0.5);
}

}  // namespace
}  // namespace motobalance::identify
