// Eigenvalues via LAPACK dgeev (balanced).
#include "motobalance/core/eig.hpp"

#include <fmt/format.h>
#include <lapacke.h>

#include <vector>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance {

CVector eigenvalues(const MatrixRef& M) {
  check::square("M", M);
  check::finite("M", M);
  const Eigen::Index n = M.rows();
  if (n == 0) return CVector(0);
  Matrix W = M;  // column-major, overwritten by dgeev
  Vector wr(n), wi(n);
  double dummy = 0.0;
  const auto nn = static_cast<lapack_int>(n);
  // dgeev_work with a fixed workspace (3n suffices without eigenvectors; 32n lets dhseqr block):
  // no workspace query and no allocation inside LAPACKE, which matters for the many small loops
  // of a Ts_max scan.
  std::vector<double> work(static_cast<size_t>(32 * n));
  const lapack_int info =
      LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', nn, W.data(), nn, wr.data(), wi.data(), &dummy, 1,
                         &dummy, 1, work.data(), static_cast<lapack_int>(work.size()));
  if (info != 0)
    throw NoSolution(fmt::format("eigenvalues: the QR algorithm did not converge (dgeev info {})", info));
  CVector ev(n);
  for (Eigen::Index i = 0; i < n; ++i) ev(i) = Complex(wr(i), wi(i));
  return ev;
}

}  // namespace motobalance
