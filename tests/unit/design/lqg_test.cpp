// lqg: the thesis's LQG designs (§5.3, appendix .6), the structure of (5.16), discrete time.
#include "motobalance/design/lqg.hpp"

#include <gtest/gtest.h>

#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "design_fixtures.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/compensator.hpp"

namespace motobalance::design {
namespace {

using testing::Motorcycle;
using testing::rel_diff;
using testing::to_matrix;

const Matrix kQb = Vector{{100.0, 0.25, 1e-5}}.asDiagonal();

// LQG case 1: K of (4.30) with the filter of (5.17)/(5.18); closed loop (5.16).
TEST(LqgThesis, CaseOneGainsAndStructure) {
  const Motorcycle mc;
  const lti::StateSpace sys(mc.A, mc.B, mc.C, mc.D);
  const LqgResult g =
      lqg(sys, kQb, Matrix::Constant(1, 1, 6.9e-5), Vector{{1e-5, 1e-4, 1e-4}}.asDiagonal().toDenseMatrix(),
          Matrix::Constant(1, 1, 1e-7));
  EXPECT_NEAR(g.K(0, 0), -1391.8, 0.1);
  EXPECT_NEAR(g.K(0, 1), -93.5, 0.1);
  EXPECT_NEAR(g.L(0, 0), 22.25, 0.01);
  EXPECT_NEAR(g.L(2, 0), -175.61, 0.01);
  const lti::StateSpace& cl = g.closed_loop;
  ASSERT_EQ(cl.nx(), 6);
  ASSERT_EQ(cl.nu(), 4);  // [w; v]
  ASSERT_EQ(cl.ny(), 6);
  const Matrix I = Matrix::Identity(3, 3);
  EXPECT_EQ(cl.A().topLeftCorner(3, 3), mc.A - mc.B * g.K);
  EXPECT_EQ(cl.A().topRightCorner(3, 3), mc.B * g.K);
  EXPECT_EQ(cl.A().bottomLeftCorner(3, 3).norm(), 0.0);
  EXPECT_EQ(cl.A().bottomRightCorner(3, 3), mc.A - g.L * mc.C);
  EXPECT_EQ(cl.B().topLeftCorner(3, 3), I);
  EXPECT_EQ(cl.B().bottomLeftCorner(3, 3), I);
  EXPECT_EQ(cl.B().topRightCorner(3, 1).norm(), 0.0);
  EXPECT_EQ(cl.B().bottomRightCorner(3, 1), -g.L);
  EXPECT_EQ(cl.C(), Matrix::Identity(6, 6));
  EXPECT_TRUE(testing::same_multiset(g.closed_loop_poles, testing::balanced_eigenvalues(cl.A()), 1e-9));
  for (Eigen::Index i = 0; i < 6; ++i) EXPECT_LT(g.closed_loop_poles(i).real(), 0.0);
  // The regulator is the compensator (4.40) with these gains.
  EXPECT_EQ(g.regulator.A(), compensator(sys, g.K, g.L).A());
  // The initial response from (5.19) decays (slowest poles -0.65, the filter, and -0.995).
  const Vector z0{{0.05, 0.1, 0.0, 0.1, 0.1, 0.1}};
  EXPECT_LT(((cl.A() * 40.0).exp() * z0).norm(), 1e-8 * z0.norm());
}

// Appendix .6 and the Octave reference: the six closed-loop poles of both LQG cases on every robot.
TEST(LqgOracle, ClosedLoopPolesAgreeWithOctave) {
  for (const std::string robot : {"thesis-printed", "arduino-kit-rev2", "appendix-geometry", "heavy-wheel"}) {
    const auto d = testing::oracle("design_" + robot);
    ASSERT_TRUE(d.has_value()) << robot;
    const auto& pl = (*d)["plant"];
    const lti::StateSpace sys(to_matrix(pl["A"]), to_matrix(pl["B"]), to_matrix(pl["C"]), to_matrix(pl["D"]));
    const auto& reg = (*d)["lqr"]["case3"];
    for (const auto& [id, v] : (*d)["kalman"].items()) {
      const LqgResult g =
          lqg(sys, to_matrix(reg["Q"]), to_matrix(reg["R"]), to_matrix(v["Qn"]), to_matrix(v["Rn"]));
      EXPECT_LT(rel_diff(g.K, to_matrix(v["K"])), 1e-10) << robot << " " << id;
      EXPECT_LT(rel_diff(g.L, to_matrix(v["L"])), 1e-10) << robot << " " << id;
      EXPECT_TRUE(
          testing::same_multiset(testing::to_cvector(v["closed_loop_poles"]), g.closed_loop_poles, 1e-10))
          << robot << " " << id;
    }
  }
}

TEST(LqgDiscrete, ZohModel) {
  const auto d = testing::oracle("design_thesis-printed");
  ASSERT_TRUE(d.has_value());
  const auto& zoh = (*d)["discrete"]["zoh"];
  const double Ts = (*d)["discrete"]["Ts"].get<double>();
  const lti::StateSpace sys(to_matrix(zoh["A"]), to_matrix(zoh["B"]), to_matrix(zoh["C"]),
                            to_matrix(zoh["D"]), lti::Timebase::discrete(Ts));
  const auto& reg = (*d)["discrete"]["dlqr"]["case3"];
  const auto& est = (*d)["discrete"]["kalman"]["lqg.case1"];
  const LqgResult g =
      lqg(sys, to_matrix(reg["Q"]), to_matrix(reg["R"]), to_matrix(est["Qn"]), to_matrix(est["Rn"]));
  EXPECT_TRUE(g.closed_loop.is_discrete());
  EXPECT_TRUE(g.regulator.is_discrete());
  EXPECT_LT(rel_diff(g.K, to_matrix(reg["K"])), 1e-10);
  EXPECT_LT(rel_diff(g.L, to_matrix(est["L"])), 1e-10);
  for (Eigen::Index i = 0; i < 6; ++i) EXPECT_LT(std::abs(g.closed_loop_poles(i)), 1.0);
  EXPECT_TRUE(
      testing::same_multiset(g.closed_loop_poles, testing::balanced_eigenvalues(g.closed_loop.A()), 1e-9));
}

TEST(LqgErrors, Throws) {
  const Motorcycle mc;
  const lti::StateSpace sys(mc.A, mc.B, mc.C, mc.D);
  EXPECT_THROW(lqg_closed_loop(sys, Matrix::Ones(1, 2), Matrix::Ones(3, 1)), DimensionError);
  EXPECT_THROW(lqg_closed_loop(sys, Matrix::Ones(1, 3), Matrix::Ones(3, 2)), DimensionError);
  EXPECT_THROW(lqg(sys, kQb, Matrix::Constant(1, 1, -1.0), Matrix::Identity(3, 3), Matrix::Ones(1, 1)),
               InvalidArgument);
  EXPECT_THROW(lqg(sys, kQb, Matrix::Ones(1, 1), Matrix::Identity(3, 3), Matrix::Zero(1, 1)),
               InvalidArgument);
  // Not detectable through y: no Kalman filter.
  const lti::StateSpace blind(mc.A, mc.B, Matrix::Zero(1, 3), mc.D);
  EXPECT_THROW(lqg(blind, kQb, Matrix::Ones(1, 1), Matrix::Identity(3, 3), Matrix::Ones(1, 1)), NoSolution);
}

}  // namespace
}  // namespace motobalance::design
