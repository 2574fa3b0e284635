// The designs of a study (thesis chapters 3-5): their inputs, and everything computed for them.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "motobalance/analysis/margins.hpp"
#include "motobalance/analysis/stability.hpp"
#include "motobalance/design/kalman.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/design/pid.hpp"
#include "motobalance/design/place.hpp"
#include "motobalance/design/ziegler_nichols.hpp"
#include "motobalance/sim/metrics.hpp"
#include "motobalance/study/chapter2.hpp"
#include "motobalance/study/model_analysis.hpp"
#include "motobalance/study/printed.hpp"

namespace motobalance::study {

enum class DesignKind { kPid, kPlace, kLqr, kCompensator, kLqg, kGain };
/// "pid", "place", "lqr", "compensator", "lqg" (the kinds of a study file), "state_feedback".
std::string to_string(DesignKind kind);

/// Thesis §3.2: a PID design's `[design.thesis_c2d]`, the closed loop feedback(G, C) converted by
/// c2d(., Ts, 'zoh') as the thesis does, with the printed coefficients of H(z).
struct ThesisC2dSpec {
  std::string equation;    ///< e.g. "(3.6)"
  double Ts = 0.01;        ///< the thesis's sampling period, s
  PrintedMatrix num, den;  ///< descending powers of z (den monic)
  /// What the thesis concluded from H(z)'s poles: "stable", "marginal" or "unstable".
  std::string thesis_verdict;
};

/// The inputs of each kind of design (DesignSpec::parameters), keys as in a study file.
struct PidSpec {
  design::Pid pid{};
  std::optional<std::pair<double, double>> pidtune{};  ///< (wc rad/s, PM deg) the gains were tuned for
  std::optional<ThesisC2dSpec> thesis_c2d{};           ///< §3.2's c2d of the closed loop
};
struct PlaceSpec {
  CVector poles{};
};
/// Q and R, or Bryson's rule from x_max/u_max (an explicit Q or R overrides Bryson's).
struct LqrSpec {
  Matrix Q{}, R{};
  Vector bryson_x_max{}, bryson_u_max{};
};
struct CompensatorSpec {
  std::string controller{};  ///< id of the state-feedback design whose K is used
  double observer_factor = 0;
  /// The thesis computed this observer's L at its printed `observer_poles` (observer_factor x its
  /// printed, rounded controller poles, Tables 4.12 and 4.14): compute that variant beside the
  /// design (which places the observer at observer_factor x the computed controller poles) and
  /// set the printed L beside it. Without printed observer poles there is no variant.
  bool printed_poles_variant = false;
};
struct LqgSpec {
  std::string controller{};  ///< id of the state-feedback design whose K is used
  Matrix Qn{}, Rn{};
  Vector x0{}, e0{};
};
/// A state-feedback gain given as it is (the command line's `simulate --K`; no study file has it).
struct GainSpec {
  Matrix K{};
};
/// One alternative per DesignKind, in its order.
using DesignParameters = std::variant<PidSpec, PlaceSpec, LqrSpec, CompensatorSpec, LqgSpec, GainSpec>;

/// One `[[design]]` of a study file: the inputs that define it. Its kind is the alternative of
/// `parameters`.
struct DesignSpec {
  std::string id;
  std::string thesis;   ///< where the thesis has it
  double window = 5.0;  ///< response horizon, s
  DesignParameters parameters{};
  /// Printed values: "K", "L", "closed_loop_poles", "observer_poles", "crossover",
  /// "phase_margin_deg", and "<response>.<metric>[_deg]".
  std::map<std::string, PrintedMatrix> printed;
  /// Inputs the thesis does not state, by key as in a study file ("window", "pidtune"), each with
  /// the reason for the value taken (`inferred = { KEY = "reason" }`).
  std::map<std::string, std::string> inferred;

  DesignKind kind() const { return static_cast<DesignKind>(parameters.index()); }
  /// The inputs of kind T (std::bad_variant_access for another kind).
  template <typename T>
  const T& get() const {
    return std::get<T>(parameters);
  }
  /// The id of the state-feedback design a compensator or LQG takes K from, "" for the others.
  const std::string& controller() const;
};

/// A response on the study's grid and its metrics (docs/contract.md).
struct ResponseResult {
  std::string name;  ///< e.g. "impulse.theta"
  Vector t, y;
  sim::ResponseMetrics metrics;
};

/// The design-layer result of each kind, as the design step computed it (DesignResult::design).
struct PidDesign {
  design::Pid pid;
  design::ClosedLoop loop;  ///< feedback(G, C), every pole kept
};
struct PlaceDesign {
  design::PlaceResult place;
};
struct LqrDesign {
  Matrix Q, R;  ///< the weights used (explicit, or Bryson's rule)
  design::LqrResult lqr;
};
/// The thesis's computation of a compensator's observer (CompensatorSpec::printed_poles_variant):
/// the observer at the printed observer poles, beside the design's own at N x the computed ones.
struct PrintedPolesObserver {
  CVector poles;                    ///< the printed observer poles
  design::ObserverResult observer;  ///< L = place(A', C', poles)'
  ResponseResult theta;             ///< impulse.theta of the closed loop (4.39) with this L
};
struct CompensatorDesign {
  Matrix K;  ///< the controller design's gain
  design::ObserverResult observer;
  std::optional<PrintedPolesObserver> printed_poles{};  ///< the thesis's variant, when asked for
};
struct LqgDesign {
  Matrix K;  ///< the controller design's gain
  design::LqeResult filter;
};
/// A state-feedback gain given as it is (no design step, no poles to map).
struct GivenGain {
  Matrix K;
};
using TypedDesign =
    std::variant<std::monostate, PidDesign, PlaceDesign, LqrDesign, CompensatorDesign, LqgDesign, GivenGain>;

/// Everything computed for one design.
struct DesignResult {
  DesignSpec spec;
  /// The design step's own result (std::monostate until one is set); the fields below
  /// summarize it for the report.
  TypedDesign design;
  Matrix K;                   ///< 1 x n (state feedback, compensators, LQG)
  Matrix L;                   ///< n x 1 (observers, Kalman filters)
  Matrix Q, R;                ///< the weights used (lqr)
  CVector controller_poles;   ///< eig(A - BK)
  CVector observer_poles;     ///< the poles asked of the observer (N x the controller poles)
  CVector closed_loop_poles;  ///< every pole of the interconnection, none cancelled
  analysis::Stability stability = analysis::Stability::kUnstable;
  double design_error = 0;                   ///< placement error or Riccati residual of the design step
  std::optional<analysis::Margins> margins;  ///< PID loops
  std::optional<design::Pid> pidtune_gains;  ///< motobalance's own tuning for the same targets
  std::optional<analysis::Margins> pidtune_margins;
  std::vector<ResponseResult> responses;
  std::vector<Comparison> comparisons;
};

/// Parses the `[[design]]` array of a study. Throws ParseError "FILE: design 'ID': KEY ..." (the
/// key as written in the file, indices 1-based) for unknown kinds, missing or unknown keys
/// (printed ones included), bad shapes, values out of range (non-finite numbers, weights that
/// are not symmetric and definite, Bryson limits or factors that are not positive), duplicate
/// ids and references to a controller that is not an earlier state-feedback design.
std::vector<DesignSpec> parse_designs(const std::string& toml_text, const std::string& origin);

/// Runs one design on the model. `earlier` holds the results of the designs before it (the
/// controllers that compensators and LQG refer to). Grid step `dt` (s).
/// Throws DimensionError naming the spec's key (as in a study file) when its size does not fit
/// the model, InvalidArgument when a response diverges (response_result), NoSolution /
/// InvalidArgument from the design functions (uncontrollable, no stabilizing solution). The
/// messages do not name the design: the caller prefixes it (in_context).
DesignResult run_design(const DesignSpec& spec, const ModelAnalysis& model,
                        const std::map<std::string, DesignResult>& earlier, double dt);

/// The continuous closed loop of a design run by run_design, every pole kept, input at the plant
/// input (the thesis's impulse): feedback(G, C) for a PID, x' = (A - BK) x + B r with every state
/// as output for state feedback, the observer-based loop in [x; e] (eq. (4.39)) for a
/// compensator and in [x; e] (eq. (5.16)) for LQG. Throws InvalidArgument for a result without
/// its typed design.
lti::StateSpace continuous_loop(const DesignResult& d, const ModelAnalysis& model);

/// A response and its metrics (sim::response_metrics, final value 0). Throws InvalidArgument
/// "the response NAME diverges: it overflows at t = ... s (sample k of N; ...)" when an entry
/// of `y` is not finite.
ResponseResult response_result(const std::string& name, const Vector& t, const Vector& y);

/// Ziegler-Nichols on the model (thesis §3.1.2): exact crossings; Ku/Pu or the reason why not.
/// When design::ziegler_nichols refuses the model (InvalidArgument: a zero numerator), an empty
/// result whose reason is "not computed: WHY" and `error` = WHY; otherwise `error` is cleared. Its
/// other errors (TimebaseError, DimensionError: the model is continuous and SISO, so they are not
/// the model's) propagate.
design::ZieglerNicholsResult ziegler_nichols_on(const ModelAnalysis& model, std::string& error);

}  // namespace motobalance::study
