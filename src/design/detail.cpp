// Helpers shared by the design sources: sorted eigenvalues, Lyapunov solves, input checks.
#include "detail.hpp"

#include <fmt/format.h>
#include <lapacke.h>

#include <cmath>
#include <limits>
#include <vector>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/core/eig.hpp"

namespace motobalance::design::detail {

CVector eigenvalues(const MatrixRef& M) { return analysis::sort_desc_real(motobalance::eigenvalues(M)); }

Vector balancing_scale(const MatrixRef& M) {
  const Eigen::Index n = M.rows();
  Matrix W = M;
  Vector scale = Vector::Ones(n);
  lapack_int ilo = 0, ihi = 0;
  const lapack_int nn = static_cast<lapack_int>(n);
  if (n == 0 || LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', nn, W.data(), nn, &ilo, &ihi, scale.data()) != 0) {
    return Vector::Ones(n);
  }
  return scale;
}

Matrix symmetrize(const MatrixRef& M) { return 0.5 * (M + M.transpose()); }

Matrix lyapunov_continuous(const MatrixRef& F, const MatrixRef& C) {
  const Eigen::Index n = F.rows();
  if (n == 0) return Matrix(0, 0);
  const Eigen::RealSchur<Matrix> schur(F);
  const Matrix& U = schur.matrixU();
  const Matrix& T = schur.matrixT();
  // F = U T U': F'X + XF = C becomes T'Y + YT = U'CU with X = U Y U'.
  Matrix Y = U.transpose() * C * U;
  double scale = 1.0;
  const lapack_int nn = static_cast<lapack_int>(n);
  const lapack_int info =
      LAPACKE_dtrsyl(LAPACK_COL_MAJOR, 'T', 'N', 1, nn, nn, T.data(), nn, T.data(), nn, Y.data(), nn, &scale);
  if (info < 0) throw NoSolution(fmt::format("Lyapunov solve: dtrsyl argument {} was illegal", -info));
  if (info == 1) throw NoSolution("Lyapunov solve: F and -F have (nearly) common eigenvalues");
  return symmetrize(U * (Y / scale) * U.transpose());
}

void check_riccati_data(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                        const MatrixRef& N, std::string_view q_name, std::string_view r_name,
                        std::string_view n_name) {
  check::square("A", A);
  const Eigen::Index n = A.rows();
  if (B.rows() != n) throw DimensionError(fmt::format("B must have {} rows (as A), got {}", n, B.rows()));
  const Eigen::Index m = B.cols();
  if (m == 0) throw DimensionError("B must have at least one column");
  check::size(q_name, Q, n, n);
  check::size(r_name, R, m, m);
  check::size(n_name, N, n, m);
  check::finite("A", A);
  check::finite("B", B);
  check::finite(q_name, Q);
  check::finite(r_name, R);
  check::finite(n_name, N);
  check::symmetric_definite(r_name, R, true);
  check::symmetric_definite(q_name, Q, false);
  if (N.size() > 0 && N.cwiseAbs().maxCoeff() != 0.0) {
    Matrix W(n + m, n + m);
    W << Q, N, N.transpose(), R;
    check::symmetric_definite(fmt::format("[{0} {1}; {1}' {2}]", q_name, n_name, r_name), W, false);
  }
}

double max_matched_relative_error(const CVector& desired, const CVector& achieved) {
  const std::vector<Eigen::Index> match = analysis::nearest_match(desired, achieved);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < desired.size(); ++i) {
    const Eigen::Index j = match[static_cast<size_t>(i)];
    if (j < 0) return std::numeric_limits<double>::infinity();
    const double d = std::abs(desired(i) - achieved(j)), mag = std::abs(desired(i));
    if (!std::isfinite(d)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, mag > 0.0 ? d / mag : d);
  }
  return worst;
}

}  // namespace motobalance::design::detail
