// Invariant zeros by the orthogonal reduction of the system pencil (Emami-Naeini & Van Dooren
// 1982) and LAPACK's QZ on the final regular pencil.
#include "motobalance/lti/zeros.hpp"

#include <fmt/format.h>
#include <lapacke.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "motobalance/core/error.hpp"

namespace motobalance::lti {

namespace {

void check_sizes(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n || C.cols() != n || D.rows() != C.rows() || D.cols() != B.cols()) {
    throw DimensionError(
        fmt::format("zeros: A {}x{}, B {}x{}, C {}x{}, D {}x{} do not form a system (A n x n, B n x m, "
                    "C p x n, D p x m)",
                    A.rows(), A.cols(), B.rows(), B.cols(), C.rows(), C.cols(), D.rows(), D.cols()));
  }
}

// Rank tolerance of the pencil: eps * max(n + p, n + m) * ||[A B; C D]||_F.
double pencil_tolerance(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D) {
  const Eigen::Index n = A.rows(), m = B.cols(), p = C.rows();
  const double norm = std::sqrt(A.squaredNorm() + B.squaredNorm() + C.squaredNorm() + D.squaredNorm());
  return std::numeric_limits<double>::epsilon() * static_cast<double>(std::max(n + p, n + m)) * norm;
}

// The state scaling of LAPACK's dgebal ('S': A_b = T^{-1} A T, T diagonal, powers of 2) applied to
// (A, B, C): the invariant zeros and the transfer function are unchanged, and a badly scaled A
// (a companion matrix with coefficients of 1e20) no longer inflates the rank tolerance.
struct Balanced {
  Matrix A, B, C;
};
Balanced balance_states(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C) {
  Balanced b{A, B, C};
  const Eigen::Index n = A.rows();
  if (n == 0) return b;
  Vector t(n);
  lapack_int ilo = 0, ihi = 0;
  const auto nn = static_cast<lapack_int>(n);
  const lapack_int info = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', nn, b.A.data(), nn, &ilo, &ihi, t.data());
  if (info != 0) throw NoSolution(fmt::format("zeros: balancing failed (dgebal info {})", info));
  b.B = t.cwiseInverse().asDiagonal() * b.B;
  b.C = b.C * t.asDiagonal();
  return b;
}

struct Reduced {
  Matrix A, B, C, D;
  Eigen::Index steps = 0;  // states removed one output direction at a time (SISO: relative degree)
  double gain = 1.0;       // SISO: product of the compressed ||C|| of the steps (sign included)
};

// Procedure "reduce" of Emami-Naeini & Van Dooren (1982), §3: a system with the same invariant
// zeros whose D has full row rank. Each step row-compresses D (SVD); the rows of C that D does
// not reach are column-compressed (QR with column pivoting of their transpose) onto mu states,
// which the zero dynamics force to 0; their derivative equations become the new outputs.
Reduced reduce(Matrix A, Matrix B, Matrix C, Matrix D, double tol) {
  Reduced r;
  for (;;) {
    const Eigen::Index n = A.rows(), m = B.cols(), p = C.rows();
    if (p == 0) break;
    Eigen::Index rho = 0;
    if (m > 0) {
      const Eigen::JacobiSVD<Matrix> svd(D, Eigen::ComputeFullU);
      rho = (svd.singularValues().array() > tol).count();
      if (rho == p) break;
      if (rho > 0) {
        const Matrix Ut = svd.matrixU().transpose();
        C = Ut * C;
        D = Ut * D;
      }
    }
    // Rows [0, rho) are [C2, Dbar] (Dbar full row rank), rows [rho, p) are [C1, 0].
    Eigen::Index mu = 0;
    Eigen::ColPivHouseholderQR<Matrix> qr;
    if (n > 0) {
      qr.compute(C.bottomRows(p - rho).transpose());
      const Eigen::Index k = std::min(n, p - rho);
      while (mu < k && std::abs(qr.matrixQR()(mu, mu)) > tol) ++mu;
    }
    if (mu == 0) {  // the rows [C1, 0] are zero rows of the pencil: no zeros, drop them
      C = Matrix(C.topRows(rho));
      D = Matrix(D.topRows(rho));
      continue;
    }
    if (p == 1) r.gain *= qr.matrixQR()(0, 0);  // C Q = [R(0,0), 0, ..., 0]
    const auto H = qr.householderQ();
    A.applyOnTheLeft(H.adjoint());
    A.applyOnTheRight(H);
    B.applyOnTheLeft(H.adjoint());
    Matrix C2 = C.topRows(rho);
    C2.applyOnTheRight(H);
    const Eigen::Index nr = n - mu;
    Matrix Cn(mu + rho, nr), Dn(mu + rho, m);
    Cn << A.topRightCorner(mu, nr), C2.rightCols(nr);
    Dn << B.topRows(mu), D.topRows(rho);
    A = Matrix(A.bottomRightCorner(nr, nr));
    B = Matrix(B.bottomRows(nr));
    C = std::move(Cn);
    D = std::move(Dn);
    ++r.steps;
  }
  r.A = std::move(A);
  r.B = std::move(B);
  r.C = std::move(C);
  r.D = std::move(D);
  return r;
}

// Generalized eigenvalues of the regular pencil (T, E) by dggev; infinite ones (beta = 0) dropped.
CVector generalized_eigenvalues(Matrix T, Matrix E) {
  const Eigen::Index n = T.rows();
  if (n == 0) return CVector(0);
  Vector ar(n), ai(n), be(n);
  double dummy = 0.0;
  const auto nn = static_cast<lapack_int>(n);
  const lapack_int info = LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', nn, T.data(), nn, E.data(), nn, ar.data(),
                                        ai.data(), be.data(), &dummy, 1, &dummy, 1);
  if (info != 0)
    throw NoSolution(fmt::format("zeros: the QZ iteration did not converge (dggev info {})", info));
  // A complex pair comes as consecutive entries (positive imaginary part first) whose betas may
  // differ in the last bits: the second is stored as the exact conjugate of the first.
  std::vector<Complex> out;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (be(i) == 0.0) continue;
    const Complex z(ar(i) / be(i), ai(i) / be(i));
    out.push_back(z);
    if (ai(i) > 0.0 && i + 1 < n && be(i + 1) != 0.0) {
      out.push_back(std::conj(z));
      ++i;
    }
  }
  return Eigen::Map<const CVector>(out.data(), static_cast<Eigen::Index>(out.size()));
}

}  // namespace

MarkovLead markov_lead(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D) {
  check_sizes(A, B, C, D);
  if (B.cols() != 1 || C.rows() != 1) {
    throw DimensionError(
        fmt::format("markov_lead needs a single-input single-output model, got {} outputs x {} inputs",
                    C.rows(), B.cols()));
  }
  const Balanced b = balance_states(A, B, C);
  const Reduced r = reduce(b.A, b.B, b.C, D, pencil_tolerance(b.A, b.B, b.C, D));
  if (r.C.rows() == 0) return {-1, 0.0};  // the output was eliminated: G = 0
  return {r.steps, r.gain * r.D(0, 0)};
}

CVector invariant_zeros(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D) {
  check_sizes(A, B, C, D);
  const Balanced b = balance_states(A, B, C);
  const double tol = pencil_tolerance(b.A, b.B, b.C, D);
  // D of full row rank, then (on the dual system) of full column rank: square and invertible.
  const Reduced r1 = reduce(b.A, b.B, b.C, D, tol);
  const Reduced r2 = reduce(r1.A.transpose(), r1.C.transpose(), r1.B.transpose(), r1.D.transpose(), tol);
  const Eigen::Index nf = r2.A.rows(), mf = r2.D.rows();
  if (nf == 0) return CVector(0);
  if (r2.D.cols() != mf) {  // the two reductions leave D square (Emami-Naeini & Van Dooren, §4)
    throw NoSolution(
        fmt::format("zeros: the reduced pencil has a {}x{} D, not a square one", r2.D.cols(), mf));
  }
  // System (Af, Bf, Cf, Df) = (r2.A', r2.C', r2.B', r2.D'). With [Cf Df] Q = [R', 0] (QR of its
  // transpose), the last nf columns of Q span its null space and the zeros are the eigenvalues of
  // ([Af Bf] Q2, [I 0] Q2), Q2 = those columns.
  Matrix M(nf + mf, mf);  // [Cf Df]' = [Bd; Dd] of the dual
  M << r2.B, r2.D;
  const Eigen::HouseholderQR<Matrix> qr(M);
  Matrix T(nf, nf + mf), E = Matrix::Zero(nf, nf + mf);
  T << r2.A.transpose(), r2.C.transpose();
  E.leftCols(nf).setIdentity();
  T.applyOnTheRight(qr.householderQ());
  E.applyOnTheRight(qr.householderQ());
  CVector z = generalized_eigenvalues(T.rightCols(nf), E.rightCols(nf));
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (std::abs(z(i).imag()) <= 1e-12 * std::abs(z(i))) z(i) = z(i).real();
  }
  return z;
}

}  // namespace motobalance::lti
