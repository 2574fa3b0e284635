// One binding per controller form: which embedded class runs a law of design::DigitalForm on the
// robot, its Params from the law (robot::embedded_params.hpp), its template sizes (the robot's,
// from the plant model) and how reset() starts it; and, per embedded class, what the exporter
// prints of it (its header, its C++ type, its Params as source lines). The simulator
// (robot::RobotController), the parameters and the exporter (robot::firmware_header) all go
// through it, so that the header prints what the simulator ran.
//
// A new form is a law type in design (its numbers, its realize_* function, its name in
// design::DigitalForm) and its Binding here; a new embedded class adds its EmbeddedClass.
#pragma once

#include <fmt/format.h>

#include <optional>
#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/design/digital_controller.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/embedded_params.hpp"

namespace motobalance::robot {

/// The robot's sizes as the embedded templates take them (compile-time), from the plant model:
/// the states x = [θ, θ̇, ω] a state feedback measures and an observer estimates, and the
/// outputs y = θ the output-feedback forms measure.
inline constexpr int kRobotStates = plant::Motorcycle::kStates;
inline constexpr int kRobotOutputs = plant::Motorcycle::kOutputs;

/// A law bound to the embedded class C that runs it (C in float for the simulator and the
/// exporter; the tests also bind in double).
/// - `params`: C's Params.
/// - `start`: the map from the plant-state estimate x̂_0 and the first measurement y_0 = x̂_0(0)
///   to the state C::reset takes (an emulated law's own state, z_0 = M x̂_0 + N y_0); empty when
///   reset takes x̂_0 as it is (observers, state feedback; a PID reads θ_0 from it).
template <class C>
struct Bound {
  using Controller = C;
  typename C::Params params;
  std::optional<design::EmulationStart> start;
};

/// The number of values the embedded controller of a law reads per step.
template <class Law>
constexpr int measured() {
  return Law::kFullState ? kRobotStates : kRobotOutputs;
}

/// The binding of a law type, one specialization per law with
/// - `static constexpr bool kDelayAware`: its command is the one for the next tick;
/// - `template <class T, class F> static auto bind(const design::DigitalCommon& c, const Law& law,
///   double v_max, F&& use)`: calls use(Bound<C>{...}) with the embedded class C (scalar T) that
///   runs the law and returns what use returns; throws for a law the robot cannot run (its sizes,
///   v_max), as the embedded_* functions.
/// A law without a binding does not compile where the simulator or the exporter visits it.
template <class Law>
struct Binding;

template <>
struct Binding<design::StateFeedbackLaw> {
  static constexpr bool kDelayAware = false;
  template <class T, class F>
  static auto bind(const design::DigitalCommon&, const design::StateFeedbackLaw& law, double v_max, F&& use) {
    using C = embedded::StateFeedback<T, kRobotStates>;
    return use(Bound<C>{state_feedback_params<T, kRobotStates>(law, v_max), std::nullopt});
  }
};

template <>
struct Binding<design::DelayAwareStateFeedbackLaw> {
  static constexpr bool kDelayAware = true;
  template <class T, class F>
  static auto bind(const design::DigitalCommon&, const design::DelayAwareStateFeedbackLaw& law, double v_max,
                   F&& use) {
    using C = embedded::DelayAwareStateFeedback<T, kRobotStates>;
    return use(Bound<C>{delay_aware_params<T, kRobotStates>(law, v_max), std::nullopt});
  }
};

/// The PID with conditional-integration anti-windup.
template <>
struct Binding<design::PidLaw> {
  static constexpr bool kDelayAware = false;
  template <class T, class F>
  static auto bind(const design::DigitalCommon&, const design::PidLaw& law, double v_max, F&& use) {
    return use(Bound<embedded::Pid<T>>{pid_params<T>(law, v_max), std::nullopt});
  }
};

/// The predictor or current-estimate observer with its state feedback, on θ.
template <>
struct Binding<design::ObserverCompensatorLaw> {
  static constexpr bool kDelayAware = false;
  template <class T, class F>
  static auto bind(const design::DigitalCommon& c, const design::ObserverCompensatorLaw& law, double v_max,
                   F&& use) {
    using C = embedded::ObserverCompensator<T, kRobotStates, kRobotOutputs>;
    return use(
        Bound<C>{observer_compensator_params<T, kRobotStates, kRobotOutputs>(c, law, v_max), std::nullopt});
  }
};

/// The discretized law itself, of order 1 to kRobotStates (an emulated compensator of the robot
/// has kRobotStates; each order is its own template), on θ. An emulated compensator starts from
/// the law state of the estimate (design::EmulatedCompensator::start), any other law from zero.
template <>
struct Binding<design::EmulationLaw> {
  static constexpr bool kDelayAware = false;
  template <class T, class F>
  static auto bind(const design::DigitalCommon& c, const design::EmulationLaw& law, double v_max, F&& use) {
    return of_order<1, T>(c, law, v_max, use);
  }

 private:
  template <int Nc, class T, class F>
  static auto of_order(const design::DigitalCommon& c, const design::EmulationLaw& law, double v_max,
                       F& use) {
    if (c.law.nx() == Nc) {
      using C = embedded::StateSpaceLaw<T, Nc, kRobotOutputs>;
      return use(Bound<C>{state_space_law_params<T, Nc, kRobotOutputs>(c, v_max), start(law, Nc)});
    }
    if constexpr (Nc < kRobotStates) {
      return of_order<Nc + 1, T>(c, law, v_max, use);
    } else {
      throw InvalidArgument(
          fmt::format("{}: the emulated controller has {} states; the robot runs at most {}", c.method,
                      c.law.nx(), kRobotStates));
    }
  }
  static design::EmulationStart start(const design::EmulationLaw& law, Eigen::Index nc);
};

/// Binds the law of `c`: Binding<its law>::bind<T>(c, law, v_max, use).
template <class T, class F>
auto bind(const design::DigitalController& c, double v_max, F&& use) {
  return std::visit(
      [&](const auto& law) {
        using Law = std::decay_t<decltype(law)>;
        return Binding<Law>::template bind<T>(c, law, v_max, use);
      },
      c.form);
}

/// What the exporter prints of an embedded class (in float), one specialization per class with
/// - `static constexpr const char* kHeader`: the embedded header that defines it;
/// - `static std::string type()`: its C++ type, the sizes from its template arguments;
/// - `static std::string params(const typename C::Params& p)`: `  p.NAME = VALUE;` lines, every
///   float printed so that it reads back as itself (float_literal).
template <class C>
struct EmbeddedClass;

/// A float literal that reads back as exactly this float (9 significant digits, suffix f).
std::string float_literal(float x);
/// `  p.NAME[i] = ...;` lines of a vector of n floats.
std::string params_vector(const char* name, const float* v, int n);
/// `  p.NAME[i][j] = ...;` lines of a row-major rows x cols matrix.
std::string params_matrix(const char* name, const float* v, int rows, int cols);
/// `  p.NAME = ...;` of one float.
std::string params_value(const char* name, float v);

template <int N>
struct EmbeddedClass<embedded::StateFeedback<float, N>> {
  static constexpr const char* kHeader = "motobalance/embedded/state_feedback.hpp";
  static std::string type() { return fmt::format("motobalance::embedded::StateFeedback<float, {}>", N); }
  static std::string params(const typename embedded::StateFeedback<float, N>::Params& p) {
    return params_vector("K", p.K, N) + params_value("v_max", p.v_max);
  }
};

template <int N>
struct EmbeddedClass<embedded::DelayAwareStateFeedback<float, N>> {
  static constexpr const char* kHeader = "motobalance/embedded/state_feedback.hpp";
  static std::string type() {
    return fmt::format("motobalance::embedded::DelayAwareStateFeedback<float, {}>", N);
  }
  static std::string params(const typename embedded::DelayAwareStateFeedback<float, N>::Params& p) {
    return params_vector("Kx", p.Kx, N) + params_value("Ku", p.Ku) + params_value("v_max", p.v_max);
  }
};

template <>
struct EmbeddedClass<embedded::Pid<float>> {
  static constexpr const char* kHeader = "motobalance/embedded/pid.hpp";
  static std::string type() { return "motobalance::embedded::Pid<float>"; }
  static std::string params(const embedded::Pid<float>::Params& p);
};

template <int N, int P>
struct EmbeddedClass<embedded::ObserverCompensator<float, N, P>> {
  static constexpr const char* kHeader = "motobalance/embedded/observer_compensator.hpp";
  static std::string type() {
    return fmt::format("motobalance::embedded::ObserverCompensator<float, {}, {}>", N, P);
  }
  static std::string params(const typename embedded::ObserverCompensator<float, N, P>::Params& p) {
    return params_matrix("F", &p.F[0][0], N, N) + params_matrix("Ly", &p.Ly[0][0], N, P) +
           params_vector("G", p.G, N) + params_vector("Kz", p.Kz, N) + params_vector("Ky", p.Ky, P) +
           params_value("v_max", p.v_max);
  }
};

template <int N, int P>
struct EmbeddedClass<embedded::StateSpaceLaw<float, N, P>> {
  static constexpr const char* kHeader = "motobalance/embedded/state_space_law.hpp";
  static std::string type() {
    return fmt::format("motobalance::embedded::StateSpaceLaw<float, {}, {}>", N, P);
  }
  static std::string params(const typename embedded::StateSpaceLaw<float, N, P>::Params& p) {
    return params_matrix("A", &p.A[0][0], N, N) + params_matrix("B", &p.B[0][0], N, P) +
           params_vector("C", p.C, N) + params_vector("D", p.D, P) + params_value("v_max", p.v_max);
  }
};

}  // namespace motobalance::robot
