// TOML reading helpers shared by the study sources (private to the study layer). Every `key` is
// the key as written in the file ("Q", "bryson.x_max"); messages name entries key[i] and
// key[i][j], 1-based as in the file. The caller prefixes the file and the design (in_context).
#pragma once

#include <toml++/toml.h>

#include <string>

#include "motobalance/core/error.hpp"
#include "motobalance/core/types.hpp"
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
toml::table parse_toml(const std::string& text, const std::string& origin);
/// A finite number (integer or float); ParseError naming `key` otherwise.
double number(const toml::node& node, const std::string& key);
/// A string; ParseError naming `key` otherwise.
std::string string(const toml::node& node, const std::string& key);
/// A non-empty array of rows of finite numbers, all rows of one length.
Matrix matrix(const toml::node& node, const std::string& key);
/// A flat non-empty array of finite numbers.
Vector vector(const toml::node& node, const std::string& key);
/// A non-empty array of [re, im] pairs (or plain numbers for real values), finite.
CVector complex_vector(const toml::node& node, const std::string& key);
/// A printed value: a string, an array of strings, or an array of arrays of strings.
PrintedMatrix printed(const toml::node& node, const std::string& key);
/// The table `key`; ParseError naming it when it is absent or not a table.
const toml::table& table(const toml::table& parent, const std::string& key, const std::string& what);
/// The entry `key` of `t`; ParseError "missing the required key" otherwise (`what` says what it is).
const toml::node& required(const toml::table& t, const std::string& key, const std::string& what);

}  // namespace motobalance::study::detail
