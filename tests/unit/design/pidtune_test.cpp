// pidtune: the crossover and phase-margin targets met exactly, the true closed-loop stability,
// and the thesis's pidtune result (§3.1.3).
#include "motobalance/design/pidtune.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "motobalance/core/error.hpp"
#include "support/polynomial.hpp"
#include "thesis_plant.hpp"

namespace motobalance::design {
namespace {

using lti::Polynomial;
constexpr double kDeg = 180.0 / std::numbers::pi;

using motobalance::testing::poly;

// |L(j wc)| = 1 and arg(-L(j wc)) = PM, evaluated independently of the tuner's own report.
void expect_targets(const lti::TransferFunction& G, const PidtuneResult& r, double wc, double pm) {
  const Complex L = G(Complex(0.0, wc)) * pid_response(r.pid, wc);
  EXPECT_NEAR(std::abs(L), 1.0, 1e-9);
  EXPECT_NEAR(std::arg(-L) * kDeg, pm, 1e-9);
  EXPECT_LE(r.magnitude_error, 1e-9);
  EXPECT_LE(r.phase_error_deg, 1e-9);
  // margin() finds that crossover among all of them.
  bool found = false;
  for (const auto& p : r.margins.phase_margins) {
    if (std::abs(p.frequency - wc) <= 1e-9 * wc) {
      found = true;
      EXPECT_NEAR(p.phase_deg, pm, 1e-7);
    }
  }
  EXPECT_TRUE(found) << "no gain crossover at wc = " << wc;
}

TEST(PidtuneThesis, TwentyRadPerSecondSixtyDegrees) {
  const lti::TransferFunction G = testing::thesis_plant();
  const PidtuneResult r = pidtune(G, 20.0, 60.0);
  expect_targets(G, r, 20.0, 60.0);
  EXPECT_NEAR(r.Ti / r.Td, 4.0, 1e-12);
  // The thesis's MATLAB pidtune: Kp = -256, Ki = -733, Kd = -22.4 (Ti / Td = 3.99).
  EXPECT_NEAR(r.pid.Kp, -256.0, 0.5);
  EXPECT_NEAR(r.pid.Ki, -733.0, 1.5);
  EXPECT_NEAR(r.pid.Kd, -22.4, 0.05);
  // Stability from the closed-loop poles (the plant is open-loop unstable): all in the LHP.
  EXPECT_EQ(r.stability, analysis::Stability::kStable);
  EXPECT_EQ(r.closed_loop_poles.size(), 4);
  EXPECT_LT(r.closed_loop_poles(0).real(), 0.0);
  EXPECT_EQ(r.margins.open_loop_unstable, 1);
  EXPECT_EQ(r.margins.nyquist_encirclements, -1);
}

TEST(Pidtune, IntegralCornerRule) {
  const lti::TransferFunction G = testing::thesis_plant();
  PidtuneOptions o;
  o.freedom = PidFreedom::kIntegralCorner;
  const PidtuneResult r = pidtune(G, 20.0, 60.0, PidForm::kPID, o);
  expect_targets(G, r, 20.0, 60.0);
  EXPECT_NEAR(r.Ti, 10.0 / 20.0, 1e-12);
}

TEST(Pidtune, FilteredDerivative) {
  const lti::TransferFunction G = testing::thesis_plant();
  PidtuneOptions o;
  o.Tf = 0.005;
  const PidtuneResult r = pidtune(G, 20.0, 45.0, PidForm::kPID, o);
  expect_targets(G, r, 20.0, 45.0);
  EXPECT_EQ(r.pid.Tf, 0.005);
  EXPECT_NEAR(r.Ti / r.Td, 4.0, 1e-9);
  EXPECT_EQ(r.closed_loop_poles.size(), 5);
}

TEST(Pidtune, PdMeetsTargetsButCannotStabilize) {
  // A PD on this plant needs |Kp| > 7762 for a positive constant coefficient (ziegler_nichols):
  // the targets are met, the loop is unstable, as closed_loop_poles show.
  const lti::TransferFunction G = testing::thesis_plant();
  const PidtuneResult r = pidtune(G, 20.0, 60.0, PidForm::kPD);
  expect_targets(G, r, 20.0, 60.0);
  EXPECT_EQ(r.pid.Ki, 0.0);
  EXPECT_EQ(r.stability, analysis::Stability::kUnstable);
  EXPECT_GT(r.closed_loop_poles(0).real(), 0.0);
}

TEST(Pidtune, PiOnALag) {
  // 1 / (s + 1)^3 at wc = 0.3: the plant gives -50.1 deg, PM 60 needs a -69.9 deg lag: a PI.
  const auto G = lti::tf(poly({1.0}), poly({1.0, 3.0, 3.0, 1.0}));
  const PidtuneResult r = pidtune(G, 0.3, 60.0, PidForm::kPI);
  expect_targets(G, r, 0.3, 60.0);
  EXPECT_GT(r.pid.Kp, 0.0);
  EXPECT_GT(r.pid.Ki, 0.0);
  EXPECT_EQ(r.pid.Kd, 0.0);
  EXPECT_EQ(r.stability, analysis::Stability::kStable);
}

TEST(Pidtune, ImpossibleFormsAndBadInput) {
  const lti::TransferFunction G = testing::thesis_plant();
  EXPECT_THROW(pidtune(G, 20.0, 60.0, PidForm::kPI), NoSolution);  // needs 58 deg of lead
  EXPECT_THROW(pidtune(G, 0.0, 60.0), InvalidArgument);
  EXPECT_THROW(pidtune(G, -1.0, 60.0), InvalidArgument);
  EXPECT_THROW(pidtune(G, std::nan(""), 60.0), InvalidArgument);
  EXPECT_THROW(pidtune(G, 20.0, 0.0), InvalidArgument);
  EXPECT_THROW(pidtune(G, 20.0, 180.0), InvalidArgument);
  EXPECT_THROW(pidtune(G, 20.0, -30.0), InvalidArgument);
  PidtuneOptions o;
  o.ti_over_td = 0.0;
  EXPECT_THROW(pidtune(G, 20.0, 60.0, PidForm::kPID, o), InvalidArgument);
  const auto Gd = lti::tf(poly({1.0}), poly({1.0, -0.5}), 0.01);
  EXPECT_THROW(pidtune(Gd, 20.0, 60.0), TimebaseError);
  // A zero of G on the axis at wc: |L(j wc)| = 1 is impossible.
  const auto Gz = lti::tf(poly({1.0, 0.0, 4.0}), poly({1.0, 1.0, 1.0, 1.0}));
  EXPECT_THROW(pidtune(Gz, 2.0, 60.0), NoSolution);
}

}  // namespace
}  // namespace motobalance::design
