// The designs of a study (thesis chapters 3-5): their inputs, and everything computed for them.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "motobalance/design/ziegler_nichols.hpp"
#include "motobalance/study/chapter2.hpp"
#include "motobalance/study/design_kind.hpp"
#include "motobalance/study/kinds/compensator.hpp"
#include "motobalance/study/kinds/gain.hpp"
#include "motobalance/study/kinds/hinf.hpp"
#include "motobalance/study/kinds/lqg.hpp"
#include "motobalance/study/kinds/lqr.hpp"
#include "motobalance/study/kinds/pid.hpp"
#include "motobalance/study/kinds/place.hpp"
#include "motobalance/study/kinds/robust_sf.hpp"
#include "motobalance/study/model_analysis.hpp"
#include "motobalance/study/printed.hpp"

namespace motobalance::study {

/// The design kinds of the study, in the order of their variant alternatives: each kind is one
/// header in study/kinds/ and one source in src/study/kinds/ (docs/architecture.md, "add a design
/// kind"); this list is the one place that names them all.
using StudyKinds =
    KindTable<PidSpec, PlaceSpec, LqrSpec, CompensatorSpec, LqgSpec, GainSpec, HinfSpec, RobustSfSpec>;
/// The inputs of a design, one alternative per kind.
using DesignParameters = StudyKinds::Parameters;
/// The design step's result, one alternative per kind (the alternative of DesignParameters' kind).
using TypedDesign = StudyKinds::Designs;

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

  /// The kind's word: "pid", "place", "lqr", "compensator", "lqg" (the kinds of a study file),
  /// "state_feedback".
  std::string kind_name() const { return StudyKinds::name(parameters); }
  /// The thesis chapter whose printed values the design reproduces (3-5), 0 for none.
  int thesis_chapter() const { return StudyKinds::thesis_chapter(parameters); }
  /// Whether the design is of kind T.
  template <typename T>
  bool is() const {
    return std::holds_alternative<T>(parameters);
  }
  /// The inputs of kind T (std::bad_variant_access for another kind).
  template <typename T>
  const T& get() const {
    return std::get<T>(parameters);
  }
  /// The id of the state-feedback design a compensator or LQG takes K from, "" for the others.
  std::string controller() const { return StudyKinds::controller_id(parameters); }
};

/// Everything computed for one design.
struct DesignResult {
  DesignSpec spec;
  /// The design step's own result, of the spec's kind.
  TypedDesign design;
  std::vector<ResponseResult> responses;
  std::vector<Comparison> comparisons;

  /// What the report and the findings read (the kind's `summary` of `design`).
  DesignSummary summary() const { return StudyKinds::summary_of(design); }
  /// The typed result of kind T, or nullptr for another kind.
  template <typename T>
  const T* get_if() const {
    return std::get_if<T>(&design);
  }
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
/// input (the thesis's impulse): its kind's continuous_loop (feedback(G, C) for a PID,
/// x' = (A - BK) x + B r with every state as output for state feedback, the observer-based loop
/// in [x; e] (eq. (4.39)) for a compensator and in [x; e] (eq. (5.16)) for LQG).
lti::StateSpace continuous_loop(const DesignResult& d, const ModelAnalysis& model);

/// The state feedback K given as it is (kind "state_feedback", id "given"), run on the model
/// with the response grid: the command line's --K. Throws DimensionError naming K for a wrong size.
DesignResult given_gain(const Matrix& K, const ModelAnalysis& model, double window, double dt);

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
