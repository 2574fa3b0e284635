// Readable text of one design or simulation (what `motobalance design` and `motobalance simulate`
// print without --json): the inputs, what was computed, the metrics of the responses and, with
// --ts, the design as a digital controller. Pure rendering of study results.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "motobalance/analysis/stability.hpp"
#include "motobalance/design/kalman.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/digital.hpp"

namespace motobalance::report {

/// Lines "label = value" of a readable summary, aligned on the '='.
using Lines = std::vector<std::pair<std::string, std::string>>;

/// "label = value" lines with the labels padded to a common width, two spaces of indent.
std::string aligned(const Lines& lines);
/// "a" for a 1 x 1 matrix, "diag(a, b, c)" for a diagonal one, "[a, b; c, d]" otherwise.
std::string weights(const Matrix& m);
/// "p1, p2, a + bi, a - bi" (5 significant digits), "none" for no poles.
std::string pole_list(const CVector& poles);
/// "Robot: NAME (ORIGIN)" line.
std::string robot_line(const plant::RobotSource& source);

/// The table of response metrics (min, max, peak time, settling time, or "does not settle in
/// the window") under "`title` (window W s, grid step dt s):".
std::string metrics_text(const std::string& title, const std::vector<study::ResponseResult>& responses,
                         double window, double dt);

/// Readable lines of a PID design: gains, closed-loop poles, the critical margins.
Lines pid_lines(const study::DesignResult& d);
/// Readable lines of the state feedback an observer or LQG design uses: where it comes from
/// (a given K, pole placement or LQR), its inputs and K.
Lines controller_lines(const study::DesignResult& c);

/// The "As a digital controller at Ts" block of --ts: method, sampled-data loop with and without
/// one sample of delay (spectral radius, verdict, Ts_max), the fastest continuous pole against the
/// Nyquist frequency, and the discrete redesign (or why there is none).
std::string digital_text(const study::DigitalResult& g);

/// `motobalance design <kind>`: the robot, the design's title, inputs and results (for an
/// observer or LQG design also its state feedback `controller`, which must then be given), and
/// the metrics of its responses on the grid step `dt`.
std::string design_text(const study::DesignResult& d, const study::DesignResult* controller,
                        const plant::RobotSource& source, double dt);

/// `motobalance simulate`: the loop of a given state feedback (an impulse at u, or the free
/// response from `x0`) or of a PID, and the metrics of its responses.
std::string simulation_text(const study::DesignResult& d, const std::optional<Vector>& x0,
                            const plant::RobotSource& source, double window, double dt);

/// `motobalance design kalman`: the steady-state Kalman filter `k` for the noise intensities Qn, Rn
/// and the `stability` of its error dynamics eig(A - LC).
std::string kalman_text(const design::LqeResult& k, const Matrix& Qn, const Matrix& Rn,
                        analysis::Stability stability, const plant::RobotSource& source);

}  // namespace motobalance::report
