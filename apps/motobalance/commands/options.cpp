// Strict number parsing for the command line: nothing is guessed, every error names the option.
#include "options.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <vector>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::cli {

namespace {

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_commas(std::string_view option, std::string_view text) {
  if (trim(text).empty()) throw InvalidArgument(fmt::format("{}: empty list", option));
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string_view part =
        trim(text.substr(start, comma == std::string_view::npos ? text.npos : comma - start));
    if (part.empty()) {
      throw InvalidArgument(fmt::format("{}: empty entry {} in '{}'", option, parts.size() + 1, text));
    }
    parts.push_back(part);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return parts;
}

void check_count(std::string_view option, std::string_view text, Eigen::Index got, Eigen::Index count) {
  if (count >= 0 && got != count) {
    throw InvalidArgument(
        fmt::format("{}: needs {} value{}, got {} in '{}'", option, count, count == 1 ? "" : "s", got, text));
  }
}

}  // namespace

double parse_number(std::string_view option, std::string_view text) {
  std::string_view s = trim(text);
  std::string_view digits = s;
  // std::from_chars takes no leading '+'; a second sign after it is still an error.
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  if (digits.empty() || digits.front() == '+' || (s.front() == '+' && digits.front() == '-')) {
    throw InvalidArgument(fmt::format("{}: '{}' is not a number", option, text));
  }
  double v = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec == std::errc::result_out_of_range) {
    throw InvalidArgument(fmt::format("{}: '{}' is out of the range of a double", option, text));
  }
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    throw InvalidArgument(fmt::format("{}: '{}' is not a number", option, text));
  }
  if (!std::isfinite(v)) throw InvalidArgument(fmt::format("{}: '{}' is not a finite number", option, text));
  return v;
}

Vector parse_numbers(std::string_view option, std::string_view text, Eigen::Index count) {
  const auto parts = split_commas(option, text);
  check_count(option, text, static_cast<Eigen::Index>(parts.size()), count);
  Vector v(static_cast<Eigen::Index>(parts.size()));
  for (size_t i = 0; i < parts.size(); ++i) v(static_cast<Eigen::Index>(i)) = parse_number(option, parts[i]);
  return v;
}

Complex parse_complex(std::string_view option, std::string_view text) {
  const std::string_view s = trim(text);
  const auto bad = [&] {
    return InvalidArgument(fmt::format("{}: '{}' is not a complex number", option, text));
  };
  if (s.empty()) throw bad();
  if (s.back() != 'i' && s.back() != 'j') return {parse_number(option, s), 0.0};
  const std::string_view body = s.substr(0, s.size() - 1);
  // The sign that starts the imaginary part: the last '+' or '-' after the first character that
  // is not an exponent's sign.
  size_t split = std::string_view::npos;
  for (size_t k = body.size(); k-- > 1;) {
    if ((body[k] == '+' || body[k] == '-') && body[k - 1] != 'e' && body[k - 1] != 'E') {
      split = k;
      break;
    }
  }
  const std::string_view re = split == std::string_view::npos ? std::string_view{} : body.substr(0, split);
  const std::string_view im = split == std::string_view::npos ? body : body.substr(split);
  double imag = 0;
  if (im.empty() || im == "+") {
    imag = 1.0;
  } else if (im == "-") {
    imag = -1.0;
  } else {
    try {
      imag = parse_number(option, im);
    } catch (const InvalidArgument&) {
      throw bad();
    }
  }
  double real = 0;
  if (!re.empty()) {
    try {
      real = parse_number(option, re);
    } catch (const InvalidArgument&) {
      throw bad();
    }
  }
  return {real, imag};
}

CVector parse_complex_numbers(std::string_view option, std::string_view text, Eigen::Index count,
                              bool conjugate_pairs) {
  const auto parts = split_commas(option, text);
  check_count(option, text, static_cast<Eigen::Index>(parts.size()), count);
  CVector v(static_cast<Eigen::Index>(parts.size()));
  for (size_t i = 0; i < parts.size(); ++i) v(static_cast<Eigen::Index>(i)) = parse_complex(option, parts[i]);
  if (conjugate_pairs) {
    // Pair each non-real entry with a distinct conjugate partner.
    std::vector<bool> used(static_cast<size_t>(v.size()), false);
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (v(i).imag() == 0.0 || used[static_cast<size_t>(i)]) continue;
      bool found = false;
      for (Eigen::Index j = 0; j < v.size() && !found; ++j) {
        if (j == i || used[static_cast<size_t>(j)]) continue;
        if (std::abs(v(j) - std::conj(v(i))) <= 1e-10 * std::abs(v(i))) {
          used[static_cast<size_t>(i)] = used[static_cast<size_t>(j)] = true;
          found = true;
        }
      }
      if (!found) {
        throw InvalidArgument(fmt::format("{}: {}{:+}i has no complex-conjugate partner in the list", option,
                                          v(i).real(), v(i).imag()));
      }
    }
  }
  return v;
}

void require_positive(std::string_view option, double value) { check::positive(option, value); }

void require_positive(std::string_view option, const Vector& values, bool strict) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double x = values(i);
    if (!std::isfinite(x) || (strict ? !(x > 0) : !(x >= 0))) {
      throw InvalidArgument(
          fmt::format("{}: entry {} is {}: it must be {}", option, i + 1, x, strict ? "positive" : ">= 0"));
    }
  }
}

void check_grid(double window, double dt) {
  require_positive("--window", window);
  require_positive("--dt", dt);
  if (dt > window) {
    throw InvalidArgument(fmt::format(
        "--dt is {} s: it must not exceed --window = {} s (the response needs two samples)", dt, window));
  }
  if (window / dt + 1 > kMaxSamples) {
    throw InvalidArgument(fmt::format("--dt: {} s over a --window of {} s gives more than {} samples", dt,
                                      window, kMaxSamples));
  }
}

Matrix diagonal_matrix(const Vector& diagonal) { return diagonal.asDiagonal(); }

}  // namespace motobalance::cli
