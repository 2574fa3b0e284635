#include "motobalance/core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace motobalance {
namespace {

TEST(ParallelJobs, RunsEveryJobOnceOnAnyThreadCount) {
  for (const int threads : {1, 2, 5}) {
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{37}}) {
      std::vector<std::atomic<int>> runs(n);
      ParallelJobs jobs(n, threads, [&](std::size_t i) { ++runs[i]; });
      int caller_side = 0;
      for (int k = 0; k < 1000; ++k) caller_side += k;  // the caller works meanwhile
      jobs.wait();
      EXPECT_EQ(caller_side, 499500);
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(runs[i].load(), 1) << threads << " " << i;
    }
  }
}

// Every job runs even when some throw, and the error of the lowest index is the one rethrown,
// whatever the scheduling.
TEST(ParallelJobs, RethrowsTheLowestFailedJob) {
  for (const int threads : {1, 2, 4}) {
    std::atomic<int> ran{0};
    ParallelJobs jobs(20, threads, [&](std::size_t i) {
      ++ran;
      if (i == 7 || i == 13 || i == 19) throw std::runtime_error("job " + std::to_string(i));
    });
    try {
      jobs.wait();
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "job 7");
    }
    EXPECT_EQ(ran.load(), 20);
  }
}

// Destroyed without wait(): the workers stop and are joined before the state their jobs use goes
// away (under AddressSanitizer a job running later would be a use after scope).
TEST(ParallelJobs, DestructorWithoutWaitJoinsTheWorkers) {
  long total = 0;
  {
    std::vector<long> values(100000, 1);
    std::atomic<long> sum{0};
    {
      ParallelJobs jobs(values.size(), 3, [&](std::size_t i) { sum += values[i]; });
    }
    total = sum.load();
    EXPECT_LE(total, 100000);
  }
  EXPECT_GE(total, 0);
}

TEST(ParallelJobs, ThreadCount) {
  EXPECT_EQ(thread_count(3), 3);
  EXPECT_GE(thread_count(0), 1);
  EXPECT_GE(thread_count(-2), 1);
}

}  // namespace
}  // namespace motobalance
