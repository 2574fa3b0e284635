// Strict tables of input files: a table may hold only the keys its format defines, so that a
// misspelt key (`tss = 0.005`, a stray `[stduy]`) is an error instead of a silently unused value.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motobalance/core/error.hpp"

namespace motobalance::keys {

/// Throws ParseError "`where`: unknown key 'k' (did you mean 'x'? known: a, b, c)" unless `key`
/// is one of `known` (without "`where`: " when `where` is empty, for callers that prefix it); `table` says
/// the entry is a table ("unknown table [k]"). The suggestion is the known key nearest to `key` by
/// optimal-string-alignment distance (letters swapped, added, dropped or changed, case ignored), given when
/// it is at most 2 and shorter than `key`.
void require_known(std::string_view where, std::string_view key, bool table,
                   const std::vector<std::string>& known);

/// require_known for every entry of `table`, a toml::table (or any range of (key, node) pairs
/// whose key has str() and whose node has is_table()).
template <class Table>
void require_known(std::string_view where, const Table& table, const std::vector<std::string>& known) {
  for (const auto& [key, node] : table) require_known(where, key.str(), node.is_table(), known);
}

}  // namespace motobalance::keys
