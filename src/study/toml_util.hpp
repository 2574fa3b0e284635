// TOML reading helpers shared by the study sources (private to the study layer).
#pragma once

#include <toml++/toml.h>

#include <string>

#include "motobalance/core/types.hpp"
#include "motobalance/study/printed.hpp"

namespace motobalance::study::detail {

/// Parses TOML text; ParseError naming `origin` and the line on syntax errors.
toml::table parse_toml(const std::string& text, const std::string& origin);
/// A number (integer or float); ParseError naming `where` otherwise.
double number(const toml::node& node, const std::string& where);
/// An array of rows of numbers.
Matrix matrix(const toml::node& node, const std::string& where);
/// A flat array of numbers.
Vector vector(const toml::node& node, const std::string& where);
/// An array of [re, im] pairs (or plain numbers for real values).
CVector complex_vector(const toml::node& node, const std::string& where);
/// A printed value: a string, an array of strings, or an array of arrays of strings.
PrintedMatrix printed(const toml::node& node, const std::string& where);

}  // namespace motobalance::study::detail
