// Printed values in study files (the other helpers are plant/toml_read.hpp).
#include "toml_util.hpp"

#include <fmt/format.h>

#include "motobalance/core/error.hpp"

namespace motobalance::study::detail {

namespace {

std::vector<PrintedValue> printed_row(const toml::array& a, const std::string& key) {
  std::vector<PrintedValue> r;
  for (size_t j = 0; j < a.size(); ++j) {
    const std::string w = fmt::format("{}[{}]", key, j + 1);
    if (!a[j].is_string()) throw ParseError(w + " must be a string (printed values are written as printed)");
    r.push_back(in_context(w, [&] { return parse_printed(a[j].value<std::string>().value()); }));
  }
  return r;
}

}  // namespace

PrintedMatrix printed(const toml::node& v, const std::string& key) {
  PrintedMatrix m;
  if (v.is_string()) {
    m.push_back({in_context(key, [&] { return parse_printed(v.value<std::string>().value()); })});
  } else if (const toml::array* a = v.as_array(); a != nullptr && !a->empty() && (*a)[0].is_array()) {
    for (size_t i = 0; i < a->size(); ++i) {
      const std::string w = fmt::format("{}[{}]", key, i + 1);
      if (!(*a)[i].is_array()) throw ParseError(w + " must be an array of strings, as row 1 is");
      m.push_back(printed_row(*(*a)[i].as_array(), w));
      if (m.back().size() != m.front().size())
        throw ParseError(
            fmt::format("{} has {} entries, {}[1] has {}", w, m.back().size(), key, m.front().size()));
    }
  } else if (a != nullptr && !a->empty()) {
    for (const auto& pv : printed_row(*a, key)) m.push_back({pv});
  } else {
    throw ParseError(key + " must be a string or a non-empty array of strings");
  }
  return m;
}

}  // namespace motobalance::study::detail
