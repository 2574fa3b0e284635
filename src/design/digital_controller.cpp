// The realizations of continuous and discrete designs as digital controllers.
#include "motobalance/design/digital_controller.hpp"

#include <fmt/format.h>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "motobalance/lti/timebase.hpp"

namespace motobalance::design {

namespace {

const char* rule_name(DiscretizationMethod m) {
  switch (m) {
    case DiscretizationMethod::kForwardEuler:
      return "forward_euler";
    case DiscretizationMethod::kBackwardEuler:
      return "backward_euler";
    case DiscretizationMethod::kTustin:
      return "tustin";
  }
  return "unknown";
}

}  // namespace

DigitalController DigitalController::with_delay(ComputationDelay d) const {
  if (form == DigitalForm::kDelayAwareStateFeedback && d != ComputationDelay::kOneSample) {
    throw InvalidArgument(fmt::format(
        "{}: a delay-aware state feedback is designed for one sample of computation delay and runs only "
        "with it",
        method));
  }
  DigitalController c = *this;
  c.delay = d;
  return c;
}

DigitalController realize_state_feedback(const MatrixRef& K, double Ts, std::string method,
                                         ComputationDelay delay) {
  check::finite("K", K);
  lti::check_sampling_time("Ts", Ts);
  DigitalController c;
  c.form = DigitalForm::kStateFeedback;
  c.method = std::move(method);
  c.delay = delay;
  c.full_state = true;
  c.law = lti::ss(K, Ts);
  c.K = K;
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
  c.form = DigitalForm::kDelayAwareStateFeedback;
  c.method = std::move(method);
  c.delay = ComputationDelay::kOneSample;
  c.full_state = true;
  // c[k+1] = v[k], v[k] = K_x x[k] - K_u c[k].
  c.law = lti::StateSpace(-Ku, Kx, -Ku, Kx, lti::Timebase(Ts));
  c.K = K;
  return c;
}

lti::StateSpace pid_realization(const Pid& pid, double Ts, const DiscretePidOptions& options) {
  // Each term on its own (discrete_pid of that term alone), realized and put in parallel.
  lti::StateSpace c = lti::ss(Matrix::Constant(1, 1, pid.Kp), Ts);
  if (pid.Ki != 0.0) {
    const Pid term{0.0, pid.Ki, 0.0, 0.0};
    c = lti::parallel(c, lti::ss(discrete_pid(term, Ts, options).controller));
  }
  if (pid.Kd != 0.0) {
    const Pid term{0.0, 0.0, pid.Kd, pid.Tf};
    c = lti::parallel(c, lti::ss(discrete_pid(term, Ts, options).controller));
  }
  return c;
}

DigitalController realize_pid(const Pid& pid, double Ts, const DiscretePidOptions& options,
                              ComputationDelay delay) {
  discrete_pid(pid, Ts, options);  // validates the gains, Ts and the options
  DigitalController c;
  c.form = DigitalForm::kPid;
  c.method = options.integral == options.derivative
                 ? fmt::format("pid_{}", rule_name(options.integral))
                 : fmt::format("pid_{}_{}", rule_name(options.integral), rule_name(options.derivative));
  c.delay = delay;
  c.law = pid_realization(pid, Ts, options);
  c.pid = pid;
  c.pid_options = options;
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
  c.form = DigitalForm::kObserverCompensator;
  c.method = std::move(method);
  c.delay = delay;
  c.law = compensator(model, K, L, form);
  c.K = K;
  c.L = L;
  c.model = model;
  c.estimator = form;
  return c;
}

DigitalController realize_emulation(const lti::StateSpace& controller, double Ts, lti::C2dMethod method,
                                    std::string name, ComputationDelay delay) {
  lti::require_continuous(controller.timebase(), "realize_emulation (the controller to discretize)");
  lti::check_sampling_time("Ts", Ts);
  DigitalController c;
  c.form = DigitalForm::kEmulation;
  c.method = std::move(name);
  c.delay = delay;
  c.law = lti::c2d(controller, Ts, method);
  c.continuous = controller;
  c.emulation = method;
  return c;
}

DigitalController realize_emulated_compensator(const lti::StateSpace& plant, const MatrixRef& K,
                                               const MatrixRef& L, double Ts, lti::C2dMethod method,
                                               ComputationDelay delay) {
  lti::require_continuous(plant.timebase(),
                          "realize_emulated_compensator (the plant the gains were designed on)");
  const char* name = method == lti::C2dMethod::kZoh ? "compensator_zoh" : "compensator_tustin";
  DigitalController c = realize_emulation(compensator(plant, K, L), Ts, method, name, delay);
  c.K = K;
  c.L = L;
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
