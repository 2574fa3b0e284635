// Robust pole placement (Kautsky-Nichols-Van Dooren, method 0) for single- and multi-input pairs.
#include "motobalance/design/place.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "detail.hpp"
#include "motobalance/analysis/controllability.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::design {
namespace {

constexpr double kConjugateTol = 1e-10;
constexpr double kRepeatTol = 1e-8;
constexpr int kMaxSweeps = 50;
// KNV sweeps stop when the best condition has not dropped by 1 % in this many sweeps (method 0
// is not monotone: on hard problems it wanders about its plateau for the remaining sweeps).
constexpr int kStall = 5;
// A balancing scale within this ratio has no grading for the second pass to recover.
constexpr double kFlatScale = 4.0;

// One column (real pole) or two columns (complex pair: real and imaginary part of the
// eigenvector of `lambda`, imag > 0) of the eigenvector matrix.
struct Slot {
  Complex lambda;
  bool pair = false;
  Eigen::Index col = 0;  // first column in X
  int repetition = 0;    // how many earlier slots hold the same value
  Matrix Sr;             // real basis of S_lambda (real pole), n x m
  CMatrix Sc;            // complex basis of S_lambda (complex pole), n x m
};

bool same_value(Complex a, Complex b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return std::abs(a - b) <= kRepeatTol * scale;
}

// Pairs up the conjugates and returns one slot per real pole or conjugate pair.
std::vector<Slot> make_slots(const CVector& poles) {
  const Eigen::Index n = poles.size();
  std::vector<bool> used(static_cast<size_t>(n), false);
  std::vector<Slot> slots;
  Eigen::Index col = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (used[static_cast<size_t>(i)]) continue;
    used[static_cast<size_t>(i)] = true;
    const Complex p = poles(i);
    Slot s;
    s.col = col;
    // A pole whose imaginary part is rounding noise (as from a complex eigensolver) is real.
    if (std::abs(p.imag()) <= kConjugateTol * std::abs(p)) {
      s.lambda = Complex(p.real(), 0.0);
      col += 1;
    } else {
      Eigen::Index partner = -1;
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = i + 1; j < n; ++j) {
        if (used[static_cast<size_t>(j)]) continue;
        const double d = std::abs(poles(j) - std::conj(p));
        if (d < best) {
          best = d;
          partner = j;
        }
      }
      if (partner < 0 || best > kConjugateTol * std::abs(p)) {
        throw InvalidArgument(
            fmt::format("poles: the set is not closed under complex conjugation ({:.6g}{:+.6g}i has no "
                        "conjugate partner)",
                        p.real(), p.imag()));
      }
      used[static_cast<size_t>(partner)] = true;
      s.lambda = p.imag() > 0.0 ? p : std::conj(p);
      s.pair = true;
      col += 2;
    }
    slots.push_back(std::move(s));
  }
  return slots;
}

// Orthonormal basis of null(M) for M = U1'(A - lambda I) of full row rank n - m: the last m
// columns of the full Q of M' = Q R (range(M') is spanned by the first n - m).
template <typename Mat>
Mat null_basis(const Mat& M, Eigen::Index n, Eigen::Index m) {
  if (M.rows() == 0) return Mat::Identity(n, n);
  const Eigen::HouseholderQR<Mat> qr(M.adjoint());
  Mat E = Mat::Zero(n, m);  // Q [0; I_m]: only the m columns wanted, not the full Q
  E.bottomRows(m).setIdentity();
  return qr.householderQ() * E;
}

// Orthonormal basis (n x k) of the orthogonal complement of range(Xo), Xo n x (n - k) with full
// column rank (numerically: the last k columns of a full QR).
Matrix complement(const Matrix& Xo, Eigen::Index n) {
  if (Xo.cols() == 0) return Matrix::Identity(n, n);
  const Eigen::Index k = n - Xo.cols();
  Matrix E = Matrix::Zero(n, k);
  E.bottomRows(k).setIdentity();
  return Eigen::HouseholderQR<Matrix>(Xo).householderQ() * E;
}

Matrix without_columns(const Matrix& X, Eigen::Index first, Eigen::Index count) {
  Matrix out(X.rows(), X.cols() - count);
  out.leftCols(first) = X.leftCols(first);
  out.rightCols(X.cols() - first - count) = X.rightCols(X.cols() - first - count);
  return out;
}

// Stores the complex eigenvector x of a pair as [Re x, Im x], rotated so that the two parts are
// orthogonal (x^T x real), scaled so that ||Re x||^2 + ||Im x||^2 = 2.
Matrix pair_columns(CVector x) {
  const Complex xtx = x.transpose() * x;
  if (std::abs(xtx) > 0.0) x *= std::exp(Complex(0.0, -0.5 * std::arg(xtx)));
  x *= std::sqrt(2.0) / x.norm();
  Matrix W(x.size(), 2);
  W.col(0) = x.real();
  W.col(1) = x.imag();
  return W;
}

void store_pair(Matrix& X, Eigen::Index col, const CVector& x) { X.middleCols(col, 2) = pair_columns(x); }

// One KNV sweep over all slots.
void sweep(Matrix& X, const std::vector<Slot>& slots) {
  const Eigen::Index n = X.rows();
  for (const Slot& s : slots) {
    if (!s.pair) {
      const Vector y = complement(without_columns(X, s.col, 1), n).col(0);
      const Vector x = s.Sr * (s.Sr.transpose() * y);
      const double nx = x.norm();
      if (nx > 1e-12) X.col(s.col) = x / nx;
    } else {
      const Matrix Y = complement(without_columns(X, s.col, 2), n);
      const CVector yp = Y.col(0).cast<Complex>() + Complex(0.0, 1.0) * Y.col(1).cast<Complex>();
      const CVector ym = Y.col(0).cast<Complex>() - Complex(0.0, 1.0) * Y.col(1).cast<Complex>();
      const CVector xp = s.Sc * (s.Sc.adjoint() * yp);
      const CVector xm = s.Sc * (s.Sc.adjoint() * ym);
      const CVector& x = xp.norm() >= xm.norm() ? xp : xm;
      if (x.norm() > 1e-12) store_pair(X, s.col, x);
    }
  }
}

// One KNV sweep with the normals read off Xinv = X^{-1}: row j of X^{-1} is orthogonal to every
// column of X but column j, so the complement of the other columns is span(Xinv.row(j)') (or of
// rows c, c + 1 for a pair). After each replacement X^{-1} is updated by Sherman-Morrison
// (Woodbury for a pair): O(n^2) per slot instead of a QR of X. Returns false (X^{-1} lost) if
// an update would divide by a vanishing pivot; the caller then falls back to `sweep`.
bool sweep_inverse(Matrix& X, Matrix& Xinv, const std::vector<Slot>& slots) {
  for (const Slot& s : slots) {
    if (!s.pair) {
      const Vector y = Xinv.row(s.col).transpose().normalized();
      Vector x = s.Sr * (s.Sr.transpose() * y);
      const double nx = x.norm();
      if (nx <= 1e-12) continue;
      x /= nx;
      const Vector z = Xinv * x;  // X^{-1} x; z(j) = 1 + e_j' X^{-1} (x - x_j)
      if (std::abs(z(s.col)) <= 1e-10 * z.norm()) return false;
      const Vector w = z - Vector::Unit(X.rows(), s.col);  // X^{-1} (x - x_j)
      const Eigen::RowVectorXd r = Xinv.row(s.col);
      Xinv.noalias() -= (w / z(s.col)) * r;
      X.col(s.col) = x;
    } else {
      const Matrix N = Xinv.middleRows(s.col, 2).transpose();
      const Matrix Y = Eigen::HouseholderQR<Matrix>(N).householderQ() * Matrix::Identity(X.rows(), 2);
      const CVector yp = Y.col(0).cast<Complex>() + Complex(0.0, 1.0) * Y.col(1).cast<Complex>();
      const CVector ym = Y.col(0).cast<Complex>() - Complex(0.0, 1.0) * Y.col(1).cast<Complex>();
      const CVector xp = s.Sc * (s.Sc.adjoint() * yp);
      const CVector xm = s.Sc * (s.Sc.adjoint() * ym);
      const CVector& x = xp.norm() >= xm.norm() ? xp : xm;
      if (x.norm() <= 1e-12) continue;
      const Matrix W = pair_columns(x);
      const Matrix Z = Xinv * W;                // X^{-1} W
      const Matrix C = Z.middleRows(s.col, 2);  // I + E' X^{-1} (W - X E)
      const Eigen::PartialPivLU<Matrix> lu(C);
      if (std::abs(C.determinant()) <= 1e-10 * C.squaredNorm()) return false;
      Matrix U = Z;  // X^{-1} (W - X E)
      U(s.col, 0) -= 1.0;
      U(s.col + 1, 1) -= 1.0;
      const Matrix R = Xinv.middleRows(s.col, 2);
      Xinv.noalias() -= U * lu.solve(R);
      X.middleCols(s.col, 2) = W;
    }
  }
  return true;
}

// KNV sweeps (Kautz, Nichols and Van Dooren) from the start X: X becomes the best
// conditioned eigenvector matrix the sweeps reached, in the Frobenius condition
// ||X||_F ||X^{-1}||_F that they decrease.
void minimize_condition(Matrix& X, std::vector<Slot>& slots) {
  auto fresh_inverse = [&](Matrix& Xinv) {
    const Eigen::PartialPivLU<Matrix> lu(X);
    if (!(lu.rcond() > 1e-13)) return std::numeric_limits<double>::infinity();
    Xinv = lu.inverse();
    return X.norm() * Xinv.norm();
  };
  Matrix Xinv;
  double c = fresh_inverse(Xinv);
  Matrix best = X;
  double best_cond = c, last = c, stall_ref = c;
  int stalled = 0;
  for (int it = 0; it < kMaxSweeps; ++it) {
    if (!std::isfinite(c) || !sweep_inverse(X, Xinv, slots)) sweep(X, slots);
    c = fresh_inverse(Xinv);
    if (c < best_cond) {
      best_cond = c;
      best = X;
    }
    if (std::isfinite(last) && std::abs(last - c) <= 1e-6 * last) break;
    last = c;
    if (best_cond < 0.99 * stall_ref) {
      stall_ref = best_cond;
      stalled = 0;
    } else if (++stalled >= kStall) {
      break;
    }
  }
  X = best;
}

// Lambda: the real block diagonal of the poles, matching the columns of X (a 2 x 2 block
// [a b; -b a] for a pair a ± bi).
Matrix real_pole_blocks(const std::vector<Slot>& slots, Eigen::Index n) {
  Matrix L = Matrix::Zero(n, n);
  for (const Slot& s : slots) {
    const Eigen::Index c = s.col;
    if (s.pair) {
      const double a = s.lambda.real(), b = s.lambda.imag();
      L(c, c) = a;
      L(c, c + 1) = b;
      L(c + 1, c) = -b;
      L(c + 1, c + 1) = a;
    } else {
      L(c, c) = s.lambda.real();
    }
  }
  return L;
}

// Placement for B of full column rank m.
Matrix place_full_rank(const Matrix& A, const Matrix& B, const CVector& poles) {
  const Eigen::Index n = A.rows(), m = B.cols();
  const Eigen::HouseholderQR<Matrix> qr(B);
  const Matrix Uf = qr.householderQ();
  const Matrix U0 = Uf.leftCols(m), U1 = Uf.rightCols(n - m);
  const Matrix Z = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();

  const Matrix U1t = U1.transpose();
  const Matrix U1tA = U1t * A;
  std::vector<Slot> slots = make_slots(poles);
  for (size_t i = 0; i < slots.size(); ++i) {
    Slot& s = slots[i];
    for (size_t j = 0; j < i; ++j) {
      if (slots[j].pair == s.pair && same_value(slots[j].lambda, s.lambda)) ++s.repetition;
    }
    if (s.pair) {
      const CMatrix M = U1tA.cast<Complex>() - s.lambda * U1t.cast<Complex>();
      s.Sc = null_basis<CMatrix>(M, n, m);
    } else {
      const Matrix M = U1tA - s.lambda.real() * U1t;
      s.Sr = null_basis<Matrix>(M, n, m);
    }
  }

  // Start: the repetition-th basis vector of each space (independent for repeated poles). With
  // m = n every space is the whole R^n and X = I (kappa = 1) is optimal.
  Matrix X(n, n);
  if (m == n) {
    X.setIdentity();
  } else {
    for (const Slot& s : slots) {
      const Eigen::Index k = s.repetition % m;
      if (s.pair) {
        store_pair(X, s.col, s.Sc.col(k));
      } else {
        X.col(s.col) = s.Sr.col(k);
      }
    }
  }
  if (m > 1 && m < n) minimize_condition(X, slots);

  const Matrix L = real_pole_blocks(slots, n);
  // (A - B K) X = X L with B = U0 Z: K X = Z^{-1} U0' (A X - X L) =: G, solved as X' K' = G'
  // (a backward-stable solve with X; forming X L X^{-1} first would square kappa(X)).
  const Matrix G = Z.triangularView<Eigen::Upper>().solve(U0.transpose() * (A * X - X * L));
  return X.transpose().partialPivLu().solve(G.transpose()).transpose();
}

}  // namespace

PlaceResult place(const MatrixRef& A, const MatrixRef& B, const CVector& poles) {
  check::square("A", A);
  const Eigen::Index n = A.rows();
  if (B.rows() != n) throw DimensionError(fmt::format("B must have {} rows (as A), got {}", n, B.rows()));
  const Eigen::Index m = B.cols();
  if (m == 0) throw DimensionError("B must have at least one column");
  if (poles.size() != n) {
    throw DimensionError(fmt::format("poles: {} values given for {} states", poles.size(), n));
  }
  check::finite("A", A);
  check::finite("B", B);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(poles(i).real()) || !std::isfinite(poles(i).imag())) {
      throw InvalidArgument(fmt::format("poles({}) is not finite", i + 1));
    }
  }
  (void)make_slots(poles);  // conjugate closure, reported before the solvability questions
  if (n == 0) return PlaceResult{Matrix(m, 0), CVector(0), 0.0};
  if (!analysis::is_controllable(A, B)) {
    throw NoSolution("place: (A, B) is not controllable, so its poles cannot all be placed");
  }

  // Reduce B to its range: B = U_r S_r V_r'.
  const Eigen::JacobiSVD<Matrix> svd(B, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Index r = analysis::rank(B);
  for (Eigen::Index i = 0; i < n; ++i) {
    int count = 0;
    for (Eigen::Index j = 0; j < n; ++j) count += same_value(poles(i), poles(j)) ? 1 : 0;
    if (count > r) {
      throw NoSolution(
          fmt::format("place: the pole {:.6g}{:+.6g}i is repeated {} times, more than rank(B) = {}",
                      poles(i).real(), poles(i).imag(), count, r));
    }
  }
  const Matrix Vr = svd.matrixV().leftCols(r);
  const Matrix Br = svd.matrixU().leftCols(r) * svd.singularValues().head(r).asDiagonal();
  // A gain that is not finite (the eigenvector matrix X singular to working precision, as for
  // nearly coincident poles next to a badly graded A) is no candidate.
  auto evaluate = [&](Matrix K) -> std::optional<PlaceResult> {
    if (!K.allFinite() || !(A - B * K).allFinite()) return std::nullopt;
    PlaceResult res;
    res.achieved_poles = detail::eigenvalues(A - B * K);
    res.max_relative_error = detail::max_matched_relative_error(poles, res.achieved_poles);
    res.K = std::move(K);
    return res;
  };
  const std::optional<PlaceResult> first = evaluate(Vr * place_full_rank(A, Br, poles));
  if (!first) {
    throw NoSolution(
        "place: the computed gain is not finite: the eigenvectors of the requested poles are numerically "
        "dependent (poles too close together for this A and B)");
  }
  // Second pass in the coordinates that balance the closed loop just found: with large gains
  // the eigenvectors are strongly graded and the first pass loses their small components.
  // x = D x~ gives A~ = D^{-1} A D, B~ = D^{-1} B and K = K~ D^{-1}.
  const Vector d = detail::balancing_scale(A - B * first->K);
  if (d.maxCoeff() <= kFlatScale * d.minCoeff()) return *first;  // no grading to recover
  const Matrix As = d.cwiseInverse().asDiagonal() * A * d.asDiagonal();
  const Matrix Bs = d.cwiseInverse().asDiagonal() * Br;
  const std::optional<PlaceResult> second =
      evaluate(Vr * place_full_rank(As, Bs, poles) * d.cwiseInverse().asDiagonal());
  return second && second->max_relative_error <= first->max_relative_error ? *second : *first;
}

PlaceResult place(const MatrixRef& A, const MatrixRef& B, const Vector& poles) {
  return place(A, B, CVector(poles.cast<Complex>()));
}

PlaceResult place(const lti::StateSpace& sys, const CVector& poles) { return place(sys.A(), sys.B(), poles); }

}  // namespace motobalance::design
