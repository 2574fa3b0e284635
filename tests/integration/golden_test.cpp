// The reproduction's outputs against the golden files of tests/golden/ (scripts/update-golden.sh):
// reproduction.json (the contract other programs read) and report.md, for every robot in robots/.
// A change of any number beyond rounding, of a key, a string or a sentence fails here; when the
// change is intended, regenerate the files and review their diff.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kRobots[] = {"arduino-kit-rev2", "thesis-printed", "appendix-geometry", "heavy-wheel",
                               "kit-rev2-datasheet-motor"};

// What the comparison allows is what each quantity's conditioning allows, so that the golden files
// hold under any BLAS/LAPACK (the suite runs under two, tests/CMakeLists.txt), not what one
// implementation's rounding happened to give:
// - a number in general: 1e-9 relative; both below 1e-12 in magnitude are rounding noise;
// - a spectrum (poles, zeros): an eigenvalue moves by about its condition number times eps times
//   the size of the matrix, so the tolerance is 1e-9 of the spectrum's largest magnitude, not of
//   the eigenvalue's own; eigenvalues that moved more (a multiple or nearly multiple eigenvalue,
//   which rounding splits by eps^(1/k)) are compared by the clusters they form, within 1e-3 of that
//   magnitude: as many on either side, and the cluster's mean to the tolerance;
// - an error estimate (design_error: a residual, or the largest relative error of placed poles,
//   which for a pole placed within rounding of 0 is itself rounding): at or below 1e-6 on both
//   sides, or within a factor of 100 (the same order of magnitude, give or take);
// - a relative deviation from a printed value: to 1e-9 absolutely (the computed value's relative
//   error; the difference would amplify it);
// - a spectral radius: as the spectrum beside it, to the cluster width;
// - a reduction's Hankel singular values and its error bound: to 1e-9 of the largest Hankel value;
// - the extremes of a response that grew by e^x (an unstable loop): x times 1e-9 relative;
// - a searched sampling period (Ts_max and its bracket): within the search's own tolerance (1e-4
//   relative, sim::TsMaxOptions::rel_tol);
// - a gain or phase crossover at a numerically zero frequency (below 1e-6 of the loop's largest
//   crossover frequency) or a numerically infinite or zero gain margin (beyond 1e8 either way) is
//   no result: it is dropped before the lists are compared, and the critical margin chosen among
//   them is then not compared either.
constexpr double kRelative = 1e-9;
constexpr double kNoise = 1e-12;
constexpr double kGainRelative = 1e-11;
constexpr double kClusterWidth = 1e-3;
constexpr double kSmallError = 1e-6;
constexpr double kErrorFactor = 100.0;
constexpr double kSearchTolerance = 1e-4;
constexpr double kZeroFrequency = 1e-6;
constexpr double kInfiniteGain = 1e8;

bool same_number(double a, double b, double rel = kRelative) {
  if (a == b) return true;
  if (std::abs(a) < kNoise && std::abs(b) < kNoise) return true;
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

std::string last_key(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

bool is_spectrum_key(const std::string& key) {
  return key.size() >= 5 &&
         (key.compare(key.size() - 5, 5, "poles") == 0 || key.compare(key.size() - 5, 5, "zeros") == 0);
}

bool is_complex_array(const json& j) {
  if (!j.is_array()) return false;
  for (const json& e : j)
    if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number()) return false;
  return true;
}

std::vector<std::complex<double>> complex_values(const json& j) {
  std::vector<std::complex<double>> v;
  for (const json& e : j) v.emplace_back(e[0].get<double>(), e[1].get<double>());
  return v;
}

// A spectrum's eigenvalues one by one where they agree to the tolerance; those that moved (a
// multiple or nearly multiple eigenvalue that rounding splits, by eps^(1/k) for k of them, into
// reals or a complex pair) by the clusters they form with the moved eigenvalues of the other side:
// each cluster holds as many of either, and its mean, well conditioned, agrees to the tolerance.
void compare_spectrum(const json& golden, const json& now, const std::string& path, double gain_norm,
                      std::vector<std::string>& out) {
  const auto g = complex_values(golden), n = complex_values(now);
  if (g.size() != n.size()) {
    out.push_back(path + ": " + std::to_string(g.size()) + " eigenvalues, now " + std::to_string(n.size()));
    return;
  }
  double scale = 0.0;
  for (const auto& z : g) scale = std::max(scale, std::abs(z));
  for (const auto& z : n) scale = std::max(scale, std::abs(z));
  const double tol = std::max(kRelative * scale + kGainRelative * gain_norm, kNoise),
               width = kClusterWidth * scale;
  std::vector<bool> used(n.size(), false);
  // Moved eigenvalues: +1 for the golden side, -1 for now.
  std::vector<std::pair<std::complex<double>, int>> moved;
  for (const auto& z : g) {
    size_t best = n.size();
    for (size_t j = 0; j < n.size(); ++j)
      if (!used[j] && (best == n.size() || std::abs(n[j] - z) < std::abs(n[best] - z))) best = j;
    if (best < n.size() && std::abs(n[best] - z) <= tol)
      used[best] = true;
    else
      moved.emplace_back(z, +1);
  }
  for (size_t j = 0; j < n.size(); ++j)
    if (!used[j]) moved.emplace_back(n[j], -1);
  while (!moved.empty()) {
    // One cluster by single linkage.
    std::vector<std::pair<std::complex<double>, int>> c{moved.back()};
    moved.pop_back();
    for (size_t i = 0; i < c.size(); ++i) {
      for (size_t j = moved.size(); j-- > 0;) {
        if (std::abs(moved[j].first - c[i].first) <= width) {
          c.push_back(moved[j]);
          moved.erase(moved.begin() + static_cast<std::ptrdiff_t>(j));
        }
      }
    }
    std::complex<double> sum_g = 0.0, sum_n = 0.0;
    int count_g = 0, count_n = 0;
    for (const auto& [z, side] : c) {
      if (side > 0) {
        sum_g += z;
        ++count_g;
      } else {
        sum_n += z;
        ++count_n;
      }
    }
    const std::complex<double> mg = count_g ? sum_g / double(count_g) : 0.0,
                               mn = count_n ? sum_n / double(count_n) : 0.0;
    if (count_g != count_n || std::abs(mg - mn) > tol) {
      out.push_back(
          fmt::format("{}: {} eigenvalue(s) near {:.17g}{:+.17g}i, now {} with mean {:.17g}{:+.17g}i "
                      "(tolerance {:.3g}); now {}",
                      path, count_g, mg.real(), mg.imag(), count_n, mn.real(), mn.imag(), tol, now.dump()));
      return;
    }
  }
}

// The crossovers that are results: not at a numerically zero frequency, not a numerically infinite
// or zero gain margin.
json crossovers(const json& list, double top_frequency) {
  json out = json::array();
  for (const json& e : list) {
    const double w = e.value("frequency", 0.0);
    if (w <= kZeroFrequency * top_frequency) continue;
    if (e.contains("gain")) {
      const double gain = e["gain"].get<double>();
      if (!(gain < kInfiniteGain && gain > 1.0 / kInfiniteGain)) continue;
    }
    out.push_back(e);
  }
  return out;
}

double top_crossover_frequency(const json& margins) {
  double top = 0.0;
  for (const char* k : {"gain_margins", "phase_margins"})
    if (margins.contains(k))
      for (const json& e : margins[k]) top = std::max(top, e.value("frequency", 0.0));
  return top;
}

void compare_json(const json& golden, const json& now, const std::string& path, double gain_norm,
                  std::vector<std::string>& out);

void compare_margins(const json& golden, const json& now, const std::string& path,
                     std::vector<std::string>& out) {
  const double top = std::max(top_crossover_frequency(golden), top_crossover_frequency(now));
  json g = golden, n = now;
  bool dropped = false;
  for (const char* k : {"gain_margins", "phase_margins"}) {
    for (json* m : {&g, &n}) {
      if (!m->contains(k)) continue;
      const size_t before = (*m)[k].size();
      (*m)[k] = crossovers((*m)[k], top);
      dropped = dropped || (*m)[k].size() != before;
    }
  }
  for (const auto& [k, v] : g.items()) {
    // The critical margin is chosen among the crossovers: compared when none was dropped.
    if (dropped && (k == "crossover" || k == "phase_margin_deg")) continue;
    if (!n.contains(k))
      out.push_back(path + "." + k + ": missing now");
    else
      compare_json(v, n[k], path + "." + k, 0.0, out);
  }
}

// The Frobenius norm of a matrix given as an array of rows (0 for anything else).
double matrix_norm(const json& m) {
  double sum = 0.0;
  if (m.is_array())
    for (const json& row : m)
      if (row.is_array())
        for (const json& v : row)
          if (v.is_number()) sum += v.get<double>() * v.get<double>();
  return std::sqrt(sum);
}

// A reduction's Hankel singular values and its error bound (twice the sum of the discarded ones):
// each value carries an absolute error of rounding times the largest Hankel value (the balancing
// transformation's scale), so a small one is compared to 1e-9 of the largest, not of its own.
void compare_hankel(const json& golden, const json& now, const std::string& path, double scale,
                    std::vector<std::string>& out) {
  if (golden.is_array() && now.is_array() && golden.size() == now.size()) {
    for (size_t i = 0; i < golden.size(); ++i)
      compare_hankel(golden[i], now[i], path + "[" + std::to_string(i) + "]", scale, out);
  } else if (golden.is_number() && now.is_number()) {
    const double a = golden.get<double>(), b = now.get<double>();
    if (!(std::abs(a - b) <= kRelative * scale))
      out.push_back(path + ": " + golden.dump() + " is now " + now.dump() +
                    " (to 1e-9 of the largest Hankel value)");
  } else if (golden != now) {
    out.push_back(path + ": " + golden.dump() + " is now " + now.dump());
  }
}

// `gain_norm`: the largest norm of the gains K and L of the design the value belongs to (they
// enter its closed-loop matrix, whose norm scales the rounding of its eigenvalues).
void compare_json(const json& golden, const json& now, const std::string& path, double gain_norm,
                  std::vector<std::string>& out) {
  if (out.size() > 40) return;
  const std::string key = last_key(path);
  if (golden.is_number() && now.is_number()) {
    const double a = golden.get<double>(), b = now.get<double>();
    bool same = same_number(a, b);
    if (key == "design_error")
      same = same || (std::abs(a) <= kSmallError && std::abs(b) <= kSmallError) ||
             (a > 0.0 && b > 0.0 && std::max(a, b) <= kErrorFactor * std::min(a, b));
    // A response that grew by a factor e^x (an unstable loop's) carries x times the relative
    // error of its exponent.
    if (path.find(".responses.") != std::string::npos && (key == "max" || key == "min"))
      same =
          same || same_number(a, b, kRelative * std::max(1.0, std::log(std::max(std::abs(a), std::abs(b)))));
    // A relative deviation from a printed value: its absolute error is the computed value's
    // relative error, so it is compared absolutely (a difference amplifies relative errors).
    if (key == "deviation") same = same || std::abs(a - b) <= kRelative * std::max(1.0, std::abs(a));
    // The largest magnitude of a spectrum compared in full beside it (`poles`), whose clusters
    // rounding may split: to the cluster width.
    if (key == "spectral_radius")
      same = same || std::abs(a - b) <= kClusterWidth * std::max(std::abs(a), std::abs(b));
    if (key == "Ts_max" || key == "ts_lo" || key == "ts_hi")
      same = same || same_number(a, b, kSearchTolerance);
    if (!same) out.push_back(path + ": " + golden.dump() + " is now " + now.dump());
    return;
  }
  if (golden.type() != now.type()) {
    out.push_back(path + ": " + std::string(golden.type_name()) + " is now " + now.type_name());
    return;
  }
  if (is_spectrum_key(key) && is_complex_array(golden) && is_complex_array(now)) {
    compare_spectrum(golden, now, path, gain_norm, out);
    return;
  }
  if (golden.is_object()) {
    for (const char* gain : {"K", "L"})
      if (golden.contains(gain)) gain_norm = std::max(gain_norm, matrix_norm(golden[gain]));
    if (key == "margins") {
      compare_margins(golden, now, path, out);
    } else {
      for (const auto& [k, v] : golden.items()) {
        if (!now.contains(k))
          out.push_back(path + "." + k + ": missing now");
        else if ((k == "hankel_sv" || k == "reduction_bound") && golden.contains("hankel_sv"))
          compare_hankel(v, now[k], path + "." + k, matrix_norm(golden["hankel_sv"]), out);
        else
          compare_json(v, now[k], path + "." + k, gain_norm, out);
      }
    }
    for (const auto& [k, v] : now.items())
      if (!golden.contains(k)) out.push_back(path + "." + k + ": new key");
  } else if (golden.is_array()) {
    if (golden.size() != now.size()) {
      out.push_back(path + ": " + std::to_string(golden.size()) + " entries, now " +
                    std::to_string(now.size()));
      return;
    }
    for (size_t i = 0; i < golden.size(); ++i)
      compare_json(golden[i], now[i], path + "[" + std::to_string(i) + "]", gain_norm, out);
  } else if (golden != now) {
    out.push_back(path + ": " + golden.dump() + " is now " + now.dump());
  }
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The report's text with every number replaced by '#', and the numbers in order.
struct Text {
  std::string shape;
  std::vector<std::string> numbers;
  std::vector<size_t> lines;  // the line of each number
};
Text split_numbers(const std::string& s) {
  static const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  Text t;
  std::string::const_iterator from = s.begin();
  size_t line = 0;
  for (std::sregex_iterator it(s.begin(), s.end(), number), end; it != end; ++it) {
    line += static_cast<size_t>(std::count(from, (*it)[0].first, '\n'));
    t.lines.push_back(line);
    t.shape.append(from, (*it)[0].first);
    t.shape += '#';
    t.numbers.push_back(it->str());
    from = (*it)[0].second;
  }
  t.shape.append(from, s.end());
  return t;
}

// Printed numbers agree to their printed precision: the same text, or within 1e-3 relative (a
// last digit rounded the other way), or both below 1e-12 (noise) or below 1e-9 of the largest
// number printed on the same line (noise of that line's quantities, as for a spectrum in the JSON).
bool same_printed(const std::string& a, const std::string& b, double line_scale) {
  if (a == b) return true;
  const double x = std::stod(a), y = std::stod(b);
  const double noise = std::max(1e-12, kRelative * line_scale);
  if (std::abs(x) < noise && std::abs(y) < noise) return true;
  return std::abs(x - y) <= 1e-3 * std::max(std::abs(x), std::abs(y));
}

class Golden : public ::testing::TestWithParam<const char*> {};

TEST_P(Golden, ReproductionMatchesTheGoldenFiles) {
  const std::string robot = GetParam();
  const fs::path golden = fs::path(MOTOBALANCE_SOURCE_DIR) / "tests" / "golden" / robot;
  ASSERT_TRUE(fs::exists(golden / "reproduction.json"))
      << "missing " << golden << ": run scripts/update-golden.sh";
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_golden", robot);
  // From the source folder, so that the robot file is named as in the golden files.
  const std::string cmd = "cd '" + std::string(MOTOBALANCE_SOURCE_DIR) + "' && " + MOTOBALANCE_CLI +
                          " reproduce --no-figures --robot robots/" + robot + ".toml --out '" +
                          (d / "rep").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  std::vector<std::string> diffs;
  compare_json(json::parse(read(golden / "reproduction.json")),
               json::parse(read(d / "rep" / "reproduction.json")), "", 0.0, diffs);
  for (const auto& x : diffs) ADD_FAILURE() << robot << " reproduction.json" << x;

  const Text g = split_numbers(read(golden / "report.md")), n = split_numbers(read(d / "rep" / "report.md"));
  if (g.shape != n.shape) {
    size_t i = 0;
    while (i < g.shape.size() && i < n.shape.size() && g.shape[i] == n.shape[i]) ++i;
    const size_t from = i > 80 ? i - 80 : 0;
    ADD_FAILURE() << robot << " report.md differs in its text near\n  golden: " << g.shape.substr(from, 200)
                  << "\n  now:    " << n.shape.substr(from, 200);
  } else {
    // The same shape puts the same numbers on the same lines.
    std::vector<double> line_scale(g.lines.empty() ? 0 : g.lines.back() + 1, 0.0);
    for (size_t i = 0; i < g.numbers.size(); ++i)
      line_scale[g.lines[i]] = std::max(
          {line_scale[g.lines[i]], std::abs(std::stod(g.numbers[i])), std::abs(std::stod(n.numbers[i]))});
    int bad = 0;
    for (size_t i = 0; i < g.numbers.size() && bad < 10; ++i) {
      if (!same_printed(g.numbers[i], n.numbers[i], line_scale[g.lines[i]])) {
        ++bad;
        ADD_FAILURE() << robot << " report.md number " << i + 1 << ": " << g.numbers[i] << " is now "
                      << n.numbers[i];
      }
    }
  }
  fs::remove_all(d);
}

INSTANTIATE_TEST_SUITE_P(Robots, Golden, ::testing::ValuesIn(kRobots),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           std::string s = i.param;
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

}  // namespace

namespace {

// The comparison itself: what it lets through and what it catches.
std::vector<std::string> diffs_of(const std::string& golden, const std::string& now) {
  std::vector<std::string> out;
  compare_json(json::parse(golden), json::parse(now), "", 0.0, out);
  return out;
}

TEST(GoldenComparison, ASplitDoublePoleIsItsClusterMean) {
  // 0.5488 twice: split into two reals on one side, a complex pair on the other.
  EXPECT_TRUE(diffs_of(R"({"poles": [[0.9, 0], [0.5488144, 0], [0.5488088, 0]]})",
                       R"({"poles": [[0.9, 0], [0.5488116, 3e-6], [0.5488116, -3e-6]]})")
                  .empty());
  // The same cluster with its mean moved by 1e-7 (beyond 1e-9 of the spectrum's size) is caught.
  EXPECT_FALSE(diffs_of(R"({"poles": [[0.9, 0], [0.5488144, 0], [0.5488088, 0]]})",
                        R"({"poles": [[0.9, 0], [0.5488117, 3e-6], [0.5488117, -3e-6]]})")
                   .empty());
}

TEST(GoldenComparison, ASimpleEigenvalueToItsSpectrumsScale) {
  EXPECT_TRUE(
      diffs_of(R"({"poles": [[-300, 0], [-1e-3, 0]]})", R"({"poles": [[-300, 0], [-1.0000001e-3, 0]]})")
          .empty());
  EXPECT_FALSE(
      diffs_of(R"({"poles": [[-300, 0], [-1e-3, 0]]})", R"({"poles": [[-300, 0], [-2e-3, 0]]})").empty());
  EXPECT_FALSE(diffs_of(R"({"poles": [[-300, 0], [-1e-3, 0]]})", R"({"poles": [[-300, 0]]})").empty());
}

TEST(GoldenComparison, ACrossoverAtZeroFrequencyOrInfiniteGainIsNoResult) {
  const std::string golden =
      R"({"margins": {"gain_margins": [{"frequency": 0.0, "gain": 5.4e12}, {"frequency": 55.4, "gain": 0.665}],
                      "phase_margins": [{"frequency": 1.3e-14, "phase_deg": -7.7}], "crossover": 69.0}})";
  EXPECT_TRUE(diffs_of(golden, R"({"margins": {"gain_margins": [{"frequency": 55.4, "gain": 0.665}],
                                   "phase_margins": [], "crossover": 70.0}})")
                  .empty());
  EXPECT_FALSE(diffs_of(golden, R"({"margins": {"gain_margins": [{"frequency": 55.4, "gain": 0.7}],
                                    "phase_margins": [], "crossover": 69.0}})")
                   .empty());
}

TEST(GoldenComparison, HankelValuesToTheirLargest) {
  // The values of the kit's hinf.spread40 under two LAPACKs: the smallest moved by 4e-8 of itself,
  // 2e-12 of the largest.
  const std::string golden = R"({"hankel_sv": [[503.2], [398.1], [0.029233210936259656]],
                                 "reduction_bound": 0.05846642187251931})";
  EXPECT_TRUE(diffs_of(golden, R"({"hankel_sv": [[503.2], [398.1], [0.029233209913417733]],
                                   "reduction_bound": 0.05846641982683547})")
                  .empty());
  // Moved by 1e-6 of the largest: caught, in the value and in the bound.
  EXPECT_FALSE(diffs_of(golden, R"({"hankel_sv": [[503.2], [398.1], [0.0297]],
                                    "reduction_bound": 0.05846642187251931})")
                   .empty());
  EXPECT_FALSE(diffs_of(golden, R"({"hankel_sv": [[503.2], [398.1], [0.029233210936259656]],
                                    "reduction_bound": 0.0590})")
                   .empty());
}

TEST(GoldenComparison, ErrorEstimatesBySizeSearchesByTheirTolerance) {
  EXPECT_TRUE(diffs_of(R"({"design_error": 1.67e-12})", R"({"design_error": 1.71e-12})").empty());
  EXPECT_FALSE(diffs_of(R"({"design_error": 1.67e-12})", R"({"design_error": 1e-3})").empty());
  EXPECT_TRUE(diffs_of(R"({"Ts_max": 0.005454})", R"({"Ts_max": 0.0054545})").empty());
  EXPECT_FALSE(diffs_of(R"({"Ts_max": 0.005454})", R"({"Ts_max": 0.00546})").empty());
  EXPECT_FALSE(diffs_of(R"({"K": 1.0})", R"({"K": 1.00000001})").empty());
}

}  // namespace
