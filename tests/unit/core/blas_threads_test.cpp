// set_blas_threads: with OpenBLAS loaded its thread count becomes the one asked for; with the
// reference BLAS there is nothing to set.
#include "motobalance/core/blas_threads.hpp"

#include <dirent.h>
#include <dlfcn.h>
#include <gtest/gtest.h>

namespace motobalance {
namespace {

// The threads of this process (its /proc/self/task entries).
int process_threads() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/task")) {
    while (const dirent* e = readdir(d))
      if (e->d_name[0] != '.') ++n;
    closedir(d);
  }
  return n;
}

TEST(BlasThreads, OpenBlasRunsTheThreadsAskedFor) {
  void* get = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
  const bool found = set_blas_threads(1);
  EXPECT_EQ(found, get != nullptr);  // the setter exists exactly when OpenBLAS is loaded
  if (get != nullptr) {
    EXPECT_EQ(reinterpret_cast<int (*)()>(get)(), 1);
    // Its idle workers are stopped too: the test binary runs no threads of its own here.
    EXPECT_EQ(process_threads(), 1);
  }
}

}  // namespace
}  // namespace motobalance
