#include "motobalance/robot/region_of_attraction.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/robot/robot_profile.hpp"

namespace motobalance::robot {
namespace {

// The key of the pooled check's lean draws (round r draws from stream_key(kDrawKey, r)): a fixed
// constant, so the search is a function of `recovers` alone.
constexpr std::uint64_t kDrawKey = 0x524F41ULL;  // "ROA"

void check_level(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0 && v < 1.0))
    throw InvalidArgument(fmt::format("region of attraction: {} is {}: it must lie in (0, 1)", name, v));
}

// Checks the options; returns the scan's end, min(upper_bound, fall_angle).
double checked_scan_end(const RoaRecovers& recovers, const RoaOptions& o) {
  if (!recovers) throw InvalidArgument("region_of_attraction: the recovery function is empty");
  check::positive("RoaOptions::fall_angle", o.fall_angle);
  check::positive("RoaOptions::resolution", o.resolution);
  if (o.upper_bound) check::positive("RoaOptions::upper_bound", *o.upper_bound);
  const double end = o.upper_bound ? std::min(*o.upper_bound, o.fall_angle) : o.fall_angle;
  if (!(o.resolution < end)) {
    throw InvalidArgument(fmt::format(
        "RoaOptions::resolution = {} must be below the scan's end (upper_bound or fall_angle) = {}",
        o.resolution, end));
  }
  if (o.noisy && o.confirm_streams < 1) {
    throw InvalidArgument(
        fmt::format("RoaOptions::confirm_streams is {}: it must be >= 1", o.confirm_streams));
  }
  check_level("RoaOptions::confidence", o.confidence);
  if (o.max_restarts < 0)
    throw InvalidArgument(fmt::format("RoaOptions::max_restarts is {}: it must be >= 0", o.max_restarts));
  return end;
}

// The islands of recovery beyond the first failure `failed`, up to the grid's last lean K: each a
// run of grid leans that recover, as [first, last] in radians.
template <typename Recovers, typename Lean>
std::vector<std::pair<double, double>> islands_beyond(long failed, long K, const Recovers& recovers,
                                                      const Lean& lean) {
  std::vector<std::pair<double, double>> islands;
  bool in_island = false;
  for (long k = failed + 1; k <= K; ++k) {
    if (recovers(k)) {
      if (!in_island) islands.push_back({lean(k), lean(k)});
      islands.back().second = lean(k);
      in_island = true;
    } else {
      in_island = false;
    }
  }
  return islands;
}

// (b)-(c) The confirmation of the grid lean c under streams 1..n and the pooled check below it,
// restarting below each failure; returns the grid index the region of attraction ends at.
template <typename Run, typename Lean>
long confirm_below(long c, const RoaOptions& o, RegionOfAttraction& r, const Run& run, const Lean& lean) {
  const auto n = static_cast<std::uint64_t>(o.confirm_streams);
  std::uint64_t next_stream = n + 1;  // the pooled check's streams, never used twice
  std::uint64_t round = 0;
  const auto failure = [&](long k, std::uint64_t s) {
    r.failures.push_back({lean(k), s});
    if (++r.restarts > o.max_restarts) r.capped = true;
  };
  while (c > 0 && !r.capped) {
    // (b)
    bool confirmed = true;
    for (std::uint64_t s = 1; s <= n; ++s) {
      if (!run(c, s)) {
        failure(c, s);
        confirmed = false;
        break;
      }
    }
    if (!confirmed) {
      --c;  // capped or not: c failed, the claim can only be about a lean below it
      continue;
    }
    r.confirmed_streams = o.confirm_streams;
    // (c) Nothing lies below the first grid lean.
    if (c == 1) break;
    RobotNoise draw(RobotNoise::stream_key(kDrawKey, round++));
    long bad = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
      // uniform() lies in (0, 1]: j in [1, c − 1], the grid leans below c.
      const long j = std::min(c - 1, 1 + static_cast<long>(draw.uniform() * static_cast<double>(c - 1)));
      const std::uint64_t s = next_stream++;
      if (!run(j, s)) {
        failure(j, s);
        bad = j;
        break;
      }
    }
    if (bad == 0) {
      r.pooled_runs = o.confirm_streams;
      break;
    }
    r.confirmed_streams = 0;
    c = bad - 1;
  }
  if (c == 0 || r.capped) r.confirmed_streams = 0;
  r.failure_bound = zero_failure_bound(o.confirm_streams, o.confidence);
  return c;
}

}  // namespace

int zero_failure_runs(double rate, double confidence) {
  check_level("the failure rate", rate);
  check_level("the confidence", confidence);
  const double n = std::ceil(std::log1p(-confidence) / std::log1p(-rate));
  // ⌈x⌉ of a quotient that is an integer up to rounding could land one above; (1 − rate)^(n−1)
  // still meeting the bound says so.
  if (n > 1 && std::pow(1.0 - rate, n - 1) <= 1.0 - confidence) return static_cast<int>(n) - 1;
  return static_cast<int>(n);
}

double zero_failure_bound(long n, double confidence) {
  if (n < 1)
    throw InvalidArgument(fmt::format("region of attraction: {} runs: the bound needs at least 1", n));
  check_level("the confidence", confidence);
  return -std::expm1(std::log1p(-confidence) / static_cast<double>(n));
}

RegionOfAttraction region_of_attraction(const RoaRecovers& recovers, const RoaOptions& o) {
  const double end = checked_scan_end(recovers, o);

  RegionOfAttraction r;
  r.scan_end = end;
  r.resolution = o.resolution;
  r.noisy = o.noisy;
  r.confidence = o.confidence;
  const auto lean = [&](long k) { return static_cast<double>(k) * o.resolution; };
  // The grid leans k = 1..K lie below the scan's end (the product, not a running sum, so no
  // rounding accumulates); a grid lean within rounding of the end counts as the end.
  const double below = end - 1e-9 * o.resolution;
  long K = static_cast<long>(std::floor(end / o.resolution));
  while (K > 0 && !(lean(K) < below)) --K;
  const auto run = [&](long k, std::uint64_t stream) {
    ++r.runs;
    return recovers(lean(k), stream);
  };

  // (a) The stream-0 scan up to the first failure.
  long failed = 0;
  for (long k = 1; k <= K; ++k) {
    if (!run(k, 0)) {
      failed = k;
      break;
    }
  }
  long c = failed > 0 ? failed - 1 : K;
  r.first_failure = failed > 0 ? lean(failed) : end;

  // (d) Islands beyond the first failure, under stream 0.
  if (failed > 0)
    r.islands = islands_beyond(
        failed, K, [&](long k) { return run(k, 0); }, lean);

  if (o.noisy && c > 0) c = confirm_below(c, o, r, run, lean);
  r.roa = lean(c);
  return r;
}

}  // namespace motobalance::robot
