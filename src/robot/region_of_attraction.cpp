#include "motobalance/robot/region_of_attraction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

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
  if (o.threads < 1)
    throw InvalidArgument(fmt::format("RoaOptions::threads is {}: it must be >= 1", o.threads));
  return end;
}

// The workers of one search: threads − 1 threads that wait for a block of runs and share it with
// the caller, so that a block costs a wake-up, not the start of a thread (which took as long as a
// run on a loaded machine).
class Workers {
 public:
  explicit Workers(int threads) {
    for (int i = 1; i < threads; ++i) pool_.emplace_back([this] { loop(); });
  }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;
  ~Workers() {
    {
      const std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : pool_) t.join();
  }
  std::size_t width() const { return pool_.size() + 1; }

  /// Runs job(0), ..., job(n − 1) once each on the workers and the caller; returns when all are
  /// done. `job` must not throw.
  void run(std::size_t n, const std::function<void(std::size_t)>& job) {
    std::unique_lock<std::mutex> lock(m_);
    job_ = &job;
    n_ = n;
    next_ = done_ = 0;
    ++generation_;
    wake_.notify_all();
    drain(lock);
    finished_.wait(lock, [&] { return done_ == n_; });
    job_ = nullptr;
  }

 private:
  void loop() {
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      drain(lock);
    }
  }
  // Takes the block's jobs one by one under the lock and runs each without it.
  void drain(std::unique_lock<std::mutex>& lock) {
    while (next_ < n_) {
      const std::size_t i = next_++;
      const std::function<void(std::size_t)>* job = job_;
      lock.unlock();
      (*job)(i);
      lock.lock();
      if (++done_ == n_) finished_.notify_all();
    }
  }

  std::mutex m_;
  std::condition_variable wake_, finished_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t n_ = 0, next_ = 0, done_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::vector<std::thread> pool_;
};

// test(0), test(1), ... in order up to the first that fails; returns its index, n when none does.
// With workers a block of their width runs in parallel and the results are taken in order: the
// tests after the block's first failure are discarded (their errors too), so the outcome and the
// error thrown are those of the sequential loop. Each test is a pure function of its index.
template <typename Test>
long first_failure(long n, Workers* workers, const Test& test) {
  if (!workers) {
    for (long i = 0; i < n; ++i)
      if (!test(i)) return i;
    return n;
  }
  const std::size_t width = workers->width();
  std::vector<char> ok(width);
  std::vector<std::exception_ptr> error(width);
  long start = 0;
  const std::function<void(std::size_t)> job = [&](std::size_t i) {
    error[i] = nullptr;
    try {
      ok[i] = test(start + static_cast<long>(i)) ? 1 : 0;
    } catch (...) {
      error[i] = std::current_exception();
    }
  };
  for (; start < n; start += static_cast<long>(width)) {
    const auto b = static_cast<std::size_t>(std::min(static_cast<long>(width), n - start));
    workers->run(b, job);
    for (std::size_t i = 0; i < b; ++i) {
      if (error[i]) std::rethrow_exception(error[i]);
      if (!ok[i]) return start + static_cast<long>(i);
    }
  }
  return n;
}

// The islands of recovery beyond the first failure `failed`, up to the grid's last lean K: each a
// run of grid leans that recover, as [first, last] in radians. Every lean is tried.
template <typename Recovers, typename Lean>
std::vector<std::pair<double, double>> islands_beyond(long failed, long K, Workers* workers,
                                                      const Recovers& recovers, const Lean& lean) {
  std::vector<char> up(static_cast<std::size_t>(std::max(0L, K - failed)));
  first_failure(K - failed, workers, [&](long i) {
    up[static_cast<std::size_t>(i)] = recovers(failed + 1 + i) ? 1 : 0;
    return true;
  });
  std::vector<std::pair<double, double>> islands;
  bool in_island = false;
  for (long k = failed + 1; k <= K; ++k) {
    if (up[static_cast<std::size_t>(k - failed - 1)]) {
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
// `run(k, s)` runs grid lean k under stream s (counted in r.runs by the caller's `count`).
template <typename Run, typename Lean>
long confirm_below(long c, const RoaOptions& o, RegionOfAttraction& r, Workers* workers, const Run& run,
                   const Lean& lean) {
  const auto n = static_cast<std::uint64_t>(o.confirm_streams);
  std::uint64_t next_stream = n + 1;  // the pooled check's streams, never used twice
  std::uint64_t round = 0;
  const auto failure = [&](long k, std::uint64_t s) {
    r.failures.push_back({lean(k), s});
    if (++r.restarts > o.max_restarts) r.capped = true;
  };
  const long runs = o.confirm_streams;
  std::vector<long> pooled(n);
  while (c > 0 && !r.capped) {
    // (b)
    const long bad_stream =
        first_failure(runs, workers, [&](long i) { return run(c, static_cast<std::uint64_t>(i) + 1); });
    r.runs += std::min(runs, bad_stream + 1);
    if (bad_stream < runs) {
      failure(c, static_cast<std::uint64_t>(bad_stream) + 1);
      --c;  // capped or not: c failed, the claim can only be about a lean below it
      continue;
    }
    r.confirmed_streams = o.confirm_streams;
    // (c) Nothing lies below the first grid lean.
    if (c == 1) break;
    // The round's leans are drawn before its runs: the draws depend on the round alone.
    RobotNoise draw(RobotNoise::stream_key(kDrawKey, round++));
    for (long& j : pooled) {
      // uniform() lies in (0, 1]: j in [1, c − 1], the grid leans below c.
      j = std::min(c - 1, 1 + static_cast<long>(draw.uniform() * static_cast<double>(c - 1)));
    }
    const long bad_run = first_failure(runs, workers, [&](long i) {
      return run(pooled[static_cast<std::size_t>(i)], next_stream + static_cast<std::uint64_t>(i));
    });
    r.runs += std::min(runs, bad_run + 1);
    if (bad_run == runs) {
      r.pooled_runs = o.confirm_streams;
      break;
    }
    const long bad = pooled[static_cast<std::size_t>(bad_run)];
    failure(bad, next_stream + static_cast<std::uint64_t>(bad_run));
    next_stream += static_cast<std::uint64_t>(bad_run) + 1;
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
  // The runs are counted where their results are taken (first_failure discards some).
  const auto run = [&](long k, std::uint64_t stream) { return recovers(lean(k), stream); };

  // (a) The stream-0 scan up to the first failure.
  std::optional<Workers> pool;
  if (o.threads > 1) pool.emplace(o.threads);
  Workers* workers = pool ? &*pool : nullptr;
  const long first = first_failure(K, workers, [&](long i) { return run(i + 1, 0); });
  const long failed = first < K ? first + 1 : 0;
  r.runs += failed > 0 ? failed : K;
  long c = failed > 0 ? failed - 1 : K;
  r.first_failure = failed > 0 ? lean(failed) : end;

  // (d) Islands beyond the first failure, under stream 0.
  if (failed > 0) {
    r.islands = islands_beyond(
        failed, K, workers, [&](long k) { return run(k, 0); }, lean);
    r.runs += K - failed;
  }

  if (o.noisy && c > 0) c = confirm_below(c, o, r, workers, run, lean);
  r.roa = lean(c);
  return r;
}

}  // namespace motobalance::robot
