// The renderings of `motobalance telemetry` (include/motobalance/report/telemetry.hpp).
#include "motobalance/report/telemetry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace motobalance::report {

namespace {

// The first `n` line numbers, then "... (k more)".
std::string line_list(const std::vector<std::size_t>& lines, std::size_t n = 10) {
  std::string out;
  for (std::size_t i = 0; i < std::min(n, lines.size()); ++i)
    out += fmt::format("{}{}", i ? ", " : "", lines[i]);
  if (lines.size() > n) out += fmt::format(" ... ({} more)", lines.size() - n);
  return out;
}

// The plan keys of the capture's experiment, as its scales line gives them (none for "none").
std::vector<std::pair<std::string, std::int64_t>> plan_keys(const plant::TelemetryScales& s) {
  const plant::TelemetryPlan& p = s.plan;
  if (s.experiment == "wheel") {
    return {{"step_mv", p.step_mv},         {"step_ms", p.step_ms}, {"prbs_mv", p.prbs_mv},
            {"prbs_bit_ms", p.prbs_bit_ms}, {"prbs_ms", p.prbs_ms}, {"coast_ms", p.coast_ms}};
  }
  if (s.experiment == "release") return {{"catch_mdeg", p.catch_mdeg}, {"max_ms", p.max_ms}};
  if (s.experiment == "balance") {
    return {{"excitation_mv", p.excitation_mv}, {"bit_ms", p.bit_ms}, {"length_ms", p.length_ms}};
  }
  return {};
}

}  // namespace

std::string telemetry_csv(const plant::TelemetryCapture& c) {
  std::string out = "t,theta,theta_dot,phi,u,battery_v,state,reason,line\n";
  for (const plant::TelemetrySample& s : c.samples) {
    out += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{},{}\n", s.t, s.theta,
                       s.theta_dot, s.phi, s.u, s.battery_v, s.state, s.reason, s.line);
  }
  return out;
}

std::string telemetry_text(const plant::TelemetryCapture& c) {
  const plant::TelemetrySample& first = c.samples.front();
  const plant::TelemetrySample& last = c.samples.back();
  std::string out = fmt::format("telemetry capture {}\n", c.name);
  out += fmt::format(
      "  samples: {} (lines {} to {}), t = {:.6f} s to {:.6f} s, duration {:.6f} s, period {} us\n",
      c.samples.size(), first.line, last.line, first.t, last.t, c.duration, c.scales.ts_us);
  out +=
      fmt::format("  missing ticks: {} in {} gap(s): dropped by the board {}, garbled {}, unexplained {}\n",
                  c.missing_lines, c.gaps.size(), c.dropped_lines, c.garbled_between, c.unexplained_missing);
  out += fmt::format("  garbled lines skipped: {}{}\n", c.garbled.size(),
                     c.garbled.empty() ? "" : " (line " + line_list(c.garbled) + ")");
  if (c.before_header != 0) out += fmt::format("  lines before the header skipped: {}\n", c.before_header);
  for (std::size_t i = 0; i < std::min<std::size_t>(10, c.gaps.size()); ++i) {
    const plant::TelemetryGap& g = c.gaps[i];
    out += fmt::format("  gap before line {} (t = {:.6f} s): {} missing, {} dropped\n", g.line, g.t,
                       g.missing, g.dropped);
  }
  if (c.gaps.size() > 10) out += fmt::format("  ... {} more gaps\n", c.gaps.size() - 10);
  const auto sign = [](int v) { return v < 0 ? "-" : ""; };
  out += fmt::format(
      "  scales: theta = {}Euler word {} / {} deg, theta_dot = {}gyro word {} / {} deg/s, phi = {}count * 2 "
      "pi / "
      "{:g}, u = {}duty * {:g} V / 100, battery = raw / {} V\n",
      sign(c.scales.tilt_sign), c.scales.tilt_euler, c.scales.lsb_per_deg, sign(c.scales.rate_sign),
      c.scales.rate_gyro, c.scales.lsb_per_deg, sign(c.scales.encoder_sign), c.scales.encoder_cpr,
      sign(c.scales.motor_sign), c.scales.rail_v, c.scales.battery_lsb_per_v);
  if (c.scales.experiment != "none") {
    std::string keys;
    for (const auto& [key, value] : plan_keys(c.scales)) keys += fmt::format(" {}={}", key, value);
    out += fmt::format("  experiment: {} ({})\n", c.scales.experiment, keys.substr(1));
  }
  return out;
}

nlohmann::json telemetry_json(const plant::TelemetryCapture& c) {
  const plant::TelemetryScales& s = c.scales;
  nlohmann::json plan = nlohmann::json::object();
  for (const auto& [key, value] : plan_keys(s)) plan[key] = value;
  nlohmann::json gaps = nlohmann::json::array();
  for (const plant::TelemetryGap& g : c.gaps) {
    gaps.push_back({{"line", g.line}, {"t", g.t}, {"missing", g.missing}, {"dropped", g.dropped}});
  }
  return {
      {"schema", "motobalance.telemetry/1"},
      {"capture", c.name},
      {"scales",
       {{"ts", static_cast<double>(s.ts_us) * 1e-6},
        {"lsb_per_deg", s.lsb_per_deg},
        {"tilt_euler", s.tilt_euler},
        {"tilt_sign", s.tilt_sign},
        {"rate_gyro", s.rate_gyro},
        {"rate_sign", s.rate_sign},
        {"encoder_cpr", s.encoder_cpr},
        {"encoder_sign", s.encoder_sign},
        {"motor_sign", s.motor_sign},
        {"rail_v", s.rail_v},
        {"battery_lsb_per_v", s.battery_lsb_per_v},
        {"experiment", s.experiment},
        {"plan", plan}}},
      {"samples", c.samples.size()},
      {"first_line", c.samples.front().line},
      {"last_line", c.samples.back().line},
      {"first_t", c.samples.front().t},
      {"last_t", c.samples.back().t},
      {"duration", c.duration},
      {"missing_ticks", c.missing_lines},
      {"dropped_lines", c.dropped_lines},
      {"garbled_lines", c.garbled.size()},
      {"garbled_between", c.garbled_between},
      {"unexplained_missing", c.unexplained_missing},
      {"lines_before_header", c.before_header},
      {"garbled", c.garbled},
      {"gaps", gaps},
  };
}

}  // namespace motobalance::report
