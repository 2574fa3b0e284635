// Printed values and their comparison with computed ones.
#include "motobalance/study/printed.hpp"

#include <fmt/format.h>

#include <cmath>
#include <regex>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "toml_util.hpp"

namespace motobalance::study {

PrintedValue parse_printed(const std::string& text) {
  static const std::regex re(R"(^\s*([-+]?)(\d+)(?:\.(\d+))?(?:[eE]([-+]?\d+))?\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, re)) {
    throw ParseError(fmt::format("printed value '{}' is not a number", text));
  }
  int decimals = m[3].matched ? static_cast<int>(m[3].length()) : 0;
  const int exponent = m[4].matched ? std::stoi(m[4].str()) : 0;
  if (!m[3].matched) {
    // Trailing zeros of an integer are placeholders: the thesis writes MATLAB's five significant
    // digits 1.6899e+05 as 168990 (Table 4.12), and -131328 as -130000 (Table 3.2).
    const std::string digits = m[2].str();
    const auto last = digits.find_last_not_of('0');
    if (last != std::string::npos) decimals = -static_cast<int>(digits.size() - 1 - last);
  }
  return PrintedValue{text, std::stod(text), 0.5 * std::pow(10.0, exponent - decimals), decimals - exponent};
}

Comparison compare(const std::string& quantity, const PrintedValue& printed, double computed) {
  const double dev = computed - printed.value;
  const bool ok = std::abs(dev) <= printed.half_unit * (1 + 1e-9) + 1e-12 * std::abs(printed.value);
  // Truncation toward zero at the printed number of decimals.
  const double unit = std::pow(10.0, -printed.decimals);
  const double cut = std::trunc(computed / unit * (1 + 1e-12)) * unit;
  // Cut digits are printed digits: an integer's placeholder zeros (decimals < 0) are only rounded.
  const bool truncated = !ok && printed.decimals >= 0 &&
                         std::abs(cut - printed.value) <= 1e-9 * unit + 1e-12 * std::abs(printed.value);
  return Comparison{quantity, printed, computed, dev, ok, truncated};
}

std::vector<Comparison> compare(const std::string& name, const PrintedMatrix& printed,
                                const Matrix& computed) {
  const auto rows = static_cast<Eigen::Index>(printed.size());
  const auto cols = rows == 0 ? 0 : static_cast<Eigen::Index>(printed.front().size());
  const bool vector = cols == 1;
  if (computed.rows() != rows || computed.cols() != cols) {
    throw DimensionError(fmt::format("{}: printed {}x{} but computed {}x{}", name, rows, cols,
                                     computed.rows(), computed.cols()));
  }
  std::vector<Comparison> out;
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      const std::string q =
          vector ? fmt::format("{}({})", name, i + 1) : fmt::format("{}({},{})", name, i + 1, j + 1);
      out.push_back(compare(q, printed[static_cast<size_t>(i)][static_cast<size_t>(j)], computed(i, j)));
    }
  }
  return out;
}

std::vector<Comparison> compare_roots(const std::string& name, const PrintedMatrix& printed,
                                      const CVector& computed) {
  CVector targets(static_cast<Eigen::Index>(printed.size()));
  for (size_t r = 0; r < printed.size(); ++r)
    targets(static_cast<Eigen::Index>(r)) =
        Complex(printed[r][0].value, printed[r].size() == 2 ? printed[r][1].value : 0.0);
  const std::vector<Eigen::Index> match = analysis::nearest_match(targets, computed);
  std::vector<Comparison> out;
  size_t k = 0;
  for (const auto& row : printed) {
    ++k;
    const bool complex_printed = row.size() == 2;
    const Eigen::Index best = match[k - 1];
    if (best < 0) {
      throw DimensionError(
          fmt::format("{}: more printed values than computed ones ({})", name, computed.size()));
    }
    if (complex_printed) {
      out.push_back(compare(fmt::format("{} {} (re)", name, k), row[0], computed(best).real()));
      out.push_back(compare(fmt::format("{} {} (im)", name, k), row[1], computed(best).imag()));
    } else {
      Comparison c = compare(fmt::format("{} {}", name, k), row[0], computed(best).real());
      const bool real_root = std::abs(computed(best).imag()) <= row[0].half_unit;
      c.within_rounding = c.within_rounding && real_root;
      c.truncated = c.truncated && real_root;
      out.push_back(c);
    }
  }
  return out;
}

PrintedValues PrintedValues::parse(const std::string& toml_text, const std::string& origin) {
  toml::table root;
  try {
    root = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    throw ParseError(
        fmt::format("{}: TOML syntax error at line {}: {}", origin, e.source().begin.line, e.description()));
  }
  PrintedValues out;
  const toml::table* printed = root["printed"].as_table();
  if (printed == nullptr) return out;
  for (const auto& [id, node] : *printed) {
    const toml::table* t = node.as_table();
    if (t == nullptr) throw ParseError(fmt::format("{}: [printed]: {} must be a table", origin, id.str()));
    for (const auto& entry : *t) {
      // Not a structured binding: the lambda below captures the key and the node, which clang 14
      // (clang-tidy's front end) does not accept for bindings.
      const toml::key& key = entry.first;
      const toml::node& v = entry.second;
      out.values_[fmt::format("{}.{}", id.str(), key.str())] =
          detail::in_file(fmt::format("{}: [printed.{}]", origin, id.str()),
                          [&] { return detail::printed(v, std::string(key.str())); });
    }
  }
  return out;
}

const PrintedMatrix& PrintedValues::at(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw InvalidArgument(fmt::format("the study has no printed value {}", key));
  return it->second;
}

}  // namespace motobalance::study
