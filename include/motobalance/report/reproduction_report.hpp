// The reproduction report: Markdown text, JSON and figures, written atomically into a folder.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "motobalance/study/reproduction.hpp"

namespace motobalance::report {

/// `motobalance reproduce --json`: schema "motobalance.reproduction/1".
nlohmann::json reproduction_json(const study::Reproduction& r);
/// The Markdown report; figure links point into `figures/` when `with_figures`.
std::string reproduction_markdown(const study::Reproduction& r, bool with_figures);

struct WriteOptions {
  bool figures = true;
  std::optional<std::filesystem::path> json;  ///< extra copy of the JSON at this path
};

/// Writes `report.md`, `reproduction.json` and `figures/` into a temporary folder next to
/// `out_dir` and moves it into place only when everything succeeded (an existing `out_dir` is
/// replaced). Returns the list of files written (relative to out_dir).
std::vector<std::string> write_reproduction(const study::Reproduction& r,
                                            const std::filesystem::path& out_dir,
                                            const WriteOptions& options);

}  // namespace motobalance::report
