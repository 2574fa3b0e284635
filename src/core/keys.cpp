// Unknown keys of input files, with the nearest known key as a suggestion.
#include "motobalance/core/keys.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>

namespace motobalance::keys {
namespace {

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

// Optimal string alignment distance (Damerau-Levenshtein without repeated edits of a substring):
// insertions, deletions, substitutions and swaps of adjacent letters each cost 1; case ignored.
size_t distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1, 0));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

void require_known(std::string_view where, std::string_view key, bool table,
                   const std::vector<std::string>& known) {
  if (std::find(known.begin(), known.end(), key) != known.end()) return;
  const std::string* nearest = nullptr;
  size_t best = 3;
  for (const auto& k : known) {
    const size_t dist = distance(key, k);
    if (dist < best && dist < key.size()) {
      best = dist;
      nearest = &k;
    }
  }
  const auto shown = [table](std::string_view k) {
    return table ? fmt::format("[{}]", k) : fmt::format("'{}'", k);
  };
  throw ParseError(fmt::format(
      "{}{}unknown {} {} ({}known: {})", where, where.empty() ? "" : ": ", table ? "table" : "key",
      shown(key), nearest ? fmt::format("did you mean {}? ", shown(*nearest)) : "", fmt::join(known, ", ")));
}

}  // namespace motobalance::keys
