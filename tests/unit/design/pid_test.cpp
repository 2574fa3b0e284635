// PID forms and the thesis's closed loops feedback(G, C): orders, poles against the printed
// values (§3.1.2.2, §3.1.3) and GNU Octave, realizations.
#include "motobalance/design/pid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "motobalance/analysis/frequency.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "thesis_plant.hpp"

namespace motobalance::design {
namespace {

void expect_pole(const CVector& poles, Complex expect, double tol) {
  double best = 1e300;
  for (auto p : poles) best = std::min(best, std::abs(p - expect));
  EXPECT_LE(best, tol) << "no pole within " << tol << " of " << expect;
}

TEST(Pid, IdealPidTransferFunction) {
  const lti::TransferFunction C = pid_tf(Pid{-280.0, -60.0, -23.0, 0.0});
  ASSERT_EQ(C.den().size(), 2);
  EXPECT_EQ(C.den()(0), 1.0);
  EXPECT_EQ(C.den()(1), 0.0);
  ASSERT_EQ(C.num().size(), 3);
  EXPECT_EQ(C.num()(0), -23.0);
  EXPECT_EQ(C.num()(1), -280.0);
  EXPECT_EQ(C.num()(2), -60.0);
  EXPECT_FALSE(C.is_proper());
}

TEST(Pid, PdHasNoIntegratorPole) {
  const lti::TransferFunction C = pid_tf(Pid{-2209.0, 0.0, -70.0, 0.0});
  EXPECT_EQ(C.order(), 0);
  ASSERT_EQ(C.num().size(), 2);
  EXPECT_EQ(C.num()(0), -70.0);
  EXPECT_EQ(C.num()(1), -2209.0);
}

TEST(Pid, FilteredFormMatchesDefinitionAndRealization) {
  const Pid c{2.0, 3.0, 0.5, 0.1};
  const lti::TransferFunction C = pid_tf(c);
  EXPECT_EQ(C.order(), 2);
  const lti::StateSpace S = pid_ss(c);
  EXPECT_EQ(S.nx(), 2);
  Vector w(4);
  w << 0.01, 1.0, 10.0, 300.0;
  const CVector hs = analysis::freqresp(S, w);
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    const Complex s(0.0, w(k));
    const Complex expect = c.Kp + c.Ki / s + c.Kd * s / (c.Tf * s + 1.0);
    EXPECT_NEAR(std::abs(C(s) - expect), 0.0, 1e-12 * std::abs(expect));
    EXPECT_NEAR(std::abs(hs(k) - expect), 0.0, 1e-12 * std::abs(expect));
    EXPECT_NEAR(std::abs(pid_response(c, w(k)) - expect), 0.0, 1e-12 * std::abs(expect));
  }
  // P and PI realizations have 0 and 1 states.
  EXPECT_EQ(pid_ss(Pid{1.0, 0.0, 0.0, 0.0}).nx(), 0);
  EXPECT_EQ(pid_ss(Pid{1.0, 2.0, 0.0, 0.0}).nx(), 1);
}

TEST(Pid, InvalidGainsAndImproperRealization) {
  EXPECT_THROW(pid_tf(Pid{1.0, 0.0, 0.0, -0.1}), InvalidArgument);
  EXPECT_THROW(pid_tf(Pid{std::nan(""), 0.0, 0.0, 0.0}), InvalidArgument);
  EXPECT_THROW(pid_ss(Pid{1.0, 1.0, 1.0, 0.0}), InvalidArgument);
}

TEST(Pid, ThesisPdTunedIsSlightlyUnstable) {
  // §3.1.2.2: PD Kp = -2209, Kd = -70, printed poles -36 +- 29.2i and 0. Order 3 (no pole
  // cancelled, no integrator), and the "0" is really +0.0206: constant coefficient
  // -62.509 - 0.0080531 * (-2209) < 0. GNU Octave 7.3: -36.1663209873879 +- 29.2991728621874i,
  // 0.0206419747758571.
  const ClosedLoop cl = pid_closed_loop(testing::thesis_plant(), Pid{-2209.0, 0.0, -70.0, 0.0});
  EXPECT_EQ(cl.closed_loop.order(), 3);
  ASSERT_EQ(cl.poles.size(), 3);
  expect_pole(cl.poles, Complex(-36.0, 29.2), 0.2);  // printed rounding
  expect_pole(cl.poles, Complex(-36.1663209873879, 29.2991728621874), 1e-9);
  EXPECT_NEAR(cl.poles(0).real(), 0.0206419747758571, 1e-11);
  EXPECT_EQ(cl.poles(0).imag(), 0.0);
  EXPECT_EQ(cl.stability, analysis::Stability::kUnstable);
}

TEST(Pid, ThesisPidTrialNearZeroPairIsStable) {
  // §3.1.3: Kp = -280, Ki = -60, Kd = -23, printed -12 +- 6.6i, -0.0029 +- 0.05i. Order n + 1 = 4.
  // GNU Octave 7.3: -12.1008714913352 +- 6.60819630365168i, -0.00287850866478565 +- 0.0503335179151595i.
  const ClosedLoop cl = pid_closed_loop(testing::thesis_plant(), Pid{-280.0, -60.0, -23.0, 0.0});
  EXPECT_EQ(cl.closed_loop.order(), 4);
  ASSERT_EQ(cl.poles.size(), 4);
  expect_pole(cl.poles, Complex(-12.0, 6.6), 0.11);
  expect_pole(cl.poles, Complex(-0.0029, 0.05), 0.0005);
  expect_pole(cl.poles, Complex(-12.1008714913352, 6.60819630365168), 1e-9);
  expect_pole(cl.poles, Complex(-0.00287850866478565, 0.0503335179151595), 1e-11);
  // The near-zero pair really is in the left half plane, by 2.9e-3 (far above round-off).
  EXPECT_LT(cl.poles(0).real(), -0.0028);
  EXPECT_EQ(cl.stability, analysis::Stability::kStable);
}

TEST(Pid, ThesisZieglerNicholsLoops) {
  // §3.1.2: PID -4657/-130000/-41.3 "reaches stability"; PD -6209/-55.1 printed
  // -28.5 +- 73i and 0, really +0.0020. GNU Octave 7.3 for the PID: -5.99650378416297 +-
  // 65.2911048666926i, -30.9366705996084, -0.00787183206564586.
  const ClosedLoop pid = pid_closed_loop(testing::thesis_plant(), Pid{-4657.0, -130000.0, -41.3, 0.0});
  EXPECT_EQ(pid.stability, analysis::Stability::kStable);
  expect_pole(pid.poles, Complex(-5.99650378416297, 65.2911048666926), 1e-8);
  expect_pole(pid.poles, Complex(-30.9366705996084, 0.0), 1e-9);
  expect_pole(pid.poles, Complex(-0.00787183206564586, 0.0), 1e-12);
  const ClosedLoop pd = pid_closed_loop(testing::thesis_plant(), Pid{-6209.0, 0.0, -55.1, 0.0});
  expect_pole(pd.poles, Complex(-28.5, 73.0), 0.8);
  expect_pole(pd.poles, Complex(-28.5319241594564, 73.7893932773157), 1e-9);
  EXPECT_NEAR(pd.poles(0).real(), 0.001998318912768701, 1e-12);
  EXPECT_EQ(pd.stability, analysis::Stability::kUnstable);
}

TEST(Pid, ClosedLoopIsGOverOnePlusGc) {
  const lti::TransferFunction G = testing::thesis_plant();
  const Pid c{-256.0, -733.0, -22.4, 0.01};
  const ClosedLoop cl = pid_closed_loop(G, c);
  EXPECT_EQ(cl.closed_loop.order(), 5);  // integrator and derivative filter: n + 2
  for (double w : {0.1, 3.0, 40.0}) {
    const Complex s(0.0, w);
    const Complex expect = G(s) / (1.0 + G(s) * pid_response(c, w));
    EXPECT_NEAR(std::abs(cl.closed_loop(s) - expect), 0.0, 1e-10 * std::abs(expect));
    EXPECT_NEAR(std::abs(cl.loop(s) - G(s) * pid_response(c, w)), 0.0, 1e-10 * std::abs(cl.loop(s)));
  }
}

// closed_loop puts C in the feedback path: G / (1 + G C) from the plant input, not the
// reference loop feedback(C * G, 1) = C G / (1 + C G). For G = 1 / (s (s + 1)) and
// C = (s + 2) / (s + 5): nG dC = s + 5 over s^3 + 6 s^2 + 6 s + 2, against s + 2 over the same.
TEST(Pid, ClosedLoopHasTheControllerInTheFeedbackPath) {
  const lti::TransferFunction G = lti::tf({1}, {1, 1, 0}), C = lti::tf({1, 2}, {1, 5});
  const ClosedLoop cl = closed_loop(G, C);
  ASSERT_EQ(cl.closed_loop.num().size(), 2);
  EXPECT_NEAR(cl.closed_loop.num()(0), 1.0, 1e-14);
  EXPECT_NEAR(cl.closed_loop.num()(1), 5.0, 1e-14);
  ASSERT_EQ(cl.closed_loop.den().size(), 4);
  const lti::TransferFunction T = lti::feedback(C * G, 1);
  const double den[] = {1.0, 6.0, 6.0, 2.0};
  ASSERT_EQ(T.den().size(), 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(cl.closed_loop.den()(i), den[i], 1e-14);
    EXPECT_NEAR(T.den()(i), den[i], 1e-14);
  }
  ASSERT_EQ(T.num().size(), 2);
  EXPECT_NEAR(T.num()(0), 1.0, 1e-14);
  EXPECT_NEAR(T.num()(1), 2.0, 1e-14);
  for (double w : {0.2, 1.0, 5.0}) {
    const Complex s(0.0, w);
    EXPECT_NEAR(std::abs(cl.loop(s) - (C * G)(s)), 0.0, 1e-12 * std::abs(cl.loop(s)));
  }
}

TEST(Pid, DiscretePlantNeedsDiscreteController) {
  const auto Gd = lti::tf(lti::Polynomial::Ones(1), lti::Polynomial::Ones(2), 0.01);
  EXPECT_THROW(pid_closed_loop(Gd, Pid{1.0, 0.0, 0.0, 0.0}), TimebaseError);
  EXPECT_THROW(closed_loop(Gd, pid_tf(Pid{1.0, 0.0, 0.0, 0.0})), TimebaseError);
}

}  // namespace
}  // namespace motobalance::design
