// Controllability / observability matrices (eqs. (4.1), (4.3)) and numerical rank (SVD).
#include "motobalance/analysis/controllability.hpp"

#include <fmt/format.h>
#include <lapacke.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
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

Eigen::Index controllable_dimension(const MatrixRef& A, const MatrixRef& B) {
  check::square("A", A);
  if (B.rows() != A.rows())
    throw DimensionError(fmt::format("B must have {} rows (as A), got {}", A.rows(), B.rows()));
  check::finite("A", A);
  check::finite("B", B);
  const Eigen::Index n = A.rows();
  // The first step's block is B itself, every later one a block of A in an orthogonal basis (which
  // keeps norms): each is compared with the rounding of its own data, n^2 eps ||B|| and
  // n^2 eps ||A|| (each step's transformations add rounding of order eps ||A||, so after n steps a
  // block that is zero in exact arithmetic is of order n eps ||A||: diag(1, -2, -3) with
  // B = [0; 1; 1] leaves 2.7e-15 = 3.2 eps ||A||_F where the exact value is 0). One tolerance
  // from max(||A||, ||B||) would call a B of small units (B -> 1e-12 B) zero, or an A of slow
  // time units (A -> 1e-12 A) uncoupled; with two, scaling the inputs or the time changes nothing.
  const double nn = static_cast<double>(std::max<Eigen::Index>(n, 1));
  const double unit = nn * nn * std::numeric_limits<double>::epsilon();
  const double tol_a = unit * A.norm();
  double tol = unit * B.norm();
  Matrix Ak = A, Bk = B;
  Eigen::Index found = 0;
  while (Ak.rows() > 0 && Bk.cols() > 0) {
    // Q^T Bk = [R; 0] with column pivoting: the first r rows of the new basis span the range of Bk.
    const Eigen::ColPivHouseholderQR<Matrix> qr(Bk);
    const Matrix& R = qr.matrixQR();
    Eigen::Index r = 0;
    while (r < std::min(R.rows(), R.cols()) && std::abs(R(r, r)) > tol) ++r;
    if (r == 0) break;
    found += r;
    if (r == Ak.rows()) break;
    // Ak in the new basis; the next step works on the part not yet reached, driven by the block
    // that couples it to the part just reached.
    Matrix T = qr.householderQ().transpose() * Ak;
    T = T * qr.householderQ();
    const Eigen::Index rest = Ak.rows() - r;
    Bk = T.bottomLeftCorner(rest, r);
    Ak = T.bottomRightCorner(rest, rest);
    tol = tol_a;
  }
  return found;
}

bool is_controllable(const MatrixRef& A, const MatrixRef& B) {
  return controllable_dimension(A, B) == A.rows();
}
bool is_observable(const MatrixRef& A, const MatrixRef& C) {
  return controllable_dimension(A.transpose(), C.transpose()) == A.rows();
}

}  // namespace motobalance::analysis
