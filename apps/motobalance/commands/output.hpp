// How `motobalance design` and `motobalance simulate` write what report rendered: the CSV of the
// traces through io::OutputFile, then the text or JSON on the standard output.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "motobalance/io/output.hpp"
#include "motobalance/study/designs.hpp"

namespace motobalance::cli {

/// Renders the CSV of `responses` when `csv` is given (report::responses_csv; InvalidArgument
/// before anything is written) and stages it, then puts out `text` and the CSV by io::finish (a
/// failing standard output leaves no CSV file). Called once everything is computed.
void write_results(const std::string& text, const std::optional<io::OutputFile>& csv,
                   const std::vector<study::ResponseResult>& responses);

}  // namespace motobalance::cli
