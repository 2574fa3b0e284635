// Reading the values of a TOML input file strictly: the one set of helpers for robot files (this
// layer) and study files (the study layer). Every `key` is the key as the message should name it
// ("Q", "bryson.x_max", "[robot] m_r"); entries are named key[i] and key[i][j], 1-based as in the
// file. Messages say what is wrong, in the wording of docs/conventions.md ("X must be a number",
// "X is V: it must be finite", "missing the required key X"); the caller prefixes where (the file,
// the table or design) with in_context (core/error.hpp).
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <string>

#include "motobalance/core/types.hpp"

namespace motobalance::plant::toml_read {

/// Parses TOML text; ParseError "`origin`: TOML syntax error at line L, column C: ..." otherwise
/// (the only helper whose message names the file: there is no key yet to name).
toml::table parse(std::string_view text, const std::string& origin);
/// 2^53: the largest magnitude up to which every integer is exactly a double.
inline constexpr std::int64_t kLargestExactInteger = std::int64_t{1} << 53;

/// A finite number, written as an integer or a float; ParseError "`key` must be a number" for
/// any other type, "`key` is V: it must be finite" for inf and nan, and "`key` is the integer N:
/// ..." for an integer beyond +-kLargestExactInteger (not exactly a double: write it as a float).
double number(const toml::node& node, const std::string& key);
/// A string; ParseError "`key` must be a string" otherwise.
std::string string(const toml::node& node, const std::string& key);
/// A flat non-empty array of finite numbers (entries checked by number()).
Vector vector(const toml::node& node, const std::string& key);
/// A non-empty array of rows of finite numbers, all rows of one length.
Matrix matrix(const toml::node& node, const std::string& key);
/// A non-empty array of [re, im] pairs (or plain numbers for real values), finite.
CVector complex_vector(const toml::node& node, const std::string& key);
/// The table `key` of `parent`; ParseError "`key` must be a table (`what`)" when it is absent or not
/// a table.
const toml::table& table(const toml::table& parent, const std::string& key, const std::string& what);
/// The entry `key` of `t`; ParseError "missing the required key `key` (`what`)" otherwise.
const toml::node& required(const toml::table& t, const std::string& key, const std::string& what);

}  // namespace motobalance::plant::toml_read
