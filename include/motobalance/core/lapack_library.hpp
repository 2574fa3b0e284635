// Which BLAS and LAPACK the running program has loaded (the build chooses one, cmake/Dependencies.cmake).
#pragma once

#include <string>

namespace motobalance {

/// The file of the shared library that provides LAPACK's `dgees_` in this process (a resolved path,
/// such as /usr/lib/x86_64-linux-gnu/lapack/liblapack.so.3.11.0), or an empty string when no loaded
/// object provides it.
std::string lapack_library();

/// The same for BLAS's `dgemm_`.
std::string blas_library();

}  // namespace motobalance
