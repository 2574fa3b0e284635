// The groups of a robot file and the robot file of given groups.
#include "motobalance/identify/groups.hpp"

#include <gtest/gtest.h>

#include "motobalance/core/error.hpp"
#include "motobalance/identify/identify.hpp"
#include "simulated_logs.hpp"

namespace motobalance::identify {
namespace {

std::size_t at(Group g) { return static_cast<std::size_t>(g); }

TEST(IdentifyGroups, KitGroupsFromTable21) {
  // Table 2.1 by hand: K_t/R_m = 0.019/6.48; I_w = 8.68e-5; A_1 = 0.2948*0.065^2 + 0.0695*0.13^2
  // + 4.46e-4 + 8.68e-5 = 2.9529e-3; J = A_1 - I_w; B_1 = 0.2948*0.065 + 0.0695*0.13 = 0.028197.
  const GroupValues g = groups_of(plant::builtin_robot());
  const double km = 0.019 / 6.48;
  const double A1 = 0.2948 * 0.065 * 0.065 + 0.0695 * 0.13 * 0.13 + 4.46e-4 + 8.68e-5;
  const double J = A1 - 8.68e-5;
  EXPECT_NEAR(g[at(Group::kA)], km / 8.68e-5, 1e-12 * g[at(Group::kA)]);
  EXPECT_NEAR(g[at(Group::kA)], 33.78, 0.01);
  EXPECT_DOUBLE_EQ(g[at(Group::kKe)], 0.019);
  EXPECT_DOUBLE_EQ(g[at(Group::kC)], 0.0);         // the kit's default: no Coulomb friction
  EXPECT_DOUBLE_EQ(g[at(Group::kU)], 6.48 * 1.0);  // R_m * 1 A
  EXPECT_NEAR(g[at(Group::kAlpha)], 9.81 * 0.028197 / J, 1e-9);
  EXPECT_NEAR(g[at(Group::kGamma)], km / J, 1e-12);
  EXPECT_NEAR(g[at(Group::kDelay)], 0.0007 + 0.0002, 1e-15);
}

TEST(IdentifyGroups, RobotWithGroupsHasThem) {
  const plant::RobotSource prior = plant::builtin_robot();
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const GroupValues want = groups_of(testing::random_robot(seed));
    const GroupValues got = groups_of(robot_with_groups(prior, want));
    for (std::size_t i = 0; i < kGroups; ++i)
      EXPECT_NEAR(got[i], want[i], 1e-12 * std::max(1.0, want[i])) << i;
  }
}

TEST(IdentifyGroups, TwoPriorsWithTheSameGroupsPredictTheSameLog) {
  // Two priors whose wheel mass and length differ but whose groups agree give the same outputs.
  const plant::RobotSource truth = testing::random_robot(3);
  plant::RobotSource other = plant::builtin_robot();
  other.robot->m_w *= 1.3;
  other.robot->l_AC *= 0.9;
  // (K_t and R_m stay: the rail's sag, V_m (V_m - K_e w) = R_m P_avail, depends on R_m itself, which the
  // groups do not fix; within the boost's power the outputs depend on the groups alone.)
  const GroupValues g = groups_of(truth);
  const plant::RobotSource a = robot_with_groups(plant::builtin_robot(), g);
  const plant::RobotSource b = robot_with_groups(other, g);
  EXPECT_NE(a.robot->m_r, b.robot->m_r);
  for (const auto kind : {embedded::ExperimentKind::kWheel, embedded::ExperimentKind::kRelease}) {
    ExperimentLog log{plant::read_telemetry(testing::simulated_log(truth, kind, 7), "sim.txt"), kind};
    const PredictedLog pa = predict_log(log, a, g, 0.02, 0.0);
    const PredictedLog pb = predict_log(log, b, g, 0.02, 0.0);
    ASSERT_EQ(pa.phi.size(), pb.phi.size());
    for (std::size_t k = 0; k < pa.phi.size(); ++k) {
      EXPECT_NEAR(pa.phi[k], pb.phi[k], 1e-9 * (1 + std::abs(pa.phi[k])));
      EXPECT_NEAR(pa.theta[k], pb.theta[k], 1e-12);
    }
  }
}

TEST(IdentifyGroups, ImpossibleGroupsAreRefused) {
  GroupValues g = groups_of(plant::builtin_robot());
  g[at(Group::kA)] = -1;
  EXPECT_THROW(robot_with_groups(plant::builtin_robot(), g), InvalidArgument);
  g = groups_of(plant::builtin_robot());
  g[at(Group::kAlpha)] *= 0.2;  // B_1 below the wheel's own m_w l_AC
  EXPECT_THROW(robot_with_groups(plant::builtin_robot(), g), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::identify
