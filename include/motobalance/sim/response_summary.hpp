// The metrics of a long discrete free response without storing it: a sampled-data loop run for a
// 5 s window at Ts = 1e-6 has 5e6 samples per signal, of which a report needs the metrics
// (docs/contract.md) and a trace thin enough to draw.
#pragma once

#include <vector>

#include "motobalance/core/types.hpp"
#include "motobalance/sim/metrics.hpp"

namespace motobalance::sim {

/// The default magnitude at which a diverging signal is cut (see initial_summary).
inline constexpr double kOverflowLimit = 1e150;

/// One output of initial_summary.
struct ResponseSummary {
  /// The thinned trace: the samples k = 0, s, 2 s, ... (s = `stride`) below `samples`, at
  /// t_k = k dt.
  Vector t, y;
  /// min, max, peak_time and settling_time (about 0) over every one of the `samples` samples,
  /// as response_metrics(t_grid.head(samples), y.head(samples), 0.0) of the full signal.
  ResponseMetrics metrics;
  /// How many samples the metrics cover: the grid's, or fewer when the signal was cut.
  Eigen::Index samples = 0;
  Eigen::Index stride = 1;
};

/// The free response x_{k+1} = F x_k from x_0 = x0 with outputs y_k = Cy x_k (p rows of Cy, one
/// summary each), on the grid t_k = k dt of time_grid(t_final, dt), computed block by block and
/// reduced as it goes: memory O((n + p) Nb + n N / Nb) for N samples and blocks of Nb = 512
/// samples, not O(N).
///
/// Each output is taken up to, not including, its first sample that is not finite or whose
/// magnitude reaches `overflow_limit` (a diverging loop overflows within long windows; at least
/// sample 0 is kept); its metrics are those of the docs/contract.md definitions over exactly those
/// samples. The trace keeps every `stride`-th of them, stride = ceil((N - 1) / (max_trace_points
/// - 1)), so every sample when N <= max_trace_points.
///
/// Algorithm: the recursion x_{k+1} = F x_k, step by step as a simulation does (powers of F
/// would lose digits for non-normal loops), into a block of Nb states whose outputs are reduced
/// at once; the state at each block's start is kept, and the settling time's last sample outside
/// the band is found in the last block whose largest |y| exceeds the band, recomputed from there.
///
/// Sizes: F n x n, Cy p x n, x0 n. Throws DimensionError for mismatched sizes, InvalidArgument for
/// non-finite F, Cy or x0, a bad t_final or dt (as time_grid), max_trace_points < 2, a
/// non-positive overflow_limit, or a sample 0 that is not finite.
std::vector<ResponseSummary> initial_summary(const MatrixRef& F, const MatrixRef& Cy, const VectorRef& x0,
                                             double t_final, double dt, Eigen::Index max_trace_points,
                                             double overflow_limit = kOverflowLimit);

}  // namespace motobalance::sim
