// Continuous and discrete algebraic Riccati equations: ordered Schur / QZ on the Hamiltonian
// matrix and the compressed symplectic pencil, then Newton polishing.
#include "motobalance/design/riccati.hpp"

#include <fmt/format.h>
#include <lapacke.h>

#include <cmath>
#include <limits>

#include "detail.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::design {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// An eigenvalue within this relative distance of the stability boundary (imaginary axis, unit
// circle) counts as on it: no stabilizing solution. Eigenvalues of a Hamiltonian on the axis
// come in Jordan blocks, which rounding splits by O(sqrt(eps)), hence a loose threshold.
constexpr double kBoundaryTol = 1e-8;
constexpr int kMaxNewtonSteps = 4;

lapack_logical select_left_half(const double* wr, const double* /*wi*/) { return *wr < 0.0 ? 1 : 0; }

lapack_logical select_inside_unit_circle(const double* ar, const double* ai, const double* beta) {
  return std::hypot(*ar, *ai) < std::abs(*beta) ? 1 : 0;
}

Matrix zero_cross(const MatrixRef& B) { return Matrix::Zero(B.rows(), B.cols()); }

// Gains and residuals of the two equations.
Matrix gain_c(const MatrixRef& B, const MatrixRef& R, const MatrixRef& N, const MatrixRef& S) {
  return R.llt().solve(B.transpose() * S + N.transpose());
}
Matrix gain_d(const MatrixRef& A, const MatrixRef& B, const MatrixRef& R, const MatrixRef& N,
              const MatrixRef& S) {
  const Matrix W = detail::symmetrize(R + B.transpose() * S * B);
  return W.ldlt().solve(B.transpose() * S * A + N.transpose());
}

struct Residual {
  Matrix res;
  double scale = 0.0;
  double relative() const { return scale > 0.0 ? res.norm() / scale : res.norm(); }
};

Residual residual_c(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                    const MatrixRef& N, const MatrixRef& S) {
  const Matrix T1 = A.transpose() * S;
  const Matrix SBN = S * B + N;
  const Matrix T3 = SBN * R.llt().solve(SBN.transpose());
  Residual r;
  r.res = detail::symmetrize(T1 + T1.transpose() - T3 + Q);
  r.scale = 2.0 * T1.norm() + T3.norm() + Q.norm();
  return r;
}

Residual residual_d(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                    const MatrixRef& N, const MatrixRef& S) {
  const Matrix T1 = A.transpose() * S * A;
  const Matrix ASBN = A.transpose() * S * B + N;
  const Matrix W = detail::symmetrize(R + B.transpose() * S * B);
  const Matrix T3 = ASBN * W.ldlt().solve(ASBN.transpose());
  Residual r;
  r.res = detail::symmetrize(T1 - S - T3 + Q);
  r.scale = T1.norm() + S.norm() + T3.norm() + Q.norm();
  return r;
}

// S = V2 V1^{-1} from a basis [V1; V2] (2n x n) of the stable subspace, after re-orthonormalizing
// the basis so that the singularity test of V1 is scale-free.
Matrix solution_from_basis(const Matrix& V, std::string_view what) {
  const Eigen::Index n = V.cols();
  const Matrix Qv = Eigen::HouseholderQR<Matrix>(V).householderQ() * Matrix::Identity(V.rows(), n);
  const Matrix V1 = Qv.topRows(n), V2 = Qv.bottomRows(n);
  const Eigen::JacobiSVD<Matrix> svd(V1);
  const double smin = svd.singularValues()(n - 1);
  if (!(smin > 1e3 * static_cast<double>(n) * kEps)) {
    throw NoSolution(
        fmt::format("{}: no stabilizing solution: the stable subspace has a singular first block (smallest "
                    "singular value {:.3g}); (A, B) is not stabilizable",
                    what, smin));
  }
  // S = V2 V1^{-1}  <=>  V1' S' = V2'.
  return detail::symmetrize(V1.transpose().fullPivLu().solve(V2.transpose()).transpose());
}

void require_stable(const CVector& poles, bool discrete, std::string_view what) {
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const bool ok = discrete ? std::abs(poles(i)) < 1.0 : poles(i).real() < 0.0;
    if (!ok) {
      throw NoSolution(
          fmt::format("{}: no stabilizing solution: the computed closed loop has the pole {:.6g}{:+.6g}i {}",
                      what, poles(i).real(), poles(i).imag(),
                      discrete ? "on or outside the unit circle" : "in the closed right half-plane"));
    }
  }
}

}  // namespace

double care_residual(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                     const MatrixRef& N, const MatrixRef& S) {
  return residual_c(A, B, Q, R, N, S).relative();
}

double dare_residual(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                     const MatrixRef& N, const MatrixRef& S) {
  return residual_d(A, B, Q, R, N, S).relative();
}

RiccatiResult care(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R) {
  return care(A, B, Q, R, zero_cross(B));
}

RiccatiResult care(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                   const MatrixRef& N) {
  detail::check_riccati_data(A, B, Q, R, N);
  const Eigen::Index n = A.rows();
  const lapack_int n2 = static_cast<lapack_int>(2 * n);

  // Hamiltonian of the equation with the cross term folded into A and Q.
  const Eigen::LLT<Matrix> llt(R);
  const Matrix RiNt = llt.solve(N.transpose());
  const Matrix At = A - B * RiNt;
  const Matrix G = detail::symmetrize(B * llt.solve(B.transpose()));
  const Matrix Qt = detail::symmetrize(Q - N * RiNt);
  Matrix H(2 * n, 2 * n);
  H << At, -G, -Qt, -At.transpose();

  lapack_int ilo = 0, ihi = 0;
  Vector bal(2 * n);
  if (LAPACKE_dgebal(LAPACK_COL_MAJOR, 'B', n2, H.data(), n2, &ilo, &ihi, bal.data()) != 0) {
    throw NoSolution("care: balancing the Hamiltonian failed");
  }
  const double hnorm = H.norm();

  Matrix U(2 * n, 2 * n);
  Vector wr(2 * n), wi(2 * n);
  lapack_int sdim = 0;
  const lapack_int info = LAPACKE_dgees(LAPACK_COL_MAJOR, 'V', 'S', select_left_half, n2, H.data(), n2, &sdim,
                                        wr.data(), wi.data(), U.data(), n2);
  if (info != 0) {
    throw NoSolution(
        fmt::format("care: the ordered Schur form of the Hamiltonian failed (dgees info {})", info));
  }
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (std::abs(wr(i)) <= kBoundaryTol * hnorm) {
      throw NoSolution(fmt::format(
          "care: no stabilizing solution: the Hamiltonian has the eigenvalue {:.3g}{:+.3g}i on the "
          "imaginary axis ((A, B) has an uncontrollable or (A, Q) an unobservable mode on the axis)",
          wr(i), wi(i)));
    }
  }
  if (sdim != static_cast<lapack_int>(n)) {
    throw NoSolution(fmt::format(
        "care: no stabilizing solution: the Hamiltonian has {} stable eigenvalues, not {}", sdim, n));
  }
  Matrix V = U.leftCols(n);
  LAPACKE_dgebak(LAPACK_COL_MAJOR, 'B', 'R', n2, ilo, ihi, bal.data(), static_cast<lapack_int>(n), V.data(),
                 n2);
  Matrix S = solution_from_basis(V, "care");

  // Newton (Kleinman) polishing: (A - BK)' dS + dS (A - BK) = -Res(S).
  Residual res = residual_c(A, B, Q, R, N, S);
  for (int step = 0; step < kMaxNewtonSteps && res.relative() > 4.0 * kEps; ++step) {
    const Matrix Ac = A - B * gain_c(B, R, N, S);
    Matrix dS;
    try {
      dS = detail::lyapunov_continuous(Ac, -res.res);
    } catch (const NoSolution&) {
      break;
    }
    const Matrix S1 = detail::symmetrize(S + dS);
    const Residual r1 = residual_c(A, B, Q, R, N, S1);
    if (!(r1.relative() < 0.5 * res.relative())) break;
    S = S1;
    res = r1;
  }

  RiccatiResult out;
  out.S = S;
  out.K = gain_c(B, R, N, S);
  out.closed_loop_poles = detail::eigenvalues(A - B * out.K);
  out.residual = res.relative();
  require_stable(out.closed_loop_poles, false, "care");
  return out;
}

RiccatiResult dare(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R) {
  return dare(A, B, Q, R, zero_cross(B));
}

RiccatiResult dare(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                   const MatrixRef& N) {
  detail::check_riccati_data(A, B, Q, R, N);
  const Eigen::Index n = A.rows(), m = B.cols();
  const Eigen::Index nt = 2 * n + m;
  const lapack_int n2 = static_cast<lapack_int>(2 * n);

  // Extended pencil F - z E acting on [x; lambda; u].
  Matrix F = Matrix::Zero(nt, nt), E = Matrix::Zero(nt, nt);
  F.block(0, 0, n, n) = A;
  F.block(0, 2 * n, n, m) = B;
  F.block(n, 0, n, n) = -Q;
  F.block(n, n, n, n).setIdentity();
  F.block(n, 2 * n, n, m) = -N;
  F.block(2 * n, 0, m, n) = N.transpose();
  F.block(2 * n, 2 * n, m, m) = R;
  E.block(0, 0, n, n).setIdentity();
  E.block(n, n, n, n) = A.transpose();
  E.block(2 * n, n, m, n) = -B.transpose();

  // Compress away the u columns: an orthogonal W with W' [B; -N; R] = [*; 0].
  const Matrix Wm = F.rightCols(m);
  const Matrix W = Eigen::HouseholderQR<Matrix>(Wm).householderQ();
  Matrix F2 = (W.transpose() * F).bottomLeftCorner(2 * n, 2 * n);
  Matrix E2 = (W.transpose() * E).bottomLeftCorner(2 * n, 2 * n);

  lapack_int ilo = 0, ihi = 0;
  Vector lscale(2 * n), rscale(2 * n);
  if (LAPACKE_dggbal(LAPACK_COL_MAJOR, 'P', n2, F2.data(), n2, E2.data(), n2, &ilo, &ihi, lscale.data(),
                     rscale.data()) != 0) {
    throw NoSolution("dare: balancing the symplectic pencil failed");
  }

  Matrix Z(2 * n, 2 * n);
  Vector ar(2 * n), ai(2 * n), be(2 * n);
  double dummy = 0.0;
  lapack_int sdim = 0;
  const lapack_int info =
      LAPACKE_dgges(LAPACK_COL_MAJOR, 'N', 'V', 'S', select_inside_unit_circle, n2, F2.data(), n2, E2.data(),
                    n2, &sdim, ar.data(), ai.data(), be.data(), &dummy, 1, Z.data(), n2);
  if (info != 0) {
    throw NoSolution(
        fmt::format("dare: the ordered QZ form of the symplectic pencil failed (dgges info {})", info));
  }
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const double a = std::hypot(ar(i), ai(i)), b = std::abs(be(i));
    if (std::abs(a - b) <= kBoundaryTol * std::max(a, b)) {
      throw NoSolution(fmt::format(
          "dare: no stabilizing solution: the symplectic pencil has the eigenvalue {:.6g}{:+.6g}i on the "
          "unit circle ((A, B) has an uncontrollable or (A, Q) an unobservable mode on the circle)",
          ar(i) / be(i), ai(i) / be(i)));
    }
  }
  if (sdim != static_cast<lapack_int>(n)) {
    throw NoSolution(
        fmt::format("dare: no stabilizing solution: the symplectic pencil has {} eigenvalues inside the unit "
                    "circle, not {}",
                    sdim, n));
  }
  Matrix V = Z.leftCols(n);
  LAPACKE_dggbak(LAPACK_COL_MAJOR, 'P', 'R', n2, ilo, ihi, lscale.data(), rscale.data(),
                 static_cast<lapack_int>(n), V.data(), n2);
  Matrix S = solution_from_basis(V, "dare");

  // Newton (Hewer) polishing: Ac' dS Ac - dS = -Res(S), mapped by the Cayley transform
  // F = (Ac - I)(Ac + I)^{-1} to the Lyapunov equation F' dS + dS F = -2 (Ac + I)^{-T} Res (Ac + I)^{-1}.
  Residual res = residual_d(A, B, Q, R, N, S);
  const Matrix I = Matrix::Identity(n, n);
  for (int step = 0; step < kMaxNewtonSteps && res.relative() > 4.0 * kEps; ++step) {
    const Matrix Ac = A - B * gain_d(A, B, R, N, S);
    const Eigen::PartialPivLU<Matrix> lu(Ac + I);
    const Matrix Fc = (Ac - I) * lu.inverse();
    const Matrix Minv = lu.inverse();
    Matrix dS;
    try {
      dS = detail::lyapunov_continuous(Fc, -2.0 * Minv.transpose() * res.res * Minv);
    } catch (const NoSolution&) {
      break;
    }
    const Matrix S1 = detail::symmetrize(S + dS);
    const Residual r1 = residual_d(A, B, Q, R, N, S1);
    if (!(r1.relative() < 0.5 * res.relative())) break;
    S = S1;
    res = r1;
  }

  RiccatiResult out;
  out.S = S;
  out.K = gain_d(A, B, R, N, S);
  out.closed_loop_poles = detail::eigenvalues(A - B * out.K);
  out.residual = res.relative();
  require_stable(out.closed_loop_poles, true, "dare");
  return out;
}

}  // namespace motobalance::design
