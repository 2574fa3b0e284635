// Controllability / observability matrices (eqs. (4.1), (4.3)) and numerical rank (SVD).
#include "motobalance/analysis/controllability.hpp"

#include <fmt/format.h>
#include <lapacke.h>

#include <algorithm>
#include <limits>

#include "motobalance/core/check.hpp"

namespace motobalance::analysis {

Matrix ctrb(const MatrixRef& A, const MatrixRef& B) {
  check::square("A", A);
  if (B.rows() != A.rows())
    throw DimensionError(fmt::format("B must have {} rows (as A), got {}", A.rows(), B.rows()));
  const Eigen::Index n = A.rows(), m = B.cols();
  Matrix Co(n, n * m);
  Matrix blk = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    Co.middleCols(k * m, m) = blk;
    blk = A * blk;
  }
  return Co;
}

Matrix obsv(const MatrixRef& A, const MatrixRef& C) {
  check::square("A", A);
  if (C.cols() != A.rows())
    throw DimensionError(fmt::format("C must have {} columns (as A), got {}", A.rows(), C.cols()));
  return ctrb(A.transpose(), C.transpose()).transpose();
}

Matrix ctrb(const lti::StateSpace& sys) { return ctrb(sys.A(), sys.B()); }
Matrix obsv(const lti::StateSpace& sys) { return obsv(sys.A(), sys.C()); }

Eigen::Index rank(const MatrixRef& M, double tol) {
  if (M.size() == 0) return 0;
  check::finite("M", M);
  // Singular values only, LAPACK dgesdd (bidiagonalization and dqds): O(r c min(r, c)).
  Matrix W = M;
  Vector s(std::min(M.rows(), M.cols()));
  double dummy = 0.0;
  const auto r = static_cast<lapack_int>(M.rows()), c = static_cast<lapack_int>(M.cols());
  const lapack_int info =
      LAPACKE_dgesdd(LAPACK_COL_MAJOR, 'N', r, c, W.data(), r, s.data(), &dummy, 1, &dummy, 1);
  if (info != 0) throw NoSolution(fmt::format("rank: the SVD did not converge (dgesdd info {})", info));
  if (tol < 0) {
    tol = static_cast<double>(std::max(M.rows(), M.cols())) * std::numeric_limits<double>::epsilon() * s(0);
  }
  return (s.array() > tol).count();
}

namespace {

// Rank of the Krylov matrix with each block column scaled to unit norm.
bool full_krylov_rank(const MatrixRef& A, const MatrixRef& B) {
  Matrix Co = ctrb(A, B);
  for (Eigen::Index j = 0; j < Co.cols(); ++j) {
    const double nj = Co.col(j).norm();
    if (nj > 0) Co.col(j) /= nj;
  }
  return rank(Co) == A.rows();
}

}  // namespace

bool is_controllable(const MatrixRef& A, const MatrixRef& B) { return full_krylov_rank(A, B); }
bool is_observable(const MatrixRef& A, const MatrixRef& C) {
  return full_krylov_rank(A.transpose(), C.transpose());
}

}  // namespace motobalance::analysis
