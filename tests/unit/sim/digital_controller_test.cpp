// Digital controllers as values: each realization's law against its defining formula, the loop
// sim::sampled_loop builds from it against closed forms written out here, and the errors.
// Built with sim's tests: the loops are sim::sampled_loop's.
#include "motobalance/design/digital_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <variant>
#include <vector>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/sim/sampled_data.hpp"

namespace motobalance::design {
namespace {

lti::StateSpace random_plant(std::mt19937& rng, Eigen::Index n, Eigen::Index m, Eigen::Index p, bool with_d) {
  std::normal_distribution<double> g;
  const auto rnd = [&](Eigen::Index r, Eigen::Index c) {
    Matrix M(r, c);
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < c; ++j) M(i, j) = g(rng);
    return M;
  };
  return lti::ss(rnd(n, n), rnd(n, m), rnd(p, n), with_d ? Matrix(0.3 * rnd(p, m)) : Matrix::Zero(p, m));
}

// H(z) of a discrete model at one point z.
CMatrix frequency_response(const lti::StateSpace& s, Complex z) {
  const Eigen::Index n = s.nx();
  const CMatrix zI_A = z * CMatrix::Identity(n, n) - s.A().cast<Complex>();
  return s.C().cast<Complex>() * zI_A.partialPivLu().solve(s.B().cast<Complex>()) + s.D().cast<Complex>();
}

TEST(DigitalController, StateFeedbackLoopIsAMinusBK) {
  std::mt19937 rng(7);
  const lti::StateSpace P = random_plant(rng, 4, 2, 1, false);
  const Matrix K = Matrix::Random(2, 4);
  const lti::StateSpace cl = state_feedback_loop(P, K);
  EXPECT_EQ(cl.A(), P.A() - P.B() * K);  // bit for bit: the loop the designs' responses use
  EXPECT_EQ(cl.B(), P.B());
  EXPECT_EQ(cl.C(), Matrix::Identity(4, 4));
  EXPECT_EQ(cl.D(), Matrix::Zero(4, 2));
  EXPECT_THROW(state_feedback_loop(P, Matrix::Ones(1, 4)), DimensionError);
}

// With a direct feedthrough D the loop u = r - Dc (C x + D u) is solved:
// u = (I + Dc D)^-1 (r - Dc C x), so A_cl = Ad - Bd (I + Dc D)^-1 Dc C.
TEST(DigitalController, SampledLoopSolvesTheAlgebraicLoop) {
  std::mt19937 rng(11);
  const double Ts = 0.05;
  const lti::StateSpace P = random_plant(rng, 3, 2, 2, true);
  const Matrix Dc = 0.5 * Matrix::Random(2, 2);
  DigitalController c = realize_emulation(lti::ss(Dc), Ts, lti::C2dMethod::kZoh, "static");
  const sim::SampledLoop loop = sim::sampled_loop(P, c);
  const lti::StateSpace Pd = sim::zoh_model(P, Ts);
  const Matrix E = (Matrix::Identity(2, 2) + Dc * P.D()).inverse();
  EXPECT_LT((loop.closed_loop.A() - (Pd.A() - Pd.B() * E * Dc * P.C())).norm(), 1e-12);
  EXPECT_LT((loop.closed_loop.B() - Pd.B() * E).norm(), 1e-12);
  // Outputs [y; u]: u = E r - E Dc C x.
  EXPECT_LT((loop.closed_loop.C().bottomRows(2) + E * Dc * P.C()).norm(), 1e-12);
  EXPECT_LT((loop.closed_loop.D().bottomRows(2) - E).norm(), 1e-12);
}

TEST(DigitalController, PidLawIsDiscretePid) {
  const Pid pid{-280.0, -60.0, -23.0, 0.004};
  for (const DiscretizationMethod mi :
       {DiscretizationMethod::kForwardEuler, DiscretizationMethod::kBackwardEuler,
        DiscretizationMethod::kTustin}) {
    const DiscretePidOptions o{mi, DiscretizationMethod::kBackwardEuler};
    const DigitalController c = realize_pid(pid, 0.01, o);
    ASSERT_TRUE(std::holds_alternative<PidLaw>(c.form));
    EXPECT_FALSE(c.full_state());
    EXPECT_DOUBLE_EQ(c.Ts(), 0.01);
    const lti::StateSpace ref = lti::ss(discrete_pid(pid, 0.01, o).controller);
    for (const Complex z : {Complex(0.3, 0.4), Complex(-0.7, 0.1), Complex(1.5, -0.2)}) {
      const Complex a = frequency_response(c.law, z)(0, 0), b = frequency_response(ref, z)(0, 0);
      EXPECT_LT(std::abs(a - b), 1e-10 * std::abs(b));
    }
  }
  EXPECT_EQ(realize_pid(pid, 0.01).method, "pid_backward_euler");
  EXPECT_EQ(
      realize_pid(pid, 0.01, {DiscretizationMethod::kTustin, DiscretizationMethod::kBackwardEuler}).method,
      "pid_tustin_backward_euler");
}

TEST(DigitalController, ObserverCompensatorKeepsItsNumbers) {
  std::mt19937 rng(3);
  const lti::StateSpace Pd = lti::c2d(random_plant(rng, 3, 1, 1, false), 0.01, lti::C2dMethod::kZoh);
  const Matrix K = Matrix::Random(1, 3), L = Matrix::Random(3, 1);
  const DigitalController c = realize_observer_compensator(Pd, K, L, "compensator_mapped_poles");
  const ObserverCompensatorLaw& o = std::get<ObserverCompensatorLaw>(c.form);
  EXPECT_EQ(o.K, K);
  EXPECT_EQ(o.L, L);
  EXPECT_EQ(o.model.A(), Pd.A());
  EXPECT_EQ(state_gains(c).K, K);
  EXPECT_EQ(state_gains(c).L, L);
  // Predictor form (4.40): Ac = A - BK - LC, Bc = L, Cc = K.
  EXPECT_LT((c.law.A() - (Pd.A() - Pd.B() * K - L * Pd.C())).norm(), 1e-14);
  EXPECT_EQ(c.law.B(), L);
  EXPECT_EQ(c.law.C(), K);
  EXPECT_THROW(realize_observer_compensator(lti::ss(Pd.A(), Pd.B(), Pd.C(), Pd.D()), K, L, "x"),
               TimebaseError);
}

TEST(DigitalController, DelayAwareRunsOnlyWithItsDelay) {
  const lti::StateSpace P =
      lti::ss(Matrix{{0.0, 1.0}, {2.0, 0.0}}, Matrix{{0.0}, {1.0}}, Matrix{{1.0, 0.0}}, Matrix::Zero(1, 1));
  const Matrix Kxi{{5.0, 2.0, 0.3}};
  const DigitalController c = realize_delay_aware_state_feedback(Kxi, 2, 0.01);
  EXPECT_EQ(c.delay, ComputationDelay::kOneSample);
  EXPECT_TRUE(c.full_state());
  EXPECT_EQ(std::get<DelayAwareStateFeedbackLaw>(c.form).K(), Kxi);
  EXPECT_EQ(state_gains(c).K, Kxi);
  EXPECT_THROW(c.with_delay(ComputationDelay::kNone), InvalidArgument);
  DigitalController wrong = c;
  wrong.delay = ComputationDelay::kNone;
  EXPECT_THROW(sim::sampled_loop(P, wrong), InvalidArgument);
  EXPECT_THROW(realize_delay_aware_state_feedback(Matrix::Ones(1, 2), 2, 0.01), DimensionError);
  // The same value and the wrapper give the same loop.
  EXPECT_EQ(sim::sampled_loop(P, c).closed_loop.A(),
            sim::sampled_delay_aware_state_feedback(P, Kxi, 0.01).closed_loop.A());
}

// The loop sim::sampled_loop builds, stepped by hand as a microcontroller runs it: sample the
// measurement, step the controller's difference equation, apply u = -v now (kNone) or at the
// next tick (kOneSample), and let the ZOH plant move; the trajectory must be the closed loop's
// free response from the same state, for every form.
TEST(DigitalController, SampledLoopIsTheControllerSteppedByHand) {
  std::mt19937 rng(5);
  const double Ts = 0.02;
  const lti::StateSpace P = random_plant(rng, 3, 1, 1, false);
  const lti::StateSpace Pd = sim::zoh_model(P, Ts);
  const Matrix K = 0.3 * Matrix::Random(1, 3), L = 0.3 * Matrix::Random(3, 1);
  const std::vector<DigitalController> forms{
      realize_state_feedback(K, Ts),
      realize_delay_aware_state_feedback(Matrix{{0.4, -0.2, 0.1, 0.3}}, 3, Ts),
      realize_pid(Pid{0.8, 0.3, 0.05, 0.01}, Ts),
      realize_observer_compensator(Pd, K, L, "compensator"),
      realize_observer_compensator(Pd, K, L, "compensator", EstimatorForm::kCurrent),
      realize_emulated_compensator(P, K, L, Ts, lti::C2dMethod::kTustin),
  };
  for (const DigitalController& base : forms) {
    for (const ComputationDelay delay : {ComputationDelay::kNone, ComputationDelay::kOneSample}) {
      if (std::holds_alternative<DelayAwareStateFeedbackLaw>(base.form) && delay == ComputationDelay::kNone)
        continue;
      const DigitalController c = base.with_delay(delay);
      const sim::SampledLoop loop = sim::sampled_loop(P, c);
      const Eigen::Index n = 3, nc = c.law.nx(), N = loop.closed_loop.nx();
      Vector z(N);
      for (Eigen::Index i = 0; i < N; ++i) z(i) = 0.1 * (i + 1) * (i % 2 == 0 ? 1.0 : -1.0);
      Vector x = z.head(n), xc = z.segment(n, nc), w = z.tail(N - n - nc);
      Vector zl = z;
      for (int k = 0; k < 25; ++k) {
        const Vector meas = c.full_state() ? x : Vector(Pd.C() * x);
        const Vector v = c.law.C() * xc + c.law.D() * meas;
        const Vector u = delay == ComputationDelay::kNone ? Vector(-v) : Vector(-w);
        xc = c.law.A() * xc + c.law.B() * meas;
        if (delay == ComputationDelay::kOneSample) w = v;
        x = Pd.A() * x + Pd.B() * u;
        zl = loop.closed_loop.A() * zl;
        const double scale = 1.0 + zl.norm();
        ASSERT_LT((zl.head(n) - x).norm(), 1e-10 * scale) << c.method << " step " << k;
        ASSERT_LT((zl.segment(n, nc) - xc).norm(), 1e-10 * scale) << c.method << " step " << k;
        if (delay == ComputationDelay::kOneSample) {
          ASSERT_LT((zl.tail(N - n - nc) - w).norm(), 1e-10 * scale) << c.method << " step " << k;
        }
      }
    }
  }
}

// The PID's recursion (PidLaw::recursion, what the embedded PID runs) is its law: stepped in
// double on one measurement sequence, both give the same v, for every pair of rules.
TEST(DigitalController, PidRecursionIsItsLaw) {
  std::mt19937 rng(13);
  std::normal_distribution<double> g(0.0, 0.05);
  std::vector<double> y(200);
  for (double& v : y) v = g(rng);
  const std::vector<DiscretizationMethod> rules{DiscretizationMethod::kForwardEuler,
                                                DiscretizationMethod::kBackwardEuler,
                                                DiscretizationMethod::kTustin};
  for (const DiscretizationMethod mi : rules) {
    for (const DiscretizationMethod md : rules) {
      const DigitalController c = realize_pid(Pid{-280.0, -60.0, -23.0, 0.02}, 0.01, {mi, md});
      const PidRecursion& q = std::get<PidLaw>(c.form).recursion;
      Vector xc = Vector::Zero(c.law.nx());
      double I = 0.0, D = 0.0, y_prev = 0.0, worst = 0.0, scale = 0.0;
      for (const double yk : y) {
        const Vector meas = Vector::Constant(1, yk);
        const double v_law = (c.law.C() * xc + c.law.D() * meas)(0);
        xc = c.law.A() * xc + c.law.B() * meas;
        I += q.ci0 * yk + q.ci1 * y_prev;
        D = q.ad * D + q.bd * (yk - y_prev);
        y_prev = yk;
        worst = std::max(worst, std::abs(q.kp * yk + I + D - v_law));
        scale = std::max(scale, std::abs(v_law));
      }
      EXPECT_LT(worst, 1e-12 * scale) << c.method;
    }
  }
}

// The observer recursion (ObserverCompensatorLaw::recursion) closed with its own command u = -v
// is the compensator's law: z+ = (F - G Kz) z + (Ly - G Ky) y, v = Kz z + Ky y has the law's
// transfer function, for both estimators; the current form of a model with D != 0 has none.
TEST(DigitalController, ObserverRecursionIsTheLaw) {
  std::mt19937 rng(17);
  const lti::StateSpace Pd = lti::c2d(random_plant(rng, 3, 1, 1, false), 0.01, lti::C2dMethod::kZoh);
  const Matrix K = Matrix::Random(1, 3), L = Matrix::Random(3, 1);
  for (const EstimatorForm form : {EstimatorForm::kPredictor, EstimatorForm::kCurrent}) {
    const DigitalController c = realize_observer_compensator(Pd, K, L, "x", form);
    const ObserverRecursion& r = *std::get<ObserverCompensatorLaw>(c.form).recursion;
    const lti::StateSpace closed(r.F - r.G * r.Kz, r.Ly - r.G * r.Ky, r.Kz, r.Ky, Pd.timebase());
    for (const Complex z : {Complex(0.3, 0.4), Complex(-0.7, 0.1), Complex(1.5, -0.2)}) {
      const Complex a = frequency_response(closed, z)(0, 0), b = frequency_response(c.law, z)(0, 0);
      EXPECT_LT(std::abs(a - b), 1e-12 * std::abs(b));
    }
  }
  const lti::StateSpace PdD(Pd.A(), Pd.B(), Pd.C(), Matrix::Constant(1, 1, 0.1), Pd.timebase());
  const DigitalController cur = realize_observer_compensator(PdD, K, L, "x", EstimatorForm::kCurrent);
  EXPECT_FALSE(std::get<ObserverCompensatorLaw>(cur.form).recursion.has_value());
  EXPECT_TRUE(std::get<ObserverCompensatorLaw>(realize_observer_compensator(PdD, K, L, "x").form).recursion);
}

// An emulated compensator keeps its gains and the map to its law's initial state: the Tustin law
// state of a continuous state x̂ with the measurement y is M x̂ + N y (lti::c2d's Tustin
// realization, z = ((I - αA) x - αB y) / √(2α)); the map is the identity for ZOH; a plain
// emulation has no compensator.
TEST(DigitalController, EmulatedCompensatorKeepsItsGainsAndStart) {
  std::mt19937 rng(19);
  const double Ts = 0.02;
  const lti::StateSpace P = random_plant(rng, 3, 1, 1, false);
  const Matrix K = Matrix::Random(1, 3), L = Matrix::Random(3, 1);
  const DigitalController t = realize_emulated_compensator(P, K, L, Ts, lti::C2dMethod::kTustin);
  const EmulationLaw& e = std::get<EmulationLaw>(t.form);
  ASSERT_TRUE(e.compensator && e.compensator->start);
  EXPECT_EQ(state_gains(t).K, K);
  EXPECT_EQ(state_gains(t).L, L);
  const Matrix& A = e.continuous.A();
  const double alpha = Ts / 2.0;
  EXPECT_LT((e.compensator->start->M - (Matrix::Identity(3, 3) - alpha * A) / std::sqrt(Ts)).norm(), 1e-14);
  EXPECT_LT((e.compensator->start->N + alpha * e.continuous.B().col(0) / std::sqrt(Ts)).norm(), 1e-14);
  const DigitalController z = realize_emulated_compensator(P, K, L, Ts, lti::C2dMethod::kZoh);
  EXPECT_EQ(std::get<EmulationLaw>(z.form).compensator->start->M, Matrix::Identity(3, 3));
  const DigitalController plain = realize_emulation(e.continuous, Ts, lti::C2dMethod::kTustin, "plain");
  EXPECT_FALSE(std::get<EmulationLaw>(plain.form).compensator);
  EXPECT_EQ(state_gains(plain).K.size(), 0);
  EXPECT_TRUE(std::get<EmulationLaw>(plain.form) == std::get<EmulationLaw>(plain.form));
  EXPECT_FALSE(std::get<EmulationLaw>(plain.form) == e);  // the same law, but no compensator
}

TEST(DigitalController, BadInput) {
  EXPECT_THROW(realize_state_feedback(Matrix::Constant(1, 2, std::nan("")), 0.01), InvalidArgument);
  EXPECT_THROW(realize_state_feedback(Matrix::Ones(1, 2), 0.0), InvalidArgument);
  EXPECT_THROW(realize_state_feedback(Matrix::Ones(1, 2), -0.01), InvalidArgument);
  EXPECT_THROW(realize_emulation(lti::ss(Matrix::Ones(1, 1), 0.01), 0.01, lti::C2dMethod::kTustin, "x"),
               TimebaseError);
  const lti::StateSpace Pd =
      lti::ss(Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1), 0.01);
  EXPECT_THROW(realize_emulated_compensator(Pd, Matrix::Ones(1, 1), Matrix::Ones(1, 1), 0.01), TimebaseError);
}

}  // namespace
}  // namespace motobalance::design
