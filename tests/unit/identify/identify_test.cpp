// identify() on logs the robot simulator made of robots unlike the kit: the groups recovered, their
// standard deviations, the groups kept from the prior and why.
#include "motobalance/identify/identify.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "motobalance/core/error.hpp"
#include "simulated_logs.hpp"

namespace motobalance::identify {
namespace {

using embedded::ExperimentKind;

std::vector<ExperimentLog> logs_of(const plant::RobotSource& truth, std::uint64_t seed, double theta0) {
  return {{plant::read_telemetry(testing::simulated_log(truth, ExperimentKind::kWheel, seed), "wheel.txt"),
           ExperimentKind::kWheel},
          {plant::read_telemetry(testing::simulated_log(truth, ExperimentKind::kRelease, seed + 1000, theta0),
                                 "release.txt"),
           ExperimentKind::kRelease}};
}

TEST(Identify, OneRobotFromAWheelAndAReleaseLog) {
  const plant::RobotSource truth = testing::random_robot(11);
  const GroupValues want = groups_of(truth);
  const auto t0 = std::chrono::steady_clock::now();
  const Identification id = identify(logs_of(truth, 5, 1.0 * testing::kDeg), plant::builtin_robot());
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (const GroupEstimate& g : id.groups) {
    std::printf("%-6s true %-12.6g est %-12.6g sd %-10.3g prior %-10.4g %s %s\n", g.key.c_str(),
                want[&g - id.groups.data()], g.value, g.sigma, g.prior, g.identified ? "identified" : "prior",
                g.reason.c_str());
  }
  for (const SignalFit& f : id.fits)
    std::printf("%s %s n=%zu sd %.3g expected %.3g explained %.6f %%\n", f.log.c_str(), f.signal.c_str(),
                f.samples, f.sigma, f.expected_sigma, f.variance_explained);
  std::printf("iterations %d, %.1f ms\n", id.iterations, ms);
  for (const Group k : {Group::kA, Group::kKe, Group::kU, Group::kAlpha}) {
    const GroupEstimate& g = id.groups[static_cast<std::size_t>(k)];
    EXPECT_TRUE(g.identified) << g.key;
    EXPECT_NEAR(g.value, want[static_cast<std::size_t>(k)], 0.02 * want[static_cast<std::size_t>(k)])
        << g.key;
  }
  EXPECT_FALSE(id.groups[static_cast<std::size_t>(Group::kGamma)].identified);
  EXPECT_FALSE(id.groups[static_cast<std::size_t>(Group::kDelay)].identified);
}

}  // namespace
}  // namespace motobalance::identify
