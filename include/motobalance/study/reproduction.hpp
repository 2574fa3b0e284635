// Running a study: the thesis reproduction for one robot, as plain result data.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "motobalance/study/chapter2.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/digital.hpp"
#include "motobalance/study/printed.hpp"

namespace motobalance::study {

/// The text of the built-in thesis study (studies/thesis.toml, compiled in).
std::string_view builtin_thesis_study();

/// The spectral radius of every design's sampled-data loop (continuous gains, no delay) against
/// the sampling period (Figure D.1): `Ts` holds `points` logarithmically spaced periods from
/// max(1e-4, ts_lo) to ts_hi, `rho` one row per design of r.designs (NaN where the controller
/// cannot be realized at that period).
struct SpectralRadiusCurves {
  Vector Ts;
  Matrix rho;
};

/// Everything `motobalance reproduce` computes.
struct Reproduction {
  std::string study_name;
  std::string study_origin;
  double grid = 0.01;       ///< s, time grid of every response
  PrintedValues printed{};  ///< the study's [printed."<id>"] values (none for a study without them)
  ModelAnalysis model;
  Chapter2 chapter2;
  design::ZieglerNicholsResult ziegler_nichols;  ///< on this model (§3.1.2)
  /// Why the Ziegler-Nichols step could not run on this model (then ziegler_nichols is empty and
  /// its reason says the same); "" when it ran. No design needs its result, so a degenerate plant
  /// (a zero numerator) does not stop the study.
  std::string ziegler_nichols_error{};
  /// Ku, Pu (the boundary pair's period) and the Table 3.2 PID/PD gains from them, vs printed.
  std::vector<Comparison> zn_comparisons{};
  std::vector<DesignResult> designs{};      ///< chapters 3-5, in study order
  std::vector<Finding> findings{};          ///< chapters 3-5: where the thesis does not hold
  double ts = 0.01;                         ///< s, sampling period of the digital implementation
  sim::TsMaxOptions ts_max_options{};       ///< the Ts_max search range and resolution
  std::vector<DigitalResult> digital{};     ///< the designs at ts, in the order of `designs`
  std::vector<Finding> digital_findings{};  ///< §3.2 and the digital implementation
  /// Figure D.1's curves (spectral_radius_curves), computed when ReproduceOptions::curves asks.
  std::optional<SpectralRadiusCurves> rho_curves{};
};

/// Figure D.1's curves of the reproduction's designs (SpectralRadiusCurves). Throws
/// InvalidArgument for points < 2.
SpectralRadiusCurves spectral_radius_curves(const Reproduction& r, int points = 61);

/// Options of reproduce().
struct ReproduceOptions {
  /// The sampling period of the digital implementation, s (overrides the study's `ts`).
  std::optional<double> ts;
  /// Also compute the figures' curves: Figure D.1's (Reproduction::rho_curves; 61 periods x every
  /// design) and the root locus of Figure 2.5 (ModelAnalysis::root_locus, empty otherwise).
  bool curves = false;
  /// Threads for the Ts_max searches (0: one per hardware thread). The results do not depend on it.
  int threads = 0;
};

/// The findings of chapters 3-5 from the design results (computed, with numbers).
std::vector<Finding> design_findings(const Reproduction& r);
/// The findings of §3.2 and of the digital implementation (computed, with numbers).
std::vector<Finding> digital_findings(const Reproduction& r);

/// A study's designs run on a robot, without chapter 2, the findings or the digital chapter: what a
/// caller that needs one design's controllers (export --design) computes instead of a reproduction.
struct StudyDesigns {
  std::string study_origin;
  double grid = 0.01;  ///< s, time grid of every response
  double ts = 0.01;    ///< s, the study's sampling period (or ReproduceOptions::ts)
  sim::TsMaxOptions ts_max_options{};
  ModelAnalysis model;
  std::vector<DesignResult> designs{};  ///< in study order, as Reproduction::designs
};

/// Parses the study and runs its designs on `robot`, as reproduce does (the same checks, the same
/// results). Throws as reproduce.
StudyDesigns run_designs(const plant::RobotSource& robot, std::string_view study_text,
                         const std::string& origin, const ReproduceOptions& options = {});

/// The digital implementation of design `id` at s.ts, as in a reproduction at that Ts
/// (Reproduction::digital, Ts_max searched): only that design and the controller design it takes
/// K from are computed. Throws InvalidArgument "--design: 'ID' is not a design of ORIGIN (one of:
/// ...)" for an id not in s.designs.
DigitalResult design_digital(const StudyDesigns& s, const std::string& id);

/// Runs the study in `study_text` (TOML; `origin` names it in messages) on `robot`.
/// Throws ParseError for a malformed study.
/// Throws ParseError for a malformed study, InvalidArgument for a bad options.ts.
Reproduction reproduce(const plant::RobotSource& robot, std::string_view study_text,
                       const std::string& origin, const ReproduceOptions& options = {});

}  // namespace motobalance::study
