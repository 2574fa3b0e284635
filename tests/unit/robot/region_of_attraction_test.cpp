// The region-of-attraction search (robot::region_of_attraction): the grid that cannot step over a
// failing band wider than its resolution, the confirmation and pooled check under noise with
// their stated test, the islands, the cap, and the statistical constant.
#include "motobalance/robot/region_of_attraction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/robot/robot_profile.hpp"

namespace motobalance::robot {
namespace {

constexpr double kDeg = 0.017453292519943295;

// A loop that the earlier 0.1° scan misjudged: it recovers up to 5.606° except from about [5.542°, 5.56°]
// (here [5.542°, 5.561°], so that no grid lean lies on an edge of the band up to rounding).
bool banded(double t, std::uint64_t) { return t < 5.542 * kDeg || (t > 5.561 * kDeg && t < 5.606 * kDeg); }

TEST(RegionOfAttraction, TheStatisticalConstantFollowsFromTheTwoLevels) {
  // 0.99^299 < 0.05 <= 0.99^298, computed here independently of the function.
  EXPECT_LT(std::pow(0.99, 299), 0.05);
  EXPECT_GT(std::pow(0.99, 298), 0.05);
  EXPECT_EQ(zero_failure_runs(0.01, 0.95), 299);
  EXPECT_EQ(RoaOptions{}.confirm_streams, 299);
  // 1 − 0.05^(1/299): just below 1 %; 10 runs bound it only at 25.9 % (the earlier verdict's 10 streams).
  EXPECT_NEAR(zero_failure_bound(299, 0.95), 1.0 - std::pow(0.05, 1.0 / 299.0), 1e-15);
  EXPECT_LT(zero_failure_bound(299, 0.95), 0.01);
  EXPECT_GT(zero_failure_bound(298, 0.95), 0.01);
  EXPECT_NEAR(zero_failure_bound(10, 0.95), 0.2589, 1e-4);
  // Other levels: (1 − 0.05)^n <= 0.1 from n = 45 (0.95^45 = 0.0994, 0.95^44 = 0.1047); a rate of
  // 0.5 at 0.75 needs exactly 2 runs (0.5^2 = 0.25: the bound is met with equality).
  EXPECT_EQ(zero_failure_runs(0.05, 0.90), 45);
  EXPECT_EQ(zero_failure_runs(0.5, 0.75), 2);
  EXPECT_THROW(zero_failure_runs(0.0, 0.95), InvalidArgument);
  EXPECT_THROW(zero_failure_runs(0.01, 1.0), InvalidArgument);
  EXPECT_THROW(zero_failure_bound(0, 0.95), InvalidArgument);
}

TEST(RegionOfAttraction, TheGridFindsAFailingBandWiderThanItsResolution) {
  const RegionOfAttraction r = region_of_attraction(banded);
  // The first grid lean of the band is 5.55° (5.54° still recovers): the roa is 5.54°, below 5.542°.
  EXPECT_NEAR(r.roa, 5.54 * kDeg, 1e-12);
  EXPECT_LT(r.roa, 5.542 * kDeg);
  EXPECT_NEAR(r.first_failure, 5.55 * kDeg, 1e-12);
  // Beyond the band it recovers again from 5.57° to 5.60°: an island, then nothing up to 12°.
  ASSERT_EQ(r.islands.size(), 1u);
  EXPECT_NEAR(r.islands[0].first, 5.57 * kDeg, 1e-12);
  EXPECT_NEAR(r.islands[0].second, 5.60 * kDeg, 1e-12);
  // Every grid lean below 12° once: 1199 runs, none of them confirmations (no noise).
  EXPECT_EQ(r.runs, 1199);
  EXPECT_EQ(r.confirmed_streams, 0);
  EXPECT_EQ(r.failure_bound, 0.0);
  // The old search scanned every 0.1° (then bisected between the last recovering scanned lean and
  // the first failing one): on that grid 5.5° and 5.6° both recover, the band lies between them and
  // the roa comes out at 5.606°, past the band. A 0.1° grid shows it: the band is not seen.
  RoaOptions coarse;
  coarse.resolution = 0.1 * kDeg;
  const RegionOfAttraction old = region_of_attraction(banded, coarse);
  EXPECT_NEAR(old.roa, 5.6 * kDeg, 1e-12);
  EXPECT_GT(old.roa, 5.56 * kDeg);
  EXPECT_TRUE(old.islands.empty());
}

TEST(RegionOfAttraction, TheUpperBoundEndsTheScans) {
  RoaOptions o;
  o.upper_bound = 5.58 * kDeg;
  const RegionOfAttraction r = region_of_attraction(banded, o);
  EXPECT_NEAR(r.roa, 5.54 * kDeg, 1e-12);
  EXPECT_EQ(r.scan_end, 5.58 * kDeg);
  ASSERT_EQ(r.islands.size(), 1u);  // 5.57° alone: 5.58° is not below the bound
  EXPECT_NEAR(r.islands[0].second, 5.57 * kDeg, 1e-12);
  EXPECT_EQ(r.runs, 557);  // leans 0.01° ... 5.57°
  // Every lean recovers: the roa is the last grid lean below the bound, first_failure the bound.
  const RegionOfAttraction all = region_of_attraction([](double, std::uint64_t) { return true; }, o);
  EXPECT_NEAR(all.roa, 5.57 * kDeg, 1e-12);
  EXPECT_EQ(all.first_failure, 5.58 * kDeg);
  // Nothing recovers: roa 0 at the first grid lean.
  const RegionOfAttraction none = region_of_attraction([](double, std::uint64_t) { return false; }, o);
  EXPECT_EQ(none.roa, 0.0);
  EXPECT_NEAR(none.first_failure, 0.01 * kDeg, 1e-15);
  EXPECT_TRUE(none.islands.empty());
}

// A synthetic noisy loop: from lean θ a run fails with probability p(θ), rising from 0 below 4°
// to 1 at 5° (p = ((θ − 4°)/1°)^2), decided by a hash of (θ, stream) so the search is repeatable.
double p_fail(double t) {
  const double x = (t / kDeg - 4.0);
  return x <= 0 ? 0.0 : std::min(1.0, x * x);
}
bool noisy(double t, std::uint64_t stream) {
  const auto k = static_cast<std::uint64_t>(std::llround(t / kDeg * 1000.0));
  RobotNoise n(RobotNoise::stream_key(k, stream));
  return n.uniform() >= p_fail(t);
}

TEST(RegionOfAttraction, UnderNoiseTheConfirmedEdgeSitsWhereFailuresAreRare) {
  RoaOptions o;
  o.noisy = true;
  o.upper_bound = 6.0 * kDeg;
  const RegionOfAttraction r = region_of_attraction(noisy, o);
  ASSERT_FALSE(r.capped);
  // Stream 0 alone goes past 4.1°, where p = 1 %: the confirmation has to bring it back.
  EXPECT_GT(r.first_failure, 4.1 * kDeg);
  // p(roa) < 1 % means roa < 4.1°; with 299 streams a lean where p >= 3 % (roa > 4.17°) passes with
  // probability below 0.97^299 = 1e-4, so the edge lies below it, and above 4° minus a few grid
  // leans (where p is 0 nothing can fail).
  EXPECT_LT(r.roa, 4.17 * kDeg);
  EXPECT_GE(r.roa, 4.0 * kDeg);
  EXPECT_LT(p_fail(r.roa), 0.03);
  EXPECT_EQ(r.confirmed_streams, 299);
  EXPECT_EQ(r.pooled_runs, 299);
  EXPECT_FALSE(r.failures.empty());
  EXPECT_EQ(r.restarts, static_cast<int>(r.failures.size()));
  EXPECT_LT(r.failure_bound, 0.01);
  // Every failure met lies at or above the edge found after it, and was really a failure.
  std::set<std::uint64_t> streams;
  for (const RoaFailure& f : r.failures) {
    EXPECT_GT(f.theta, r.roa);
    EXPECT_FALSE(noisy(f.theta, f.stream));
    EXPECT_GE(f.stream, 1u);
  }
  // The search is a function of `recovers` alone.
  const RegionOfAttraction again = region_of_attraction(noisy, o);
  EXPECT_EQ(again.roa, r.roa);
  EXPECT_EQ(again.runs, r.runs);
  // Without noise the same function is run under stream 0 alone: its edge is stream 0's.
  RoaOptions quiet = o;
  quiet.noisy = false;
  EXPECT_NEAR(region_of_attraction(noisy, quiet).roa, r.first_failure - 0.01 * kDeg, 1e-12);
}

// The pooled check finds a failure below the edge that the edge's own confirmation cannot see:
// a loop that fails at 2.00° under every stream but 0, and recovers everywhere else up to 3°.
TEST(RegionOfAttraction, ThePooledCheckMovesTheEdgeBelowAFailureBeneathIt) {
  const auto hole = [](double t, std::uint64_t s) {
    if (t >= 3.0 * kDeg - 1e-12) return false;
    return !(std::abs(t - 2.0 * kDeg) < 1e-9 && s != 0);
  };
  RoaOptions o;
  o.noisy = true;
  o.confirm_streams = 2000;  // a pooled check large enough to draw 2.00° (1 lean in 299) for sure
  const RegionOfAttraction r = region_of_attraction(hole, o);
  ASSERT_FALSE(r.capped);
  ASSERT_FALSE(r.failures.empty());
  EXPECT_NEAR(r.failures.front().theta, 2.0 * kDeg, 1e-12);
  EXPECT_GT(r.failures.front().stream, 2000u);  // a pooled stream, not a confirmation stream
  EXPECT_NEAR(r.roa, 1.99 * kDeg, 1e-12);
  EXPECT_EQ(r.pooled_runs, 2000);
  EXPECT_NEAR(r.first_failure, 3.0 * kDeg, 1e-12);
}

TEST(RegionOfAttraction, TheCapStopsTheSearchAndSaysSo) {
  // Every stream but 0 fails everywhere: each confirmation fails, c steps down until the cap.
  const auto only_stream0 = [](double t, std::uint64_t s) { return s == 0 && t < 3.0 * kDeg; };
  RoaOptions o;
  o.noisy = true;
  o.max_restarts = 5;
  const RegionOfAttraction r = region_of_attraction(only_stream0, o);
  EXPECT_TRUE(r.capped);
  EXPECT_EQ(r.restarts, 6);
  EXPECT_EQ(r.failures.size(), 6u);
  EXPECT_EQ(r.confirmed_streams, 0);
  EXPECT_NEAR(r.failures.front().theta, 2.99 * kDeg, 1e-12);
  EXPECT_NEAR(r.roa, 2.93 * kDeg, 1e-12);  // six failures: 2.99° ... 2.94°, the next candidate 2.93°
  o.max_restarts = 1000;
  const RegionOfAttraction all = region_of_attraction(only_stream0, o);
  EXPECT_FALSE(all.capped);
  EXPECT_EQ(all.roa, 0.0);  // no lean is confirmed
}

// Every field of two results.
void expect_same(const RegionOfAttraction& a, const RegionOfAttraction& b) {
  EXPECT_EQ(a.roa, b.roa);
  EXPECT_EQ(a.first_failure, b.first_failure);
  EXPECT_EQ(a.scan_end, b.scan_end);
  EXPECT_EQ(a.islands, b.islands);
  EXPECT_EQ(a.runs, b.runs);
  EXPECT_EQ(a.confirmed_streams, b.confirmed_streams);
  EXPECT_EQ(a.pooled_runs, b.pooled_runs);
  EXPECT_EQ(a.failure_bound, b.failure_bound);
  ASSERT_EQ(a.failures.size(), b.failures.size());
  for (std::size_t i = 0; i < a.failures.size(); ++i) {
    EXPECT_EQ(a.failures[i].theta, b.failures[i].theta) << i;
    EXPECT_EQ(a.failures[i].stream, b.failures[i].stream) << i;
  }
  EXPECT_EQ(a.restarts, b.restarts);
  EXPECT_EQ(a.capped, b.capped);
}

// The runs tried several at a time give the one-thread search exactly (the runs counted, the
// failures and their streams, the islands, the cap), though the tests after a block's failure ran
// too; an error is the one the one-thread search meets, not that of a discarded run after it.
TEST(RegionOfAttraction, ThreadsGiveTheSameSearch) {
  const auto hole = [](double t, std::uint64_t s) {
    if (t >= 3.0 * kDeg - 1e-12) return false;
    return !(std::abs(t - 2.0 * kDeg) < 1e-9 && s != 0);
  };
  const auto only_stream0 = [](double t, std::uint64_t s) { return s == 0 && t < 3.0 * kDeg; };
  for (const int threads : {2, 3, 8}) {
    RoaOptions o;
    o.noisy = true;
    o.upper_bound = 6.0 * kDeg;
    RoaOptions t = o;
    t.threads = threads;
    const RegionOfAttraction one = region_of_attraction(noisy, o);
    ASSERT_GT(one.restarts, 0);
    expect_same(region_of_attraction(noisy, t), one);
    const RegionOfAttraction band = region_of_attraction(banded, o);
    ASSERT_FALSE(band.islands.empty());
    expect_same(region_of_attraction(banded, t), band);
    o.confirm_streams = t.confirm_streams = 2000;
    expect_same(region_of_attraction(hole, t), region_of_attraction(hole, o));
    o.confirm_streams = t.confirm_streams = 299;
    o.max_restarts = t.max_restarts = 5;
    const RegionOfAttraction capped = region_of_attraction(only_stream0, o);
    ASSERT_TRUE(capped.capped);
    expect_same(region_of_attraction(only_stream0, t), capped);
    // A confirmation whose stream 1 fails at every candidate above 0.505°: the one-thread search
    // never runs stream 2 there (a block of streams 1 and 2 does, and must drop its error); at 0.50°
    // stream 1 passes and stream 2 throws, for any thread count.
    const auto throws_at_stream = [](double th, std::uint64_t s) {
      if (s == 2) throw InvalidArgument("stream 2 at " + std::to_string(std::lround(th / kDeg * 100.0)));
      return !(s == 1 && th > 0.505 * kDeg) && th < 1.0 * kDeg;
    };
    for (const int n : {1, threads}) {
      RoaOptions confirm;
      confirm.noisy = true;
      confirm.upper_bound = 2.0 * kDeg;
      confirm.max_restarts = 1000;
      confirm.threads = n;
      try {
        region_of_attraction(throws_at_stream, confirm);
        FAIL() << "stream 2 runs at 0.50°";
      } catch (const InvalidArgument& e) {
        EXPECT_STREQ(e.what(), "stream 2 at 50") << n;
      }
    }
  }
}

TEST(RegionOfAttraction, BadOptionsAreRefused) {
  const auto check = [](auto change) {
    RoaOptions o;
    change(o);
    EXPECT_THROW(region_of_attraction(banded, o), InvalidArgument);
  };
  check([](RoaOptions& o) { o.resolution = 0.0; });
  check([](RoaOptions& o) { o.resolution = 20.0 * kDeg; });
  check([](RoaOptions& o) { o.upper_bound = 0.005 * kDeg; });  // below the first grid lean
  check([](RoaOptions& o) { o.upper_bound = -1.0; });
  check([](RoaOptions& o) { o.fall_angle = std::nan(""); });
  check([](RoaOptions& o) {
    o.noisy = true;
    o.confirm_streams = 0;
  });
  check([](RoaOptions& o) { o.confidence = 1.0; });
  check([](RoaOptions& o) { o.max_restarts = -1; });
  check([](RoaOptions& o) { o.threads = 0; });
  EXPECT_THROW(region_of_attraction(RoaRecovers{}), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::robot
