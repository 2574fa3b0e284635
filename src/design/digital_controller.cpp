// The realizations of continuous and discrete designs as digital controllers.
#include "motobalance/design/digital_controller.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <variant>

#include "motobalance/core/check.hpp"
#include "motobalance/core/enum_names.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "motobalance/lti/timebase.hpp"

namespace motobalance::design {

namespace {

const char* rule_name(DiscretizationMethod m) {
  static constexpr EnumNames<DiscretizationMethod, 3> kNames{
      {{DiscretizationMethod::kForwardEuler, "forward_euler"},
       {DiscretizationMethod::kBackwardEuler, "backward_euler"},
       {DiscretizationMethod::kTustin, "tustin"}}};
  return name_of(kNames, m);
}

// Each term of the PID on its own (discrete_pid of that term alone): the integral and the
// derivative, empty when its gain is 0.
struct PidTerms {
  std::optional<lti::TransferFunction> integral, derivative;
};

PidTerms pid_terms(const Pid& pid, double Ts, const DiscretePidOptions& options) {
  PidTerms t;
  if (pid.Ki != 0.0) t.integral = discrete_pid({0.0, pid.Ki, 0.0, 0.0}, Ts, options).controller;
  if (pid.Kd != 0.0) t.derivative = discrete_pid({0.0, 0.0, pid.Kd, pid.Tf}, Ts, options).controller;
  return t;
}

// The terms realized and put in parallel (states [integral; derivative]).
lti::StateSpace pid_law(const Pid& pid, double Ts, const PidTerms& t) {
  lti::StateSpace c = lti::ss(Matrix::Constant(1, 1, pid.Kp), Ts);
  if (t.integral) c = lti::parallel(c, lti::ss(*t.integral));
  if (t.derivative) c = lti::parallel(c, lti::ss(*t.derivative));
  return c;
}

PidRecursion pid_recursion(const Pid& pid, const PidTerms& t) {
  PidRecursion q;
  q.kp = pid.Kp;
  if (t.integral) {
    // Ki F_I(z) = (n0 z + n1) / (z - 1): I[k] - I[k-1] = n0 y[k] + n1 y[k-1].
    const Eigen::Index nn = t.integral->num().size();
    if (t.integral->den().size() != 2 || nn > 2)
      throw InvalidArgument("realize_pid: the integral term is not first order");
    q.ci0 = nn == 2 ? t.integral->num()(0) : 0.0;
    q.ci1 = t.integral->num()(nn - 1);
  }
  if (t.derivative) {
    // Kd (z - 1) / (a z + b), stored monic: num = Kd / a [1, -1], den = [1, b / a].
    if (t.derivative->den().size() != 2 || t.derivative->num().size() != 2)
      throw InvalidArgument("realize_pid: the derivative term is not first order");
    q.bd = t.derivative->num()(0);
    q.ad = -t.derivative->den()(1);
  }
  return q;
}

// The observer's recursion on the model (ObserverRecursion); empty for the current estimate of a
// model with D != 0, whose measurement update would depend on the input it computes.
std::optional<ObserverRecursion> observer_recursion(const lti::StateSpace& m, const MatrixRef& K,
                                                    const MatrixRef& L, EstimatorForm form) {
  const Matrix& A = m.A();
  const Matrix& C = m.C();
  ObserverRecursion r;
  if (form == EstimatorForm::kPredictor) {
    r.F = A - L * C;
    r.Ly = L;
    r.G = m.B() - L * m.D();
    r.Kz = K;
    r.Ky = Matrix::Zero(K.rows(), m.ny());
    return r;
  }
  if (!m.D().isZero(0.0)) return std::nullopt;
  const Matrix E = Matrix::Identity(m.nx(), m.nx()) - L * C;
  r.F = A * E;
  r.Ly = A * L;
  r.G = m.B();
  r.Kz = K * E;
  r.Ky = K * L;
  return r;
}

// The law state of lti::c2d's realization of a continuous compensator whose state is x̂
// (design::compensator), from x̂_0 and the first measurement (one measurement).
EmulationStart emulation_start(const lti::StateSpace& k, double Ts, lti::C2dMethod method) {
  const Eigen::Index n = k.nx();
  if (method == lti::C2dMethod::kTustin) {
    // Trapezoidal rule with z[k] = ((I - αA) x[k] - α B y[k]) / r, r = √(2α) (lti::c2d's Tustin).
    const double alpha = Ts / 2.0, r = std::sqrt(2.0 * alpha);
    return EmulationStart{(Matrix::Identity(n, n) - alpha * k.A()) / r, -alpha * k.B().col(0) / r};
  }
  return EmulationStart{Matrix::Identity(n, n), Vector::Zero(n)};  // ZOH: the state is sampled as it is
}

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

bool same(const MatrixRef& a, const MatrixRef& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

bool same(const lti::StateSpace& a, const lti::StateSpace& b) {
  return same(a.A(), b.A()) && same(a.B(), b.B()) && same(a.C(), b.C()) && same(a.D(), b.D()) &&
         a.is_discrete() == b.is_discrete() && (!a.is_discrete() || a.ts() == b.ts());
}

}  // namespace

bool operator==(const StateFeedbackLaw& a, const StateFeedbackLaw& b) { return same(a.K, b.K); }

bool operator==(const DelayAwareStateFeedbackLaw& a, const DelayAwareStateFeedbackLaw& b) {
  return same(a.Kx, b.Kx) && same(a.Ku, b.Ku);
}

bool operator==(const PidLaw& a, const PidLaw& b) {
  const PidRecursion &p = a.recursion, &q = b.recursion;
  return a.pid.Kp == b.pid.Kp && a.pid.Ki == b.pid.Ki && a.pid.Kd == b.pid.Kd && a.pid.Tf == b.pid.Tf &&
         a.options.integral == b.options.integral && a.options.derivative == b.options.derivative &&
         p.kp == q.kp && p.ci0 == q.ci0 && p.ci1 == q.ci1 && p.ad == q.ad && p.bd == q.bd;
}

bool operator==(const ObserverCompensatorLaw& a, const ObserverCompensatorLaw& b) {
  if (!same(a.model, b.model) || !same(a.K, b.K) || !same(a.L, b.L) || a.estimator != b.estimator ||
      a.recursion.has_value() != b.recursion.has_value()) {
    return false;
  }
  if (!a.recursion) return true;
  const ObserverRecursion &p = *a.recursion, &q = *b.recursion;
  return same(p.F, q.F) && same(p.Ly, q.Ly) && same(p.G, q.G) && same(p.Kz, q.Kz) && same(p.Ky, q.Ky);
}

bool operator==(const EmulationLaw& a, const EmulationLaw& b) {
  if (!same(a.continuous, b.continuous) || a.method != b.method ||
      a.compensator.has_value() != b.compensator.has_value()) {
    return false;
  }
  if (!a.compensator) return true;
  const EmulatedCompensator &p = *a.compensator, &q = *b.compensator;
  if (!same(p.K, q.K) || !same(p.L, q.L) || p.start.has_value() != q.start.has_value()) return false;
  return !p.start || (same(p.start->M, q.start->M) && same(p.start->N, q.start->N));
}

Matrix DelayAwareStateFeedbackLaw::K() const {
  Matrix K(Kx.rows(), Kx.cols() + Ku.cols());
  K << Kx, Ku;
  return K;
}

bool DigitalController::full_state() const {
  return std::visit([](const auto& f) { return std::decay_t<decltype(f)>::kFullState; }, form);
}

const char* DigitalController::form_name() const {
  return std::visit([](const auto& f) { return std::decay_t<decltype(f)>::kName; }, form);
}

DigitalController DigitalController::with_delay(ComputationDelay d) const {
  if (std::holds_alternative<DelayAwareStateFeedbackLaw>(form) && d != ComputationDelay::kOneSample) {
    throw InvalidArgument(fmt::format(
        "{}: a delay-aware state feedback is designed for one sample of computation delay and runs only "
        "with it",
        method));
  }
  DigitalController c = *this;
  c.delay = d;
  return c;
}

StateGains state_gains(const DigitalController& c) {
  return std::visit(
      Overloaded{[](const StateFeedbackLaw& f) {
                   return StateGains{f.K, Matrix()};
                 },
                 [](const DelayAwareStateFeedbackLaw& f) {
                   return StateGains{f.K(), Matrix()};
                 },
                 [](const PidLaw&) { return StateGains{}; },
                 [](const ObserverCompensatorLaw& f) {
                   return StateGains{f.K, f.L};
                 },
                 [](const EmulationLaw& f) {
                   return f.compensator ? StateGains{f.compensator->K, f.compensator->L} : StateGains{};
                 }},
      c.form);
}

DigitalController realize_state_feedback(const MatrixRef& K, double Ts, std::string method,
                                         ComputationDelay delay) {
  check::finite("K", K);
  lti::check_sampling_time("Ts", Ts);
  DigitalController c;
  c.method = std::move(method);
  c.delay = delay;
  c.law = lti::ss(K, Ts);
  c.form = StateFeedbackLaw{K};
  return c;
}

DigitalController realize_delay_aware_state_feedback(const MatrixRef& K, Eigen::Index n, double Ts,
                                                     std::string method) {
  const Eigen::Index m = K.rows();
  check::size("K", K, m, n + m);
  check::finite("K", K);
  lti::check_sampling_time("Ts", Ts);
  const Matrix Kx = K.leftCols(n), Ku = K.rightCols(m);
  DigitalController c;
  c.method = std::move(method);
  c.delay = ComputationDelay::kOneSample;
  // c[k+1] = v[k], v[k] = K_x x[k] - K_u c[k].
  c.law = lti::StateSpace(-Ku, Kx, -Ku, Kx, lti::Timebase(Ts));
  c.form = DelayAwareStateFeedbackLaw{Kx, Ku};
  return c;
}

lti::StateSpace pid_realization(const Pid& pid, double Ts, const DiscretePidOptions& options) {
  return pid_law(pid, Ts, pid_terms(pid, Ts, options));
}

DigitalController realize_pid(const Pid& pid, double Ts, const DiscretePidOptions& options,
                              ComputationDelay delay) {
  discrete_pid(pid, Ts, options);  // validates the gains, Ts and the options
  const PidTerms terms = pid_terms(pid, Ts, options);
  DigitalController c;
  c.method = options.integral == options.derivative
                 ? fmt::format("pid_{}", rule_name(options.integral))
                 : fmt::format("pid_{}_{}", rule_name(options.integral), rule_name(options.derivative));
  c.delay = delay;
  c.law = pid_law(pid, Ts, terms);
  c.form = PidLaw{pid, options, pid_recursion(pid, terms)};
  return c;
}

DigitalController realize_observer_compensator(const lti::StateSpace& model, const MatrixRef& K,
                                               const MatrixRef& L, std::string method, EstimatorForm form,
                                               ComputationDelay delay) {
  if (!model.is_discrete()) {
    throw TimebaseError(
        "realize_observer_compensator: the plant model is continuous; the observer runs the discrete "
        "model (for instance sim::zoh_model(plant, Ts))");
  }
  DigitalController c;
  c.method = std::move(method);
  c.delay = delay;
  c.law = compensator(model, K, L, form);  // checks the sizes of K and L
  c.form = ObserverCompensatorLaw{model, K, L, form, observer_recursion(model, K, L, form)};
  return c;
}

DigitalController realize_emulation(const lti::StateSpace& controller, double Ts, lti::C2dMethod method,
                                    std::string name, ComputationDelay delay) {
  lti::require_continuous(controller.timebase(), "realize_emulation (the controller to discretize)");
  lti::check_sampling_time("Ts", Ts);
  DigitalController c;
  c.method = std::move(name);
  c.delay = delay;
  c.law = lti::c2d(controller, Ts, method);
  c.form = EmulationLaw{controller, method, std::nullopt};
  return c;
}

DigitalController realize_emulated_compensator(const lti::StateSpace& plant, const MatrixRef& K,
                                               const MatrixRef& L, double Ts, lti::C2dMethod method,
                                               ComputationDelay delay) {
  lti::require_continuous(plant.timebase(),
                          "realize_emulated_compensator (the plant the gains were designed on)");
  const char* name = method == lti::C2dMethod::kZoh ? "compensator_zoh" : "compensator_tustin";
  DigitalController c = realize_emulation(compensator(plant, K, L), Ts, method, name, delay);
  EmulationLaw& e = std::get<EmulationLaw>(c.form);
  e.compensator = EmulatedCompensator{K, L, std::nullopt};
  // The start map reads one measurement; with more, the law starts from zero.
  if (e.continuous.nu() == 1) e.compensator->start = emulation_start(e.continuous, Ts, method);
  return c;
}

lti::StateSpace state_feedback_loop(const lti::StateSpace& plant, const MatrixRef& K) {
  const Eigen::Index n = plant.nx(), m = plant.nu();
  check::size("K", K, m, n);
  const lti::StateSpace full(plant.A(), plant.B(), Matrix::Identity(n, n), Matrix::Zero(n, m),
                             plant.timebase());
  return lti::feedback(full, lti::ss(K, plant.ts()));
}

}  // namespace motobalance::design
