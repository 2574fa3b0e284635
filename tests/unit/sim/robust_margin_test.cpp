#include "motobalance/sim/robust_margin.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/core/interval.hpp"

namespace motobalance::sim {
namespace {

// x' = a (1 + q) x + u, u = -k x[k] sampled and held at Ts: the loop is the scalar
// M(a) = e^{a Ts} - k (e^{a Ts} - 1) / a, which is 1 exactly at a = k and stays in (-1, 1) for
// a in [a0 / 2, k) when k Ts < 2 (the slope argument of docs/robust.md): with a0 = 1, k = 1.5 the
// true margin is q = 0.5, reached at q = +x.
constexpr double kA0 = 1.0, kGain = 1.5, kTs = 0.1;

PlantFamily scalar_family() {
  PlantFamily f;
  f.parameters = 1;
  f.C = Matrix::Identity(1, 1);
  f.at = [](const Vector& q) {
    return PlantFamily::Matrices{Matrix::Constant(1, 1, kA0 * (1.0 + q(0))), Matrix::Identity(1, 1)};
  };
  f.enclose = [](const Vector& lo, const Vector& hi) {
    const Interval a = Interval(kA0) * (Interval(1.0) + Interval(lo(0), hi(0)));
    // ∂a/∂q = a0 exactly, ∂b/∂q = 0.
    return PlantFamily::Enclosure{
        {Matrix::Constant(1, 1, a.mid()), Matrix::Constant(1, 1, a.radius())},
        {Matrix::Identity(1, 1), Matrix::Zero(1, 1)},
        {{Matrix::Constant(1, 1, kA0), Matrix::Zero(1, 1)}},
        {{Matrix::Zero(1, 1), Matrix::Zero(1, 1)}},
        (0.5 * (hi - lo)) * (1.0 + 1e-15),
        {Matrix::Constant(1, 1, kA0 * (1.0 + 0.5 * (lo(0) + hi(0)))), Matrix::Constant(1, 1, 1e-15)},
        {Matrix::Identity(1, 1), Matrix::Zero(1, 1)}};
  };
  return f;
}

design::DigitalController scalar_feedback() {
  return design::realize_state_feedback(Matrix::Constant(1, 1, kGain), kTs);
}

TEST(RobustMargin, TheScalarLoopsMarginIsBelowItsClosedFormBoundaryAndNearIt) {
  RobustMarginOptions o;
  o.tolerance = 1e-3;
  const RobustMargin r = robust_margin(scalar_family(), scalar_feedback(), CommandDelay{}, o);
  ASSERT_TRUE(r.nominal_stable);
  const double boundary = kGain / kA0 - 1.0;  // 0.5
  EXPECT_LE(r.guaranteed, boundary);
  EXPECT_GE(r.guaranteed, boundary - 0.01);  // the stated gap: tolerance plus the certificate's loss
  ASSERT_TRUE(r.counterexample.has_value());
  EXPECT_GE(r.counterexample->spread, boundary);
  EXPECT_LE(r.counterexample->spread, boundary + 1e-3);
  EXPECT_GT(r.counterexample->q(0), 0.0);  // the unstable side is a > k
  EXPECT_GT(r.counterexample->spectral_radius, 1.0);
  EXPECT_FALSE(r.undecided.has_value());
}

// The closed form itself: the loop matrix of the delay-free scalar loop.
TEST(RobustMargin, TheDelayFreeLoopIsTheSampledLoop) {
  const lti::StateSpace plant(Matrix::Constant(1, 1, 1.2), Matrix::Identity(1, 1), Matrix::Identity(1, 1),
                              Matrix::Zero(1, 1));
  const SampledLoop l = delayed_sampled_loop(plant, scalar_feedback(), 0.0);
  ASSERT_EQ(l.closed_loop.nx(), 1);
  const double e = std::exp(1.2 * kTs);
  EXPECT_NEAR(l.closed_loop.A()(0, 0), e - kGain * (e - 1.0) / 1.2, 1e-14);
}

// A two-state unstable plant with state feedback: the fractional delay's loop at d = 0 is
// sampled_loop's loop without delay, and at d = Ts it has the poles of the one-sample delay loop.
TEST(RobustMargin, TheDelayedLoopMeetsSampledLoopAtBothEnds) {
  Matrix A(2, 2), B(2, 1), K(1, 2);
  A << 0, 1, 9, -0.5;
  B << 0, 2;
  K << 12, 2.5;
  const lti::StateSpace plant(A, B, Matrix::Identity(2, 2), Matrix::Zero(2, 1));
  const design::DigitalController c = design::realize_state_feedback(K, 0.02);
  const SampledLoop none = sampled_loop(plant, c);
  const SampledLoop at0 = delayed_sampled_loop(plant, c, 0.0);
  EXPECT_LE((none.closed_loop.A() - at0.closed_loop.A()).cwiseAbs().maxCoeff(), 1e-13);
  const design::DigitalController late =
      design::realize_state_feedback(K, 0.02, "state_feedback_zoh", ComputationDelay::kOneSample);
  const SampledLoop one = sampled_loop(plant, late);
  const SampledLoop atTs = delayed_sampled_loop(plant, c, 0.02);
  EXPECT_NEAR(one.spectral_radius, atTs.spectral_radius, 1e-12);
  // Half a period: two half-period ZOH steps, the first with the previous command, the second with
  // the new one (x+ = Φ_h (Φ_h x + Γ_h u_prev) + Γ_h u, Φ_h = e^{A Ts/2}), built here by hand.
  const lti::StateSpace half = sim::zoh_model(plant, 0.01);
  const Matrix& Ph = half.A();
  const Matrix& Gh = half.B();
  Matrix M(3, 3);
  M.topLeftCorner(2, 2) = Ph * Ph - Gh * K;
  M.topRightCorner(2, 1) = Ph * Gh;
  M.bottomLeftCorner(1, 2) = -K;
  M(2, 2) = 0.0;
  const double expected = M.eigenvalues().cwiseAbs().maxCoeff();
  EXPECT_NEAR(delayed_sampled_loop(plant, c, 0.01).spectral_radius, expected, 1e-12);
}

// The open plant of the delayed loop: at half a period its matrices are the two half-period ZOH
// steps built by hand (x+ = Φ_h (Φ_h x + Γ_h u_prev) + Γ_h u), and closing u = -K x on it gives
// delayed_sampled_loop's spectral radius at every delay.
TEST(RobustMargin, TheDelayedZohIsTheOpenPlantOfTheDelayedLoop) {
  Matrix A(2, 2), B(2, 1), K(1, 2);
  A << 0, 1, 9, -0.5;
  B << 0, 2;
  K << 12, 2.5;
  const lti::StateSpace plant(A, B, Matrix::Identity(2, 2), Matrix::Zero(2, 1));
  const lti::StateSpace half = sim::zoh_model(plant, 0.01);
  const lti::StateSpace d = delayed_zoh(plant, 0.02, 0.01);
  ASSERT_EQ(d.nx(), 3);
  EXPECT_TRUE(d.is_discrete());
  EXPECT_LE((d.A().topLeftCorner(2, 2) - half.A() * half.A()).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LE((d.A().topRightCorner(2, 1) - half.A() * half.B()).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LE((d.B().topRows(2) - half.B()).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_EQ(d.B()(2, 0), 1.0);
  EXPECT_TRUE(d.A().bottomRows(1).isZero(0.0));
  const design::DigitalController c = design::realize_state_feedback(K, 0.02);
  for (const double delay : {0.0, 0.003, 0.01, 0.02}) {
    const lti::StateSpace o = delayed_zoh(plant, 0.02, delay);
    const Matrix F = o.A() - o.B() * K * o.C();
    EXPECT_NEAR(F.eigenvalues().cwiseAbs().maxCoeff(), delayed_sampled_loop(plant, c, delay).spectral_radius,
                1e-12)
        << delay;
  }
  EXPECT_THROW(delayed_zoh(plant, 0.02, 0.03), InvalidArgument);
}

// A box the certificate accepts has only stable loops, and the certificate fails on a box that
// holds an unstable plant.
TEST(RobustMargin, ACertifiedBoxHoldsOnlyStableLoops) {
  const PlantFamily f = scalar_family();
  const design::DigitalController c = scalar_feedback();
  const Vector lo = Vector::Constant(1, -0.3), hi = Vector::Constant(1, 0.3);
  const BoxCertificate yes = certify_box(f.enclose(lo, hi), f.C, c, CommandDelay{});
  ASSERT_TRUE(yes.certified) << yes.centre_norm << " + " << yes.deviation;
  EXPECT_LT(yes.centre_norm, 1.0);
  for (int i = 0; i <= 100; ++i) {
    const double q = -0.3 + 0.006 * i;
    const PlantFamily::Matrices m = f.at(Vector::Constant(1, q));
    const lti::StateSpace plant(m.A, m.B, f.C, Matrix::Zero(1, 1));
    EXPECT_LT(delayed_sampled_loop(plant, c, 0.0).spectral_radius, 1.0) << q;
  }
  const BoxCertificate no =
      certify_box(f.enclose(Vector::Constant(1, 0.4), Vector::Constant(1, 0.6)), f.C, c, CommandDelay{});
  EXPECT_FALSE(no.certified);
}

// A double integrator x'' = b (1 + q) u with state feedback K = [k1 k2] at Ts: the loop's
// characteristic polynomial z^2 - (2 - β (k1 Ts^2 / 2 + k2 Ts)) z + 1 - β (k2 Ts - k1 Ts^2 / 2),
// β = b (1 + q), has its root at z = -1 exactly when β = 2 / (k2 Ts), and (Jury) both roots inside
// the circle for 0 < β < 2 / (k2 Ts) (with k1 Ts < 2 k2): the margin is 2 / (b k2 Ts) - 1 = 2/3,
// the eigenvalue leaving at ω = π, the grid's end.
constexpr double kK1 = 10.0, kK2 = 12.0;

PlantFamily double_integrator_family() {
  PlantFamily f;
  f.parameters = 1;
  f.C = Matrix::Identity(2, 2);
  Matrix A(2, 2);
  A << 0, 1, 0, 0;
  f.at = [A](const Vector& q) {
    Matrix B(2, 1);
    B << 0, 1.0 + q(0);
    return PlantFamily::Matrices{A, B};
  };
  f.enclose = [A](const Vector& lo, const Vector& hi) {
    const Interval b = Interval(1.0) + Interval(lo(0), hi(0));
    const Matrix zero2 = Matrix::Zero(2, 2), zero1 = Matrix::Zero(2, 1);
    Matrix B_mid = zero1, B_rad = zero1, dB = zero1, B_centre = zero1;
    B_mid(1) = b.mid();
    B_rad(1) = b.radius();
    dB(1) = 1.0;
    B_centre(1) = 1.0 + 0.5 * (lo(0) + hi(0));
    return PlantFamily::Enclosure{{A, zero2},
                                  {B_mid, B_rad},
                                  {{zero2, zero2}},
                                  {{dB, zero1}},
                                  (0.5 * (hi - lo)) * (1.0 + 1e-15),
                                  {A, zero2},
                                  {B_centre, Matrix::Constant(2, 1, 1e-15)}};
  };
  return f;
}

TEST(RobustMargin, TheDoubleIntegratorsMarginIsBelowItsClosedFormBoundaryAndNearIt) {
  Matrix K(1, 2);
  K << kK1, kK2;
  const design::DigitalController c = design::realize_state_feedback(K, kTs);
  RobustMarginOptions o;
  o.tolerance = 1e-3;
  const RobustMargin r = robust_margin(double_integrator_family(), c, CommandDelay{}, o);
  ASSERT_TRUE(r.nominal_stable);
  const double boundary = 2.0 / (kK2 * kTs) - 1.0;  // 2/3
  EXPECT_LE(r.guaranteed, boundary);
  EXPECT_GE(r.guaranteed, boundary - 0.01);
  ASSERT_TRUE(r.counterexample.has_value());
  EXPECT_GE(r.counterexample->spread, boundary);
  EXPECT_LE(r.counterexample->spread, boundary + 1e-3);
  EXPECT_GT(r.counterexample->q(0), 0.0);
  EXPECT_FALSE(r.undecided.has_value());
  // Boxes near the boundary are proven by the zero exclusion (the Lyapunov weight fails them).
  EXPECT_GT(r.zero_exclusion_boxes, 0);
}

TEST(RobustMargin, BadOptionsAndDelaysAreNamed) {
  const PlantFamily f = scalar_family();
  const design::DigitalController c = scalar_feedback();
  RobustMarginOptions o;
  o.box_budget = 0;
  EXPECT_THROW(robust_margin(f, c, CommandDelay{}, o), InvalidArgument);
  o = {};
  o.tolerance = 0;
  EXPECT_THROW(robust_margin(f, c, CommandDelay{}, o), InvalidArgument);
  EXPECT_THROW(robust_margin(f, c, CommandDelay{0.0, 0.2}, {}), InvalidArgument);  // beyond Ts
  EXPECT_THROW(robust_margin(f, c, CommandDelay{0.05, 0.01}, {}), InvalidArgument);
  const lti::StateSpace with_d(Matrix::Identity(1, 1), Matrix::Identity(1, 1), Matrix::Identity(1, 1),
                               Matrix::Identity(1, 1));
  EXPECT_THROW(delayed_sampled_loop(with_d, c, 0.0), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::sim
