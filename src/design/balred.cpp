// Balanced truncation: the stable/unstable split, the Gramians and the square-root projection.
#include "motobalance/design/balred.hpp"

#include <fmt/format.h>
#include <lapacke.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "detail.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::design {

namespace {

lapack_logical is_stable(const double* re, const double* /*im*/) { return *re < 0.0; }

// A factor Z with M = Z Zᵀ of a symmetric positive semidefinite M (the Gramians), through its
// eigen-decomposition: a Cholesky factor fails on a Gramian that is singular to rounding.
Matrix square_root_factor(const Matrix& M) {
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(detail::symmetrize(M));
  const Vector root = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * root.asDiagonal();
}

}  // namespace

BalredResult balred(const lti::StateSpace& sys, Eigen::Index order) {
  if (sys.is_discrete())
    throw TimebaseError("balred: the model is discrete; balred reduces continuous models");
  const Eigen::Index n = sys.nx();
  if (!sys.A().allFinite() || !sys.B().allFinite() || !sys.C().allFinite() || !sys.D().allFinite()) {
    throw InvalidArgument("balred: the model has non-finite entries");
  }
  if (order < 0 || order > n) {
    throw InvalidArgument(fmt::format("balred: order {} must lie in [0, {}] (the model's states)", order, n));
  }
  // 1. A = U T Uᵀ with the stable eigenvalues leading T.
  Matrix T = sys.A(), U(n, n);
  Vector wr(n), wi(n);
  lapack_int sdim = 0;
  const lapack_int nn = static_cast<lapack_int>(n);
  if (n > 0) {
    const lapack_int info = LAPACKE_dgees(LAPACK_COL_MAJOR, 'V', 'S', is_stable, nn, T.data(), nn, &sdim,
                                          wr.data(), wi.data(), U.data(), nn);
    if (info != 0) throw NoSolution(fmt::format("balred: the Schur form of A failed (dgees info {})", info));
  }
  const Eigen::Index ns = sdim, nu = n - ns;
  BalredResult out;
  out.unstable = nu;
  if (order < nu) {
    throw InvalidArgument(fmt::format(
        "balred: order {} is below the model's {} unstable modes (truncation keeps every unstable mode)",
        order, nu));
  }
  // T11 X − X T22 = −T12 decouples the two parts: x = U [I X; 0 I] x̃ makes the state matrix
  // block-diagonal.
  Matrix X = -T.topRightCorner(ns, nu);
  if (ns > 0 && nu > 0) {
    double scale = 1.0;
    const Matrix T11 = T.topLeftCorner(ns, ns), T22 = T.bottomRightCorner(nu, nu);
    const lapack_int info =
        LAPACKE_dtrsyl(LAPACK_COL_MAJOR, 'N', 'N', -1, static_cast<lapack_int>(ns),
                       static_cast<lapack_int>(nu), T11.data(), static_cast<lapack_int>(ns), T22.data(),
                       static_cast<lapack_int>(nu), X.data(), static_cast<lapack_int>(ns), &scale);
    if (info < 0) throw NoSolution(fmt::format("balred: dtrsyl argument {} was illegal", -info));
    X /= scale;
  }
  Matrix V = Matrix::Identity(n, n), Vinv = Matrix::Identity(n, n);
  V.topRightCorner(ns, nu) = X;
  Vinv.topRightCorner(ns, nu) = -X;
  const Matrix Bt = Vinv * U.transpose() * sys.B(), Ct = sys.C() * U * V;
  const Matrix As = T.topLeftCorner(ns, ns), Au = T.bottomRightCorner(nu, nu);
  const Matrix Bs = Bt.topRows(ns), Bu = Bt.bottomRows(nu), Cs = Ct.leftCols(ns), Cu = Ct.rightCols(nu);

  // 2.-3. The Gramians of the stable part and its balanced projection.
  const Matrix P = detail::lyapunov_continuous(As.transpose(), -Bs * Bs.transpose());
  const Matrix Q = detail::lyapunov_continuous(As, -Cs.transpose() * Cs);
  const Matrix Zc = square_root_factor(P), Zo = square_root_factor(Q);
  const Eigen::JacobiSVD<Matrix> svd(Zo.transpose() * Zc, Eigen::ComputeFullU | Eigen::ComputeFullV);
  out.hankel_sv = svd.singularValues();
  const Eigen::Index r = order - nu;
  // A value within a thousand roundings of the largest carries no state the projection can keep
  // (its Σ^{-1/2} would amplify noise).
  const double floor = 1e3 * std::numeric_limits<double>::epsilon() *
                       static_cast<double>(std::max<Eigen::Index>(ns, 1)) * (ns > 0 ? out.hankel_sv(0) : 0.0);
  if (r > 0 && !(out.hankel_sv(r - 1) > floor)) {
    throw NoSolution(fmt::format(
        "balred: the stable part's Hankel singular value {} is {:.3g}, at rounding level of the largest "
        "({:.3g}): it has fewer than {} controllable and observable states; ask for a lower order",
        r, out.hankel_sv(r - 1), out.hankel_sv(0), r));
  }
  out.error_bound = 2.0 * out.hankel_sv.tail(ns - r).sum();
  const Vector inv_root = out.hankel_sv.head(r).cwiseSqrt().cwiseInverse();
  const Matrix Tr = Zc * svd.matrixV().leftCols(r) * inv_root.asDiagonal();
  const Matrix Tl = inv_root.asDiagonal() * svd.matrixU().leftCols(r).transpose() * Zo.transpose();

  // 4. The reduced stable part beside the unstable one.
  Matrix A = Matrix::Zero(order, order), B(order, sys.nu()), C(sys.ny(), order);
  A.topLeftCorner(r, r) = Tl * As * Tr;
  A.bottomRightCorner(nu, nu) = Au;
  B.topRows(r) = Tl * Bs;
  B.bottomRows(nu) = Bu;
  C.leftCols(r) = Cs * Tr;
  C.rightCols(nu) = Cu;
  out.reduced = lti::StateSpace(A, B, C, sys.D(), sys.timebase());
  return out;
}

}  // namespace motobalance::design
