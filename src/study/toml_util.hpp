// TOML reading for the study sources (private to the study layer): the strict value helpers of
// plant/toml_read.hpp, which robot files use too, and what only study files have (printed values,
// in_file). Every `key` is the key as written in the file ("Q", "bryson.x_max"); the caller
// prefixes the file and the design (in_file, in_context).
#pragma once

#include <toml++/toml.h>

#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/toml_read.hpp"
#include "motobalance/study/printed.hpp"

namespace motobalance::study::detail {

/// Runs `f`, the reading of one part of a study file: every InvalidArgument it throws (a value
/// out of range, a bad shape, a malformed entry) comes out as a ParseError with "`where`: " first.
template <class F>
auto in_file(const std::string& where, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InvalidArgument& e) {
    throw ParseError(where + ": " + e.what());
  }
}

/// Parses TOML text; ParseError naming `origin` and the line on syntax errors.
inline toml::table parse_toml(const std::string& text, const std::string& origin) {
  return plant::toml_read::parse(text, origin);
}
using plant::toml_read::complex_vector;
using plant::toml_read::matrix;
using plant::toml_read::number;
using plant::toml_read::required;
using plant::toml_read::string;
using plant::toml_read::table;
using plant::toml_read::vector;

/// A printed value: a string, an array of strings, or an array of arrays of strings.
PrintedMatrix printed(const toml::node& node, const std::string& key);

}  // namespace motobalance::study::detail
