// TOML reading helpers for study files.
#include "toml_util.hpp"

#include <fmt/format.h>

#include "motobalance/core/error.hpp"

namespace motobalance::study::detail {

toml::table parse_toml(const std::string& text, const std::string& origin) {
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw ParseError(fmt::format("{}: TOML syntax error at line {}, column {}: {}", origin,
                                 e.source().begin.line, e.source().begin.column, e.description()));
  }
}

double number(const toml::node& node, const std::string& where) {
  if (node.is_integer() || node.is_floating_point()) return node.value<double>().value();
  throw ParseError(fmt::format("{} must be a number", where));
}

Vector vector(const toml::node& node, const std::string& where) {
  const toml::array* a = node.as_array();
  if (a == nullptr) throw ParseError(fmt::format("{} must be an array of numbers", where));
  Vector v(static_cast<Eigen::Index>(a->size()));
  for (size_t i = 0; i < a->size(); ++i)
    v(static_cast<Eigen::Index>(i)) = number((*a)[i], fmt::format("{}[{}]", where, i + 1));
  return v;
}

Matrix matrix(const toml::node& node, const std::string& where) {
  const toml::array* rows = node.as_array();
  if (rows == nullptr || rows->empty())
    throw ParseError(fmt::format("{} must be a non-empty array of rows", where));
  Matrix m;
  for (size_t i = 0; i < rows->size(); ++i) {
    const Vector r = vector((*rows)[i], fmt::format("{} row {}", where, i + 1));
    if (i == 0) m.resize(static_cast<Eigen::Index>(rows->size()), r.size());
    if (r.size() != m.cols() || r.size() == 0) {
      throw ParseError(
          fmt::format("{} row {} has {} entries, row 1 has {}", where, i + 1, r.size(), m.cols()));
    }
    m.row(static_cast<Eigen::Index>(i)) = r.transpose();
  }
  return m;
}

CVector complex_vector(const toml::node& node, const std::string& where) {
  const toml::array* a = node.as_array();
  if (a == nullptr || a->empty())
    throw ParseError(fmt::format("{} must be a non-empty array of [re, im] pairs", where));
  CVector v(static_cast<Eigen::Index>(a->size()));
  for (size_t i = 0; i < a->size(); ++i) {
    const std::string w = fmt::format("{}[{}]", where, i + 1);
    if (const toml::array* pair = (*a)[i].as_array()) {
      if (pair->size() != 2) throw ParseError(w + " must be [re, im]");
      v(static_cast<Eigen::Index>(i)) = Complex(number((*pair)[0], w), number((*pair)[1], w));
    } else {
      v(static_cast<Eigen::Index>(i)) = number((*a)[i], w);
    }
  }
  return v;
}

namespace {

std::vector<PrintedValue> printed_row(const toml::array& a, const std::string& where) {
  std::vector<PrintedValue> r;
  for (const auto& v : a) {
    if (!v.is_string()) throw ParseError(fmt::format("{}: printed values must be strings", where));
    r.push_back(parse_printed(v.value<std::string>().value()));
  }
  return r;
}

}  // namespace

PrintedMatrix printed(const toml::node& v, const std::string& where) {
  PrintedMatrix m;
  if (v.is_string()) {
    m.push_back({parse_printed(v.value<std::string>().value())});
  } else if (const toml::array* a = v.as_array(); a != nullptr && !a->empty() && (*a)[0].is_array()) {
    for (const auto& row : *a) {
      if (!row.is_array()) throw ParseError(where + ": mixed rows");
      m.push_back(printed_row(*row.as_array(), where));
      if (m.back().size() != m.front().size()) throw ParseError(where + ": rows of different lengths");
    }
  } else if (a != nullptr && !a->empty()) {
    for (const auto& pv : printed_row(*a, where)) m.push_back({pv});
  } else {
    throw ParseError(where + ": expected a string or an array of strings");
  }
  return m;
}

}  // namespace motobalance::study::detail
