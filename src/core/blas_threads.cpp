#include "motobalance/core/blas_threads.hpp"

#include <dlfcn.h>

namespace motobalance {

bool set_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  using Shutdown = int (*)();
  // Looked up at run time: the BLAS is whichever the system's alternatives provide.
  void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (symbol == nullptr) return false;
  reinterpret_cast<SetThreads>(symbol)(threads);
  // OpenBLAS starts its worker threads when it is loaded, and each spins (sched_yield) for about
  // 0.1 s before it sleeps: a short program's own threads share the cores with them. With one
  // thread asked for they are never used, so they are stopped (blas_thread_shutdown_, which
  // OpenBLAS also calls at fork; a later call that needs threads would start them again).
  if (threads == 1) {
    if (void* shutdown = dlsym(RTLD_DEFAULT, "blas_thread_shutdown_")) reinterpret_cast<Shutdown>(shutdown)();
  }
  return true;
}

}  // namespace motobalance
