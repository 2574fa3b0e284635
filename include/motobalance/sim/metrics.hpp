// Metrics of one sampled response signal (docs/contract.md, "Response names and metrics"), and the
// classical step-response figures (rise time, overshoot, steady-state error).
#pragma once

#include <optional>

#include "motobalance/core/types.hpp"
#include "motobalance/sim/response.hpp"

namespace motobalance::sim {

/// The default settling band: 2 % of the largest deviation from the final value.
inline constexpr double kSettlingBand = 0.02;

/// Metrics of a signal y(t) sampled on a grid t (docs/contract.md).
struct ResponseMetrics {
  /// Smallest and largest sample.
  double min;
  double max;
  /// The grid time of the largest |y| (the first such sample on ties).
  double peak_time;
  /// See settling_time(); nullopt when the signal is still outside the band at the end.
  std::optional<double> settling_time;
};

/// Settling time of the samples y (N) on the grid t (N, strictly increasing) about the final
/// value y_f, with the band b = `band` * max_k |y_k - y_f| (max over the whole window):
/// - let k be the last sample with |y_k - y_f| > b (strictly outside);
/// - no such k (the signal equals y_f everywhere, e.g. all zero): the settling time is t_0;
/// - k is the last sample (N-1): nullopt, the signal is still outside at the end of the window;
/// - otherwise the signal is interpolated linearly on [t_k, t_{k+1}] and the result is the time
///   at which that straight line crosses the band edge y_f + s b, s = sign(y_k - y_f), the
///   edge on the side of y_k:
///     t_k + (t_{k+1} - t_k) (d_k - b) / (d_k - s (y_{k+1} - y_f)),   d_k = |y_k - y_f|,
///   i.e. the last time the piecewise-linear interpolant leaves the band (MATLAB's response-plot
///   convention; when y_{k+1} is on the same side as y_k this is the interpolation of |y - y_f|).
/// It describes the window, not the system: a slowly diverging signal can have a settling time.
/// Throws DimensionError when t and y differ in size or are empty; InvalidArgument for
/// non-finite samples, a grid that is not strictly increasing, a non-finite y_f, or `band`
/// outside (0, 1).
std::optional<double> settling_time(const VectorRef& t, const VectorRef& y, double y_final = 0.0,
                                    double band = kSettlingBand);

/// min, max, peak_time and settling_time (about y_f: 0 for impulse and initial-condition
/// responses, the DC gain for step responses). Throws as settling_time().
ResponseMetrics response_metrics(const VectorRef& t, const VectorRef& y, double y_final = 0.0,
                                 double band = kSettlingBand);
/// The metrics of output `output` of channel `input` of a response.
ResponseMetrics response_metrics(const Response& r, Eigen::Index output, Eigen::Index input = 0,
                                 double y_final = 0.0, double band = kSettlingBand);

/// Step-response figures of a signal y (N) on the grid t, for a unit step, y_f its final value
/// (the DC gain of the channel) and y_0 = y(t_0) its initial value.
struct StepMetrics {
  /// min, max, peak time and settling time about y_f.
  ResponseMetrics response;
  /// The final value the figures refer to.
  double y_final;
  /// 10-90 % rise time: t_90 - t_10, where t_q is the first time y reaches y_0 + q (y_f - y_0),
  /// interpolated linearly between the two samples around the crossing (t_0 if sample 0
  /// already reaches it). nullopt when y never reaches 90 % in the window or y_f == y_0.
  std::optional<double> rise_time;
  /// Overshoot in percent: 100 max(0, max_k (y_k - y_0) / (y_f - y_0) - 1); 0 when y_f == y_0.
  double overshoot_percent;
  /// 1 - y_f: the steady-state error of a unit-step reference followed by this output
  /// (meaningful for a closed loop from reference to output).
  double steady_state_error;
};

/// The step figures above. Throws as settling_time().
StepMetrics step_metrics(const VectorRef& t, const VectorRef& y, double y_final, double band = kSettlingBand);

}  // namespace motobalance::sim
