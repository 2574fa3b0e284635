// Reading an identification telemetry capture (include/motobalance/plant/telemetry.hpp).
#include "motobalance/plant/telemetry.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include "input_file.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::plant {

namespace {

constexpr std::string_view kScalesTag = "# motobalance-telemetry raw 1";
constexpr std::string_view kColumns = "t_us,tilt_lsb,rate_lsb,count,duty,battery_raw,state,reason,drops";

// The whole of s as an integer, or nothing (a sign, then digits only).
std::optional<std::int64_t> to_int(std::string_view s) {
  if (s.empty() || s.size() > 20) return std::nullopt;
  std::int64_t v = 0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  const auto [p, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || p != last) return std::nullopt;
  return v;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = s.find(sep, start);
    out.push_back(s.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) return out;
    start = end + 1;
  }
}

// One key of the scales line, an integer within [lo, hi].
std::int64_t scale(const std::map<std::string, std::int64_t, std::less<>>& keys, std::string_view key,
                   std::int64_t lo, std::int64_t hi, const std::string& where) {
  const auto it = keys.find(key);
  if (it == keys.end()) throw ParseError(fmt::format("{}: the scales line has no {}", where, key));
  if (it->second < lo || it->second > hi) {
    throw ParseError(
        fmt::format("{}: {}={} is out of range: it must be in [{}, {}]", where, key, it->second, lo, hi));
  }
  return it->second;
}

std::int64_t sign(const std::map<std::string, std::int64_t, std::less<>>& keys, std::string_view key,
                  const std::string& where) {
  const std::int64_t s = scale(keys, key, -1, 1, where);
  if (s == 0) throw ParseError(fmt::format("{}: {}=0: a sign must be 1 or -1", where, key));
  return s;
}

constexpr std::string_view kExperimentKey = "experiment=";

// The experiment's plan keys (each required, an integer in its range); the keys of other
// experiments are unknown keys, ignored as any other.
void parse_plan(const std::map<std::string, std::int64_t, std::less<>>& keys, TelemetryScales& s,
                const std::string& where) {
  constexpr std::int64_t kMaxMv = 100000;   // 100 V
  constexpr std::int64_t kMaxMs = 3600000;  // an hour
  constexpr std::int64_t kMaxMdeg = 90000;  // 90°
  TelemetryPlan& p = s.plan;
  if (s.experiment == "wheel") {
    p.step_mv = scale(keys, "step_mv", 0, kMaxMv, where);
    p.step_ms = scale(keys, "step_ms", 0, kMaxMs, where);
    p.prbs_mv = scale(keys, "prbs_mv", 0, kMaxMv, where);
    p.prbs_bit_ms = scale(keys, "prbs_bit_ms", 1, kMaxMs, where);
    p.prbs_ms = scale(keys, "prbs_ms", 0, kMaxMs, where);
    p.coast_ms = scale(keys, "coast_ms", 0, kMaxMs, where);
  } else if (s.experiment == "release") {
    p.catch_mdeg = scale(keys, "catch_mdeg", 1, kMaxMdeg, where);
    p.max_ms = scale(keys, "max_ms", 0, kMaxMs, where);
  } else if (s.experiment == "balance") {
    p.excitation_mv = scale(keys, "excitation_mv", 0, kMaxMv, where);
    p.bit_ms = scale(keys, "bit_ms", 1, kMaxMs, where);
    p.length_ms = scale(keys, "length_ms", 0, kMaxMs, where);
  }
}

TelemetryScales parse_scales(std::string_view line, const std::string& where) {
  std::map<std::string, std::int64_t, std::less<>> keys;
  std::optional<std::string> experiment;
  for (std::string_view word : split(line.substr(kScalesTag.size()), ' ')) {
    if (word.empty()) continue;
    // The one key whose value is a word.
    if (word.starts_with(kExperimentKey)) {
      const std::string_view kind = word.substr(kExperimentKey.size());
      if (experiment) throw ParseError(fmt::format("{}: the scales line has experiment= twice", where));
      if (kind != "none" && kind != "wheel" && kind != "release" && kind != "balance") {
        throw ParseError(
            fmt::format("{}: experiment={} is not an experiment: it must be wheel, release, balance or none",
                        where, kind));
      }
      experiment = std::string(kind);
      continue;
    }
    const std::size_t eq = word.find('=');
    const std::optional<std::int64_t> v =
        eq == std::string_view::npos ? std::nullopt : to_int(word.substr(eq + 1));
    if (!v) throw ParseError(fmt::format("{}: '{}' in the scales line is not key=integer", where, word));
    keys.emplace(std::string(word.substr(0, eq)), *v);
  }
  TelemetryScales s;
  s.ts_us = scale(keys, "ts_us", 1, 1000000, where);
  s.lsb_per_deg = static_cast<int>(scale(keys, "lsb_per_deg", 1, 1000, where));
  s.tilt_euler = static_cast<int>(scale(keys, "tilt_euler", 0, 2, where));
  s.tilt_sign = static_cast<int>(sign(keys, "tilt_sign", where));
  s.rate_gyro = static_cast<int>(scale(keys, "rate_gyro", 0, 2, where));
  s.rate_sign = static_cast<int>(sign(keys, "rate_sign", where));
  s.encoder_cpr = static_cast<double>(scale(keys, "cpr_milli", 1, 1000000000, where)) / 1000.0;
  s.encoder_sign = static_cast<int>(sign(keys, "encoder_sign", where));
  s.motor_sign = static_cast<int>(sign(keys, "motor_sign", where));
  s.rail_v = static_cast<double>(scale(keys, "rail_mv", 1, 100000, where)) / 1000.0;
  s.battery_lsb_per_v = static_cast<int>(scale(keys, "battery_lsb_per_v", 1, 100000, where));
  s.experiment = experiment.value_or("none");
  parse_plan(keys, s, where);
  return s;
}

// The raw columns of a sample line, or nothing when the line is garbled (a column missing or
// extra, not an integer, outside the range the firmware can write).
std::optional<TelemetrySample> parse_sample(std::string_view line) {
  const std::vector<std::string_view> f = split(line, ',');
  if (f.size() != 9) return std::nullopt;
  struct Range {
    std::int64_t lo, hi;
  };
  static constexpr Range kRanges[9] = {
      {0, 4294967295},            // t_us (uint32)
      {-32768, 32767},            // tilt_lsb (int16)
      {-32768, 32767},            // rate_lsb (int16)
      {-2147483648, 2147483647},  // count (int32)
      {-100, 100},                // duty (whole percent)
      {-1, 1023},                 // battery_raw (10 bits; -1 none)
      {0, 4},                     // state (RunState: 4 an experiment finished)
      {0, 9},                     // reason (TripReason: 9 the frame moved)
      {0, 4294967295},            // drops (uint32)
  };
  std::int64_t v[9];
  for (int i = 0; i < 9; ++i) {
    const std::optional<std::int64_t> x = to_int(f[static_cast<std::size_t>(i)]);
    if (!x || *x < kRanges[i].lo || *x > kRanges[i].hi) return std::nullopt;
    v[i] = *x;
  }
  TelemetrySample s;
  s.t_us = v[0];
  s.tilt_lsb = static_cast<int>(v[1]);
  s.rate_lsb = static_cast<int>(v[2]);
  s.count = static_cast<std::int32_t>(v[3]);
  s.duty = static_cast<int>(v[4]);
  s.battery_raw = static_cast<int>(v[5]);
  s.state = static_cast<int>(v[6]);
  s.reason = static_cast<int>(v[7]);
  s.drops = static_cast<std::uint32_t>(v[8]);
  return s;
}

void to_si(TelemetrySample& s, const TelemetryScales& c) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  s.t = static_cast<double>(s.t_us) / 1e6;  // correctly rounded: 1080000 µs is 1.08 s
  s.theta = c.tilt_sign * s.tilt_lsb * kDeg / c.lsb_per_deg;
  s.theta_dot = c.rate_sign * s.rate_lsb * kDeg / c.lsb_per_deg;
  s.phi = c.encoder_sign * static_cast<double>(s.count) * (2.0 * std::numbers::pi / c.encoder_cpr);
  s.u = c.motor_sign * s.duty * c.rail_v / 100.0;
  s.battery_v = s.battery_raw < 0 ? std::numeric_limits<double>::quiet_NaN()
                                  : static_cast<double>(s.battery_raw) / c.battery_lsb_per_v;
}

// The step from the previous sample to `s` (raw time raw_t, line `number`): time must increase
// (modulo the 2^32 wrap of micros(), counted in `wraps`) and the drop counter must not decrease;
// a step of more than 1.5 periods is a gap.
void check_step(TelemetryCapture& cap, const TelemetrySample& s, std::uint32_t raw_t,
                std::uint32_t last_raw_t, std::int64_t& wraps, const std::string& where, std::size_t number) {
  const TelemetrySample& prev = cap.samples.back();
  // The board's micros() wraps at 2^32: a forward step is the difference modulo 2^32.
  const std::uint32_t step = raw_t - last_raw_t;
  if (step == 0 || step >= 0x80000000u) {
    throw ParseError(fmt::format("{}: t_us {} does not come after {} (line {}): time must increase", where,
                                 raw_t, last_raw_t, prev.line));
  }
  if (raw_t < last_raw_t) ++wraps;
  if (s.drops < prev.drops) {
    throw ParseError(fmt::format("{}: drops {} is below {} (line {}): the counter never decreases", where,
                                 s.drops, prev.drops, prev.line));
  }
  const std::int64_t ts = cap.scales.ts_us;
  // More than 1.5 periods: the lines of the ticks in between are missing.
  if (2 * static_cast<std::int64_t>(step) > 3 * ts) {
    TelemetryGap g;
    g.line = number;
    g.missing = (static_cast<std::int64_t>(step) + ts / 2) / ts - 1;
    g.dropped = static_cast<std::int64_t>(s.drops) - static_cast<std::int64_t>(prev.drops);
    cap.gaps.push_back(g);
  }
}

// The capture's duration and what it lost: lines missing in gaps, dropped by the board, garbled.
void count_losses(TelemetryCapture& cap) {
  const TelemetrySample& first = cap.samples.front();
  const TelemetrySample& last = cap.samples.back();
  cap.duration = static_cast<double>(last.t_us - first.t_us) / 1e6;
  for (const TelemetryGap& g : cap.gaps) cap.missing_lines += g.missing;
  cap.dropped_lines = static_cast<std::int64_t>(last.drops) - static_cast<std::int64_t>(first.drops);
  for (std::size_t l : cap.garbled) {
    if (l > first.line && l < last.line) ++cap.garbled_between;
  }
  cap.unexplained_missing = std::max<std::int64_t>(
      0, cap.missing_lines - cap.dropped_lines - static_cast<std::int64_t>(cap.garbled_between));
}

}  // namespace

TelemetryCapture read_telemetry(std::string_view text, const std::string& name) {
  TelemetryCapture cap;
  cap.name = name;
  enum class Expect { kScales, kColumns, kSamples } expect = Expect::kScales;
  std::size_t number = 0, scales_line = 0;
  std::uint32_t last_raw_t = 0;
  std::int64_t wraps = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const bool whole = end != std::string_view::npos;
    std::string_view line = text.substr(start, whole ? end - start : std::string_view::npos);
    start = whole ? end + 1 : text.size();
    ++number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = fmt::format("{}: line {}", name, number);
    if (line.starts_with(kScalesTag)) {
      TelemetryScales scales = parse_scales(line, where);
      if (expect != Expect::kScales) {
        // An experiment's header after a plain capture's: the experiment's log starts here.
        if (cap.scales.experiment != "none" || scales.experiment == "none") {
          throw ParseError(
              fmt::format("{}: a second header (the first at line {}): the board restarted or left the "
                          "experiment; split the capture there",
                          where, scales_line));
        }
        cap = TelemetryCapture();
        cap.name = name;
        cap.before_header = number - 1;
        wraps = 0;
      }
      cap.scales = std::move(scales);
      scales_line = number;
      expect = Expect::kColumns;
      continue;
    }
    if (expect == Expect::kScales) {
      ++cap.before_header;
      continue;
    }
    if (expect == Expect::kColumns) {
      if (line != kColumns) {
        throw ParseError(fmt::format("{}: expected the column line '{}' after the scales line, found '{}'",
                                     where, kColumns, line.substr(0, 80)));
      }
      expect = Expect::kSamples;
      continue;
    }
    std::optional<TelemetrySample> s = whole ? parse_sample(line) : std::nullopt;
    if (!s) {
      cap.garbled.push_back(number);
      continue;
    }
    s->line = number;
    const auto raw_t = static_cast<std::uint32_t>(s->t_us);
    if (!cap.samples.empty()) check_step(cap, *s, raw_t, last_raw_t, wraps, where, number);
    last_raw_t = raw_t;
    s->t_us = wraps * (std::int64_t{1} << 32) + raw_t;
    to_si(*s, cap.scales);
    if (!cap.gaps.empty() && cap.gaps.back().line == number) cap.gaps.back().t = s->t;
    cap.samples.push_back(*s);
  }
  if (expect == Expect::kScales) {
    throw ParseError(
        fmt::format("{}: no header line '{} ts_us=...': not an identification capture (the "
                    "firmware prints it once at start: capture from before the board starts)",
                    name, kScalesTag));
  }
  if (expect == Expect::kColumns) {
    throw ParseError(fmt::format("{}: line {}: the scales line is not followed by the column line '{}'", name,
                                 scales_line, kColumns));
  }
  if (cap.samples.empty())
    throw ParseError(fmt::format("{}: no sample after the header (line {})", name, scales_line + 1));
  count_losses(cap);
  return cap;
}

TelemetryCapture read_telemetry_file(const std::filesystem::path& path) {
  std::ifstream in = detail::open_input(path, "telemetry capture");
  const std::string text = detail::rest_of(in);
  if (in.bad()) throw ParseError(fmt::format("{}: cannot read the telemetry capture", path.string()));
  return read_telemetry(text, path.string());
}

}  // namespace motobalance::plant
