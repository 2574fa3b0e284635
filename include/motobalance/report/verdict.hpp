// The verdict's renderings: JSON (docs/contract.md, "Verdict", schema motobalance.verdict/1) and the
// ranking as text. Pure conversion: nothing is computed here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "motobalance/io/output.hpp"
#include "motobalance/report/reproduction_report.hpp"
#include "motobalance/study/identified.hpp"
#include "motobalance/study/verdict.hpp"

namespace motobalance::report {

/// A run's summary: outcome, fell_at (s or null), max_abs_theta_deg, peak_voltage, rms_voltage,
/// saturated_fraction, peak_wheel_speed (the `from_2deg` object of motobalance.verdict/1).
nlohmann::json robot_summary_json(const robot::RobotSummary& s);
nlohmann::json verdict_json(const study::Verdict& v);
/// The ranking table (widest region of attraction first) and the limits, for a terminal.
std::string verdict_text(const study::Verdict& v);
/// The chapter "The real robot" as Markdown: limits, the ranking table, the rule and its choice,
/// the figures (when `with_figures`).
std::string verdict_markdown(const study::Verdict& v, bool with_figures);
/// verdict.md, verdict.json and figures/ (θ(t) and V(t) from 2° of the recommended variant and
/// the thesis's favourites; the regions of attraction against the limits), staged for the folder
/// `out` by stage_report_folder: in place once its outputs are committed.
StagedReport stage_verdict(const study::Verdict& v, const io::OutputFolder& out, const WriteOptions& options);
/// The same for a verdict on an identified robot (`v` is `identified`'s verdict on it): verdict.md
/// ends with a link to identified.md, and the folder also holds identified.md and identified.json
/// (report/identified.hpp).
StagedReport stage_verdict(const study::Verdict& v, const io::OutputFolder& out, const WriteOptions& options,
                           const study::IdentifiedComparison& identified);

}  // namespace motobalance::report
