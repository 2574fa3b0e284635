// Design kind "robust_sf": parse, the scenario robots, the worst-case tuning of the gain and its
// summary (its loop and digital form are those of every state feedback, kinds/state_feedback.hpp).
#include "motobalance/study/kinds/robust_sf.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "kind_util.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/redesign.hpp"
#include "motobalance/plant/parameter_box.hpp"
#include "motobalance/robot/robust_margin.hpp"
#include "motobalance/sim/robust_margin.hpp"
#include "motobalance/study/digital.hpp"

namespace motobalance::study {

std::vector<std::string> RobustSfSpec::input_keys() {
  return {"ts", "spread", "bryson", "Q", "R", "time_constant", "max_evaluations", "restarts", "tolerance"};
}
std::vector<std::string> RobustSfSpec::response_names() {
  return {"impulse.theta", "impulse.theta_dot", "impulse.omega"};
}
std::vector<std::string> RobustSfSpec::printed_keys() { return {}; }

namespace {

int optional_whole(const toml::table& t, const char* key, int fallback, int lo, int hi, const char* what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return fallback;
  const std::optional<int64_t> v = n->value<int64_t>();
  if (!n->is_integer() || !v || *v < lo || *v > hi)
    throw ParseError(fmt::format("{} must be a whole number in [{}, {}] ({})", key, lo, hi, what));
  return static_cast<int>(*v);
}

}  // namespace

RobustSfSpec RobustSfSpec::parse(const toml::table& t, const ParseContext& c) {
  RobustSfSpec s;
  s.ts = detail::number(detail::required(t, "ts", "the sampling period of the scenario loops, s"), "ts");
  check_sampling_period("ts", s.ts);
  s.spread = detail::number(
      detail::required(t, "spread", "the box: every physical parameter within nominal (1 ± spread)"),
      "spread");
  if (!(s.spread > 0.0 && s.spread < 1.0)) {
    throw ParseError(fmt::format(
        "spread is {}: it must lie in (0, 1) (each physical parameter within nominal (1 ± spread), all "
        "positive)",
        s.spread));
  }
  if (!t.get("bryson")) {
    throw ParseError(
        "missing the required key bryson (x_max: the initial states the worst-case cost averages over, and "
        "Bryson's Q; u_max: its R)");
  }
  s.weights = LqrSpec::parse(t, c);
  if (const toml::node* n = t.get("time_constant")) {
    s.time_constant = detail::number(*n, "time_constant");
    if (!(s.time_constant > s.ts && std::isfinite(s.time_constant))) {
      throw ParseError(fmt::format(
          "time_constant is {} s: it must be a finite number of seconds above ts = {} s (the slowest mode "
          "every scenario's loop must beat)",
          s.time_constant, s.ts));
    }
    s.options.decay = std::exp(-s.ts / s.time_constant);
  }
  s.options.max_evaluations = optional_whole(t, "max_evaluations", s.options.max_evaluations, 10, 1000000,
                                             "the objective evaluations of the optimizer");
  s.options.restarts =
      optional_whole(t, "restarts", s.options.restarts, 0, 100, "fresh simplices after the first search");
  if (const toml::node* n = t.get("tolerance")) {
    s.options.tolerance = detail::number(*n, "tolerance");
    if (!(s.options.tolerance > 0.0 && s.options.tolerance < 0.1)) {
      throw ParseError(fmt::format(
          "tolerance is {}: it must lie in (0, 0.1) (the relative spread of the simplex's costs at which a "
          "search stops)",
          s.options.tolerance));
    }
  }
  return s;
}

std::string controller_of(const RobustSfSpec&) { return ""; }

std::vector<RobustSfScenario> robust_sf_scenarios(double spread, double delay_lo, double delay_hi) {
  std::vector<Vector> qs;
  constexpr int n = plant::kSpreadParameters;
  for (int corner = 0; corner < (1 << n); ++corner) {
    Vector q(n);
    for (int i = 0; i < n; ++i) q(i) = (corner >> i) & 1 ? spread : -spread;
    qs.push_back(q);
  }
  qs.push_back(Vector::Zero(n));
  std::vector<RobustSfScenario> out;
  for (const Vector& q : qs) {
    out.push_back({q, delay_lo});
    if (delay_hi != delay_lo) out.push_back({q, delay_hi});
  }
  return out;
}

RunOutput<RobustSfDesign> run(const RobustSfSpec& s, const RunContext& c) {
  const ModelAnalysis& m = c.model;
  const Eigen::Index n = m.sys.nx(), nu = m.sys.nu();
  RunOutput<RobustSfDesign> r;
  RobustSfDesign& d = r.design;
  std::tie(d.Q, d.R) = lqr_weights(s.weights, n, nu);
  const Vector& x_max = s.weights.bryson_x_max;
  kinds::require_length("bryson.x_max", x_max.size(), n, "one per state");
  const plant::TimingParameters& timing = m.source.hardware.timing;
  d.delay_lo = timing.computation_delay;
  d.delay_hi = timing.computation_delay + timing.computation_jitter;
  if (!(d.delay_hi <= s.ts)) {
    throw InvalidArgument(
        fmt::format("ts is {} s: the robot's computation delay with its jitter ({} s) must not exceed it",
                    s.ts, d.delay_hi));
  }
  // The start, and the gain's size: dlqr of the same weights on the nominal ZOH model.
  d.K_start = design::redesign_lqr(m.sys, d.Q, d.R, s.ts).K;

  // Each scenario's plant: the robot's model with the delayed command, the previous command a
  // state ([x; u_prev]); the gain sees x, the cost weighs x and u (not u_prev itself, whose effect
  // shows in x).
  d.scenarios = robust_sf_scenarios(s.spread, d.delay_lo, d.delay_hi);
  if (!m.source.robot) {
    // A [model] file has matrices, not the physical parameters a spread scales.
    std::erase_if(d.scenarios, [](const RobustSfScenario& x) { return !x.q.isZero(0.0); });
    d.note =
        "the model has no physical parameters (a [model] file): the scenarios are the nominal model at both "
        "ends of the delay, no box";
  }
  const std::optional<sim::PlantFamily> family =
      m.source.robot ? std::optional(robot::spread_family(*m.source.robot)) : std::nullopt;
  const auto plant_at = [&](const Vector& q) {
    return family ? family->at(q) : sim::PlantFamily::Matrices{m.sys.A(), m.sys.B()};
  };
  std::vector<design::GainScenario> plants;
  Matrix C = Matrix::Zero(n, n + nu);
  C.leftCols(n).setIdentity();
  Matrix Q_aug = Matrix::Zero(n + nu, n + nu);
  Q_aug.topLeftCorner(n, n) = d.Q;
  for (const RobustSfScenario& sc : d.scenarios) {
    sim::PlantFamily::Matrices ab;
    try {
      ab = plant_at(sc.q);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(
          fmt::format("spread is {}: a corner of the box is not a valid robot: {}", s.spread, e.what()));
    }
    const lti::StateSpace ct(ab.A, ab.B, Matrix::Identity(n, n), Matrix::Zero(n, nu));
    const lti::StateSpace dt = sim::delayed_zoh(ct, s.ts, sc.delay);
    plants.push_back({dt.A(), dt.B(), C, Q_aug});
  }
  d.X0 = Matrix::Zero(n + nu, n + nu);
  d.X0.topLeftCorner(n, n) = x_max.cwiseAbs2().asDiagonal();
  try {
    d.tuning = design::minimax_gain(plants, d.R, d.X0, d.K_start, s.options);
  } catch (const NoSolution& e) {
    throw NoSolution(fmt::format("spread is {}: {}", s.spread, e.what()));
  }
  const kinds::StateFeedbackLoop loop = kinds::state_feedback_run(d.tuning.K, c, r.responses);
  d.poles = loop.poles;
  d.stability = loop.stability;
  return r;
}

DesignSummary summary(const RobustSfDesign& d) {
  DesignSummary s;
  s.K = d.tuning.K;
  s.Q = d.Q;
  s.R = d.R;
  s.controller_poles = s.closed_loop_poles = d.poles;
  s.stability = d.stability;
  return s;
}

RedesignOutcome redesign(const RobustSfSpec&, const RobustSfDesign&, const RedesignContext&) {
  return std::string(
      "the robust_sf gain is tuned on the sampled loops at its ts already (no continuous design to "
      "redesign); its digital form is that gain sampled and held");
}

}  // namespace motobalance::study
