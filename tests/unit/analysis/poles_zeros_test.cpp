// nearest_match: the greedy matching the placement error, the root-locus branches and the
// printed-pole comparisons share.
#include "motobalance/analysis/poles_zeros.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace motobalance::analysis {
namespace {

TEST(NearestMatch, EachTargetTakesTheNearestFreeCandidate) {
  const CVector targets{{Complex(-1.0, 0.0), Complex(-10.0, 2.0), Complex(-10.0, -2.0)}};
  const CVector candidates{{Complex(-10.1, -2.0), Complex(-0.9, 0.0), Complex(-9.9, 2.1)}};
  EXPECT_EQ(nearest_match(targets, candidates), (std::vector<Eigen::Index>{1, 2, 0}));
}

// Greedy, not optimal: the first target takes the candidate the second one is closer to.
TEST(NearestMatch, GreedyInTargetOrderAndFirstOnTies) {
  const CVector targets{{Complex(0.0, 0.0), Complex(0.9, 0.0)}};
  const CVector candidates{{Complex(1.0, 0.0), Complex(-1.5, 0.0)}};
  EXPECT_EQ(nearest_match(targets, candidates), (std::vector<Eigen::Index>{0, 1}));
  const CVector tie{{Complex(1.0, 0.0), Complex(-1.0, 0.0)}};
  EXPECT_EQ(nearest_match(CVector::Zero(1), tie), (std::vector<Eigen::Index>{0}));
}

TEST(NearestMatch, MoreTargetsThanCandidatesGiveMinusOne) {
  const CVector targets{{Complex(1.0, 0.0), Complex(2.0, 0.0), Complex(3.0, 0.0)}};
  const CVector candidates{{Complex(2.1, 0.0)}};
  EXPECT_EQ(nearest_match(targets, candidates), (std::vector<Eigen::Index>{0, -1, -1}));
  EXPECT_TRUE(nearest_match(CVector(0), candidates).empty());
}

}  // namespace
}  // namespace motobalance::analysis
