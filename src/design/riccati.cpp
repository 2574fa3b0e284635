// Continuous and discrete algebraic Riccati equations: scaling, ordered Schur / QZ on the
// Hamiltonian matrix and the compressed symplectic pencil, Newton refinement, and acceptance by
// the count of stable eigenvalues, the conditioning of the subspace basis and the residual.
#include "motobalance/design/riccati.hpp"

#include <fmt/format.h>
#include <lapacke.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "detail.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::design {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// A candidate whose relative residual is still above this after refinement solves no nearby
// equation: the stable subspace was not separated from the unstable one.
constexpr double kResidualTol = 1e-8;
constexpr int kMaxNewtonSteps = 8;
// Relative to ||S||_F, the negative eigenvalue that rounding can give a semidefinite S.
constexpr double kSemidefiniteTol = 1e-10;

lapack_logical select_inside_unit_circle(const double* ar, const double* ai, const double* beta) {
  return std::hypot(*ar, *ai) < std::abs(*beta) ? 1 : 0;
}
// dgges returns beta >= 0: a finite eigenvalue in the open left half-plane has ar < 0 < beta.
lapack_logical select_left_half_plane(const double* ar, const double* /*ai*/, const double* beta) {
  return *beta > 0.0 && *ar < 0.0 ? 1 : 0;
}

Matrix zero_cross(const MatrixRef& B) { return Matrix::Zero(B.rows(), B.cols()); }

// Gains and residuals of the two equations.
// R^-1 X: by Cholesky for the positive definite R of LQ problems, by LU for the indefinite R of
// the H-infinity equations (care_indefinite).
Matrix solve_r(const MatrixRef& R, const Matrix& X) {
  const Eigen::LLT<Matrix> llt(R);
  if (llt.info() == Eigen::Success) return llt.solve(X);
  return R.partialPivLu().solve(X);
}

Matrix gain_c(const MatrixRef& B, const MatrixRef& R, const MatrixRef& N, const MatrixRef& S) {
  return solve_r(R, B.transpose() * S + N.transpose());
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
  const Matrix T3 = SBN * solve_r(R, SBN.transpose());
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

// The data in scaled coordinates x = E x~, u = T u~ (E = diag(e), T = diag(t), powers of two,
// so that scaling and unscaling are exact): A~ = E^-1 A E, B~ = E^-1 B T, Q~ = E Q E,
// R~ = T R T, N~ = E N T. The solutions are related by S~ = E S E and K~ = T^-1 K E.
struct Scaled {
  Matrix A, B, Q, R, N;
  Vector e, t;
};

Scaled scale_problem(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                     const MatrixRef& N, const Vector& e, const Vector& t) {
  Scaled s;
  s.e = e;
  s.t = t;
  const auto E = e.asDiagonal();
  const auto Ei = e.cwiseInverse().asDiagonal();
  const auto T = t.asDiagonal();
  s.A = Ei * A * E;
  s.B = Ei * B * T;
  s.Q = E * Q * E;
  s.R = T * R * T;
  s.N = E * N * T;
  return s;
}

Matrix unscale_solution(const Scaled& s, const Matrix& S) {
  const auto Ei = s.e.cwiseInverse().asDiagonal();
  return Ei * S * Ei;
}
Matrix unscale_gain(const Scaled& s, const Matrix& K) {
  return s.t.asDiagonal() * K * s.e.cwiseInverse().asDiagonal();
}

double nearest_power_of_two(double log2_value) {
  return std::ldexp(1.0, static_cast<int>(std::lround(log2_value)));
}

// Input scaling that brings the diagonal of R~ = T R T into [1/2, 2).
Vector input_scale(const MatrixRef& R) {
  Vector t(R.rows());
  for (Eigen::Index j = 0; j < R.rows(); ++j) t(j) = nearest_power_of_two(-0.5 * std::log2(R(j, j)));
  return t;
}

// Symplectic state scaling from a diagonal balance d (2n) of the Hamiltonian matrix or the
// symplectic pencil: diag(E, E^-1) closest to diag(d) in the logarithm, e_i = sqrt(d_i / d_n+i)
// (the scalings that keep the Hamiltonian structure, Benner, "Symplectic balancing of
// Hamiltonian matrices", SIAM J. Sci. Comput. 22(5), 2001).
Vector symplectic_scale(const Vector& d) {
  const Eigen::Index n = d.size() / 2;
  Vector e(n);
  for (Eigen::Index i = 0; i < n; ++i)
    e(i) = nearest_power_of_two(0.5 * (std::log2(d(i)) - std::log2(d(n + i))));
  return e;
}

// The Hamiltonian H = [A - B R^-1 N', -B R^-1 B'; -(Q - N R^-1 N'), -(A - B R^-1 N')'].
Matrix hamiltonian(const Scaled& s) {
  const Eigen::Index n = s.A.rows();
  const Eigen::LLT<Matrix> llt(s.R);
  const Matrix RiNt = llt.solve(s.N.transpose());
  const Matrix At = s.A - s.B * RiNt;
  const Matrix G = detail::symmetrize(s.B * llt.solve(s.B.transpose()));
  const Matrix Qt = detail::symmetrize(s.Q - s.N * RiNt);
  Matrix H(2 * n, 2 * n);
  H << At, -G, -Qt, -At.transpose();
  return H;
}

// The extended pencil F - z E on [x; lambda; u], compressed to 2n x 2n by an orthogonal W with
// W' [B; -N; R] = [*; 0] (Van Dooren 1981).
void symplectic_pencil(const Scaled& s, Matrix& F2, Matrix& E2) {
  const Eigen::Index n = s.A.rows(), m = s.B.cols(), nt = 2 * n + m;
  Matrix F = Matrix::Zero(nt, nt), E = Matrix::Zero(nt, nt);
  F.block(0, 0, n, n) = s.A;
  F.block(0, 2 * n, n, m) = s.B;
  F.block(n, 0, n, n) = -s.Q;
  F.block(n, n, n, n).setIdentity();
  F.block(n, 2 * n, n, m) = -s.N;
  F.block(2 * n, 0, m, n) = s.N.transpose();
  F.block(2 * n, 2 * n, m, m) = s.R;
  E.block(0, 0, n, n).setIdentity();
  E.block(n, n, n, n) = s.A.transpose();
  E.block(2 * n, n, m, n) = -s.B.transpose();
  const Eigen::HouseholderQR<Matrix> qr(F.rightCols(m));
  const auto Wt = qr.householderQ().transpose();
  F2 = (Wt * F).bottomLeftCorner(2 * n, 2 * n);
  E2 = (Wt * E).bottomLeftCorner(2 * n, 2 * n);
}

// The continuous extended Hamiltonian pencil on [x; lambda; u],
//   [A 0 B; -Q -A' -N; N' B' R] - s [I 0 0; 0 I 0; 0 0 0],
// compressed to 2n x 2n as symplectic_pencil (Van Dooren 1981). R is never inverted, so the
// eigenvalues of a problem with a small R keep their accuracy where those of H (with B R^-1 B')
// do not.
void hamiltonian_pencil(const Scaled& s, Matrix& F2, Matrix& E2) {
  const Eigen::Index n = s.A.rows(), m = s.B.cols(), nt = 2 * n + m;
  Matrix F = Matrix::Zero(nt, nt), E = Matrix::Zero(nt, nt);
  F.block(0, 0, n, n) = s.A;
  F.block(0, 2 * n, n, m) = s.B;
  F.block(n, 0, n, n) = -s.Q;
  F.block(n, n, n, n) = -s.A.transpose();
  F.block(n, 2 * n, n, m) = -s.N;
  F.block(2 * n, 0, m, n) = s.N.transpose();
  F.block(2 * n, n, m, n) = s.B.transpose();
  F.block(2 * n, 2 * n, m, m) = s.R;
  E.block(0, 0, 2 * n, 2 * n).setIdentity();
  const Eigen::HouseholderQR<Matrix> qr(F.rightCols(m));
  const auto Wt = qr.householderQ().transpose();
  F2 = (Wt * F).bottomLeftCorner(2 * n, 2 * n);
  E2 = (Wt * E).bottomLeftCorner(2 * n, 2 * n);
}

// A compressed pencil in scaled coordinates: `build` makes it from the data scaled by (e, t);
// the state scaling e is the symplectic part of dggbal's balance of the pencil of the data
// scaled in the inputs only.
using PencilBuilder = void (*)(const Scaled&, Matrix&, Matrix&);
Scaled balance_pencil(PencilBuilder build, const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q,
                      const MatrixRef& R, const MatrixRef& N, const Vector& t) {
  const Eigen::Index n = A.rows();
  const lapack_int n2 = static_cast<lapack_int>(2 * n);
  Matrix F2, E2;
  build(scale_problem(A, B, Q, R, N, Vector::Ones(n), t), F2, E2);
  Vector lscale = Vector::Ones(2 * n), rscale = Vector::Ones(2 * n);
  lapack_int ilo = 0, ihi = 0;
  if (LAPACKE_dggbal(LAPACK_COL_MAJOR, 'S', n2, F2.data(), n2, E2.data(), n2, &ilo, &ihi, lscale.data(),
                     rscale.data()) != 0) {
    rscale.setOnes();
  }
  return scale_problem(A, B, Q, R, N, symplectic_scale(rscale), t);
}

// The generalized real Schur form of F - z E with the eigenvalues `select` accepts first
// (dgges); `what` names the pencil in the error.
struct OrderedQz {
  Matrix Z;  // right Schur vectors
  Vector ar, ai, be;
  lapack_int selected = 0;
};
OrderedQz ordered_qz(Matrix F, Matrix E, LAPACK_D_SELECT3 select, std::string_view what) {
  const Eigen::Index n2 = F.rows();
  const lapack_int ld = static_cast<lapack_int>(n2);
  OrderedQz q{Matrix(n2, n2), Vector(n2), Vector(n2), Vector(n2), 0};
  double dummy = 0.0;
  const lapack_int info =
      LAPACKE_dgges(LAPACK_COL_MAJOR, 'N', 'V', 'S', select, ld, F.data(), ld, E.data(), ld, &q.selected,
                    q.ar.data(), q.ai.data(), q.be.data(), &dummy, 1, q.Z.data(), ld);
  if (info != 0) {
    throw NoSolution(fmt::format("{}: the ordered QZ form failed (dgges info {})", what, info));
  }
  return q;
}

// Selection of the n leftmost eigenvalues of a real Schur form (a complex pair counts twice and
// is taken whole); empty when the n-th and (n+1)-th are the two halves of one pair.
std::vector<lapack_logical> leftmost(const Vector& wr, const Vector& wi, Eigen::Index n) {
  const Eigen::Index n2 = wr.size();
  std::vector<Eigen::Index> first;  // first index of each 1x1 or 2x2 block
  for (Eigen::Index i = 0; i < n2; i += (wi(i) != 0.0 ? 2 : 1)) first.push_back(i);
  std::stable_sort(first.begin(), first.end(), [&](Eigen::Index a, Eigen::Index b) { return wr(a) < wr(b); });
  std::vector<lapack_logical> select(static_cast<size_t>(n2), 0);
  Eigen::Index count = 0;
  for (const Eigen::Index i : first) {
    if (count == n) break;
    const Eigen::Index size = wi(i) != 0.0 ? 2 : 1;
    if (count + size > n) return {};
    for (Eigen::Index k = 0; k < size; ++k) select[static_cast<size_t>(i + k)] = 1;
    count += size;
  }
  return select;
}

// The eigenvalue closest to the stability boundary, relative to its modulus: for the imaginary
// axis |Re l| / |l|, for the unit circle ||l| - 1|. Values (ar + i ai) / be; be = 1 for a matrix.
struct Nearest {
  Complex value;
  double distance = std::numeric_limits<double>::infinity();  // |Re l| or ||l| - 1|
  double relative = std::numeric_limits<double>::infinity();  // |Re l| / |l| or ||l| - 1|
};

Nearest nearest_to_boundary(const Vector& ar, const Vector& ai, const Vector& be, bool discrete) {
  Nearest best;
  for (Eigen::Index i = 0; i < ar.size(); ++i) {
    if (be(i) == 0.0) continue;  // infinite eigenvalue of the pencil
    const Complex l(ar(i) / be(i), ai(i) / be(i));
    const double dist = discrete ? std::abs(std::abs(l) - 1.0) : std::abs(l.real());
    const double rel = discrete ? dist : (std::abs(l) > 0.0 ? dist / std::abs(l) : 0.0);
    if (rel < best.relative || (rel == best.relative && dist < best.distance)) best = Nearest{l, dist, rel};
  }
  return best;
}

std::string describe(const Nearest& p, bool discrete) {
  if (!std::isfinite(p.distance)) return "no finite eigenvalue";
  if (discrete) {
    return fmt::format("the eigenvalue closest to the unit circle is {:.6g}{:+.6g}i (||z| - 1| = {:.3g})",
                       p.value.real(), p.value.imag(), p.distance);
  }
  return fmt::format(
      "the eigenvalue closest to the imaginary axis is {:.6g}{:+.6g}i (|Re| = {:.3g}, |Re| / |s| = {:.3g})",
      p.value.real(), p.value.imag(), p.distance, p.relative);
}

// S~ = V2 V1^-1 from an orthonormal basis [V1; V2] (2n x n) of the stable subspace. V1 is
// singular to working precision (reciprocal condition number below eps, the test of SLICOT
// SB02OD and SciPy) when (A, B) is not stabilizable; a large but well-determined S (a weakly
// controllable unstable mode) has an ill-conditioned V1 and is accepted, the residual and the
// closed loop are checked after refinement.
Matrix solution_from_basis(const Matrix& V, std::string_view what, const std::string& boundary) {
  const Eigen::Index n = V.cols();
  const Eigen::PartialPivLU<Matrix> lu(V.topRows(n).transpose());
  const double rcond = lu.rcond();
  if (!(rcond > kEps)) {
    throw NoSolution(fmt::format(
        "{}: no stabilizing solution: the basis of the stable subspace has a singular first block "
        "(reciprocal condition number {:.3g}), so (A, B) is not stabilizable; {}",
        what, rcond, boundary));
  }
  // S = V2 V1^{-1}  <=>  V1' S' = V2'.
  Matrix S = detail::symmetrize(lu.solve(V.bottomRows(n).transpose()).transpose());
  if (!S.allFinite()) {
    throw NoSolution(
        fmt::format("{}: no stabilizing solution: the basis of the stable subspace has a singular first "
                    "block, so (A, B) is "
                    "not stabilizable; {}",
                    what, boundary));
  }
  return S;
}

// Newton refinement: each step solves the Lyapunov (continuous, Kleinman 1968) or Stein
// (discrete, Hewer 1971) equation of the current closed loop for the correction. A small relative
// residual does not mean an accurate S when the equation is ill conditioned (closed-loop poles near
// the boundary): an error along a direction the residual hardly sees (e.g. a multiple of I for a
// rotation A, where A'E + EA = 0) leaves the residual at roundoff. So the steps go on while they
// still change S (beyond eps ||S||) and keep the residual at or below max(its value, roundoff);
// each step against the exact data (the residual of A, B, Q, R, N, not of the Hamiltonian's
// rounded basis) removes what the subspace computation lost.
template <typename ResidualFn, typename StepFn>
Matrix refine(Matrix S, ResidualFn residual, StepFn step) {
  Residual res = residual(S);
  for (int k = 0; k < kMaxNewtonSteps; ++k) {
    Matrix dS;
    try {
      dS = step(S, res.res);
    } catch (const NoSolution&) {
      break;
    }
    if (!dS.allFinite() || dS.norm() <= kEps * S.norm()) break;
    const Matrix S1 = detail::symmetrize(S + dS);
    const Residual r1 = residual(S1);
    if (!(r1.relative() <= std::max(res.relative(), 4.0 * kEps))) break;
    S = S1;
    res = r1;
  }
  return S;
}

void require_solution(const RiccatiResult& r, bool discrete, std::string_view what,
                      const std::string& boundary, bool semidefinite = true) {
  for (Eigen::Index i = 0; i < r.closed_loop_poles.size(); ++i) {
    const Complex p = r.closed_loop_poles(i);
    const bool ok = discrete ? std::abs(p) < 1.0 : p.real() < 0.0;
    if (!ok) {
      throw NoSolution(fmt::format(
          "{}: no stabilizing solution: the computed closed loop has the pole {:.6g}{:+.6g}i {}; {}", what,
          p.real(), p.imag(), discrete ? "on or outside the unit circle" : "in the closed right half-plane",
          boundary));
    }
  }
  // With [Q N; N' R] >= 0 the stabilizing solution is positive semidefinite; an indefinite
  // candidate with a stable closed loop comes from eigenvalues that rounding put on the wrong side.
  const double snorm = r.S.norm();
  if (semidefinite && snorm > 0.0) {
    const double lo = Eigen::SelfAdjointEigenSolver<Matrix>(r.S, Eigen::EigenvaluesOnly).eigenvalues()(0);
    if (lo < -kSemidefiniteTol * snorm) {
      throw NoSolution(
          fmt::format("{}: no stabilizing solution: the candidate is not positive semidefinite (eigenvalue "
                      "{:.3g}, ||S|| = "
                      "{:.3g}): eigenvalues lie within rounding of the {}; {}",
                      what, lo, snorm, discrete ? "unit circle" : "imaginary axis", boundary));
    }
  }
  if (!(r.residual <= kResidualTol)) {
    throw NoSolution(
        fmt::format("{}: no stabilizing solution: the stable subspace does not define one (relative residual "
                    "{:.3g} after "
                    "refinement): eigenvalues lie within rounding of the {}; {}",
                    what, r.residual, discrete ? "unit circle" : "imaginary axis", boundary));
  }
}

// A stable-subspace solution before refinement, with the description of the eigenvalue closest
// to the stability boundary that every refusal names.
struct Candidate {
  Scaled scaled;  // the coordinates S is in
  Matrix S;
  std::string boundary;
};

// eq. (4.18) by Laub's method: the real Schur form of H, its n leftmost eigenvalues moved to the
// top (dtrsen), S = U21 U11^-1. Rounding can put eigenvalues very close to the axis on its wrong
// side; the n leftmost are still the stable half of a Hamiltonian spectrum, and the closed loop
// and the residual decide afterwards.
Candidate care_schur(const Scaled& s) {
  const Eigen::Index n = s.A.rows();
  const lapack_int n2 = static_cast<lapack_int>(2 * n);
  Matrix H = hamiltonian(s);
  Matrix U(2 * n, 2 * n);
  Vector wr(2 * n), wi(2 * n);
  lapack_int sdim = 0;
  lapack_int info = LAPACKE_dgees(LAPACK_COL_MAJOR, 'V', 'N', nullptr, n2, H.data(), n2, &sdim, wr.data(),
                                  wi.data(), U.data(), n2);
  if (info != 0) {
    throw NoSolution(fmt::format("care: the Schur form of the Hamiltonian failed (dgees info {})", info));
  }
  std::string boundary = describe(nearest_to_boundary(wr, wi, Vector::Ones(2 * n), false), false);
  const Eigen::Index stable = (wr.array() < 0.0).count();
  if (stable != n) {
    boundary += fmt::format("; {} of the 2n = {} Hamiltonian eigenvalues are in the open left half-plane",
                            stable, 2 * n);
  }
  std::vector<lapack_logical> select = leftmost(wr, wi, n);
  if (select.empty()) {
    throw NoSolution(fmt::format(
        "care: no stabilizing solution: the n = {} leftmost Hamiltonian eigenvalues split a complex pair "
        "((A, B) has an uncontrollable or (A, Q) an unobservable mode on the imaginary axis); {}",
        n, boundary));
  }
  lapack_int msel = 0;
  double s_unused = 0.0, sep_unused = 0.0;
  // The _work interface with explicit workspace: LAPACKE_dtrsen's own workspace query writes to
  // an integer workspace it does not allocate for job 'N'.
  std::vector<double> work(static_cast<size_t>(2 * n));
  lapack_int iwork = 0;
  info = LAPACKE_dtrsen_work(LAPACK_COL_MAJOR, 'N', 'V', select.data(), n2, H.data(), n2, U.data(), n2,
                             wr.data(), wi.data(), &msel, &s_unused, &sep_unused, work.data(),
                             static_cast<lapack_int>(work.size()), &iwork, 1);
  if (info != 0) {
    throw NoSolution(
        fmt::format("care: no stabilizing solution: reordering the Schur form failed (dtrsen info {}: "
                    "eigenvalues too close "
                    "to separate); {}",
                    info, boundary));
  }
  return Candidate{s, solution_from_basis(U.leftCols(n), "care", boundary), boundary};
}

// The result in the original coordinates from the solution S in the scaled ones `s` (dare's
// equation when `discrete`, else care's): its gain, the closed loop's poles and the residual of
// the original equation, refused (require_solution) unless the closed loop is stable.
RiccatiResult checked_result(const Scaled& s, const Matrix& S, bool discrete, const MatrixRef& A,
                             const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R, const MatrixRef& N,
                             std::string_view what, const std::string& boundary, bool semidefinite = true) {
  RiccatiResult out;
  out.K = unscale_gain(s, discrete ? gain_d(s.A, s.B, s.R, s.N, S) : gain_c(s.B, s.R, s.N, S));
  out.S = unscale_solution(s, S);
  out.closed_loop_poles = detail::eigenvalues(A - B * out.K);
  out.residual = (discrete ? residual_d(A, B, Q, R, N, out.S) : residual_c(A, B, Q, R, N, out.S)).relative();
  require_solution(out, discrete, what, boundary, semidefinite);
  return out;
}

// Checks the data (detail::check_riccati_data); the result of the problem without states (a 0 x 0
// S, an m x 0 K), or nothing when there is an equation to solve.
std::optional<RiccatiResult> checked_empty(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q,
                                           const MatrixRef& R, const MatrixRef& N) {
  detail::check_riccati_data(A, B, Q, R, N);
  if (A.rows() != 0) return std::nullopt;
  return RiccatiResult{Matrix(0, 0), Matrix(B.cols(), 0), CVector(0), 0.0};
}

// How a pencil's refusal is told: "<what>: no stabilizing solution: <pencil> has k eigenvalues
// <region>, not n<hint>; <boundary>".
struct PencilNames {
  std::string_view what, pencil, region, hint;
};

// A solution in the scaled coordinates and the eigenvalue nearest the stability boundary.
struct PencilSolution {
  Matrix S;
  std::string boundary;
};

// The stabilizing solution of the pencil `build` makes of `s` by ordered QZ, the eigenvalues
// `select` picks (the stable ones, n of them when a solution exists) first, S = Z21 Z11^-1.
PencilSolution solve_pencil(const Scaled& s, Eigen::Index n, PencilBuilder build, LAPACK_D_SELECT3 select,
                            bool discrete, const PencilNames& names) {
  Matrix F2, E2;
  build(s, F2, E2);
  const OrderedQz q =
      ordered_qz(std::move(F2), std::move(E2), select, fmt::format("{}: {}", names.what, names.pencil));
  const lapack_int sdim = q.selected;
  std::string boundary = describe(nearest_to_boundary(q.ar, q.ai, q.be, discrete), discrete);
  if (sdim != static_cast<lapack_int>(n)) {
    throw NoSolution(fmt::format("{}: no stabilizing solution: {} has {} eigenvalues {}, not {}{}; {}",
                                 names.what, names.pencil, sdim, names.region, n, names.hint, boundary));
  }
  Matrix S = solution_from_basis(q.Z.leftCols(n), names.what, boundary);
  return PencilSolution{std::move(S), std::move(boundary)};
}

// The same subspace from the compressed extended pencil (hamiltonian_pencil) by ordered QZ
// (dgges, left half-plane first), S = Z21 Z11^-1; the states scaled by the symplectic part of
// dggbal's balance of the pencil, the inputs not scaled (an input scaling that brings a tiny R
// to 1 inflates B and costs the small eigenvalues the accuracy the pencil is there to keep).
Candidate care_pencil(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                      const MatrixRef& N) {
  const Scaled s = balance_pencil(hamiltonian_pencil, A, B, Q, R, N, Vector::Ones(B.cols()));
  PencilSolution p = solve_pencil(s, A.rows(), hamiltonian_pencil, select_left_half_plane, false,
                                  {"care", "the Hamiltonian pencil", "in the open left half-plane", ""});
  return Candidate{s, std::move(p.S), std::move(p.boundary)};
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

RiccatiResult detail::care_indefinite(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q,
                                      const MatrixRef& R, const MatrixRef& N, std::string_view what) {
  const Eigen::Index n = A.rows();
  if (n == 0) return RiccatiResult{Matrix(0, 0), Matrix(B.cols(), 0), CVector(0), 0.0};
  // The extended pencil never inverts R, whatever its inertia; Newton's step is the same Lyapunov
  // equation of the closed loop (the Fréchet derivative of the Riccati map does not involve R's sign).
  Candidate c = care_pencil(A, B, Q, R, N);
  const Scaled& s = c.scaled;
  const Matrix S = refine(
      std::move(c.S), [&](const Matrix& X) { return residual_c(s.A, s.B, s.Q, s.R, s.N, X); },
      [&](const Matrix& X, const Matrix& res) {
        return detail::lyapunov_continuous(s.A - s.B * gain_c(s.B, s.R, s.N, X), -res);
      });
  return checked_result(s, S, false, A, B, Q, R, N, what, c.boundary, false);
}

RiccatiResult care(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R) {
  return care(A, B, Q, R, zero_cross(B));
}

RiccatiResult care(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                   const MatrixRef& N) {
  if (std::optional<RiccatiResult> none = checked_empty(A, B, Q, R, N)) return *std::move(none);
  const Eigen::Index n = A.rows();
  const lapack_int n2 = static_cast<lapack_int>(2 * n);

  // Scaling: inputs to a unit-diagonal R, then the symplectic part of LAPACK's balance of H.
  const Vector t = input_scale(R);
  Matrix H = hamiltonian(scale_problem(A, B, Q, R, N, Vector::Ones(n), t));
  Vector d = Vector::Ones(2 * n);
  lapack_int ilo = 0, ihi = 0;
  if (LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', n2, H.data(), n2, &ilo, &ihi, d.data()) != 0) d.setOnes();
  Vector e = symplectic_scale(d);
  {
    // A scalar factor on top, c^4 = ||G~|| / ||Q~||, gives the quadratic and the constant term
    // the same norm (S~ = c^2 E S E); dgebal leaves them apart when A dominates both.
    const Matrix He = hamiltonian(scale_problem(A, B, Q, R, N, e, t));
    const double g = He.topRightCorner(n, n).norm(), q = He.bottomLeftCorner(n, n).norm();
    if (g > 0.0 && q > 0.0) e *= nearest_power_of_two(0.25 * (std::log2(g) - std::log2(q)));
  }
  const Scaled s = scale_problem(A, B, Q, R, N, e, t);
  // Newton (Kleinman) refinement in the scaled coordinates, (A - BK)' dS + dS (A - BK) = -Res(S),
  // and the checks of the result in the original ones.
  const auto finish = [&](Candidate c) {
    const Scaled& s = c.scaled;
    const Matrix S = refine(
        std::move(c.S), [&](const Matrix& X) { return residual_c(s.A, s.B, s.Q, s.R, s.N, X); },
        [&](const Matrix& X, const Matrix& res) {
          return detail::lyapunov_continuous(s.A - s.B * gain_c(s.B, s.R, s.N, X), -res);
        });
    return checked_result(s, S, false, A, B, Q, R, N, "care", c.boundary);
  };
  try {
    return finish(care_schur(s));
  } catch (const NoSolution& schur) {
    // A small R makes B R^-1 B' dominate H and rounds its small eigenvalues away (Q = 1e8 I,
    // R = 1e-6 on the motorcycle: |s| = 9.7 is lost next to 3.5e8); the extended pencil, which
    // never inverts R and is not scaled in the inputs, keeps them. The Schur route's message
    // stands when the pencil cannot do better.
    try {
      return finish(care_pencil(A, B, Q, R, N));
    } catch (const NoSolution&) {
      throw schur;
    }
  }
}

RiccatiResult dare(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R) {
  return dare(A, B, Q, R, zero_cross(B));
}

RiccatiResult dare(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Q, const MatrixRef& R,
                   const MatrixRef& N) {
  if (std::optional<RiccatiResult> none = checked_empty(A, B, Q, R, N)) return *std::move(none);
  const Eigen::Index n = A.rows();

  // Scaling: inputs to a unit-diagonal R, then the symplectic part of LAPACK's balance of the
  // compressed pencil (its right scaling, which acts on [x; lambda]).
  const Scaled s = balance_pencil(symplectic_pencil, A, B, Q, R, N, input_scale(R));
  PencilSolution p =
      solve_pencil(s, n, symplectic_pencil, select_inside_unit_circle, true,
                   {"dare", "the symplectic pencil", "inside the unit circle",
                    " ((A, B) has an uncontrollable or (A, Q) an unobservable mode on the circle)"});
  Matrix S = std::move(p.S);
  const std::string& boundary = p.boundary;

  // Newton (Hewer) refinement: Ac' dS Ac - dS = -Res(S), mapped by the Cayley transform
  // F = (Ac - I)(Ac + I)^{-1} to the Lyapunov equation F' dS + dS F = -2 (Ac + I)^{-T} Res (Ac + I)^{-1}.
  const Matrix I = Matrix::Identity(n, n);
  S = refine(
      S, [&](const Matrix& X) { return residual_d(s.A, s.B, s.Q, s.R, s.N, X); },
      [&](const Matrix& X, const Matrix& res) {
        const Matrix Ac = s.A - s.B * gain_d(s.A, s.B, s.R, s.N, X);
        const Eigen::PartialPivLU<Matrix> lu(Ac + I);
        const Matrix Minv = lu.inverse();
        return detail::lyapunov_continuous((Ac - I) * Minv, -2.0 * Minv.transpose() * res * Minv);
      });

  return checked_result(s, S, true, A, B, Q, R, N, "dare", boundary);
}

}  // namespace motobalance::design
