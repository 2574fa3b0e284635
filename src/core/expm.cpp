// Balanced matrix exponential (LAPACK dgebal + Eigen MatrixFunctions).
#include "motobalance/core/expm.hpp"

#include <lapacke.h>

#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "motobalance/core/check.hpp"

namespace motobalance {

Matrix expm(const MatrixRef& M) {
  check::square("M", M);
  const auto n = static_cast<lapack_int>(M.rows());
  if (n == 0) return Matrix(0, 0);
  Matrix Mb = M;  // column-major, as LAPACK expects
  std::vector<double> scale(static_cast<size_t>(n));
  lapack_int ilo = 0, ihi = 0;
  if (LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', n, Mb.data(), n, &ilo, &ihi, scale.data()) != 0) {
    return Matrix(M).exp();
  }
  Matrix E = Mb.exp();
  for (lapack_int i = 0; i < n; ++i) {
    for (lapack_int j = 0; j < n; ++j)
      E(i, j) *= scale[static_cast<size_t>(i)] / scale[static_cast<size_t>(j)];
  }
  return E;
}

}  // namespace motobalance
