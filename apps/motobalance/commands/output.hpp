// What `motobalance design` and `motobalance simulate` print and write: readable summaries of a
// design, the metrics table of its responses and the CSV of the traces (written by io::OutputFile).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "motobalance/plant/robot.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/digital.hpp"

namespace motobalance::cli {

/// Lines "label = value" of a readable summary, aligned on the '='.
using Lines = std::vector<std::pair<std::string, std::string>>;

/// "label = value" lines with the labels padded to a common width, two spaces of indent.
std::string aligned(const Lines& lines);

/// "a" for a 1 x 1 matrix, "diag(a, b, c)" for a diagonal one, "[a, b; c, d]" otherwise.
std::string weights(const Matrix& m);
/// "p1, p2, a + bi, a - bi" (5 significant digits).
std::string pole_list(const CVector& poles);

/// "Robot: NAME (ORIGIN)" line.
std::string robot_line(const plant::RobotSource& source);

/// The table of response metrics (min, max, peak time, settling time, or "does not settle in
/// the window") under "`title` (window W s, grid step dt s):".
std::string metrics_text(const std::string& title, const std::vector<study::ResponseResult>& responses,
                         double window, double dt);

/// The "As a digital controller at Ts" block of --ts: method, sampled-data loop with and without
/// one sample of delay (spectral radius, verdict, Ts_max), the fastest continuous pole against the
/// Nyquist frequency, and the discrete redesign (or why there is none).
std::string digital_text(const study::DigitalResult& g);

/// The traces as CSV: a header "t,<name>,<name>,..." and one line per grid point, every value
/// printed with 10 significant digits ("{:.10g}"). The responses must share the same grid (all
/// responses of one design do); throws InvalidArgument otherwise or when there are none.
std::string responses_csv(const std::vector<study::ResponseResult>& responses);

}  // namespace motobalance::cli
