// An identification experiment's log as the fit takes it: a telemetry capture, the experiment it
// records, and the checks that refuse a log the fit cannot use (too short, clipped, with gaps, in
// other units than the prior robot's).
#pragma once

#include <string>
#include <string_view>

#include "motobalance/embedded/experiment.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/plant/telemetry.hpp"

namespace motobalance::identify {

/// A log and the experiment it records (embedded::ExperimentKind: wheel, release or balance).
struct ExperimentLog {
  plant::TelemetryCapture capture;
  embedded::ExperimentKind kind = embedded::ExperimentKind::kNone;
};

/// The kind named `word` ("wheel", "release", "balance"). Throws InvalidArgument naming `where` and
/// the word for anything else (including "none": a plain balancing capture is no experiment).
embedded::ExperimentKind parse_experiment(std::string_view word, const std::string& where);

/// The fewest samples a log of `kind` must have (wheel 200, release 10 before the catch, balance 200).
std::size_t minimum_samples(embedded::ExperimentKind kind);

/// The samples of a release the fit uses: those up to and including the first whose measured lean
/// reaches `catch_angle` (rad; the robot is caught there, the model no longer holds after it).
std::size_t release_samples(const plant::TelemetryCapture& c, double catch_angle);

/// Throws ParseError naming the capture, the line and the reason when the log cannot be fitted with
/// the prior robot `prior`:
/// - its scales disagree with the prior's hardware: the control period (ts_us vs [timing] ts), the
///   IMU's LSB per degree (vs [sensors] tilt_resolution_deg and rate_resolution_dps), the encoder's
///   counts per revolution ([sensors] encoder_cpr) or the rail (rail_mv vs [power] rail_voltage):
///   the log would be read in the wrong units;
/// - it has a gap (lines missing, TelemetryCapture::gaps) or a garbled line between samples;
/// - it is too short (fewer than minimum_samples(kind), counted up to the catch for a release);
/// - it is clipped: a duty at ±100 % (the driver saturated, the model's input is no longer the
///   command), a tilt word at ±90° or a rate word at the gyroscope's ±2000 °/s range.
/// `catch_angle` (rad) as for release_samples.
void check_log(const ExperimentLog& log, const plant::RobotSource& prior, double catch_angle);

}  // namespace motobalance::identify
