// The motorcycle model: linearization against a numerical Jacobian of the nonlinear equations,
// equilibrium, energy balance, and the thesis's printed matrices.
#include "motobalance/plant/motorcycle.hpp"

#include <gtest/gtest.h>

#include "motobalance/core/error.hpp"

namespace motobalance::plant {
namespace {

// Central differences of f around (x0, u0, d0).
LinearMatrices numerical_jacobian(const Motorcycle& m) {
  LinearMatrices j;
  j.A = Matrix(3, 3);
  j.B = Matrix(3, 1);
  j.F = Matrix(3, 1);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e(k) = h;
    j.A.col(k) = (m.dynamics(e, 0.0) - m.dynamics(-e, 0.0)) / (2 * h);
  }
  j.B.col(0) = (m.dynamics(Eigen::Vector3d::Zero(), h) - m.dynamics(Eigen::Vector3d::Zero(), -h)) / (2 * h);
  j.F.col(0) =
      (m.dynamics(Eigen::Vector3d::Zero(), 0.0, h) - m.dynamics(Eigen::Vector3d::Zero(), 0.0, -h)) / (2 * h);
  return j;
}

TEST(Motorcycle, LinearizationMatchesNumericalJacobian) {
  for (const auto& p : {kit_rev2(), RobotParameters{"other", 0.5, 0.1, 0.1, 0.2, 1e-3, 2e-4, 0.03, 0.025, 3.0,
                                                    9.80665, 24.0}}) {
    const Motorcycle m(p);
    const LinearMatrices lin = m.linearize();
    const LinearMatrices num = numerical_jacobian(m);
    EXPECT_LT((lin.A - num.A).norm(), 1e-7 * lin.A.norm()) << p.name;
    EXPECT_LT((lin.B - num.B).norm(), 1e-7 * lin.B.norm()) << p.name;
    EXPECT_LT((lin.F - num.F).norm(), 1e-7 * lin.F.norm()) << p.name;
  }
}

TEST(Motorcycle, UprightIsAnEquilibrium) {
  const Motorcycle m(kit_rev2());
  EXPECT_EQ(m.dynamics(Eigen::Vector3d::Zero(), 0.0).norm(), 0.0);
  // Hanging straight down (θ = π) is an equilibrium too.
  EXPECT_LT(m.dynamics(Eigen::Vector3d(M_PI, 0, 0), 0.0).norm(), 1e-12);
}

TEST(Motorcycle, FreeMotionConservesEnergyWithoutMotor) {
  // With zero current (open circuit is not modelled, but K_t -> 0 decouples the motor) the energy
  // T + V of eqs. (2.2)-(2.3) is conserved; integrate with a fine RK4 step.
  RobotParameters p = kit_rev2();
  p.K_t = 1e-12;
  const Motorcycle m(p);
  auto energy = [&](const Eigen::Vector3d& x) {
    const double a1 = m.A1(), Iw = p.I_w_C;
    return 0.5 * a1 * x(1) * x(1) + 0.5 * Iw * x(2) * x(2) + Iw * x(1) * x(2) + p.g * std::cos(x(0)) * m.B1();
  };
  Eigen::Vector3d x(0.3, 0.0, 5.0);
  const double e0 = energy(x);
  const double h = 1e-4;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d k1 = m.dynamics(x, 0), k2 = m.dynamics(x + h / 2 * k1, 0),
                          k3 = m.dynamics(x + h / 2 * k2, 0), k4 = m.dynamics(x + h * k3, 0);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR(energy(x), e0, 1e-9 * std::abs(e0));
}

TEST(Motorcycle, KitMatricesAgreeWithThesisToItsRounding) {
  // Eq. (2.14) prints A21 = 96.52, A23 = 0.0194, A33 = -0.667, B = [0, -1.0235, 34.7743] and (2.20)
  // F = [0, 349, -349]. The exact linearization of Table 2.1 agrees with A21, A23 and F to the printed
  // digits; A33, B2 and B3 differ beyond rounding (the report explains this).
  const LinearMatrices m = Motorcycle(kit_rev2()).linearize();
  EXPECT_NEAR(m.A(1, 0), 96.52, 0.01);
  EXPECT_NEAR(m.A(1, 2), 0.0194, 0.00005);
  EXPECT_NEAR(m.F(1, 0), 349.0, 0.5);
  EXPECT_NEAR(m.A(2, 0), -m.A(1, 0), 0.0);
  EXPECT_GT(std::abs(m.B(1, 0) - (-1.0235)), 0.00005);
}

TEST(Motorcycle, InvalidParametersAreRejected) {
  RobotParameters p = kit_rev2();
  p.m_r = -1.0;
  EXPECT_THROW(Motorcycle{p}, InvalidArgument);
  p = kit_rev2();
  p.R_m = std::nan("");
  try {
    Motorcycle{p};
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("R_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace motobalance::plant
