// The check of the validation on simulated logs that the verdict of an identified robot recommends
// a design whose region of attraction on the true robot is >= 95 % of the true robot's best design's
// (docs/identification.md, "The verdict's choice on the true robot"), on the runs of
// support/identify_runs.hpp. Shared by the study layer's test and bench/validation/identify_validation.cpp.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "motobalance/identify/groups.hpp"
#include "motobalance/study/identified.hpp"
#include "motobalance/study/verdict.hpp"
#include "support/identify_runs.hpp"

namespace motobalance::identify::testing {

/// The verdict's choice on an identified robot, judged on the true robot.
/// - `chosen`, `chosen_gains`: the variant the verdict recommends on the identified robot ("" when
///   it recommends none);
/// - `best`, `best_gains`: the variant it recommends on the true robot ("" when none);
/// - `roa_chosen`, `roa_best`: their regions of attraction on the true robot (rad), and `ratio`
///   roa_chosen / roa_best (the criterion: >= 0.95), when both verdicts recommend one;
/// - by the region of attraction alone (defined also where the verdict's rule recommends nothing,
///   e.g. a robot whose from-rest limit is below the rule's 2° start): `widest_chosen`, the
///   identified robot's widest variant (the first of the verdict's order), its region on the true
///   robot `roa_widest_chosen`, the true robot's widest region `roa_widest`, and `ratio_widest`.
struct RoaCheck {
  std::string chosen, best, widest_chosen;
  study::Gains chosen_gains = study::Gains::kContinuous, best_gains = study::Gains::kContinuous,
               widest_chosen_gains = study::Gains::kContinuous;
  double roa_chosen = 0.0, roa_best = 0.0, ratio = 0.0;
  double roa_widest_chosen = 0.0, roa_widest = 0.0, ratio_widest = 0.0;
  bool recommended = false;  ///< both verdicts recommended a variant
};

/// The recommendation of the verdict `on_identified` judged on the verdict `on_truth` (the same
/// study and options on the true robot).
inline RoaCheck judge_choice(const study::Verdict& on_identified, const study::Verdict& on_truth) {
  RoaCheck c;
  for (const study::VerdictDesign& d : on_truth.designs) c.roa_widest = std::max(c.roa_widest, d.roa.roa);
  const study::VerdictDesign* widest = nullptr;
  for (const study::VerdictDesign& d : on_identified.designs)
    if (!widest || d.roa.roa > widest->roa.roa) widest = &d;
  if (widest) {
    c.widest_chosen = widest->id;
    c.widest_chosen_gains = widest->gains;
    c.roa_widest_chosen = study::variant_roa(on_truth, widest->id, widest->gains).value_or(0.0);
    c.ratio_widest = c.roa_widest > 0.0 ? c.roa_widest_chosen / c.roa_widest : 0.0;
  }
  if (on_identified.recommended) {
    const study::VerdictDesign& chosen = on_identified.designs[*on_identified.recommended];
    c.chosen = chosen.id;
    c.chosen_gains = chosen.gains;
    c.roa_chosen = study::variant_roa(on_truth, chosen.id, chosen.gains).value_or(0.0);
  }
  if (on_truth.recommended) {
    const study::VerdictDesign& best = on_truth.designs[*on_truth.recommended];
    c.best = best.id;
    c.best_gains = best.gains;
    c.roa_best = best.roa.roa;
  }
  c.recommended = on_identified.recommended && on_truth.recommended;
  if (c.recommended && c.roa_best > 0.0) c.ratio = c.roa_chosen / c.roa_best;
  return c;
}

/// The identified robot with the truth's gamma = K_t / (R_m J) in place of the one it kept from the
/// prior (identify::robot_with_groups): the robot a log that determines gamma (a balance log)
/// would add to the wheel's and the release's; a diagnostic, since the truth is not known.
inline plant::RobotSource with_true_gamma(const plant::RobotSource& identified,
                                          const plant::RobotSource& truth) {
  GroupValues g = groups_of(identified);
  g[static_cast<std::size_t>(Group::kGamma)] = groups_of(truth)[static_cast<std::size_t>(Group::kGamma)];
  return robot_with_groups(identified, g);
}

/// The checks of one run: on the identified robot, and on it with the truth's gamma
/// (with_true_gamma, only when asked); whether the identification determined gamma; the wall
/// time of the identification and the verdicts (s).
struct RoaChecks {
  RoaCheck identified;
  std::optional<RoaCheck> true_gamma;
  bool gamma_identified = false;
  double seconds = 0.0;
};

/// Identifies `truth` from the logs of `run` (validation_logs, the kit as the prior), runs the
/// verdict of `study_text` with `options` on the identified robot (and, with `true_gamma`, on
/// with_true_gamma of it) and on `truth`, and judges the first's recommendations on the second
/// (judge_choice).
inline RoaChecks check_identified_choice(const plant::RobotSource& truth, std::uint64_t robot, int run,
                                         std::string_view study_text, const study::VerdictOptions& options,
                                         bool true_gamma = false, bool balance = false) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ExperimentLog> logs = validation_logs(truth, robot, run);
  if (balance) logs.push_back(validation_balance_log(truth, robot, run));
  const Identification id = identify(logs, plant::builtin_robot());
  const study::Verdict on_truth = study::verdict(truth, study_text, "validation study", options);
  RoaChecks c;
  c.gamma_identified = id.groups[static_cast<std::size_t>(Group::kGamma)].identified;
  c.identified = judge_choice(study::verdict(id.robot, study_text, "validation study", options), on_truth);
  if (true_gamma) {
    c.true_gamma = judge_choice(
        study::verdict(with_true_gamma(id.robot, truth), study_text, "validation study", options), on_truth);
  }
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

}  // namespace motobalance::identify::testing
