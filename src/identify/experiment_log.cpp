// The checks of an experiment's log before the fit (docs/identification.md, "Logs it refuses").
#include "motobalance/identify/experiment_log.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "motobalance/core/error.hpp"

namespace motobalance::identify {

embedded::ExperimentKind parse_experiment(std::string_view word, const std::string& where) {
  for (const auto k : {embedded::ExperimentKind::kWheel, embedded::ExperimentKind::kRelease,
                       embedded::ExperimentKind::kBalance}) {
    if (word == embedded::experiment_name(k)) return k;
  }
  throw InvalidArgument(
      fmt::format("{}: unknown experiment '{}' (one of: wheel, release, balance)", where, word));
}

std::size_t minimum_samples(embedded::ExperimentKind kind) {
  return kind == embedded::ExperimentKind::kRelease ? 10 : 200;
}

std::size_t release_samples(const plant::TelemetryCapture& c, double catch_angle) {
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    if (std::abs(c.samples[i].theta) >= catch_angle) return i + 1;
  }
  return c.samples.size();
}

namespace {

[[noreturn]] void refuse(const plant::TelemetryCapture& c, std::size_t line, const std::string& why) {
  throw ParseError(fmt::format("{}: line {}: {}", c.name, line, why));
}

void check_scales(const plant::TelemetryCapture& c, const plant::RobotSource& prior) {
  const plant::TelemetryScales& s = c.scales;
  const plant::RobotHardware& hw = prior.hardware;
  const std::size_t line = c.before_header + 1;
  const auto near = [](double x, double y) { return std::abs(x - y) <= 1e-6 * std::abs(y); };
  if (!near(static_cast<double>(s.ts_us) * 1e-6, hw.timing.ts)) {
    refuse(c, line,
           fmt::format("ts_us={} but the prior robot's [timing] ts is {} s: the log is of another loop",
                       s.ts_us, hw.timing.ts));
  }
  if (!near(1.0 / s.lsb_per_deg, hw.sensors.tilt_resolution_deg) ||
      !near(1.0 / s.lsb_per_deg, hw.sensors.rate_resolution_dps)) {
    refuse(c, line,
           fmt::format("lsb_per_deg={} but the prior robot's [sensors] tilt_resolution_deg and "
                       "rate_resolution_dps are {} and {}: the words would be read in the wrong units",
                       s.lsb_per_deg, hw.sensors.tilt_resolution_deg, hw.sensors.rate_resolution_dps));
  }
  if (!near(s.encoder_cpr, hw.sensors.encoder_cpr)) {
    refuse(c, line,
           fmt::format(
               "cpr_milli={} but the prior robot's [sensors] encoder_cpr is {}: the counts would be read "
               "in the wrong units",
               std::lround(s.encoder_cpr * 1000), hw.sensors.encoder_cpr));
  }
  if (!near(s.rail_v, hw.power.rail_voltage)) {
    refuse(c, line,
           fmt::format(
               "rail_mv={} but the prior robot's [power] rail_voltage is {} V: the duty would be read in "
               "the wrong units",
               std::lround(s.rail_v * 1000), hw.power.rail_voltage));
  }
}

}  // namespace

void check_log(const ExperimentLog& log, const plant::RobotSource& prior, double catch_angle) {
  const plant::TelemetryCapture& c = log.capture;
  check_scales(c, prior);
  if (!c.gaps.empty()) {
    const plant::TelemetryGap& g = c.gaps.front();
    refuse(c, g.line,
           fmt::format("{} line(s) missing before this one (a gap at t = {} s): the fit needs every tick",
                       g.missing, g.t));
  }
  if (c.garbled_between > 0) {
    for (std::size_t l : c.garbled) {
      if (l > c.samples.front().line && l < c.samples.back().line) {
        refuse(c, l, "a garbled line between samples: the fit needs every tick");
      }
    }
  }
  const std::size_t used =
      log.kind == embedded::ExperimentKind::kRelease ? release_samples(c, catch_angle) : c.samples.size();
  const std::size_t need = minimum_samples(log.kind);
  if (used < need) {
    refuse(c, c.samples[used - 1].line,
           fmt::format("the {} log ends after {} sample(s){}: it needs at least {}",
                       embedded::experiment_name(log.kind), used,
                       log.kind == embedded::ExperimentKind::kRelease ? " before the catch" : "", need));
  }
  const int tilt_limit = 90 * c.scales.lsb_per_deg;
  const int rate_limit = 2000 * c.scales.lsb_per_deg;
  for (std::size_t i = 0; i < used; ++i) {
    const plant::TelemetrySample& s = c.samples[i];
    if (std::abs(s.duty) >= 100) {
      refuse(c, s.line,
             fmt::format(
                 "duty {} is at the driver's limit: the log is clipped (the motor did not get the command)",
                 s.duty));
    }
    if (std::abs(s.tilt_lsb) >= tilt_limit) {
      refuse(c, s.line, fmt::format("tilt word {} is at its limit (±90°): the log is clipped", s.tilt_lsb));
    }
    if (std::abs(s.rate_lsb) >= rate_limit) {
      refuse(c, s.line,
             fmt::format("rate word {} is at the gyroscope's limit (±2000 °/s): the log is clipped",
                         s.rate_lsb));
    }
  }
}

}  // namespace motobalance::identify
