// The reproduction report: Markdown text, JSON and figures, staged into a folder that is put in
// place whole.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "motobalance/io/output.hpp"
#include "motobalance/report/plot.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::report {

/// `motobalance reproduce --json`: schema "motobalance.reproduction/1".
nlohmann::json reproduction_json(const study::Reproduction& r);
/// The Markdown report; figure links point into `figures/` when `with_figures`.
std::string reproduction_markdown(const study::Reproduction& r, bool with_figures);

struct WriteOptions {
  bool figures = true;
  const io::OutputFile* json = nullptr;  ///< an extra copy of the JSON (must lie outside the folder)
};

/// What a report folder holds: its page (Markdown), its JSON and its figures (`figures` is called
/// only when the options ask for figures).
struct ReportFolder {
  std::string page_name, page, json_name, json;
  std::function<std::vector<Plot>()> figures;
};

/// A report folder complete in its staging folder, with the extra JSON staged beside its own
/// target: nothing is in place until `outputs()` are committed (io::finish, after the standard
/// output). Destroying it uncommitted removes everything it staged.
struct StagedReport {
  io::OutputFolder::Staging folder;
  std::optional<io::PendingFile> json;
  std::vector<std::string> files;  ///< the files of the folder, relative to it
  /// The folder, then the extra JSON when there is one, for io::finish.
  std::vector<io::Pending*> outputs();
};

/// Writes a report folder into the staging folder of `out` (figures drawn into figures/) and
/// stages the extra JSON of `options`. Throws io::OutputError (nothing is left behind) or
/// io::Interrupted.
StagedReport stage_report_folder(const ReportFolder& folder, const io::OutputFolder& out,
                                 const WriteOptions& options);

/// `report.md`, `reproduction.json` and `figures/`, staged for `out` by stage_report_folder (by the
/// rules of io::OutputFolder and io::OutputFile).
StagedReport stage_reproduction(const study::Reproduction& r, const io::OutputFolder& out,
                                const WriteOptions& options);

}  // namespace motobalance::report
