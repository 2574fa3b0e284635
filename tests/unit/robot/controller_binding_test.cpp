// The bindings of the controller forms (robot::Binding): each law of design::DigitalForm names its
// embedded class and its sizes, and a form added the way docs/architecture.md says ("Add a
// controller form": a law type and its binding, here in this file alone) runs in the simulator's
// robot::RobotController and is printed by the exporter through the same generic code, without
// an edit there.
#include "motobalance/robot/controller_binding.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <regex>
#include <string>
#include <type_traits>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/firmware_header.hpp"
#include "motobalance/robot/robot_controller.hpp"
#include "motobalance/sim/sampled_data.hpp"
#include "support/header_floats.hpp"

// A toy embedded class, as a new one would be added to embedded/: v = k y on one measurement,
// u = sat(-v, ±v_max), 0 and faulted() for a non-finite sample.
namespace toy {
template <typename T>
class LeanGain {
 public:
  struct Params {
    T k;
    T v_max;
  };
  explicit LeanGain(const Params& p) : p_(p) {}
  void reset(const T*) { faulted_ = false; }
  T step(const T* y) {
    const T v = p_.k * y[0];
    if (!std::isfinite(v)) {
      faulted_ = true;
      return T(0);
    }
    const T u = -v;
    return u > p_.v_max ? p_.v_max : (u < -p_.v_max ? -p_.v_max : u);
  }
  void applied(T) {}
  bool faulted() const { return faulted_; }

 private:
  Params p_;
  bool faulted_ = false;
};

// The toy form: its law type, as design would hold it (its numbers only).
struct LeanGainLaw {
  static constexpr bool kFullState = false;
  static constexpr const char* kName = "lean gain";
  double k = 0.0;
};

// A second toy form that reuses an embedded class: a proportional law on θ run by embedded::Pid.
struct ProportionalLaw {
  static constexpr bool kFullState = false;
  static constexpr const char* kName = "proportional";
  double kp = 0.0;
};
}  // namespace toy

namespace motobalance::robot {

// The toy's binding and what the exporter prints of its class: all a new form needs on the robot.
template <>
struct Binding<toy::LeanGainLaw> {
  static constexpr bool kDelayAware = false;
  template <class T, class F>
  static auto bind(const design::DigitalCommon&, const toy::LeanGainLaw& law, double v_max, F&& use) {
    check_voltage_limit(v_max);
    using C = toy::LeanGain<T>;
    return use(Bound<C>{typename C::Params{static_cast<T>(law.k), static_cast<T>(v_max)}, std::nullopt});
  }
};
template <>
struct EmbeddedClass<toy::LeanGain<float>> {
  static constexpr const char* kHeader = "toy/lean_gain.hpp";
  static std::string type() { return "toy::LeanGain<float>"; }
  static std::string params(const toy::LeanGain<float>::Params& p) {
    return params_value("k", p.k) + params_value("v_max", p.v_max);
  }
};

template <>
struct Binding<toy::ProportionalLaw> {
  static constexpr bool kDelayAware = false;
  template <class T, class F>
  static auto bind(const design::DigitalCommon&, const toy::ProportionalLaw& law, double v_max, F&& use) {
    design::PidLaw pid;
    pid.recursion.kp = law.kp;
    return use(Bound<embedded::Pid<T>>{pid_params<T>(pid, v_max), std::nullopt});
  }
};

namespace {

using motobalance::testing::printed_floats;
using motobalance::testing::same_bits;

constexpr double kTs = 0.01;

design::DigitalCommon common(const char* method) {
  design::DigitalCommon c;
  c.method = method;
  c.law = lti::ss(Matrix::Constant(1, 1, 2.5), kTs);  // v = 2.5 θ as a state-space law
  return c;
}

const FirmwareSource kSource{"kit", "study", "toy.design", "continuous", 1, 2};

TEST(ControllerBinding, AToyFormRunsInTheSimulatorAndIsExported) {
  const toy::LeanGainLaw law{2.5};
  const design::DigitalCommon c = common("lean_gain");
  RobotController rc = RobotController::of(c, law, 3.0);
  EXPECT_EQ(rc.inputs(), 1);  // one output of the plant, from kFullState
  EXPECT_EQ(rc.method(), "lean_gain");
  rc.reset(nullptr);
  const float y1 = 0.4f, y2 = -2.0f, bad = std::nanf("");
  EXPECT_EQ(rc.step(&y1), -2.5f * 0.4f);
  EXPECT_EQ(rc.step(&y2), 3.0f);  // saturated
  RobotController copy = rc;
  EXPECT_EQ(rc.step(&bad), 0.0f);
  EXPECT_TRUE(rc.faulted());
  EXPECT_FALSE(copy.faulted());  // copies are independent
  EXPECT_THROW(RobotController::of(c, law, 0.0), InvalidArgument);

  const std::string h = firmware_header(c, law, 3.0, kSource);
  EXPECT_NE(h.find("#include \"toy/lean_gain.hpp\""), std::string::npos) << h;
  EXPECT_NE(h.find("typedef toy::LeanGain<float> Controller;"), std::string::npos) << h;
  EXPECT_NE(h.find("static const int kMeasured = 1;  // y = [theta]"), std::string::npos) << h;
  EXPECT_NE(h.find("kDelayAware = false"), std::string::npos) << h;
  EXPECT_NE(h.find("z0[i] = x0[i];"), std::string::npos) << h;
  const std::vector<float> v = printed_floats(h);
  ASSERT_EQ(v.size(), 2u) << h;
  EXPECT_TRUE(same_bits(v[0], 2.5f));
  EXPECT_TRUE(same_bits(v[1], 3.0f));
}

// A toy form bound to an existing class prints what that class's own form prints: the header of
// the proportional law is the PID's with Kp alone, byte for byte.
TEST(ControllerBinding, AToyFormOnAnExistingClassPrintsAsThatForm) {
  const design::DigitalController pid = design::realize_pid({-4.25, 0.0, 0.0, 0.0}, kTs);
  const toy::ProportionalLaw law{-4.25};
  EXPECT_EQ(firmware_header(pid, law, 12.0, kSource), firmware_header(pid, 12.0, kSource));
  RobotController a = RobotController::of(pid, law, 12.0), b(pid, 12.0);
  a.reset(nullptr);
  b.reset(nullptr);
  for (const float y : {0.1f, -0.3f, 5.0f}) EXPECT_EQ(a.step(&y), b.step(&y));
}

// The class and sizes each law of the library binds to, and what the exporter calls them: the
// sizes are the plant's (kRobotStates, kRobotOutputs), the names printed from the templates.
template <class Law>
std::string bound_type(const design::DigitalController& c) {
  return Binding<Law>::template bind<float>(c, std::get<Law>(c.form), 12.0, [](const auto& b) {
    return EmbeddedClass<typename std::decay_t<decltype(b)>::Controller>::type();
  });
}

TEST(ControllerBinding, EachLawNamesItsEmbeddedClass) {
  static_assert(kRobotStates == plant::Motorcycle::kStates && kRobotOutputs == plant::Motorcycle::kOutputs);
  static_assert(std::tuple_size_v<std::decay_t<decltype(plant::state_names())>> == kRobotStates);
  const plant::LinearMatrices lm = plant::Motorcycle(plant::kit_rev2()).linearize();
  const lti::StateSpace siso = plant::plant_model(lm);
  const Matrix Q = Eigen::Vector3d(100.0, 0.25, 1e-5).asDiagonal();
  const Matrix K = design::lqr(lm.A, lm.B, Q, Matrix::Constant(1, 1, 0.0069)).K;
  const Matrix L = Matrix::Constant(3, 1, 10.0);
  const lti::StateSpace Pd = sim::zoh_model(siso, kTs);
  Matrix Kxi(1, 4);
  Kxi << K, 0.1;
  EXPECT_EQ(bound_type<design::StateFeedbackLaw>(design::realize_state_feedback(K, kTs)),
            "motobalance::embedded::StateFeedback<float, 3>");
  EXPECT_EQ(
      bound_type<design::DelayAwareStateFeedbackLaw>(design::realize_delay_aware_state_feedback(Kxi, 3, kTs)),
      "motobalance::embedded::DelayAwareStateFeedback<float, 3>");
  EXPECT_EQ(bound_type<design::PidLaw>(design::realize_pid({1.0, 2.0, 0.1, 0.01}, kTs)),
            "motobalance::embedded::Pid<float>");
  EXPECT_EQ(bound_type<design::ObserverCompensatorLaw>(design::realize_observer_compensator(Pd, K, L, "x")),
            "motobalance::embedded::ObserverCompensator<float, 3, 1>");
  EXPECT_EQ(bound_type<design::EmulationLaw>(design::realize_emulated_compensator(siso, K, L, kTs)),
            "motobalance::embedded::StateSpaceLaw<float, 3, 1>");
  // An emulated law of a lower order binds to its own order.
  const design::DigitalController first =
      design::realize_emulation(lti::ss(Matrix{{-2.0}}, Matrix{{1.0}}, Matrix{{3.0}}, Matrix{{0.5}}), kTs,
                                lti::C2dMethod::kTustin, "first_order");
  EXPECT_EQ(bound_type<design::EmulationLaw>(first), "motobalance::embedded::StateSpaceLaw<float, 1, 1>");
  EXPECT_EQ(RobotController(first, 12.0).inputs(), 1);
  // The exporter refuses it: the firmware's reset state is the robot's.
  EXPECT_THROW(firmware_header(first, 12.0, kSource), InvalidArgument);
}

// The delay-aware state feedback's header: the simulator's floats, kDelayAware, y = x.
TEST(ControllerBinding, DelayAwareHeaderPrintsTheSimulatorsFloats) {
  Matrix Kxi(1, 4);
  Kxi << -190.5, -19.25, -0.036, 0.3;
  const design::DigitalController c = design::realize_delay_aware_state_feedback(Kxi, 3, kTs);
  const std::string h = firmware_header(c, 12.0, kSource);
  const auto p = embedded_delay_aware_state_feedback<float, 3>(c, 12.0);
  const std::vector<float> v = printed_floats(h);
  ASSERT_EQ(v.size(), 5u) << h;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_bits(v[size_t(i)], p.Kx[i])) << i;
  EXPECT_TRUE(same_bits(v[3], p.Ku));
  EXPECT_TRUE(same_bits(v[4], p.v_max));
  EXPECT_NE(h.find("static const bool kDelayAware = true;"), std::string::npos) << h;
  EXPECT_NE(h.find("static const int kMeasured = 3;  // y = [theta, theta_dot, omega]"), std::string::npos)
      << h;
}

}  // namespace
}  // namespace motobalance::robot
