// The model of every shipped robot against GNU Octave's control package
// (tests/oracle/model_reference.m -> tests/oracle/data/model_<robot>.json).
#include "motobalance/study/model_analysis.hpp"

#include <gtest/gtest.h>

#include "motobalance/lti/conversions.hpp"
#include "support/oracle.hpp"

namespace motobalance::study {
namespace {

using testing::complex_of;
using testing::matrix_of;
using testing::rel_diff;
using testing::vector_of;

class ModelOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(ModelOracle, MatchesOctave) {
  const std::string robot = GetParam();
  const auto j = testing::load_oracle("model_" + robot + ".json");
  const ModelAnalysis m =
      analyze_model(plant::load_robot_file(testing::kSourceDir + "/robots/" + robot + ".toml"));
  constexpr double kTol = 1e-9;
  EXPECT_LT(rel_diff(m.matrices.A, matrix_of(j["A"])), kTol);
  EXPECT_LT(rel_diff(m.matrices.B, matrix_of(j["B"])), kTol);
  EXPECT_EQ(m.matrices.C, matrix_of(j["C"]));
  EXPECT_EQ(m.matrices.D, matrix_of(j["D"]));
  EXPECT_LT(rel_diff(m.matrices.F, matrix_of(j["F"])), kTol);
  EXPECT_LT(rel_diff(m.ctrb, matrix_of(j["ctrb"])), kTol);
  EXPECT_LT(rel_diff(m.obsv, matrix_of(j["obsv"])), kTol);
  EXPECT_EQ(m.ctrb_rank, j["ctrb_rank"].get<int>());
  EXPECT_EQ(m.obsv_rank, j["obsv_rank"].get<int>());
  EXPECT_LT(testing::multiset_rel_diff(m.poles, complex_of(j["poles"])), kTol);
  // Denominator coefficients (monic) to 1e-9 relative; the numerator's scale is its leading term.
  const Vector den = vector_of(j["tf"]["den"]), num = vector_of(j["tf"]["num"]);
  ASSERT_EQ(m.tf.den().size(), den.size());
  EXPECT_LT(rel_diff(m.tf.den(), den), kTol);
  ASSERT_EQ(m.tf.num().size(), num.size());
  EXPECT_LT((m.tf.num() - num).cwiseAbs().maxCoeff() / std::abs(num(0)), kTol);
  EXPECT_NEAR(m.zpk.gain(), j["zpk"]["gain"].get<double>(), kTol * std::abs(j["zpk"]["gain"].get<double>()));
  // Zeros: exactly at s = 0 for a parameter robot (Octave returns +-1e-16); compare in absolute
  // terms against the pole scale.
  const CVector z = complex_of(j["zeros"]);
  ASSERT_EQ(m.zeros.size(), z.size());
  const double scale = m.poles.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    EXPECT_LT(std::abs(m.zeros(i) - z(i)), std::max(kTol * std::abs(z(i)), 1e-13 * scale)) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ModelOracle,
                         ::testing::Values("arduino-kit-rev2", "appendix-geometry", "heavy-wheel",
                                           "thesis-printed"));

TEST(ModelAnalysis, ParameterRobotsHaveAZeroAtTheOrigin) {
  // Analytically a23 b3 = a33 b2, so the numerator of (2.16) has no constant term: G(0) = 0.
  for (const auto& p : {plant::kit_rev2(), plant::appendix_geometry_robot()}) {
    plant::RobotSource s;
    s.robot = p;
    s.name = p.name;
    const ModelAnalysis m = analyze_model(s);
    ASSERT_EQ(m.zeros.size(), 1);
    EXPECT_LT(std::abs(m.zeros(0)), 1e-14 * m.poles.cwiseAbs().maxCoeff());
  }
}

TEST(ModelAnalysis, RootLocusStartsAtPolesAndIsSymmetric) {
  const ModelAnalysis m = analyze_model(plant::builtin_robot());
  const auto& rl = m.root_locus;
  ASSERT_EQ(rl.gains(0), 0.0);
  EXPECT_LT(testing::multiset_rel_diff(rl.poles.col(0), m.poles), 1e-12);
  // Every column is closed under conjugation and branches move continuously.
  for (Eigen::Index j = 1; j < rl.gains.size(); ++j) {
    EXPECT_LT(testing::multiset_rel_diff(rl.poles.col(j), rl.poles.col(j).conjugate()), 1e-9);
  }
  // At the largest gain the finite branch has reached the zero.
  const Eigen::Index last = rl.gains.size() - 1;
  double nearest = 1e300;
  for (Eigen::Index b = 0; b < rl.poles.rows(); ++b)
    nearest = std::min(nearest, std::abs(rl.poles(b, last) - m.zeros(0)));
  EXPECT_LT(nearest, 0.1);
}

}  // namespace
}  // namespace motobalance::study
