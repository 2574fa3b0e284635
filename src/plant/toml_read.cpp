// Strict reading of TOML values for the input files (robot files and study files).
#include "motobalance/plant/toml_read.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>

#include "motobalance/core/error.hpp"

namespace motobalance::plant::toml_read {

toml::table parse(std::string_view text, const std::string& origin) {
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw ParseError(fmt::format("{}: TOML syntax error at line {}, column {}: {}", origin,
                                 e.source().begin.line, e.source().begin.column, e.description()));
  }
}

double number(const toml::node& node, const std::string& key) {
  if (const toml::value<std::int64_t>* i = node.as_integer()) {
    // Beyond 2^53 a double does not hold every integer, so the value read would not be the one
    // written (and toml++ refuses the conversion): the user is told, and how to write it.
    const std::int64_t n = i->get();
    if (n > kLargestExactInteger || n < -kLargestExactInteger) {
      throw ParseError(fmt::format(
          "{} is the integer {}: beyond +-2^53 = {} an integer is not exactly a double; write it as "
          "a float (e.g. {:.15e})",
          key, n, kLargestExactInteger, static_cast<double>(n)));
    }
    return static_cast<double>(n);
  }
  if (!node.is_floating_point()) throw ParseError(fmt::format("{} must be a number", key));
  const double v = node.as_floating_point()->get();
  if (!std::isfinite(v)) throw ParseError(fmt::format("{} is {}: it must be finite", key, v));
  return v;
}

std::string string(const toml::node& node, const std::string& key) {
  if (!node.is_string()) throw ParseError(fmt::format("{} must be a string", key));
  return node.value<std::string>().value();
}

Vector vector(const toml::node& node, const std::string& key) {
  const toml::array* a = node.as_array();
  if (a == nullptr || a->empty())
    throw ParseError(fmt::format("{} must be a non-empty array of numbers", key));
  Vector v(static_cast<Eigen::Index>(a->size()));
  for (size_t i = 0; i < a->size(); ++i)
    v(static_cast<Eigen::Index>(i)) = number((*a)[i], fmt::format("{}[{}]", key, i + 1));
  return v;
}

Matrix matrix(const toml::node& node, const std::string& key) {
  const toml::array* rows = node.as_array();
  if (rows == nullptr || rows->empty())
    throw ParseError(fmt::format("{} must be a non-empty array of rows", key));
  Matrix m;
  for (size_t i = 0; i < rows->size(); ++i) {
    const Vector r = vector((*rows)[i], fmt::format("{}[{}]", key, i + 1));
    if (i == 0) m.resize(static_cast<Eigen::Index>(rows->size()), r.size());
    if (r.size() != m.cols()) {
      throw ParseError(
          fmt::format("{}[{}] has {} entries, {}[1] has {}", key, i + 1, r.size(), key, m.cols()));
    }
    m.row(static_cast<Eigen::Index>(i)) = r.transpose();
  }
  return m;
}

CVector complex_vector(const toml::node& node, const std::string& key) {
  const toml::array* a = node.as_array();
  if (a == nullptr || a->empty())
    throw ParseError(fmt::format("{} must be a non-empty array of numbers or [re, im] pairs", key));
  CVector v(static_cast<Eigen::Index>(a->size()));
  for (size_t i = 0; i < a->size(); ++i) {
    const std::string w = fmt::format("{}[{}]", key, i + 1);
    if (const toml::array* pair = (*a)[i].as_array()) {
      if (pair->size() != 2) throw ParseError(w + " must be a number or a pair [re, im]");
      v(static_cast<Eigen::Index>(i)) = Complex(number((*pair)[0], w + "[1]"), number((*pair)[1], w + "[2]"));
    } else {
      v(static_cast<Eigen::Index>(i)) = number((*a)[i], w);
    }
  }
  return v;
}

const toml::table& table(const toml::table& parent, const std::string& key, const std::string& what) {
  const toml::node* n = parent.get(key);
  if (n == nullptr || !n->is_table()) throw ParseError(fmt::format("{} must be a table ({})", key, what));
  return *n->as_table();
}

const toml::node& required(const toml::table& t, const std::string& key, const std::string& what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) throw ParseError(fmt::format("missing the required key {} ({})", key, what));
  return *n;
}

}  // namespace motobalance::plant::toml_read
