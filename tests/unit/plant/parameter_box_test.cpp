#include "motobalance/plant/parameter_box.hpp"

#include <gtest/gtest.h>

#include <random>

#include "motobalance/plant/motorcycle.hpp"

namespace motobalance::plant {
namespace {

// The product's double path: (2.14) written out as the linearization had it before the formulas
// were shared with the interval enclosure; the shared template must give the same bits.
TEST(ParameterBox, TheLinearizationIsBitForBitTheFormulaOf214) {
  for (const RobotParameters& p : {kit_rev2(), appendix_geometry_robot()}) {
    const double a1 = p.m_r * p.l_AB * p.l_AB + p.m_w * p.l_AC * p.l_AC + p.I_r_B + p.I_w_C;
    const double b1 = p.m_r * p.l_AB + p.m_w * p.l_AC, Iw = p.I_w_C, J = a1 - Iw, km = p.K_t / p.R_m;
    const LinearMatrices m = Motorcycle(p).linearize();
    EXPECT_EQ(m.A(0, 1), 1.0);
    EXPECT_EQ(m.A(1, 0), p.g * b1 / J);
    EXPECT_EQ(m.A(1, 2), km * p.K_e / J);
    EXPECT_EQ(m.A(2, 0), -p.g * b1 / J);
    EXPECT_EQ(m.A(2, 2), -a1 * km * p.K_e / (Iw * J));
    EXPECT_EQ(m.B(1, 0), -km / J);
    EXPECT_EQ(m.B(2, 0), a1 * km / (Iw * J));
    EXPECT_EQ(m.A(0, 0), 0.0);
    EXPECT_EQ(m.B(0, 0), 0.0);
  }
}

// Every robot of the box linearizes inside the enclosure (random robots and the box's corners).
TEST(ParameterBox, EveryRobotOfTheBoxIsInsideTheEnclosure) {
  const RobotParameters nominal = kit_rev2();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const double x : {0.01, 0.2, 0.6}) {
    Vector lo = Vector::Constant(kSpreadParameters, -x), hi = Vector::Constant(kSpreadParameters, x);
    hi(2) = 0.5 * x;  // an asymmetric side too
    const LinearEnclosure e = linear_enclosure(nominal, lo, hi);
    const auto inside = [&](const Vector& q) {
      const LinearMatrices m = Motorcycle(scaled_parameters(nominal, q)).linearize();
      EXPECT_TRUE(((m.A - e.A.mid).cwiseAbs().array() <= e.A.radius.array()).all()) << q.transpose();
      EXPECT_TRUE(((m.B - e.B.mid).cwiseAbs().array() <= e.B.radius.array()).all()) << q.transpose();
    };
    for (int k = 0; k < 300; ++k) {
      Vector q(kSpreadParameters);
      for (int i = 0; i < kSpreadParameters; ++i) q(i) = lo(i) + u(rng) * (hi(i) - lo(i));
      inside(q);
    }
    for (int mask = 0; mask < (1 << kSpreadParameters); ++mask) {
      Vector q(kSpreadParameters);
      for (int i = 0; i < kSpreadParameters; ++i) q(i) = (mask >> i) & 1 ? hi(i) : lo(i);
      inside(q);
    }
  }
}

// A point box encloses the nominal model within a few ulps, and the radius grows with the box.
TEST(ParameterBox, APointBoxIsTightAndAWiderBoxIsWider) {
  const RobotParameters nominal = kit_rev2();
  const Vector zero = Vector::Zero(kSpreadParameters);
  const LinearEnclosure e = linear_enclosure(nominal, zero, zero);
  const LinearMatrices m = Motorcycle(nominal).linearize();
  EXPECT_LE((e.A.mid - m.A).cwiseAbs().maxCoeff(), 1e-13 * m.A.cwiseAbs().maxCoeff());
  EXPECT_LE(e.A.radius.maxCoeff(), 1e-13 * m.A.cwiseAbs().maxCoeff());
  const LinearEnclosure w = linear_enclosure(nominal, Vector::Constant(8, -0.1), Vector::Constant(8, 0.1));
  EXPECT_GT(w.A.radius(2, 2), 0.1 * std::abs(m.A(2, 2)));  // a22 moves with five parameters
}

TEST(ParameterBox, BadBoxesNameTheParameter) {
  const RobotParameters nominal = kit_rev2();
  Vector lo = Vector::Zero(8), hi = Vector::Zero(8);
  lo(5) = 0.1;
  try {
    linear_enclosure(nominal, lo, hi);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("I_w_C"), std::string::npos) << e.what();
  }
  EXPECT_THROW(linear_enclosure(nominal, Vector::Zero(7), Vector::Zero(7)), DimensionError);
  lo(5) = -1.0;
  EXPECT_THROW(linear_enclosure(nominal, lo, hi), InvalidArgument);
  EXPECT_THROW(scaled_parameters(nominal, Vector::Zero(3)), DimensionError);
  EXPECT_EQ(spread_parameter_names()[6], "K_e");
}

}  // namespace
}  // namespace motobalance::plant
