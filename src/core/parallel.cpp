#include "motobalance/core/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>

namespace motobalance {

int thread_count(int requested) {
  if (requested > 0) return requested;
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

ParallelJobs::ParallelJobs(std::size_t n, int threads, std::function<void(std::size_t)> job)
    : n_(n), job_(std::move(job)), errors_(n) {
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)) - 1, n);
  workers_.reserve(workers);
  for (std::size_t w = 0; w < workers; ++w) workers_.emplace_back([this] { work(); });
}

ParallelJobs::~ParallelJobs() {
  if (waited_) return;
  next_ = n_;  // the workers finish their current job and stop
  for (std::thread& t : workers_) t.join();
}

void ParallelJobs::work() {
  for (std::size_t i = next_++; i < n_; i = next_++) {
    try {
      job_(i);
    } catch (...) {
      errors_[i] = std::current_exception();
    }
  }
}

void ParallelJobs::wait() {
  if (waited_) return;
  work();
  for (std::thread& t : workers_) t.join();
  waited_ = true;
  for (const std::exception_ptr& e : errors_)
    if (e) std::rethrow_exception(e);
}

void parallel_for(long n, long chunk, int threads, const std::function<void(long, long)>& work,
                  const std::function<void(long, long)>& progress) {
  if (n < 0 || chunk < 1) throw std::invalid_argument("parallel_for: n must be >= 0 and chunk >= 1");
  const long chunks = (n + chunk - 1) / chunk;
  const auto range = [&](std::size_t c) {
    const long begin = static_cast<long>(c) * chunk;
    return std::pair<long, long>{begin, std::min(n, begin + chunk)};
  };
  if (!progress) {
    ParallelJobs jobs(static_cast<std::size_t>(chunks), threads, [&](std::size_t c) {
      const auto [begin, end] = range(c);
      work(begin, end);
    });
    jobs.wait();
    return;
  }
  std::mutex mutex;
  std::condition_variable changed;
  long done = 0, finished = 0;  // items and chunks, under the mutex
  // threads workers and the caller, which only reports: ParallelJobs counts the caller as one.
  ParallelJobs jobs(static_cast<std::size_t>(chunks), std::max(threads, 1) + 1, [&](std::size_t c) {
    // Plain variables, not a structured binding: the lambda below captures them, which clang 14
    // (clang-tidy's front end) does not accept for bindings.
    const std::pair<long, long> r = range(c);
    const long begin = r.first, end = r.second;
    const auto count = [&] {
      const std::lock_guard<std::mutex> lock(mutex);
      done += end - begin;
      ++finished;
      changed.notify_all();
    };
    try {
      work(begin, end);
    } catch (...) {
      count();
      throw;
    }
    count();
  });
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (!changed.wait_for(lock, std::chrono::milliseconds(100), [&] { return finished == chunks; })) {
      const long now = done;
      lock.unlock();
      progress(now, n);
      lock.lock();
    }
  }
  jobs.wait();  // every chunk has run: it only joins the workers and rethrows
  progress(n, n);
}

}  // namespace motobalance
