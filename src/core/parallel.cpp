#include "motobalance/core/parallel.hpp"

#include <algorithm>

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

}  // namespace motobalance
