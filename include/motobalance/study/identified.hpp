// The identified robot beside the nominal one (the chapter "The identified robot"): what an
// identification reported (motobalance.identify/1, read back), its estimates beside the nominal
// robot's values, and the verdict's ranking on both robots.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "motobalance/identify/identify.hpp"
#include "motobalance/identify/robot_file.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/study/verdict.hpp"

namespace motobalance::study {

/// What `motobalance identify --json` reported, as read back from its document: `origin` the file
/// it was read from, `robot_file` the --out path the identification wrote, the logs, the seven
/// groups (estimate, 1σ, prior, identified or the reason not) and the robot file's values.
struct IdentificationRecord {
  std::string origin, date, robot_file;
  std::vector<identify::LogSource> logs;
  std::vector<identify::GroupEstimate> groups;
  std::vector<identify::ParameterValue> parameters;
};

/// The value of a robot file key that an identification lists in its parameters: a [robot] key
/// (plant::parameter_table), coulomb_friction, driver_current_limit or computation_delay; nullopt
/// for any other key, or a [robot] key of a file without a [robot] table.
std::optional<double> robot_value(const plant::RobotSource& robot, const std::string& key);

/// Throws InvalidArgument, naming `record.origin`, the key and `robot.origin`, when the robot file is
/// not the one the identification wrote: a parameter it lists that the file lacks or has another
/// value for (to 1e-12 relative: the robot file's numbers are written to round trip), or a record
/// with no parameters at all.
void check_identified_robot(const IdentificationRecord& record, const plant::RobotSource& robot);

/// One group beside the nominal robot's value of it (identify::groups_of).
struct GroupComparison {
  identify::GroupEstimate estimate;
  double nominal = 0.0;
};

/// One robot file value: the nominal robot's, the identified file's (`identified` false: kept from
/// the prior), and its 1σ when it follows from one identified group alone with every other
/// number kept from the prior (K_e from K_e, I_w_C = K_t / (R_m a) from a, driver_current_limit =
/// U / R_m from U, computation_delay from the delay), with that group's key; nullopt otherwise (a
/// value from several groups needs their covariance, which the identification does not report).
struct ParameterComparison {
  std::string key, unit;
  double nominal = 0.0, value = 0.0;
  bool identified = false;
  std::optional<double> sigma{};
  std::string from_group{};
};

/// A variant of the verdicts: its rank (1: the widest region of attraction, the order of the
/// verdict's table) and region of attraction (rad) on each robot; nullopt where that verdict has no
/// such variant. `worst_*`: the worst case over the scenarios when they ran for the variant.
struct RankComparison {
  std::string id;
  Gains gains = Gains::kContinuous;
  std::optional<std::size_t> rank_identified{}, rank_nominal{};
  std::optional<double> roa_identified{}, roa_nominal{};
  std::optional<double> worst_identified{}, worst_nominal{};
};

/// The chapter's data. `ranking` lists the identified robot's variants in its rank order, then
/// those only the nominal verdict has. `recommended_*`: indices into `ranking`.
struct IdentifiedComparison {
  IdentificationRecord identification;
  std::string identified_robot, identified_origin, nominal_robot, nominal_origin;
  std::vector<GroupComparison> groups;
  std::vector<ParameterComparison> parameters;
  std::vector<RankComparison> ranking;
  std::optional<std::size_t> recommended_identified{}, recommended_nominal{};
  /// The recommended variant of the identified robot's verdict: its region of attraction on the
  /// nominal robot over that of the nominal robot's own recommendation (nullopt when either is
  /// missing).
  std::optional<double> roa_ratio_on_nominal{};
};

/// The comparison of the verdict `identified` (on the robot file the identification wrote, checked
/// by check_identified_robot) with the verdict `nominal` (the same study and options on the nominal
/// robot, which must have a [robot] table and no viscous friction). Throws InvalidArgument as
/// check_identified_robot and identify::groups_of.
IdentifiedComparison compare_identified(const IdentificationRecord& record, const Verdict& identified,
                                        const Verdict& nominal);

/// The region of attraction (rad) of the variant `id`/`gains` in verdict `v`, nullopt when it has none.
std::optional<double> variant_roa(const Verdict& v, const std::string& id, Gains gains);

}  // namespace motobalance::study
