// The thread count of a multithreaded BLAS/LAPACK (OpenBLAS's pthread build), when one is loaded.
#pragma once

namespace motobalance {

/// Asks the loaded BLAS for `threads` threads (OpenBLAS: openblas_set_num_threads). Returns false
/// when the BLAS has no such setting (the reference BLAS is single-threaded). The library's
/// matrices are small (a few to a few hundred states): there a threaded BLAS spends more time
/// waking and spinning its threads than computing, so the program asks for one thread. With
/// threads == 1 OpenBLAS's idle worker threads are also stopped (they spin for about 0.1 s after
/// the library is loaded, taking a core from the program's own threads).
bool set_blas_threads(int threads);

}  // namespace motobalance
