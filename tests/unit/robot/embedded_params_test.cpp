// The embedded controllers, filled by robot::embedded_* from the library's digital controllers of
// the kit's robot, against the library's double-precision law stepped by hand (as
// DigitalController.SampledLoopIsTheControllerSteppedByHand): in the same sampled loop with the
// same disturbance, in float to float accuracy and in double to rounding; and the errors.
#include "motobalance/robot/embedded_params.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/design/kalman.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/design/redesign.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/sim/sampled_data.hpp"

namespace motobalance::robot {
namespace {

using design::ComputationDelay;
using design::DigitalController;
using design::EstimatorForm;

constexpr double kTs = 0.01;  // the kit's loop rate, 100 Hz
constexpr int kSteps = 300;   // 3 s

// The kit's robot: the SISO plant u -> θ and the full-state variant, the LQR weights of the
// thesis's LQR case (studies/thesis.toml) and noise intensities for the Kalman filters.
struct Kit {
  plant::LinearMatrices lm = plant::Motorcycle(plant::kit_rev2()).linearize();
  lti::StateSpace siso = plant::plant_model(lm);
  lti::StateSpace full = plant::full_state_model(lm);
  Matrix Q = Eigen::Vector3d(100.0, 0.25, 1e-5).asDiagonal();
  Matrix R = Matrix::Constant(1, 1, 0.0069);
  Matrix Qn = Eigen::Vector3d(1e-4, 1e-2, 1.0).asDiagonal();
  Matrix Rn = Matrix::Constant(1, 1, 1e-6);
};

const Kit& kit() {
  static const Kit k;
  return k;
}

// The loop's plant input sequence: the ZOH plant from a lean of 0.05 rad, a seeded random
// disturbance w added at the plant input, the controller's command applied now (kNone) or at the
// next tick (kOneSample).
std::vector<double> disturbance(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.5);
  std::vector<double> w(kSteps);
  for (double& x : w) x = g(rng);
  return w;
}

// The library's law stepped by hand, in double.
std::vector<double> library_loop(const lti::StateSpace& plant, const DigitalController& c,
                                 const std::vector<double>& w) {
  const lti::StateSpace Pd = sim::zoh_model(plant, c.Ts());
  Vector x = Vector::Zero(Pd.nx());
  x(0) = 0.05;
  Vector xc = Vector::Zero(c.law.nx());
  double held = 0.0;
  std::vector<double> u(kSteps);
  for (int k = 0; k < kSteps; ++k) {
    const Vector meas = c.full_state() ? x : Vector(Pd.C() * x);
    const double v = (c.law.C() * xc + c.law.D() * meas)(0);
    xc = c.law.A() * xc + c.law.B() * meas;
    u[k] = c.delay == ComputationDelay::kNone ? -v : held;
    held = -v;
    x = Pd.A() * x + Pd.B() * (u[k] + w[k]);
  }
  return u;
}

// An embedded controller in the same loop (the plant in double, the controller in its scalar).
template <typename Controller, typename T>
std::vector<double> embedded_loop(const lti::StateSpace& plant, const DigitalController& c, Controller& ctl,
                                  const std::vector<double>& w) {
  const lti::StateSpace Pd = sim::zoh_model(plant, c.Ts());
  Vector x = Vector::Zero(Pd.nx());
  x(0) = 0.05;
  ctl.reset(nullptr);
  double held = 0.0;
  std::vector<double> u(kSteps);
  for (int k = 0; k < kSteps; ++k) {
    const Vector meas = c.full_state() ? x : Vector(Pd.C() * x);
    T y[8];
    for (Eigen::Index i = 0; i < meas.size(); ++i) y[i] = static_cast<T>(meas(i));
    const double command = static_cast<double>(ctl.step(y));
    u[k] = c.delay == ComputationDelay::kNone ? command : held;
    held = command;
    x = Pd.A() * x + Pd.B() * (u[k] + w[k]);
  }
  EXPECT_FALSE(ctl.faulted());
  return u;
}

// max_k |a[k] - b[k]| / max_k |b[k]|.
double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    d = std::max(d, std::abs(a[k] - b[k]));
    scale = std::max(scale, std::abs(b[k]));
  }
  return d / scale;
}

// No saturation in the comparisons: the library's law is linear.
constexpr double kNoLimit = 1e6;
// The bounds: float's unit roundoff is 6e-8, the loop's sensitivity to rounding in the
// controller's recursion over 300 steps of the kit's loops: measured 6e-8 .. 7e-7 of the
// command's scale (the placed compensator with fast observer poles the largest); bound 2e-6.
// Double: 0 .. 3e-15.
constexpr double kFloatBound = 2e-6;
constexpr double kDoubleBound = 1e-12;

template <template <typename> class Make>
void expect_agreement(const lti::StateSpace& plant, const DigitalController& c, const std::string& what) {
  const std::vector<double> w = disturbance(17);
  const std::vector<double> ref = library_loop(plant, c, w);
  auto ctl_f = Make<float>::make(c);
  auto ctl_d = Make<double>::make(c);
  const double ef = relative_difference(embedded_loop<decltype(ctl_f), float>(plant, c, ctl_f, w), ref);
  const double ed = relative_difference(embedded_loop<decltype(ctl_d), double>(plant, c, ctl_d, w), ref);
  EXPECT_LT(ef, kFloatBound) << what << " float";
  EXPECT_LT(ed, kDoubleBound) << what << " double";
  ::testing::Test::RecordProperty(what + "_float", std::to_string(ef));
  ::testing::Test::RecordProperty(what + "_double", std::to_string(ed));
  std::printf("[ embedded ] %-34s float %.2e  double %.2e\n", what.c_str(), ef, ed);
}

template <typename T>
struct MakeStateFeedback {
  static embedded::StateFeedback<T, 3> make(const DigitalController& c) {
    return embedded::StateFeedback<T, 3>(embedded_state_feedback<T, 3>(c, kNoLimit));
  }
};
template <typename T>
struct MakeDelayAware {
  static embedded::DelayAwareStateFeedback<T, 3> make(const DigitalController& c) {
    return embedded::DelayAwareStateFeedback<T, 3>(embedded_delay_aware_state_feedback<T, 3>(c, kNoLimit));
  }
};
template <typename T>
struct MakePid {
  static embedded::Pid<T> make(const DigitalController& c) {
    return embedded::Pid<T>(embedded_pid<T>(c, kNoLimit));
  }
};
template <typename T>
struct MakeCompensator {
  static embedded::ObserverCompensator<T, 3, 1> make(const DigitalController& c) {
    return embedded::ObserverCompensator<T, 3, 1>(embedded_observer_compensator<T, 3, 1>(c, kNoLimit));
  }
};
template <typename T>
struct MakeLaw {
  static embedded::StateSpaceLaw<T, 3, 1> make(const DigitalController& c) {
    return embedded::StateSpaceLaw<T, 3, 1>(embedded_state_space_law<T, 3, 1>(c, kNoLimit));
  }
};

TEST(EmbeddedParams, StateFeedbackMatchesTheLibrary) {
  const Kit& k = kit();
  const Matrix K = design::dlqr(sim::zoh_model(k.full, kTs), k.Q, k.R).K;
  for (const ComputationDelay d : {ComputationDelay::kNone, ComputationDelay::kOneSample}) {
    const DigitalController c = design::realize_state_feedback(K, kTs, "dlqr", d);
    ASSERT_EQ(sim::sampled_loop(k.full, c).stability, analysis::Stability::kStable);
    expect_agreement<MakeStateFeedback>(k.full, c, d == ComputationDelay::kNone ? "dlqr" : "dlqr_delayed_1");
  }
}

// Placement designs: the state feedback with poles mapped to z = e^{s Ts}, and a compensator
// whose observer poles are four times faster (z^4), both on the ZOH model.
TEST(EmbeddedParams, PlacementDesignsMatchTheLibrary) {
  const Kit& k = kit();
  const Vector s_poles = Eigen::Vector3d(-8.0, -10.0, -12.0);
  const Matrix K = design::redesign_place(k.full, s_poles, kTs).K;
  const DigitalController sf = design::realize_state_feedback(K, kTs, "place_mapped_poles");
  ASSERT_EQ(sim::sampled_loop(k.full, sf).stability, analysis::Stability::kStable);
  expect_agreement<MakeStateFeedback>(k.full, sf, "place_mapped_poles");
  const lti::StateSpace Pd = sim::zoh_model(k.siso, kTs);
  const CVector z_poles = design::map_poles(CVector(s_poles.cast<Complex>()), kTs);
  const Matrix L = design::observer_gain(Pd, design::faster_poles(z_poles, 4.0, Pd.timebase())).L;
  const DigitalController comp = design::realize_observer_compensator(Pd, K, L, "compensator_mapped_poles");
  ASSERT_EQ(sim::sampled_loop(k.siso, comp).stability, analysis::Stability::kStable);
  expect_agreement<MakeCompensator>(k.siso, comp, "compensator_mapped_poles");
}

TEST(EmbeddedParams, DelayAwareStateFeedbackMatchesTheLibrary) {
  const Kit& k = kit();
  const DigitalController c = design::realize_delay_aware_state_feedback(
      design::redesign_lqr_delayed(k.full, k.Q, k.R, kTs).K, 3, kTs);
  ASSERT_EQ(sim::sampled_loop(k.full, c).stability, analysis::Stability::kStable);
  expect_agreement<MakeDelayAware>(k.full, c, "dlqr_delay_aware");
}

TEST(EmbeddedParams, ObserverCompensatorIsTheLqgLaw) {
  const Kit& k = kit();
  const lti::StateSpace Pd = sim::zoh_model(k.siso, kTs);
  const Matrix K = design::dlqr(Pd, k.Q, k.R).K;
  const design::KalmanResult kf = design::kalman(Pd, k.Qn, k.Rn);
  for (const ComputationDelay d : {ComputationDelay::kNone, ComputationDelay::kOneSample}) {
    const DigitalController pred =
        design::realize_observer_compensator(Pd, K, kf.L, "lqg", EstimatorForm::kPredictor, d);
    const DigitalController cur =
        design::realize_observer_compensator(Pd, K, kf.M, "lqg_current", EstimatorForm::kCurrent, d);
    const std::string tag = d == ComputationDelay::kNone ? "" : "_delayed_1";
    if (sim::sampled_loop(k.siso, pred).stability == analysis::Stability::kStable) {
      expect_agreement<MakeCompensator>(k.siso, pred, "lqg_predictor" + tag);
    } else {
      ADD_FAILURE() << "the predictor LQG loop is not stable" << tag;
    }
    if (sim::sampled_loop(k.siso, cur).stability == analysis::Stability::kStable) {
      expect_agreement<MakeCompensator>(k.siso, cur, "lqg_current" + tag);
    } else {
      ADD_FAILURE() << "the current-estimate LQG loop is not stable" << tag;
    }
  }
}

TEST(EmbeddedParams, StateSpaceLawRunsTheEmulatedCompensator) {
  const Kit& k = kit();
  const Matrix K = design::lqr(k.full, k.Q, k.R).K;
  const Matrix L = design::kalman(k.siso, k.Qn, k.Rn).L;
  for (const lti::C2dMethod m : {lti::C2dMethod::kTustin, lti::C2dMethod::kZoh}) {
    const DigitalController c = design::realize_emulated_compensator(k.siso, K, L, kTs, m);
    ASSERT_EQ(sim::sampled_loop(k.siso, c).stability, analysis::Stability::kStable) << c.method;
    expect_agreement<MakeLaw>(k.siso, c, c.method);
  }
}

// The embedded PID against the library's law (pid_realization) in double, for one measurement
// sequence.
void expect_pid_agreement(const DigitalController& c, const std::vector<double>& y) {
  std::vector<double> ref(y.size()), uf(y.size()), ud(y.size());
  Vector xc = Vector::Zero(c.law.nx());
  for (std::size_t k = 0; k < y.size(); ++k) {
    const Vector meas = Vector::Constant(1, y[k]);
    ref[k] = -(c.law.C() * xc + c.law.D() * meas)(0);
    xc = c.law.A() * xc + c.law.B() * meas;
  }
  embedded::Pid<float> pf(embedded_pid<float>(c, kNoLimit));
  embedded::Pid<double> pd(embedded_pid<double>(c, kNoLimit));
  pf.reset(nullptr);
  pd.reset(nullptr);
  for (std::size_t k = 0; k < y.size(); ++k) {
    const float yf = static_cast<float>(y[k]);
    uf[k] = pf.step(&yf);
    ud[k] = pd.step(&y[k]);
  }
  const double ef = relative_difference(uf, ref), ed = relative_difference(ud, ref);
  EXPECT_LT(ef, kFloatBound) << c.method;
  EXPECT_LT(ed, kDoubleBound) << c.method;
  std::printf("[ embedded ] %-34s float %.2e  double %.2e\n", c.method.c_str(), ef, ed);
}

// The PID's own recursion is marginally stable (the integrator), so it is fed a measurement
// sequence instead of closing a loop (a PID on θ alone does not stabilize the wheel): every pair
// of rules with a filtered derivative; the study's PID (Kp, Ki, Kd of studies/thesis.toml, ideal
// derivative, backward Euler); a PD (no integral term: the law has one state).
TEST(EmbeddedParams, PidMatchesTheLibraryForEveryRule) {
  using design::DiscretizationMethod;
  std::mt19937 rng(23);
  std::normal_distribution<double> g(0.0, 0.05);
  std::vector<double> y(kSteps);
  for (double& v : y) v = g(rng);
  for (const DiscretizationMethod mi :
       {DiscretizationMethod::kForwardEuler, DiscretizationMethod::kBackwardEuler,
        DiscretizationMethod::kTustin}) {
    for (const DiscretizationMethod md :
         {DiscretizationMethod::kForwardEuler, DiscretizationMethod::kBackwardEuler,
          DiscretizationMethod::kTustin}) {
      expect_pid_agreement(design::realize_pid({-280.0, -60.0, -23.0, 0.02}, kTs, {mi, md}), y);
    }
  }
  const DigitalController thesis = design::realize_pid({-4657.0, -130000.0, -41.3, 0.0}, kTs);
  EXPECT_EQ(embedded_pid<double>(thesis, 12.0).ad, 0.0);  // Tf = 0: D[k] = Kd / Ts (y[k] - y[k-1])
  EXPECT_DOUBLE_EQ(embedded_pid<double>(thesis, 12.0).bd, -41.3 / kTs);
  expect_pid_agreement(thesis, y);
  const DigitalController pd = design::realize_pid({-300.0, 0.0, -20.0, 0.01}, kTs);
  ASSERT_EQ(pd.law.nx(), 1);
  expect_pid_agreement(pd, y);
}

// With a limit, the embedded loop never exceeds it and its observer follows the plant (fed the
// applied input), where the library's linear law would keep an estimate of an unsaturated plant.
TEST(EmbeddedParams, SaturatedCompensatorStaysWithinTheLimit) {
  const Kit& k = kit();
  const double v_max = plant::kit_rev2().V_max;
  const lti::StateSpace Pd = sim::zoh_model(k.siso, kTs);
  const DigitalController c = design::realize_observer_compensator(Pd, design::dlqr(Pd, k.Q, k.R).K,
                                                                   design::kalman(Pd, k.Qn, k.Rn).L, "lqg");
  embedded::ObserverCompensator<float, 3, 1> ctl(embedded_observer_compensator<float, 3, 1>(c, v_max));
  ctl.reset(nullptr);
  Vector x = Vector::Zero(3), xc = Vector::Zero(3);  // xc: the library's law fed the same y
  x(0) = 0.1;
  int saturated = 0;
  double embedded_error = 0.0, library_error = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double y = (Pd.C() * x)(0);
    const float yf = static_cast<float>(y);
    const float u = ctl.step(&yf);
    ASSERT_LE(std::abs(u), static_cast<float>(v_max));
    saturated += std::abs(u) == static_cast<float>(v_max);
    xc = c.law.A() * xc + c.law.B() * Vector::Constant(1, y);
    x = Pd.A() * x + Pd.B() * static_cast<double>(u);
    if (i == 30) {
      embedded_error =
          (Eigen::Vector3f(ctl.state()[0], ctl.state()[1], ctl.state()[2]).cast<double>() - x).norm();
      library_error = (xc - x).norm();
    }
  }
  std::printf("[ embedded ] saturated %d samples; estimate error at 0.3 s: embedded %.2e, library law %.2e\n",
              saturated, embedded_error, library_error);
  EXPECT_GT(saturated, 3);          // the test reaches the limit
  EXPECT_LT(std::abs(x(0)), 1e-3);  // and the robot recovers
  // The estimate fed the applied input follows the plant (its error decays as (A - LC)^k, the
  // wheel speed's slowly: 0.12 here), the one fed the unsaturated -K x̂ does not (51).
  EXPECT_LT(100.0 * embedded_error, library_error);
}

// The observer alone (the steady-state Kalman filter of the LQG design) has the compensator's
// numbers: fed the compensator's measurements and commands it holds the same estimate.
TEST(EmbeddedParams, ObserverAloneIsTheCompensatorsKalmanFilter) {
  const Kit& k = kit();
  const lti::StateSpace Pd = sim::zoh_model(k.siso, kTs);
  const design::KalmanResult kf = design::kalman(Pd, k.Qn, k.Rn);
  const DigitalController c = design::realize_observer_compensator(Pd, design::dlqr(Pd, k.Q, k.R).K, kf.M,
                                                                   "lqg_current", EstimatorForm::kCurrent);
  embedded::ObserverCompensator<float, 3, 1> ctl(embedded_observer_compensator<float, 3, 1>(c, 12.0));
  embedded::Observer<float, 3, 1> obs(embedded_observer<float, 3, 1>(c));
  const float x0[3] = {0.01f, 0.0f, 0.0f};
  ctl.reset(x0);
  obs.reset(x0);
  for (int i = 0; i < 100; ++i) {
    const float y = 0.02f * std::sin(0.1f * static_cast<float>(i));
    const float u = ctl.step(&y);
    obs.step(&y, u);
    for (int j = 0; j < 3; ++j) ASSERT_EQ(obs.state()[j], ctl.state()[j]);
  }
}

TEST(EmbeddedParams, BadFormsAndSizes) {
  const Kit& k = kit();
  const lti::StateSpace Pd = sim::zoh_model(k.siso, kTs);
  const Matrix K = design::dlqr(Pd, k.Q, k.R).K;
  const DigitalController sf = design::realize_state_feedback(K, kTs);
  const DigitalController comp =
      design::realize_observer_compensator(Pd, K, design::kalman(Pd, k.Qn, k.Rn).L, "lqg");
  EXPECT_THROW((embedded_state_feedback<float, 4>(sf, 12.0)), DimensionError);
  EXPECT_THROW((embedded_state_feedback<float, 3>(comp, 12.0)), InvalidArgument);
  EXPECT_THROW((embedded_state_feedback<float, 3>(sf, 0.0)), InvalidArgument);
  EXPECT_THROW((embedded_state_feedback<float, 3>(sf, std::nan(""))), InvalidArgument);
  EXPECT_THROW((embedded_delay_aware_state_feedback<float, 3>(sf, 12.0)), InvalidArgument);
  EXPECT_THROW((embedded_pid<float>(sf, 12.0)), InvalidArgument);
  try {
    embedded_observer_compensator<float, 4, 1>(comp, 12.0);
    ADD_FAILURE() << "no error";
  } catch (const DimensionError& e) {
    EXPECT_NE(std::string(e.what()).find("the observer compensator has 3 states, the embedded controller 4"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((embedded_observer_compensator<float, 3, 3>(comp, 12.0)), DimensionError);
  EXPECT_THROW((embedded_observer<float, 3, 1>(sf)), InvalidArgument);
  EXPECT_THROW((embedded_state_space_law<float, 3, 1>(sf, 12.0)), DimensionError);
  // A current-estimate observer of a model with a direct feedthrough.
  const lti::StateSpace PdD(Pd.A(), Pd.B(), Pd.C(), Matrix::Constant(1, 1, 0.1), Pd.timebase());
  const DigitalController curD =
      design::realize_observer_compensator(PdD, K, Matrix::Constant(3, 1, 0.1), "x", EstimatorForm::kCurrent);
  EXPECT_THROW((embedded_observer_compensator<float, 3, 1>(curD, 12.0)), InvalidArgument);
  EXPECT_THROW(embedded_complementary_filter<float>(-1.0, 0.01), InvalidArgument);
  EXPECT_THROW(embedded_complementary_filter<float>(0.5, 0.0), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::robot
