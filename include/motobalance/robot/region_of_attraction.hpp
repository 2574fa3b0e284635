// The region of attraction of a loop on the simulated robot: the largest initial lean from rest
// from which it recovers (docs/contract.md, "Verdict", roa_deg), the statistical test it rests on
// under noise, and the islands beyond it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace motobalance::robot {

/// The failure rate the region of attraction bounds under noise (1 %) and the confidence of the
/// bound (95 %).
inline constexpr double kRoaFailureRate = 0.01;
inline constexpr double kRoaConfidence = 0.95;

/// The fewest runs without a failure that bound a failure probability below `rate` at
/// `confidence`: the least n with (1 − rate)^n <= 1 − confidence, n = ⌈ln(1 − confidence) /
/// ln(1 − rate)⌉ (299 for 1 % at 95 %: 0.99^299 < 0.05 < 0.99^298). Throws InvalidArgument
/// unless both lie in (0, 1).
int zero_failure_runs(double rate, double confidence);

/// The bound n runs without a failure give at `confidence`: the failure probability p with
/// (1 − p)^n = 1 − confidence, p = 1 − (1 − confidence)^(1/n) (one-sided Clopper-Pearson at 0
/// failures). Throws InvalidArgument unless n >= 1 and confidence lies in (0, 1).
double zero_failure_bound(long n, double confidence);

/// The search of region_of_attraction, radians.
/// - `fall_angle`: leans from fall_angle on are not tried (the robot has fallen).
/// - `resolution` δ: the grid of leans k δ, k = 1, 2, ...: every grid lean is tried, so a
///   failing band wider than δ cannot be stepped over (it holds a grid lean).
/// - `upper_bound`: a lean no controller can pass (the physical from-rest limit): the scans stop
///   below it instead of below fall_angle.
/// - `noisy`: the runs depend on the noise stream (the kit profile); false: stream 0 alone.
/// - `confirm_streams` N: the streams that confirm the edge, and the size of the pooled check
///   below it (default: zero_failure_runs(kRoaFailureRate, kRoaConfidence) = 299).
/// - `confidence`: of the failure-rate bound the result states (zero_failure_bound).
/// - `max_restarts`: failures met by the confirmation and the pooled check after which the
///   search stops (RegionOfAttraction::capped).
/// - `threads`: the runs of each step of the search are tried this many at a time, in parallel
///   (`recovers` must then be safe to call concurrently); those after a failure in the same block
///   are discarded, so the result, `runs` included, is that of one thread (1: one at a time).
struct RoaOptions {
  double fall_angle = 12.0 * 0.017453292519943295;
  double resolution = 0.01 * 0.017453292519943295;
  std::optional<double> upper_bound;
  bool noisy = false;
  int confirm_streams = zero_failure_runs(kRoaFailureRate, kRoaConfidence);
  double confidence = kRoaConfidence;
  int max_restarts = 40;
  int threads = 1;
};

/// A failure met after the stream-0 scan: the lean and the noise stream.
struct RoaFailure {
  double theta = 0.0;
  std::uint64_t stream = 0;
};

/// The result, radians.
/// - `roa`: the edge c of the method (region_of_attraction): every grid lean up to c recovered
///   under stream 0 and, when noisy, c under `confirmed_streams` further streams and the pooled
///   check below c passed; 0 when not even the first grid lean recovers (or none is confirmed).
/// - `first_failure`: the smallest grid lean that failed under stream 0; the scan's end
///   (`scan_end`) when every grid lean below it recovered.
/// - `scan_end`: min(upper_bound, fall_angle): no lean from it on was tried.
/// - `islands`: intervals [a, b] of grid leans beyond first_failure that recover under stream 0
///   (saturated loops), up to scan_end; resolved to δ, under stream 0 alone.
/// - `runs`: the simulations the search took.
/// - `noisy`, `confirmed_streams` (N at roa, 0 when not noisy or roa = 0), `pooled_runs` (the
///   (lean, stream) pairs of the last pooled check, none failed), `failure_bound`: the failure
///   rate the N runs without failure bound at `confidence` (zero_failure_bound; 0 when not noisy).
/// - `failures`: every failure the confirmation and the pooled checks met, in order; `restarts`
///   their count. `capped`: the search stopped at max_restarts: roa is the last candidate, not
///   confirmed.
struct RegionOfAttraction {
  double roa = 0.0;
  double first_failure = 0.0;
  double scan_end = 0.0;
  double resolution = 0.0;
  std::vector<std::pair<double, double>> islands;
  long runs = 0;
  bool noisy = false;
  int confirmed_streams = 0;
  long pooled_runs = 0;
  double confidence = kRoaConfidence;
  double failure_bound = 0.0;
  std::vector<RoaFailure> failures;
  int restarts = 0;
  bool capped = false;
};

/// `recovers(θ_0, stream)`: whether the loop recovers from the lean θ_0 at rest under noise
/// stream `stream` (0, 1, 2, ...; the caller maps it to its noise seed).
using RoaRecovers = std::function<bool(double theta0, std::uint64_t stream)>;

/// The region of attraction by this method, on the grid θ_k = k δ below scan_end:
/// (a) scan: every grid lean upward under stream 0 until the first failure; the candidate c is
///     the last grid lean before it (a failing band wider than δ always holds a grid lean).
/// (b) when noisy, confirm c under streams 1..N; on a failure c steps down one grid lean and is
///     confirmed again.
/// (c) when noisy, the pooled check: N pairs (θ_j, s), θ_j drawn uniformly among the grid leans
///     below c (RobotNoise, keyed by the round: deterministic), s a stream not used before
///     (N + 1, N + 2, ...); a failure at θ_j sets c to the grid lean below θ_j and repeats
///     (b)-(c).
/// (d) islands: the stream-0 scan goes on from the first failure to scan_end.
/// The claim: every grid lean up to c recovered under stream 0, c under N more streams, and the
/// failure rate averaged over the grid leans below c is below failure_bound (< 1 % for N = 299)
/// at `confidence`, by the last round's N pooled runs without a failure. Between grid leans, and
/// under other streams at a given lean below c, nothing is claimed.
/// Throws InvalidArgument for an empty function, fall_angle or resolution not finite and
/// positive, resolution not below the scan's end, upper_bound not finite and positive,
/// confirm_streams < 1 when noisy, confidence not in (0, 1), max_restarts < 0, threads < 1.
RegionOfAttraction region_of_attraction(const RoaRecovers& recovers, const RoaOptions& options = {});

}  // namespace motobalance::robot
