// lft(P, K) and the unit bilinear map against their definitions evaluated at a frequency.
#include <gtest/gtest.h>

#include <random>

#include "motobalance/core/error.hpp"
#include "motobalance/lti/bilinear.hpp"
#include "motobalance/lti/interconnect.hpp"

namespace motobalance::lti {
namespace {

CMatrix response(const StateSpace& s, Complex z) {
  const Eigen::Index n = s.nx();
  CMatrix G = s.D().cast<Complex>();
  if (n > 0) {
    G += s.C().cast<Complex>() *
         (z * CMatrix::Identity(n, n) - s.A().cast<Complex>()).partialPivLu().solve(s.B().cast<Complex>());
  }
  return G;
}

Matrix random(std::mt19937& g, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> d;
  Matrix m(r, c);
  for (Eigen::Index i = 0; i < r; ++i)
    for (Eigen::Index j = 0; j < c; ++j) m(i, j) = d(g);
  return m;
}

// F_l(P, K) = P11 + P12 K (I − P22 K)⁻¹ P21 at s = 0.7j, with D22 and D_K nonzero.
TEST(Lft, MatchesTheDefinitionAtAFrequency) {
  std::mt19937 g(5);
  const StateSpace P(random(g, 3, 3), random(g, 3, 4), random(g, 5, 3), 0.3 * random(g, 5, 4));
  const StateSpace K(random(g, 2, 2), random(g, 2, 2), random(g, 1, 2), 0.2 * random(g, 1, 2));
  const StateSpace F = lft(P, K, 2, 1);
  EXPECT_EQ(F.nu(), 3);
  EXPECT_EQ(F.ny(), 3);
  const Complex s(0.0, 0.7);
  const CMatrix Ps = response(P, s), Ks = response(K, s);
  const CMatrix P11 = Ps.topLeftCorner(3, 3), P12 = Ps.topRightCorner(3, 1), P21 = Ps.bottomLeftCorner(2, 3),
                P22 = Ps.bottomRightCorner(2, 1);
  const CMatrix want = P11 + P12 * Ks * (CMatrix::Identity(2, 2) - P22 * Ks).inverse() * P21;
  EXPECT_LT((response(F, s) - want).norm(), 1e-12 * want.norm());
  EXPECT_THROW(lft(P, K, 1, 1), DimensionError);
}

// G_c(s) = G_d((1 + s)/(1 − s)) and back.
TEST(UnitBilinear, IsTheSubstitutionAndItsInverse) {
  std::mt19937 g(9);
  const StateSpace d(0.3 * random(g, 3, 3), random(g, 3, 2), random(g, 2, 3), random(g, 2, 2), Timebase(0.1));
  const StateSpace c = unit_bilinear_to_continuous(d);
  const Complex s(0.2, 1.3);
  EXPECT_LT((response(c, s) - response(d, (1.0 + s) / (1.0 - s))).norm(), 1e-12 * response(c, s).norm());
  const StateSpace back = unit_bilinear_to_discrete(c, 0.1);
  const Complex z(0.4, -0.5);
  EXPECT_LT((response(back, z) - response(d, z)).norm(), 1e-12 * response(d, z).norm());
  EXPECT_THROW(unit_bilinear_to_continuous(c), TimebaseError);
  EXPECT_THROW(unit_bilinear_to_discrete(d, 0.1), TimebaseError);
  EXPECT_THROW(unit_bilinear_to_discrete(c, 0.0), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::lti
