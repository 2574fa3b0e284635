// The chapter "The identified robot" (identified.md, identified.json: schema
// motobalance.identified/1, docs/contract.md) and the identification's JSON read back.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "motobalance/study/identified.hpp"

namespace motobalance::report {

/// Reads the document `motobalance identify --json` writes (schema motobalance.identify/1,
/// docs/schemas/identify.schema.json) from `text`, the file `origin`. Throws ParseError naming
/// `origin` and the key (e.g. "groups[2].sigma") for a text that is not JSON, another schema tag,
/// and a missing key or a value of the wrong type (a number not finite, a group key out of
/// identify::group_table's order).
study::IdentificationRecord read_identification(std::string_view text, const std::string& origin);

/// The chapter's JSON, schema motobalance.identified/1: the identification (file, date, logs),
/// the groups and parameters beside the nominal robot's, and both rankings (regions of attraction
/// in degrees).
nlohmann::json identified_json(const study::IdentifiedComparison& c);
/// The chapter "The identified robot" as Markdown.
std::string identified_markdown(const study::IdentifiedComparison& c);
/// The groups and the two rankings, for a terminal.
std::string identified_text(const study::IdentifiedComparison& c);

}  // namespace motobalance::report
