// Sampled-data loops: closed-form scalar cases, the interconnection against lti::feedback of the ZOH
// model, convergence to the continuous loop as Ts -> 0, Ts_max on an analytic case, the errors,
// and the thesis's designs against the Octave reference (tests/oracle/sampled_reference.m).
// It is built with robot's tests: the thesis's designs run on the kit's model, from plant, which sim
// itself does not see.
#include "motobalance/sim/sampled_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/design/pid.hpp"
#include "motobalance/design/place.hpp"
#include "motobalance/design/redesign.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "support/oracle.hpp"

namespace motobalance::sim {
namespace {

using design::EstimatorForm;
using testing::complex_of;
using testing::load_oracle;
using testing::matrix_of;
using testing::multiset_rel_diff;

constexpr ComputationDelay kDelays[] = {ComputationDelay::kNone, ComputationDelay::kOneSample};

lti::StateSpace scalar_plant(double a, double b) {
  return lti::ss(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, b), Matrix::Ones(1, 1),
                 Matrix::Zero(1, 1));
}

// The rounded matrices of thesis appendix .2.
lti::StateSpace thesis_plant() {
  Matrix A(3, 3), B(3, 1), C(1, 3);
  A << 0.0, 1.0, 0.0, 96.524, 0.0, 0.0194, -96.524, 0.0, -0.667;
  B << 0.0, -1.0235, 34.7743;
  C << 1.0, 0.0, 0.0;
  return lti::ss(A, B, C, Matrix::Zero(1, 1));
}

Matrix random_matrix(std::mt19937& gen, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> d(0.0, 1.0);
  Matrix M(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) M(i, j) = d(gen);
  return M;
}

// Largest |log(z)/Ts - s| / |s| over the continuous poles s, each matched to the nearest z.
double continuum_error(const CVector& s, const CVector& z, double Ts) {
  double worst = 0.0;
  for (auto p : s) {
    double best = std::numeric_limits<double>::infinity();
    for (auto q : z) best = std::min(best, std::abs(std::log(q) / Ts - p) / std::abs(p));
    worst = std::max(worst, best);
  }
  return worst;
}

// ------------------------------------------------------------------------------------------
// Closed forms

TEST(SampledDataScalar, StateFeedbackPoleIsExact) {
  // x' = a x + b u, u = -k x[k] held: x[k+1] = (e^{aTs} - (e^{aTs} - 1) b k / a) x[k].
  for (double a : {2.0, -0.5, 9.8}) {
    for (double Ts : {0.001, 0.01, 0.2}) {
      const double b = 3.0, k = 4.0;
      const SampledLoop r = sampled_state_feedback(scalar_plant(a, b), Matrix::Constant(1, 1, k), Ts);
      const double e = std::exp(a * Ts);
      const double expected = e - (e - 1.0) * b * k / a;
      ASSERT_EQ(r.poles.size(), 1);
      EXPECT_NEAR(r.poles(0).real(), expected, 1e-13 * std::max(1.0, std::abs(expected)));
      EXPECT_EQ(r.poles(0).imag(), 0.0);
      EXPECT_NEAR(r.spectral_radius, std::abs(expected), 1e-13 * std::max(1.0, std::abs(expected)));
      EXPECT_EQ(r.stability,
                std::abs(expected) < 1.0 ? analysis::Stability::kStable : analysis::Stability::kUnstable);
      EXPECT_EQ(r.plant_states, 1);
      EXPECT_EQ(r.controller_states, 0);
      EXPECT_EQ(r.delay_states, 0);
      EXPECT_DOUBLE_EQ(r.closed_loop.ts(), Ts);
    }
  }
}

TEST(SampledDataScalar, OneSampleDelayCharacteristicPolynomial) {
  // With w[k+1] = k x[k], u = -w: [x; w]+ = [[Phi, -Gamma], [k, 0]] [x; w],
  // characteristic polynomial z^2 - Phi z + Gamma k, Gamma = (e^{aTs} - 1) b / a.
  const double a = 2.0, b = 3.0, k = 4.0;
  for (double Ts : {0.001, 0.01, 0.05, 0.2}) {
    const SampledLoop r = sampled_state_feedback(scalar_plant(a, b), Matrix::Constant(1, 1, k), Ts,
                                                 ComputationDelay::kOneSample);
    const double Phi = std::exp(a * Ts), Gamma = (Phi - 1.0) * b / a;
    ASSERT_EQ(r.closed_loop.nx(), 2);
    EXPECT_EQ(r.delay_states, 1);
    EXPECT_NEAR(r.closed_loop.A()(0, 0), Phi, 1e-14);
    EXPECT_NEAR(r.closed_loop.A()(0, 1), -Gamma, 1e-14);
    EXPECT_NEAR(r.closed_loop.A()(1, 0), k, 1e-14);
    EXPECT_EQ(r.closed_loop.A()(1, 1), 0.0);
    const Complex disc = std::sqrt(Complex(Phi * Phi - 4.0 * Gamma * k, 0.0));
    const CVector expected = (CVector(2) << 0.5 * (Phi + disc), 0.5 * (Phi - disc)).finished();
    EXPECT_LT(multiset_rel_diff(r.poles, expected), 1e-12) << "Ts = " << Ts;
    // Product and sum of the roots: the polynomial's coefficients.
    EXPECT_NEAR((r.poles(0) * r.poles(1)).real(), Gamma * k, 1e-12);
    EXPECT_NEAR((r.poles(0) + r.poles(1)).real(), Phi, 1e-12);
  }
}

TEST(SampledDataScalar, TsMaxMatchesTheClosedForm) {
  // p(T) = c - (c - 1) e^{aT}, c = bk/a > 1, leaves the unit circle at p = -1:
  // T* = ln((c + 1)/(c - 1)) / a.
  const double a = 10.0, b = 2.0, k = 25.0, c = b * k / a;  // T* = ln(1.5) / 10 = 40.5 ms
  const double expected = std::log((c + 1.0) / (c - 1.0)) / a;
  const lti::StateSpace P = scalar_plant(a, b);
  const TsMaxResult r = ts_max(
      [&](double Ts) { return sampled_state_feedback(P, Matrix::Constant(1, 1, k), Ts).spectral_radius; });
  ASSERT_TRUE(r.ts_max.has_value());
  ASSERT_TRUE(r.first_unstable.has_value());
  EXPECT_LT(*r.ts_max, expected);
  EXPECT_GE(*r.first_unstable, expected);
  EXPECT_LE(*r.first_unstable - *r.ts_max, 1e-4 * *r.ts_max);
  EXPECT_NEAR(*r.ts_max / expected, 1.0, 1e-4);
  EXPECT_GT(r.evaluations, 2);
}

TEST(SampledDataLoop, StructureOfTheStateFeedbackLoop) {
  const lti::StateSpace P = thesis_plant();
  const Matrix K = design::lqr(P, Matrix::Identity(3, 3), Matrix::Constant(1, 1, 0.01)).K;
  const double Ts = 0.004;
  const lti::StateSpace Pd = lti::c2d(P, Ts);
  const SampledLoop r = sampled_state_feedback(P, K, Ts);
  EXPECT_LT(testing::rel_diff(r.closed_loop.A(), Pd.A() - Pd.B() * K), 1e-14);
  EXPECT_LT(testing::rel_diff(r.closed_loop.B(), Pd.B()), 1e-14);
  // Outputs [x; u], u = r - K x.
  ASSERT_EQ(r.closed_loop.ny(), 4);
  EXPECT_LT(testing::rel_diff(r.closed_loop.C().topRows(3), Matrix::Identity(3, 3)), 1e-15);
  EXPECT_LT(testing::rel_diff(r.closed_loop.C().bottomRows(1), -K), 1e-15);
  EXPECT_EQ(r.closed_loop.D()(3, 0), 1.0);
  EXPECT_EQ(r.plant.nx(), 3);
  EXPECT_EQ(r.plant.ny(), 3);  // full state measured

  const SampledLoop d = sampled_state_feedback(P, K, Ts, ComputationDelay::kOneSample);
  ASSERT_EQ(d.closed_loop.nx(), 4);
  EXPECT_LT(testing::rel_diff(d.closed_loop.A().topLeftCorner(3, 3), Pd.A()), 1e-15);
  EXPECT_LT(testing::rel_diff(d.closed_loop.A().topRightCorner(3, 1), -Pd.B()), 1e-15);
  EXPECT_LT(testing::rel_diff(d.closed_loop.A().bottomLeftCorner(1, 3), K), 1e-15);
  EXPECT_EQ(d.closed_loop.A()(3, 3), 0.0);
  EXPECT_EQ(d.closed_loop.C()(3, 3), -1.0);  // u = r - w
}

TEST(SampledDataLoop, AgreesWithFeedbackOfTheZohModel) {
  // Random MIMO plants with feedthrough and dynamic controllers with feedthrough: the loop must be
  // lti::feedback(Pd, Cd) (states [x; x_c]) and, with the delay, lti::feedback(Pd, z^-1 Cd).
  std::mt19937 gen(20240611u);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Index n = 2 + trial % 4, m = 1 + trial % 2, p = 1 + (trial / 2) % 3, nc = trial % 3;
    const double Ts = 0.05;
    const lti::StateSpace P(random_matrix(gen, n, n), random_matrix(gen, n, m), random_matrix(gen, p, n),
                            0.3 * random_matrix(gen, p, m));
    const lti::StateSpace Cd(0.5 * random_matrix(gen, nc, nc), random_matrix(gen, nc, p),
                             random_matrix(gen, m, nc), 0.3 * random_matrix(gen, m, p), lti::Timebase(Ts));
    const lti::StateSpace Pd = lti::c2d(P, Ts);

    const SampledLoop r = sampled_loop(P, Cd);
    const lti::StateSpace f = lti::feedback(Pd, Cd);
    ASSERT_EQ(r.closed_loop.nx(), n + nc);
    EXPECT_LT(testing::rel_diff(r.closed_loop.A(), f.A()), 1e-12) << trial;
    EXPECT_LT(testing::rel_diff(r.closed_loop.B(), f.B()), 1e-12) << trial;
    EXPECT_LT(testing::rel_diff(r.closed_loop.C().topRows(p), f.C()), 1e-12) << trial;
    EXPECT_LT(testing::rel_diff(r.closed_loop.D().topRows(p), f.D()), 1e-12) << trial;

    const lti::StateSpace delay(Matrix::Zero(m, m), Matrix::Identity(m, m), Matrix::Identity(m, m),
                                Matrix::Zero(m, m), lti::Timebase(Ts));
    const SampledLoop rd = sampled_loop(P, Cd, ComputationDelay::kOneSample);
    const lti::StateSpace fd = lti::feedback(Pd, lti::series(Cd, delay));
    ASSERT_EQ(rd.closed_loop.nx(), n + nc + m);
    EXPECT_LT(testing::rel_diff(rd.closed_loop.A(), fd.A()), 1e-12) << trial;
    EXPECT_LT(testing::rel_diff(rd.closed_loop.B(), fd.B()), 1e-12) << trial;
    EXPECT_LT(testing::rel_diff(rd.closed_loop.C().topRows(p), fd.C()), 1e-12) << trial;
    EXPECT_LT(multiset_rel_diff(rd.poles, analysis::pole(fd)), 1e-10) << trial;
  }
}

TEST(SampledDataLoop, ControlOutputIsTheAppliedInput) {
  // Propagate the loop one step by hand: u[k] from the output row equals r - v.
  std::mt19937 gen(7u);
  const lti::StateSpace P(random_matrix(gen, 3, 3), random_matrix(gen, 3, 1), random_matrix(gen, 1, 3),
                          Matrix::Constant(1, 1, 0.2));
  const lti::StateSpace Cd(Matrix::Constant(1, 1, 0.5), Matrix::Ones(1, 1), Matrix::Constant(1, 1, 2.0),
                           Matrix::Constant(1, 1, 0.7), lti::Timebase(0.1));
  const SampledLoop r = sampled_loop(P, Cd);
  const Vector z = random_matrix(gen, 4, 1);
  const double rr = 0.3;
  const Vector out = r.closed_loop.C() * z + r.closed_loop.D() * Vector::Constant(1, rr);
  const double y = out(0), u = out(1);
  // y = C x + D u and u = r - (Cc xc + Dc y).
  EXPECT_NEAR(y, (P.C() * z.head(3))(0) + 0.2 * u, 1e-14);
  EXPECT_NEAR(u, rr - (2.0 * z(3) + 0.7 * y), 1e-14);
}

// ------------------------------------------------------------------------------------------
// Towards continuous time

TEST(SampledDataContinuum, StateFeedbackPolesApproachTheContinuousLoop) {
  // z = e^{s_cl Ts} + O(Ts^2), so log(z)/Ts -> s_cl with an error proportional to Ts.
  const lti::StateSpace P = thesis_plant();
  Matrix Q = Matrix::Zero(3, 3);
  Q.diagonal() << 100.0, 0.25, 1e-5;
  const design::LqrResult lq = design::lqr(P, Q, Matrix::Constant(1, 1, 0.000069));
  for (ComputationDelay delay : kDelays) {
    const double e1 =
        continuum_error(lq.closed_loop_poles, sampled_state_feedback(P, lq.K, 1e-4, delay).poles, 1e-4);
    const double e2 =
        continuum_error(lq.closed_loop_poles, sampled_state_feedback(P, lq.K, 1e-5, delay).poles, 1e-5);
    EXPECT_LT(e1, 0.05);
    EXPECT_GT(e1 / e2, 8.0);
    EXPECT_LT(e1 / e2, 12.0);
  }
  // With the delay the extra pole tends to z = 0.
  const SampledLoop d = sampled_state_feedback(P, lq.K, 1e-4, ComputationDelay::kOneSample);
  EXPECT_LT(std::abs(d.poles(d.poles.size() - 1)), 0.05);
}

TEST(SampledDataContinuum, PidAndCompensatorsApproachTheContinuousLoop) {
  const lti::StateSpace P = thesis_plant();
  // PID Kp = -280, Ki = -60, Kd = -23 (thesis §3.1.3): the continuous loop has 4 poles, the
  // discrete one 5 (backward-Euler derivative pole at z = 0).
  const design::Pid pid{-280.0, -60.0, -23.0, 0.0};
  const design::ClosedLoop cl = design::pid_closed_loop(lti::tf(P), pid);
  double previous = 0.0;
  for (double Ts : {1e-3, 1e-4}) {
    const SampledLoop r = sampled_pid(P, pid, Ts);
    ASSERT_EQ(r.poles.size(), 5);
    const double e = continuum_error(cl.poles, r.poles, Ts);
    EXPECT_LT(e, 50.0 * Ts);
    if (previous > 0.0) {
      EXPECT_GT(previous / e, 5.0);
    }
    previous = e;
  }
  // Compensators emulated (Tustin and ZOH of the continuous compensator): the error is O(Ts).
  // A tame plant (x'' = 2 x + u, y = x; controller poles -2, -3, observer -6, -8): the
  // motorcycle's observer gains (up to 1e9) need Ts far below 1e-5 to reach the asymptotic regime.
  {
    const lti::StateSpace G =
        lti::ss((Matrix(2, 2) << 0.0, 1.0, 2.0, 0.0).finished(), (Matrix(2, 1) << 0.0, 1.0).finished(),
                (Matrix(1, 2) << 1.0, 0.0).finished(), Matrix::Zero(1, 1));
    const Matrix Kg = design::place(G.A(), G.B(), Vector((Vector(2) << -2.0, -3.0).finished())).K;
    const Matrix Lg = design::observer_gain(G.A(), G.C(), Vector((Vector(2) << -6.0, -8.0).finished())).L;
    const CVector sg = (CVector(4) << -2.0, -3.0, -6.0, -8.0).finished();
    for (lti::C2dMethod method : {lti::C2dMethod::kTustin, lti::C2dMethod::kZoh}) {
      const SampledLoop r1 = emulated_compensator(G, Kg, Lg, 1e-3, method);
      const SampledLoop r2 = emulated_compensator(G, Kg, Lg, 1e-4, method);
      ASSERT_EQ(r1.poles.size(), 4);
      const double e1 = continuum_error(sg, r1.poles, 1e-3), e2 = continuum_error(sg, r2.poles, 1e-4);
      EXPECT_LT(e1, 0.1) << lti::to_string(method);
      EXPECT_GT(e1 / e2, 7.0) << lti::to_string(method);
      EXPECT_LT(e1 / e2, 13.0) << lti::to_string(method);
    }
  }
  // Compensator place.case1 with a 10x faster observer redesigned on the ZOH model (predictor
  // and current forms).
  const Vector pc = (Vector(3) << -9.835, -9.816, -0.6475).finished();
  CVector s(6);
  s << pc.cast<Complex>(), (10.0 * pc).cast<Complex>();
  const double Ts = 1e-4;
  for (EstimatorForm form : {EstimatorForm::kPredictor, EstimatorForm::kCurrent}) {
    const Matrix Kd = design::redesign_place(P, pc, Ts).K;
    const Matrix Ld = design::redesign_observer(P, CVector((10.0 * pc).cast<Complex>()), Ts, form).L;
    const SampledLoop r = sampled_compensator(P, Kd, Ld, Ts, form);
    // Redesigned without delay: the separation principle puts the poles exactly at e^{s Ts}.
    EXPECT_LT(continuum_error(s, r.poles, Ts), 1e-6);
  }
}

TEST(SampledDataRedesign, MappedPolesAreExactWithoutDelay) {
  const lti::StateSpace P = thesis_plant();
  const Vector pc = (Vector(3) << -60.0, -30.0, -20.0).finished();
  for (double Ts : {0.001, 0.01, 0.05}) {
    const Matrix Kd = design::redesign_place(P, pc, Ts).K;
    const SampledLoop r = sampled_state_feedback(P, Kd, Ts);
    EXPECT_LT(multiset_rel_diff(r.poles, design::map_poles(pc, Ts)), 1e-9) << Ts;
  }
}

TEST(SampledDataPid, ParallelRealizationIsTheDiscretePid) {
  const design::Pid pid{-280.0, -60.0, -23.0, 0.0};
  for (double Ts : {1e-5, 0.01}) {
    for (design::DiscretizationMethod integral :
         {design::DiscretizationMethod::kBackwardEuler, design::DiscretizationMethod::kTustin}) {
      const design::DiscretePidOptions o{integral, design::DiscretizationMethod::kBackwardEuler};
      const lti::StateSpace c = design::pid_realization(pid, Ts, o);
      const lti::TransferFunction g = design::discrete_pid(pid, Ts, o).controller;
      ASSERT_EQ(c.nx(), 2);
      EXPECT_DOUBLE_EQ(c.ts(), Ts);
      for (Complex z : {Complex(0.3, 0.4), Complex(-0.7, 0.1), Complex(2.0, -1.0)}) {
        const CMatrix R = (z * CMatrix::Identity(2, 2) - c.A().cast<Complex>()).inverse();
        const Complex v = (c.D().cast<Complex>() + c.C().cast<Complex>() * R * c.B().cast<Complex>())(0, 0);
        EXPECT_LT(std::abs(v - g(z)), 1e-12 * std::abs(g(z))) << z;
      }
    }
  }
  // PD: one state; P: none.
  EXPECT_EQ(design::pid_realization(design::Pid{-2209.0, 0.0, -70.0, 0.0}, 0.01).nx(), 1);
  EXPECT_EQ(design::pid_realization(design::Pid{-2209.0, 0.0, 0.0, 0.0}, 0.01).nx(), 0);
}

TEST(SampledDataPid, TinySamplingPeriodsAgreeWithSixtyDigits) {
  // tests/oracle/sampled_mpmath.py: 1 - rho ~ 3e-9 at Ts = 1e-6, near the 1e-9 stability
  // tolerance; the parallel realization keeps 3 digits of it (the companion form of the
  // combined polynomial, and Octave's ss(tf), do not: both call the loop unstable there).
  const nlohmann::json j = load_oracle("sampled_mpmath_thesis-printed.json");
  const lti::StateSpace P = thesis_plant();
  const design::Pid pid{-280.0, -60.0, -23.0, 0.0};
  ASSERT_EQ(j["cases"].size(), 8u);
  for (const nlohmann::json& c : j["cases"]) {
    const design::DiscretePidOptions o{c["id"] == "pid.pid.trial.tustin"
                                           ? design::DiscretizationMethod::kTustin
                                           : design::DiscretizationMethod::kBackwardEuler,
                                       design::DiscretizationMethod::kBackwardEuler};
    const ComputationDelay d = c["delay"] == "none" ? ComputationDelay::kNone : ComputationDelay::kOneSample;
    const double Ts = c["Ts"].get<double>(), expected = c["spectral_radius_minus_one"].get<double>();
    const SampledLoop r = sampled_pid(P, pid, Ts, o, d);
    EXPECT_NEAR(r.spectral_radius - 1.0, expected, 0.01 * std::abs(expected)) << c.dump();
    EXPECT_EQ(r.stability, analysis::Stability::kStable) << c.dump();
  }
}

TEST(SampledDataRedesign, DelayAwareStateFeedback) {
  // dlqr on the model with the input delay: the loop run with the delay has the poles of the
  // design loop plus one at z = 0 (controller copy of the held command).
  const lti::StateSpace P = thesis_plant();
  const Matrix Q = Matrix::Identity(3, 3), R = Matrix::Constant(1, 1, 0.01);
  for (double Ts : {0.002, 0.01, 0.02}) {
    const design::LqrResult d = design::redesign_lqr_delayed(P, Q, R, Ts);
    ASSERT_EQ(d.K.cols(), 4);
    const SampledLoop r = sampled_delay_aware_state_feedback(P, d.K, Ts);
    ASSERT_EQ(r.closed_loop.nx(), 5);
    EXPECT_EQ(r.delay_states, 1);
    EXPECT_EQ(r.controller_states, 1);
    CVector expected(5);
    expected << d.closed_loop_poles, Complex(0.0, 0.0);
    // The design loop has a pole at z = 0 (dlqr on the delayed model) and the copy c = w adds
    // another: a 2x2 Jordan block at 0, whose computed eigenvalues split by ~sqrt(eps ||A||)
    // (1e-8 at Ts = 0.01, 2e-7 at 0.02, as LAPACK's balanced dgeev returns them).
    EXPECT_LT(multiset_rel_diff(r.poles, expected), 1e-6) << Ts;
    EXPECT_EQ(r.stability, analysis::Stability::kStable) << Ts;
  }
  EXPECT_THROW(sampled_delay_aware_state_feedback(P, Matrix::Ones(1, 3), 0.01), DimensionError);
  EXPECT_THROW(sampled_delay_aware_state_feedback(P, Matrix::Ones(1, 4), 0.0), InvalidArgument);
}

// ------------------------------------------------------------------------------------------
// Errors

TEST(SampledDataErrors, BadSamplingTimes) {
  const lti::StateSpace P = scalar_plant(1.0, 1.0);
  const Matrix K = Matrix::Constant(1, 1, 3.0);
  for (double Ts : {0.0, -0.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(sampled_state_feedback(P, K, Ts), InvalidArgument) << Ts;
    EXPECT_THROW(sampled_pid(P, design::Pid{1.0, 0.0, 0.0, 0.0}, Ts), InvalidArgument) << Ts;
    EXPECT_THROW(sampled_compensator(P, K, K, Ts), InvalidArgument) << Ts;
    EXPECT_THROW(emulated_compensator(P, K, K, Ts), InvalidArgument) << Ts;
    EXPECT_THROW(zoh_model(P, Ts), InvalidArgument) << Ts;
  }
}

TEST(SampledDataErrors, TimebasesAreNeverMixed) {
  const lti::StateSpace P = scalar_plant(1.0, 1.0);
  const lti::StateSpace continuous_controller = lti::ss(Matrix::Constant(1, 1, 3.0));
  EXPECT_THROW(sampled_loop(P, continuous_controller), TimebaseError);
  const lti::StateSpace c01 = lti::ss(Matrix::Constant(1, 1, 3.0), 0.01);
  const lti::StateSpace Pd02 = lti::c2d(P, 0.02);
  EXPECT_THROW(sampled_loop(Pd02, c01), TimebaseError);
  EXPECT_THROW(sampled_state_feedback(Pd02, Matrix::Constant(1, 1, 3.0), 0.01), TimebaseError);
  EXPECT_THROW(sampled_compensator(Pd02, Matrix::Ones(1, 1), Matrix::Ones(1, 1), 0.01), TimebaseError);
  // The same discrete plant on the right Ts is accepted as the ZOH model.
  const SampledLoop ok = sampled_loop(lti::c2d(P, 0.01), c01);
  EXPECT_LT(std::abs(ok.poles(0).real() -
                     sampled_state_feedback(P, Matrix::Constant(1, 1, 3.0), 0.01).poles(0).real()),
            1e-15);
  // Emulation discretizes a continuous controller of a continuous plant.
  EXPECT_THROW(emulated_controller(P, c01, 0.01), TimebaseError);
  EXPECT_THROW(emulated_compensator(Pd02, Matrix::Ones(1, 1), Matrix::Ones(1, 1), 0.02), TimebaseError);
}

TEST(SampledDataErrors, SizesAndAlgebraicLoops) {
  const lti::StateSpace P = thesis_plant();
  EXPECT_THROW(sampled_state_feedback(P, Matrix::Ones(1, 2), 0.01), DimensionError);
  EXPECT_THROW(sampled_state_feedback(P, Matrix::Constant(1, 3, std::nan("")), 0.01), InvalidArgument);
  EXPECT_THROW(sampled_loop(P, lti::ss(Matrix::Ones(1, 3), 0.01)), DimensionError);
  EXPECT_THROW(sampled_compensator(P, Matrix::Ones(1, 3), Matrix::Ones(2, 1), 0.01), DimensionError);
  const lti::StateSpace mimo(Matrix::Identity(2, 2), Matrix::Identity(2, 2), Matrix::Identity(2, 2),
                             Matrix::Zero(2, 2));
  EXPECT_THROW(sampled_pid(mimo, design::Pid{1.0, 0.0, 0.0, 0.0}, 0.01), DimensionError);
  // Tustin derivative without a filter is refused by discrete_pid.
  EXPECT_THROW(
      sampled_pid(P, design::Pid{-2209.0, 0.0, -70.0, 0.0}, 0.01,
                  {design::DiscretizationMethod::kBackwardEuler, design::DiscretizationMethod::kTustin}),
      InvalidArgument);
  // u = r - Dc (C x + D u) with D Dc = -1: no solution; the delay removes the algebraic loop.
  const lti::StateSpace Pf =
      lti::ss(Matrix::Constant(1, 1, -1.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1));
  const lti::StateSpace c = lti::ss(Matrix::Constant(1, 1, -1.0), 0.1);
  EXPECT_THROW(sampled_loop(Pf, c), NoSolution);
  EXPECT_NO_THROW(sampled_loop(Pf, c, ComputationDelay::kOneSample));
}

// ------------------------------------------------------------------------------------------
// Ts_max

TEST(TsMax, EdgesOfTheRange) {
  // Stable everywhere: ts_hi; unstable at ts_lo: nullopt.
  const TsMaxResult all = ts_max([](double) { return 0.5; });
  ASSERT_TRUE(all.ts_max.has_value());
  EXPECT_EQ(*all.ts_max, 0.1);
  EXPECT_FALSE(all.first_unstable.has_value());
  EXPECT_EQ(all.evaluations, 26);  // ts_lo, every 8th grid point, ts_hi
  TsMaxOptions each;
  each.coarse_stride = 1;
  EXPECT_EQ(ts_max([](double) { return 0.5; }, each).evaluations, 200);
  const TsMaxResult none = ts_max([](double) { return 1.5; });
  EXPECT_FALSE(none.ts_max.has_value());
  EXPECT_EQ(none.evaluations, 1);
  // A boundary within the stability tolerance counts as not stable.
  EXPECT_FALSE(ts_max([](double) { return 1.0 - 1e-10; }).ts_max.has_value());
  // A known threshold, and the verdict overload on the same criterion.
  const double T = 0.0123;
  const TsMaxResult r = ts_max([&](double Ts) { return Ts < T ? 0.9 : 1.1; });
  const TsMaxResult v = ts_max(
      [&](double Ts) { return Ts < T ? analysis::Stability::kStable : analysis::Stability::kMarginal; });
  ASSERT_TRUE(r.ts_max && r.first_unstable && v.ts_max);
  EXPECT_LT(*r.ts_max, T);
  EXPECT_GE(*r.first_unstable, T);
  EXPECT_LE(*r.first_unstable - *r.ts_max, 1e-4 * *r.ts_max);
  ASSERT_TRUE(v.first_unstable.has_value());
  EXPECT_LT(*v.ts_max, T);
  EXPECT_GE(*v.first_unstable, T);
  EXPECT_LE(*v.first_unstable - *v.ts_max, 1e-4 * *v.ts_max);
  // Custom range and resolution.
  TsMaxOptions o;
  o.ts_lo = 1e-3;
  o.ts_hi = 1.0;
  o.grid_points = 10;
  o.rel_tol = 1e-8;
  const TsMaxResult c = ts_max([&](double Ts) { return Ts < T ? 0.9 : 1.1; }, o);
  ASSERT_TRUE(c.ts_max.has_value());
  EXPECT_NEAR(*c.ts_max, T, 2e-8 * T);
}

// The coarse-then-fine scan finds the point-by-point scan's first failure, wherever it lies on
// the grid (between, on, and at either end of the coarse points), with fewer evaluations past
// the first coarse points.
TEST(TsMax, CoarseScanGivesThePointByPointAnswer) {
  TsMaxOptions each;
  each.coarse_stride = 1;
  const Vector grid = log_grid(1e-6, 0.1, 200);
  for (Eigen::Index k = 1; k < grid.size(); ++k) {
    for (const double T : {grid(k), std::sqrt(grid(k - 1) * grid(k))}) {
      const auto f = [&](double Ts) { return Ts < T ? 0.9 : 1.1; };
      const TsMaxResult fast = ts_max(f), slow = ts_max(f, each);
      ASSERT_TRUE(fast.ts_max && slow.ts_max) << k;
      EXPECT_EQ(*fast.ts_max, *slow.ts_max) << k;
      EXPECT_EQ(*fast.first_unstable, *slow.first_unstable) << k;
      EXPECT_LE(fast.evaluations, slow.evaluations + 1) << k;  // + 1: a coarse point past the failure
      if (k >= 16) {
        EXPECT_LT(fast.evaluations, slow.evaluations) << k;
      }
    }
  }
  // An instability window narrower than the coarse spacing, between two stable coarse points,
  // is what the coarse scan gives up (sampled_data.hpp): the point-by-point scan sees it.
  const double a = grid(10), b = grid(12);
  const auto island = [&](double Ts) { return Ts > a && Ts < b ? 1.1 : 0.9; };
  EXPECT_EQ(*ts_max(island).ts_max, 0.1);
  EXPECT_LT(*ts_max(island, each).ts_max, b);
}

// On a smooth spectral radius the final bracket is narrowed by regula falsi, in fewer
// evaluations than the bisection that a bare verdict allows, to the same tolerance around the
// crossing rho = 1 - stability_tol (known here in closed form).
TEST(TsMax, InterpolationNeedsFewerEvaluationsThanBisection) {
  for (const double a : {6.0, 40.0, 900.0}) {
    const auto rho = [&](double Ts) { return 0.2 + std::exp(a * Ts) - 1.0 + 0.4 * std::sqrt(Ts); };
    const TsMaxOptions o;
    const double limit = 1.0 - o.stability_tol;
    double lo = 1e-6, hi = 0.1;  // the crossing, by bisection to the last bit
    for (int i = 0; i < 200; ++i) (rho(0.5 * (lo + hi)) < limit ? lo : hi) = 0.5 * (lo + hi);
    const double T = lo;
    const TsMaxResult graded = ts_max(std::function<double(double)>(rho), o);
    const TsMaxResult verdict =
        ts_max(std::function<analysis::Stability(double)>([&](double Ts) {
                 return rho(Ts) < limit ? analysis::Stability::kStable : analysis::Stability::kUnstable;
               }),
               o);
    for (const TsMaxResult* r : {&graded, &verdict}) {
      ASSERT_TRUE(r->ts_max && r->first_unstable) << a;
      EXPECT_LE(*r->ts_max, T) << a;
      EXPECT_GE(*r->first_unstable, T) << a;
      EXPECT_LE(*r->first_unstable - *r->ts_max, o.rel_tol * *r->ts_max) << a;
    }
    EXPECT_LE(graded.evaluations + 4, verdict.evaluations) << a;
  }
}

// A radius of +inf (a loop that cannot be built at that Ts) is "not stable"; the refinement then
// bisects, and still meets the tolerance.
TEST(TsMax, InfiniteRadiusIsNotStable) {
  const double T = 0.0321;
  const TsMaxResult r =
      ts_max([&](double Ts) { return Ts < T ? 0.5 : std::numeric_limits<double>::infinity(); });
  ASSERT_TRUE(r.ts_max && r.first_unstable);
  EXPECT_LT(*r.ts_max, T);
  EXPECT_GE(*r.first_unstable, T);
  EXPECT_LE(*r.first_unstable - *r.ts_max, 1e-4 * *r.ts_max);
  EXPECT_THROW(ts_max([](double) { return -std::numeric_limits<double>::infinity(); }), InvalidArgument);
}

TEST(TsMax, BadInput) {
  const auto f = [](double) { return 0.5; };
  TsMaxOptions o;
  o.ts_lo = 0.0;
  EXPECT_THROW(ts_max(f, o), InvalidArgument);
  o = {};
  o.ts_hi = o.ts_lo;
  EXPECT_THROW(ts_max(f, o), InvalidArgument);
  o = {};
  o.grid_points = 1;
  EXPECT_THROW(ts_max(f, o), InvalidArgument);
  o = {};
  o.coarse_stride = 0;
  EXPECT_THROW(ts_max(f, o), InvalidArgument);
  o = {};
  o.rel_tol = 0.0;
  EXPECT_THROW(ts_max(f, o), InvalidArgument);
  o = {};
  o.stability_tol = std::nan("");
  EXPECT_THROW(ts_max(f, o), InvalidArgument);
  EXPECT_THROW(ts_max([](double) { return std::nan(""); }), InvalidArgument);
  EXPECT_THROW(ts_max([](double) { return -1.0; }), InvalidArgument);
  EXPECT_THROW(ts_max(std::function<double(double)>()), InvalidArgument);
  EXPECT_THROW(log_grid(1.0, 1.0, 5), InvalidArgument);
  EXPECT_THROW(log_grid(0.0, 1.0, 5), InvalidArgument);
  EXPECT_THROW(log_grid(1.0, 2.0, 1), InvalidArgument);
  EXPECT_THROW(spectral_radius_curve(f, (Vector(2) << 0.01, 0.0).finished()), InvalidArgument);
  EXPECT_THROW(spectral_radius_curve([](double) { return INFINITY; }, Vector::Constant(1, 0.01)),
               InvalidArgument);
}

TEST(TsMax, LogGridAndCurve) {
  const Vector g = log_grid(1e-6, 0.1, 6);
  ASSERT_EQ(g.size(), 6);
  for (Eigen::Index k = 0; k < g.size(); ++k)
    EXPECT_NEAR(g(k), std::pow(10.0, -6.0 + k), 1e-15 * std::pow(10.0, k));
  EXPECT_EQ(g(5), 0.1);
  const lti::StateSpace P = scalar_plant(2.0, 3.0);
  const auto rho = [&](double Ts) {
    return sampled_state_feedback(P, Matrix::Constant(1, 1, 4.0), Ts).spectral_radius;
  };
  const SpectralRadiusCurve c = spectral_radius_curve(rho, g);
  ASSERT_EQ(c.spectral_radius.size(), 6);
  for (Eigen::Index k = 0; k < g.size(); ++k) {
    const double e = std::exp(2.0 * g(k));
    EXPECT_NEAR(c.spectral_radius(k), std::abs(e - (e - 1.0) * 12.0 / 2.0), 1e-13);
    EXPECT_EQ(c.Ts(k), g(k));
  }
}

// ------------------------------------------------------------------------------------------
// The thesis's designs against Octave (tests/oracle/data/sampled_<robot>.json)

struct Design {
  std::string id;
  std::function<SampledLoop(double Ts, ComputationDelay delay)> loop;
};

std::vector<Design> designs_of(const nlohmann::json& ds, const lti::StateSpace& P) {
  std::vector<Design> out;
  for (const std::string id : {"lqr.case1", "lqr.case3", "place.case1", "place.case4"}) {
    const Matrix K = matrix_of(ds["state_feedback." + id]["K"]);
    out.push_back({"state_feedback." + id,
                   [P, K](double Ts, ComputationDelay d) { return sampled_state_feedback(P, K, Ts, d); }});
    const nlohmann::json& r = ds["redesign." + id];
    if (id.rfind("lqr", 0) == 0) {
      const Matrix Q = matrix_of(r["Q"]), R = matrix_of(r["R"]);
      out.push_back({"redesign." + id, [P, Q, R](double Ts, ComputationDelay d) {
                       return sampled_state_feedback(P, design::redesign_lqr(P, Q, R, Ts).K, Ts, d);
                     }});
      // Always with the delay: both entries of the file hold the same loop.
      out.push_back({"redesign_delayed." + id, [P, Q, R](double Ts, ComputationDelay) {
                       return sampled_delay_aware_state_feedback(
                           P, design::redesign_lqr_delayed(P, Q, R, Ts).K, Ts);
                     }});
    } else {
      const CVector poles = complex_of(r["poles"]);
      out.push_back({"redesign." + id, [P, poles](double Ts, ComputationDelay d) {
                       return sampled_state_feedback(P, design::redesign_place(P, poles, Ts).K, Ts, d);
                     }});
    }
  }
  for (const std::string id :
       {"pid.pd.tuned.backward_euler", "pid.pid.trial.backward_euler", "pid.pid.trial.tustin"}) {
    const nlohmann::json& e = ds[id];
    const design::Pid pid{e["Kp"].get<double>(), e["Ki"].get<double>(), e["Kd"].get<double>(), 0.0};
    const design::DiscretePidOptions o{e["integral"] == "tustin"
                                           ? design::DiscretizationMethod::kTustin
                                           : design::DiscretizationMethod::kBackwardEuler,
                                       design::DiscretizationMethod::kBackwardEuler};
    out.push_back({id, [P, pid, o](double Ts, ComputationDelay d) { return sampled_pid(P, pid, Ts, o, d); }});
  }
  for (const std::string method : {"tustin", "zoh"}) {
    const std::string id = "emulated.compensator.place.case1.x10." + method;
    const Matrix K = matrix_of(ds[id]["K"]), L = matrix_of(ds[id]["L"]);
    const lti::C2dMethod m = method == "tustin" ? lti::C2dMethod::kTustin : lti::C2dMethod::kZoh;
    out.push_back({id, [P, K, L, m](double Ts, ComputationDelay d) {
                     return emulated_compensator(P, K, L, Ts, m, d);
                   }});
  }
  for (const std::string form : {"predictor", "current"}) {
    const std::string id = "redesign.compensator.place.case1.x10." + form;
    const EstimatorForm f = form == "current" ? EstimatorForm::kCurrent : EstimatorForm::kPredictor;
    const CVector poles = complex_of(ds["redesign.place.case1"]["poles"]);
    const CVector fast = 10.0 * poles;
    out.push_back({id, [P, poles, fast, f](double Ts, ComputationDelay d) {
                     const Matrix K = design::redesign_place(P, poles, Ts).K;
                     const Matrix L = design::redesign_observer(P, fast, Ts, f).L;
                     return sampled_compensator(P, K, L, Ts, f, d);
                   }});
  }
  return out;
}

lti::StateSpace plant_of(const nlohmann::json& j) {
  // The matrices of the robot file, as Octave's robot_model computed them (design_<robot>.json).
  return lti::ss(matrix_of(j["A"]), matrix_of(j["B"]), matrix_of(j["C"]), matrix_of(j["D"]));
}

class SampledDataOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(SampledDataOracle, SpectralRadiusAndTsMaxAgreeWithOctave) {
  const nlohmann::json s = load_oracle("sampled_" + GetParam() + ".json");
  lti::StateSpace P = plant_of(load_oracle("design_" + GetParam() + ".json")["plant"]);
  if (GetParam() == "arduino-kit-rev2") {
    // The kit's plant as the library computes it (Table 2.1 through the linearization).
    const lti::StateSpace kit = plant::plant_model(plant::Motorcycle(plant::kit_rev2()).linearize());
    ASSERT_LT(testing::rel_diff(kit.A(), P.A()), 1e-12);
    ASSERT_LT(testing::rel_diff(kit.B(), P.B()), 1e-12);
    P = kit;
  }
  const double Ts = s["Ts"].get<double>();
  TsMaxOptions o;
  o.ts_lo = s["scan"]["ts_lo"].get<double>();
  o.ts_hi = s["scan"]["ts_hi"].get<double>();
  o.grid_points = s["scan"]["grid_points"].get<int>();
  o.rel_tol = s["scan"]["rel_tol"].get<double>();
  o.stability_tol = s["scan"]["stability_tol"].get<double>();
  const std::vector<Design> designs = designs_of(s["designs"], P);
  ASSERT_EQ(designs.size(), s["designs"].size());
  for (const Design& d : designs) {
    const nlohmann::json& e = s["designs"][d.id];
    for (ComputationDelay delay : kDelays) {
      const std::string tag = delay == ComputationDelay::kNone ? "none" : "one_sample";
      const std::string what = d.id + " / " + tag;
      const SampledLoop r = d.loop(Ts, delay);
      const CVector octave_poles = complex_of(e["loop_poles"][tag]);
      // Same inputs (K, L, gains from the file): 1e-8. Redesigns compute their own gains, which
      // differ from Octave's dlqr / place by up to ~3e-9 (tests/oracle/README.md) and more for the
      // 10x observer: 1e-6.
      const bool redesign = d.id.rfind("redesign", 0) == 0;
      const double rho = e["spectral_radius"][tag].get<double>();
      EXPECT_LT(multiset_rel_diff(r.poles, octave_poles), redesign ? 1e-6 : 1e-8) << what;
      EXPECT_NEAR(r.spectral_radius, rho, (redesign ? 1e-7 : 1e-9) * rho) << what;

      const TsMaxResult t = ts_max([&](double T) { return d.loop(T, delay).spectral_radius; }, o);
      const nlohmann::json& ot = e["ts_max"][tag];
      if (ot.is_null()) {
        EXPECT_FALSE(t.ts_max.has_value()) << what << ": C++ " << t.ts_max.value_or(-1.0);
      } else {
        ASSERT_TRUE(t.ts_max.has_value()) << what;
        EXPECT_NEAR(*t.ts_max / ot.get<double>(), 1.0, 2e-4) << what;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, SampledDataOracle, ::testing::Values("thesis-printed", "arduino-kit-rev2"));

TEST(SampledDataThesis, FindingsAtTenMilliseconds) {
  // What the microcontroller's Ts = 0.01 s does to the thesis's designs (thesis-printed plant):
  // lqr.case1 has a closed-loop pole at -347.9 rad/s (|s Ts| = 3.5): its continuous gain run
  // through a ZOH is unstable with or without delay, and its Ts_max is about 5.5 ms.
  const lti::StateSpace P = thesis_plant();
  const design::LqrResult lq = design::lqr(P, Matrix::Identity(3, 3), Matrix::Constant(1, 1, 0.01));
  EXPECT_NEAR(lq.closed_loop_poles(lq.closed_loop_poles.size() - 1).real(), -347.9, 0.1);
  const SampledLoop r = sampled_state_feedback(P, lq.K, 0.01);
  EXPECT_EQ(r.stability, analysis::Stability::kUnstable);
  EXPECT_GT(r.spectral_radius, 2.0);
  const TsMaxResult t =
      ts_max([&](double Ts) { return sampled_state_feedback(P, lq.K, Ts).spectral_radius; });
  ASSERT_TRUE(t.ts_max.has_value());
  EXPECT_LT(*t.ts_max, 0.01);
  // The thesis's §3.2 procedure, c2d(feedback(G, C), Ts, 'zoh') of the continuous closed loop,
  // only maps its poles by e^{s Ts}: it calls this loop stable (rho = e^{-9.676 Ts} = 0.908).
  const lti::StateSpace continuous_loop(P.A() - P.B() * lq.K, P.B(), P.C(), P.D());
  const CVector mapped = analysis::pole(lti::c2d(continuous_loop, 0.01));
  EXPECT_LT(analysis::stability_abscissa(mapped, lti::Timebase(0.01)), 0.91);
  // The dlqr redesign with the same weights is stable at 0.01 s without delay.
  const SampledLoop d = sampled_state_feedback(
      P, design::redesign_lqr(P, Matrix::Identity(3, 3), Matrix::Constant(1, 1, 0.01), 0.01).K, 0.01);
  EXPECT_EQ(d.stability, analysis::Stability::kStable);
  // The thesis's PID "on the unit circle" (§3.2.2) is a slow stable pair: |z| = 0.99997.
  const SampledLoop p = sampled_pid(P, design::Pid{-280.0, -60.0, -23.0, 0.0}, 0.01);
  EXPECT_EQ(p.stability, analysis::Stability::kStable);
  EXPECT_GT(p.spectral_radius, 0.9999);
}

}  // namespace
}  // namespace motobalance::sim
