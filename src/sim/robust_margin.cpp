// The guaranteed robust margin of a sampled-data loop: the ZOH map and its deviation bound, the
// Lyapunov certificate of a box, and the branch and bound with the bisection on the level.
#include "motobalance/sim/robust_margin.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <limits>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/expm.hpp"

namespace motobalance::sim {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Relative allowance for the rounding of the exponentials (Padé scaling and squaring of matrices
// of a few entries: errors of order 1e-15 of the entries of e^{|W|}); see docs/robust.md.
constexpr double kExpAllowance = 1e-10;
// A loop counts as unstable (a counterexample) when its spectral radius exceeds 1 by more than
// the eigenvalue solver's rounding could.
constexpr double kUnstableBy = 1e-9;

// Φ and Γ(t) of the ZOH at a time t: the blocks of e^{[[A B] [0 0]] t}.
struct ZohBlocks {
  Matrix Phi, Gamma;
};

Matrix augmented(const MatrixRef& A, const MatrixRef& B) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Matrix Z = Matrix::Zero(n + m, n + m);
  Z.topLeftCorner(n, n) = A;
  Z.topRightCorner(n, m) = B;
  return Z;
}

ZohBlocks zoh_blocks(const MatrixRef& A, const MatrixRef& B, double t) {
  const Eigen::Index n = A.rows(), m = B.cols();
  const Matrix E = expm(augmented(A, B) * t);
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

// A bound of |e^{W} - e^{W_mid}| entrywise over every W with |W - W_mid| <= W_rad:
// e^{|W_mid| + W_rad} - e^{|W_mid|} (each term of the series of the difference is a sum of
// products with at least one deviation factor), plus the rounding allowance.
Matrix exp_deviation(const Matrix& W_mid, const Matrix& W_rad) {
  const Matrix N0 = W_mid.cwiseAbs();
  const Matrix E1 = expm(N0 + W_rad);
  const Matrix E0 = expm(N0);
  return (E1 - E0).cwiseMax(0.0) + kExpAllowance * E1 + Matrix::Constant(E1.rows(), E1.cols(), kEps);
}

void check_delay(const CommandDelay& d, double Ts, const char* what) {
  if (!(std::isfinite(d.lo) && std::isfinite(d.hi) && d.lo >= 0 && d.lo <= d.hi && d.hi <= Ts)) {
    throw InvalidArgument(fmt::format(
        "{}: the delay interval [{}, {}] s must satisfy 0 <= lo <= hi <= Ts = {} s", what, d.lo, d.hi, Ts));
  }
}

// The loop of the discrete plant (Φ, Γ_a, Γ_b; C) around the law: with `with_previous` the
// previous command is a plant state (x_aug = [x; u_prev]).
SampledLoop discrete_loop(const Matrix& Phi, const Matrix& Gamma_a, const Matrix& Gamma_b, const MatrixRef& C,
                          const design::DigitalController& c, bool with_previous) {
  const Eigen::Index n = Phi.rows(), m = Gamma_b.cols();
  const Matrix Cm = c.full_state() ? Matrix(Matrix::Identity(n, n)) : Matrix(C);
  const Eigen::Index p = Cm.rows();
  const lti::Timebase tb = c.law.timebase();
  if (!with_previous) return sampled_loop(lti::StateSpace(Phi, Gamma_b, Cm, Matrix::Zero(p, m), tb), c.law);
  Matrix Ad = Matrix::Zero(n + m, n + m), Bd = Matrix::Zero(n + m, m), Cd = Matrix::Zero(p, n + m);
  Ad.topLeftCorner(n, n) = Phi;
  Ad.topRightCorner(n, m) = Gamma_a;
  Bd.topRows(n) = Gamma_b;
  Bd.bottomRows(m) = Matrix::Identity(m, m);
  Cd.leftCols(n) = Cm;
  return sampled_loop(lti::StateSpace(Ad, Bd, Cd, Matrix::Zero(p, m), tb), c.law);
}

void check_plant_sizes(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const char* what) {
  check::square(fmt::format("{}: A", what), A);
  check::size(fmt::format("{}: B", what), B, A.rows(), B.cols());
  check::size(fmt::format("{}: C", what), C, C.rows(), A.rows());
}

// The loop at a point, from its continuous A, B.
SampledLoop point_loop(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C,
                       const design::DigitalController& c, double delay, bool with_previous) {
  const double Ts = c.Ts();
  const ZohBlocks full = zoh_blocks(A, B, Ts);
  if (!with_previous) return discrete_loop(full.Phi, Matrix(), full.Gamma, C, c, false);
  const ZohBlocks early = zoh_blocks(A, B, Ts - delay);
  return discrete_loop(full.Phi, full.Gamma - early.Gamma, early.Gamma, C, c, true);
}

// P with M^T P M - P = -I (M Schur stable), by the Kronecker form (the loops here have a few
// states); nullopt when the solve fails or P is not positive definite.
std::optional<Matrix> discrete_lyapunov(const Matrix& M) {
  const Eigen::Index N = M.rows();
  // vec(M^T P M) = (M^T ⊗ M^T) vec(P) with column-major vec.
  Matrix K = Matrix::Identity(N * N, N * N);
  for (Eigen::Index i1 = 0; i1 < N; ++i1)
    for (Eigen::Index j1 = 0; j1 < N; ++j1)
      for (Eigen::Index i2 = 0; i2 < N; ++i2)
        for (Eigen::Index j2 = 0; j2 < N; ++j2) K(i1 * N + i2, j1 * N + j2) -= M(j1, i1) * M(j2, i2);
  const Matrix I = Matrix::Identity(N, N);
  const Vector q = Eigen::Map<const Vector>(I.data(), N * N);
  const Vector p = K.partialPivLu().solve(q);
  if (!p.allFinite()) return std::nullopt;
  Matrix P = Eigen::Map<const Matrix>(p.data(), N, N);
  P = 0.5 * (P + P.transpose()).eval();
  return P;
}

double upper_norm2(const Matrix& X) {
  // Both are upper bounds of the spectral norm of any matrix.
  const double fro = X.norm();
  const double mixed =
      std::sqrt(X.cwiseAbs().colwise().sum().maxCoeff() * X.cwiseAbs().rowwise().sum().maxCoeff());
  return std::min(fro, mixed);
}

// Where the ZOH's arguments lie: W = Z Ts for Φ and Γ, W = Z t with t in Ts - [d_lo, d_hi] for
// Γ_b (t_c = Ts - d_mid, half-width h).
struct DeviationGeometry {
  double Ts, d_mid, h;
  bool with_previous;
};

// Entrywise bounds of the plant rows' deviation: R_x of ΔΦ S_x + ΔΓ_a S_prev (n x N) and R_b of
// ΔΓ_b (n x m, multiplied by the command row C_u in the loop).
struct PlantDeviation {
  Matrix R_x, R_b;
};

// The deviation of the loop's plant rows when Z moves within |Z - Z_c| <= R_Z (and the delay
// within its interval).
PlantDeviation plant_deviation(const Matrix& Z_c, const Matrix& R_Z, const DeviationGeometry& g,
                               Eigen::Index n, Eigen::Index m, Eigen::Index N) {
  const double grow = 1.0 + 4.0 * kEps;  // the products' rounding
  const Matrix dev_full = exp_deviation(Z_c * g.Ts, R_Z * g.Ts * grow);
  PlantDeviation out{Matrix::Zero(n, N), dev_full.topRightCorner(n, m)};
  out.R_x.leftCols(n) = dev_full.topLeftCorner(n, n);
  if (g.with_previous) {
    const double t_c = g.Ts - g.d_mid;
    const Matrix dev_early = exp_deviation(Z_c * t_c, (R_Z * (t_c + g.h) + Z_c.cwiseAbs() * g.h) * grow);
    out.R_b = dev_early.topRightCorner(n, m);
    out.R_x.middleCols(n, m) = dev_full.topRightCorner(n, m) + out.R_b;  // Γ_a = Γ(Ts) - Γ_b
  }
  return out;
}

// The derivative of the loop's plant rows with respect to one parameter, ∂M/∂q_i = E_n J, over
// the box: J = J_mid ± R_J (n x N, the command's row already multiplied in).
struct DerivativeEnclosure {
  Matrix J_mid, R_J;
};

// e^{[[W, V], [0, W]]} = [[e^W, L(W, V)], [0, e^W]], L the Fréchet derivative of the exponential
// at W in the direction V (Higham, "Functions of Matrices", SIAM 2008, Thm. 3.6 and §10.6): the
// derivative of Φ, Γ(t) along ∂Z/∂q_i is the top-right block, enclosed by exp_deviation of the
// block matrix.
std::pair<Matrix, Matrix> frechet_enclosure(const Matrix& W_c, const Matrix& R_W, const Matrix& V_c,
                                            const Matrix& R_V) {
  const Eigen::Index k = W_c.rows();
  Matrix X = Matrix::Zero(2 * k, 2 * k), R = Matrix::Zero(2 * k, 2 * k);
  X.topLeftCorner(k, k) = W_c;
  X.bottomRightCorner(k, k) = W_c;
  X.topRightCorner(k, k) = V_c;
  R.topLeftCorner(k, k) = R_W;
  R.bottomRightCorner(k, k) = R_W;
  R.topRightCorner(k, k) = R_V;
  return {expm(X).topRightCorner(k, k), exp_deviation(X, R).topRightCorner(k, k)};
}

DerivativeEnclosure derivative_enclosure(const Matrix& Z_c, const Matrix& R_Z, const Matrix& dZ_c,
                                         const Matrix& R_dZ, const DeviationGeometry& g, const Matrix& Cu,
                                         Eigen::Index n, Eigen::Index m, Eigen::Index N) {
  const double grow = 1.0 + 4.0 * kEps;
  const auto [F_full, R_full] =
      frechet_enclosure(Z_c * g.Ts, R_Z * g.Ts * grow, dZ_c * g.Ts, R_dZ * g.Ts * grow);
  Matrix dGb = F_full.topRightCorner(n, m), R_dGb = R_full.topRightCorner(n, m);
  DerivativeEnclosure out{Matrix::Zero(n, N), Matrix::Zero(n, N)};
  out.J_mid.leftCols(n) = F_full.topLeftCorner(n, n);
  out.R_J.leftCols(n) = R_full.topLeftCorner(n, n);
  if (g.with_previous) {
    const double t_c = g.Ts - g.d_mid, t_hi = t_c + g.h;
    const auto [F_e, R_e] = frechet_enclosure(Z_c * t_c, (R_Z * t_hi + Z_c.cwiseAbs() * g.h) * grow,
                                              dZ_c * t_c, (R_dZ * t_hi + dZ_c.cwiseAbs() * g.h) * grow);
    dGb = F_e.topRightCorner(n, m);
    R_dGb = R_e.topRightCorner(n, m);
    out.J_mid.middleCols(n, m) = F_full.topRightCorner(n, m) - dGb;
    out.R_J.middleCols(n, m) = R_full.topRightCorner(n, m) + R_dGb;
  }
  out.J_mid += dGb * Cu;
  out.R_J += R_dGb * Cu.cwiseAbs();
  return out;
}

// An enclosure (mid, radius) of g = e^{A t} B over every A, B of the box and t in
// Ts - [d_lo, d_hi]: the slope of Γ_b(Ts - d) in d, up to its sign.
std::pair<Matrix, Matrix> delay_enclosure(const Matrix& Z_c, const Matrix& R_Z, const DeviationGeometry& g,
                                          Eigen::Index n, Eigen::Index m) {
  const double grow = 1.0 + 4.0 * kEps;
  const double t_c = g.Ts - g.d_mid, t_hi = t_c + g.h;
  const Matrix W_c = Z_c * t_c;
  const Matrix E_c = expm(W_c).topLeftCorner(n, n);
  const Matrix R_E = exp_deviation(W_c, (R_Z * t_hi + Z_c.cwiseAbs() * g.h) * grow).topLeftCorner(n, n);
  const Matrix B_c = Z_c.topRightCorner(n, m), R_B = R_Z.topRightCorner(n, m);
  const Matrix mid = E_c * B_c;
  const Matrix radius = (E_c.cwiseAbs() * R_B + R_E * B_c.cwiseAbs() + R_E * R_B) * (1.0 + 1e-12) +
                        Matrix::Constant(n, m, 1e-14 * (E_c.cwiseAbs() * B_c.cwiseAbs()).maxCoeff());
  return {mid, radius};
}

// A Lyapunov weight S (P = S^T S), its inverse and condition number.
struct Weight {
  Matrix S, S_inv;
  double kappa;
};

std::optional<Weight> weight_of(const Matrix& M) {
  const std::optional<Matrix> P = discrete_lyapunov(M);
  if (!P) return std::nullopt;
  const Eigen::LLT<Matrix> llt(*P);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Eigen::Index N = M.rows();
  Weight w{llt.matrixU(), Matrix(), 0.0};
  w.S_inv = w.S.triangularView<Eigen::Upper>().solve(Matrix::Identity(N, N));
  if (!w.S_inv.allFinite()) return std::nullopt;
  const Eigen::JacobiSVD<Matrix> sv(w.S);
  w.kappa = sv.singularValues()(0) / sv.singularValues()(N - 1);
  return w;
}

// The real modal weight: S = V^-1 with V the real (pseudo-)eigenvectors of M, columns of unit
// length, so that S M S^-1 is block diagonal with 1 x 1 blocks λ and 2 x 2 blocks [[a, b], [-b, a]]
// (scaled rotations): its norm is the spectral radius itself. Nullopt when V is singular.
std::optional<Weight> modal_weight(const Matrix& M) {
  const Eigen::EigenSolver<Matrix> es(M);
  if (es.info() != Eigen::Success) return std::nullopt;
  Matrix V = es.pseudoEigenvectors();
  for (Eigen::Index j = 0; j < V.cols(); ++j) {
    const double norm = V.col(j).norm();
    if (!(norm > 0)) return std::nullopt;
    V.col(j) /= norm;
  }
  const Eigen::JacobiSVD<Matrix> sv(V);
  const double kappa = sv.singularValues()(0) / sv.singularValues()(V.cols() - 1);
  if (!(kappa < 1e8)) return std::nullopt;
  Weight w{V.inverse(), V, kappa};
  if (!w.S.allFinite()) return std::nullopt;
  return w;
}

// ‖S E_n Δ S^-1‖_2 over the deviations: ‖|S E_n| R_x |S^-1|‖ + ‖|S E_n| R_b‖ ‖C_u S^-1‖.
double weighted(const PlantDeviation& d, const Weight& w, const Matrix& Cu, Eigen::Index n) {
  const Matrix Sn = w.S.leftCols(n).cwiseAbs();
  return upper_norm2(Sn * d.R_x * w.S_inv.cwiseAbs()) + upper_norm2(Sn * d.R_b) * upper_norm2(Cu * w.S_inv);
}

// sup over the box of ‖S E_n J S^-1‖_2: ‖S E_n J_mid S^-1‖_2 (its signs kept) + ‖|S E_n| R_J |S^-1|‖.
double weighted(const DerivativeEnclosure& d, const Weight& w, Eigen::Index n) {
  const Matrix T = w.S.leftCols(n) * d.J_mid * w.S_inv;
  const double exact = T.size() ? Eigen::JacobiSVD<Matrix>(T).singularValues()(0) : 0.0;
  return exact * (1.0 + 1e-12) + upper_norm2(w.S.leftCols(n).cwiseAbs() * d.R_J * w.S_inv.cwiseAbs());
}

// The zero exclusion (docs/robust.md): no matrix M_c + Δ with |Δ| <= R entrywise has an
// eigenvalue on the unit circle when, on every arc of a grid of ω in [0, π] (the conjugate half
// follows since the loops are real), ρ(|G(z)| (R + h I)) < 1 at the arc's midpoint z, h the
// half chord (z' = z + η on the arc, |η| <= h, lumped into Δ).
constexpr int kInitialArcs = 32;
// An arc narrower than π / 2^14 that still fails fails the box.
constexpr int kFinestSplit = 14;
constexpr long kMaxArcs = 8192;

// A rigorous upper bound of the Perron root of a nonnegative A (Collatz-Wielandt): for any x > 0,
// ρ(A) <= max_i (A x)_i / x_i. x is the eigenvector of the largest eigenvalue (in absolute value,
// floored positive) improved by a few power steps; the solver is only trusted for the choice of x.
struct PerronBound {
  double bound;
  Vector x;  // positive, with A x <= bound x up to the rounding in `bound`
};

PerronBound perron_upper_bound(const Matrix& A) {
  const Eigen::Index N = A.rows();
  Vector x = Vector::Ones(N);
  const Eigen::EigenSolver<Matrix> es(A);
  if (es.info() == Eigen::Success) {
    Eigen::Index k = 0;
    es.eigenvalues().real().maxCoeff(&k);  // the Perron root is real and the largest real part
    const Vector v = es.eigenvectors().col(k).cwiseAbs();
    if (v.allFinite() && v.maxCoeff() > 0) x = v / v.maxCoeff();
  }
  for (int i = 0; i < 4; ++i) {
    x = (x.cwiseMax(1e-12) + A * x).eval();
    x /= x.maxCoeff();
  }
  x = x.cwiseMax(1e-12);
  const Vector Ax = A * x;
  double ratio = 0.0;
  for (Eigen::Index i = 0; i < N; ++i) ratio = std::max(ratio, Ax(i) / x(i));
  // The products and sums of nonnegative numbers err by at most N eps relative; the division by
  // one more eps.
  return {ratio * (1.0 + 2.0 * static_cast<double>(N + 2) * kEps), x};
}

// The deviation of the loop's plant rows over a box, ΔM = E_n Δ (Δ: n x N), in the structured
// form Δ = Σ_k L_k' F_k + P with L_k' within L_k ± L_rad,k entrywise (a parameter's half-width times
// its derivative's enclosure, F_k = I; the delay's half-width times the slope's g, F_k the command's
// row S_prev - C_u) and |P| <= `rest`; and the plain bound |Δ| <= `plain`.
struct StructuredDeviation {
  struct Term {
    Matrix L, L_rad, F;
  };
  std::vector<Term> terms;
  Matrix rest, plain;
};

// The zero exclusion's test on one arc, midpoint z = e^{iω}, half chord h. With H(z) = G(z) E_n,
// z I - M_c - E_n Δ is singular only if ρ(Δ H(z)) >= 1 (ρ(G E_n Δ) = ρ(Δ G E_n)), and
// |Δ H| <= Σ_k (|L_k F_k H| + L_rad,k |F_k H|) + rest |H| entrywise (each parameter's term keeps
// its phase), or <= plain |H|; the Perron root is monotone in the entries. H at every point of the
// arc is within ε of the computed Y E_n: |G(z_j) - Y| <= ‖Y‖_∞ r / (1 - r) entrywise with
// r = ‖I - (z_j I - M_c) Y‖_∞ (G = Y (I - Res)^-1, plus the residual's own rounding), and
// ‖G(z) - G(z_j)‖_2 <= h F² / (1 - h F) for |z - z_j| <= h, F >= ‖G(z_j)‖_2 (G(z) = (I + η G_j)^-1 G_j).
// Infinity when r >= 1/2 or h F >= 1/2.
double arc_bound(const Matrix& M, const StructuredDeviation& d, Eigen::Index n, double omega, double h) {
  using CMatrix = Eigen::MatrixXcd;
  const Eigen::Index N = M.rows();
  const double inf = std::numeric_limits<double>::infinity();
  const std::complex<double> z(std::cos(omega), std::sin(omega));
  const CMatrix T = CMatrix::Identity(N, N) * z - M.cast<std::complex<double>>();
  const CMatrix Y = T.partialPivLu().inverse();
  if (!Y.allFinite()) return inf;
  const CMatrix Res = CMatrix::Identity(N, N) - T * Y;
  const Matrix absY = Y.cwiseAbs();
  const double product = (T.cwiseAbs() * absY).rowwise().sum().maxCoeff();
  const double r =
      Res.cwiseAbs().rowwise().sum().maxCoeff() + 4.0 * static_cast<double>(N + 2) * kEps * product;
  if (!(r < 0.5)) return inf;
  const double widen = absY.rowwise().sum().maxCoeff() * r / (1.0 - r);
  // z itself is rounded (within 2 eps of the circle's point at ω): 4 eps more in h.
  const double hz = h + 4.0 * kEps;
  // Along the arc, G(z) - G_j = Σ_{k>=1} (-η)^k G_j^{k+1}, so |G(z) - G_j| <= |G_j| Σ_k Q^k with
  // Q = h |G_j|; with |G_j| x <= ρ x (x > 0, Collatz-Wielandt), Q^k <= (h ρ)^k x (1/x)^T
  // entrywise, hence |G(z) - G_j| <= θ / (1 - θ) (|G_j| x) (1/x)^T with θ = h ρ < 1. This is
  // invariant to the states' units, where a norm of G is not.
  const Matrix absG = absY + Matrix::Constant(N, N, widen);
  Matrix E_H = Matrix::Constant(N, n, widen);
  if (h > 0) {
    const PerronBound pg = perron_upper_bound(absG);
    const double theta = hz * pg.bound;
    if (!(theta < 0.5)) return inf;
    const Vector Gx = absG * pg.x;
    E_H += (theta / (1.0 - theta)) * Gx * pg.x.head(n).cwiseInverse().transpose();
  }
  E_H *= 1.0 + 1e-12;
  const CMatrix H = Y.leftCols(n);
  const Matrix absH = H.cwiseAbs() + E_H;
  // The signed products' rounding: N eps of the product of the absolute values (generous).
  const double round = 4.0 * static_cast<double>(N + 2) * kEps;
  Matrix X = d.rest * absH;
  for (const StructuredDeviation::Term& t : d.terms) {
    const CMatrix FH = t.F.cast<std::complex<double>>() * H;
    const Matrix absF = t.F.cwiseAbs();
    const Matrix absL = t.L.cwiseAbs();
    X += (t.L.cast<std::complex<double>>() * FH).cwiseAbs() + absL * absF * (E_H + round * H.cwiseAbs()) +
         t.L_rad * (FH.cwiseAbs() + absF * (E_H + round * H.cwiseAbs()));
  }
  X = X.cwiseMin(d.plain * absH) * (1.0 + 1e-12);
  return perron_upper_bound(X).bound;
}

struct ZeroExclusion {
  bool certified = false;
  double worst = 0.0;
  long arcs = 0;
};

ZeroExclusion zero_exclusion(const Matrix& M, const StructuredDeviation& d, Eigen::Index n) {
  ZeroExclusion out;
  const double pi = std::acos(-1.0);
  const double finest = pi / std::ldexp(1.0, kFinestSplit);
  std::vector<std::pair<double, double>> stack;
  for (int j = kInitialArcs - 1; j >= 0; --j)
    stack.emplace_back(pi * j / kInitialArcs, j + 1 == kInitialArcs ? pi : pi * (j + 1) / kInitialArcs);
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (++out.arcs > kMaxArcs) return out;
    const double mid = 0.5 * (a + b);
    // The chord from the midpoint to either end: 2 sin((b - a) / 4), rounded up.
    const double h = 2.0 * std::sin(0.25 * (b - a)) * (1.0 + 8.0 * kEps) + 8.0 * kEps;
    const double bound = arc_bound(M, d, n, mid, h);
    if (bound < 1.0) {
      out.worst = std::max(out.worst, bound);
      continue;
    }
    // The midpoint alone (h = 0) failing means no finer grid can succeed here.
    if (b - a <= finest || !(arc_bound(M, d, n, mid, 0.0) < 1.0)) {
      out.worst = std::max(out.worst, bound);
      return out;
    }
    stack.emplace_back(mid, b);
    stack.emplace_back(a, mid);
  }
  out.certified = true;
  return out;
}

}  // namespace

SampledLoop delayed_sampled_loop(const lti::StateSpace& plant, const design::DigitalController& c,
                                 double delay) {
  if (plant.is_discrete()) throw InvalidArgument("delayed_sampled_loop: the plant must be continuous");
  if (!plant.D().isZero(0.0)) throw InvalidArgument("delayed_sampled_loop: the plant must have D = 0");
  check_delay({delay, delay}, c.Ts(), "delayed_sampled_loop");
  return point_loop(plant.A(), plant.B(), plant.C(), c, delay, delay > 0);
}

lti::StateSpace delayed_zoh(const lti::StateSpace& plant, double Ts, double delay) {
  if (plant.is_discrete()) throw InvalidArgument("delayed_zoh: the plant must be continuous");
  if (!plant.D().isZero(0.0)) throw InvalidArgument("delayed_zoh: the plant must have D = 0");
  if (!(std::isfinite(Ts) && Ts > 0))
    throw InvalidArgument(fmt::format("delayed_zoh: Ts = {} must be > 0", Ts));
  check_delay({delay, delay}, Ts, "delayed_zoh");
  const Eigen::Index n = plant.nx(), m = plant.nu(), p = plant.ny();
  const ZohBlocks full = zoh_blocks(plant.A(), plant.B(), Ts);
  const ZohBlocks early = zoh_blocks(plant.A(), plant.B(), Ts - delay);
  Matrix Ad = Matrix::Zero(n + m, n + m), Bd = Matrix::Zero(n + m, m), Cd = Matrix::Zero(p, n + m);
  Ad.topLeftCorner(n, n) = full.Phi;
  Ad.topRightCorner(n, m) = full.Gamma - early.Gamma;
  Bd.topRows(n) = early.Gamma;
  Bd.bottomRows(m) = Matrix::Identity(m, m);
  Cd.leftCols(n) = plant.C();
  return lti::StateSpace(Ad, Bd, Cd, Matrix::Zero(p, m), lti::Timebase(Ts));
}

BoxCertificate certify_box(const PlantFamily::Enclosure& e, const MatrixRef& C,
                           const design::DigitalController& c, const CommandDelay& delay,
                           DelayVariation variation) {
  const double Ts = c.Ts();
  check_delay(delay, Ts, "certify_box");
  check_plant_sizes(e.A.mid, e.B.mid, C, "certify_box");
  const Eigen::Index n = e.A.mid.rows(), m = e.B.mid.cols();
  const bool centred = !e.dA.empty() && e.A_centre.mid.size() > 0;
  const DeviationGeometry g{Ts, 0.5 * (delay.lo + delay.hi), 0.5 * (delay.hi - delay.lo), delay.hi > 0};
  // Everything is measured from the centre point's model (the box's own mid without a centre).
  const Matrix Z_c = centred ? augmented(e.A_centre.mid, e.B_centre.mid) : augmented(e.A.mid, e.B.mid);
  const Matrix Z_box = augmented(e.A.radius, e.B.radius) + (augmented(e.A.mid, e.B.mid) - Z_c).cwiseAbs();
  const Matrix A_c = Z_c.topLeftCorner(n, n), B_c = Z_c.topRightCorner(n, m);
  const ZohBlocks full = zoh_blocks(A_c, B_c, Ts);
  Matrix Gamma_a, Gamma_b = full.Gamma;
  if (g.with_previous) {
    const ZohBlocks early = zoh_blocks(A_c, B_c, Ts - g.d_mid);
    Gamma_b = early.Gamma;
    Gamma_a = full.Gamma - early.Gamma;
  }
  const SampledLoop centre = discrete_loop(full.Phi, Gamma_a, Gamma_b, C, c, g.with_previous);
  const Matrix& M = centre.closed_loop.A();
  const Eigen::Index N = M.rows();
  const Matrix Cu = centre.closed_loop.C().bottomRows(m);
  const PlantDeviation plain = plant_deviation(Z_c, Z_box, g, n, m, N);
  std::optional<PlantDeviation> point;
  std::vector<DerivativeEnclosure> derivatives;
  std::optional<std::pair<Matrix, Matrix>> delay_slope;
  if (centred) {
    // The centre point at the delay's midpoint; the delay's own move is the term of ∂M/∂d below.
    DeviationGeometry at_mid = g;
    at_mid.h = 0.0;
    point = plant_deviation(Z_c, augmented(e.A_centre.radius, e.B_centre.radius), at_mid, n, m, N);
    if (g.with_previous && g.h > 0) delay_slope = delay_enclosure(Z_c, Z_box, g, n, m);
    for (size_t i = 0; i < e.dA.size(); ++i) {
      derivatives.push_back(derivative_enclosure(Z_c, Z_box, augmented(e.dA[i].mid, e.dB[i].mid),
                                                 augmented(e.dA[i].radius, e.dB[i].radius), g, Cu, n, m, N));
    }
  }
  BoxCertificate best;
  best.centre_spectral_radius = centre.spectral_radius;
  best.deviation = std::numeric_limits<double>::infinity();
  best.centre_norm = std::numeric_limits<double>::infinity();
  if (!(centre.spectral_radius < 1.0)) return best;
  // The modal weight, then Lyapunov weights of M / r for r between the centre's spectral radius and
  // 1 (a smaller r gives a norm nearer the spectral radius but a worse conditioned weight).
  std::vector<std::optional<Weight>> weights{modal_weight(M)};
  for (const double f : {0.5, 0.25, 0.75, 1.0})
    weights.push_back(weight_of(M / (centre.spectral_radius + f * (1.0 - centre.spectral_radius))));
  // The command's row of the delay slope ∂M/∂d = E_n g (S_prev - C_u).
  Matrix prev_minus_u = -Cu;
  if (g.with_previous) prev_minus_u.middleCols(n, m) += Matrix::Identity(m, m);
  bool centre_proven = false;  // some weight proves M_c itself Schur stable
  for (const std::optional<Weight>& w : weights) {
    if (!w) continue;
    BoxCertificate b = best;
    b.centre_norm = Eigen::JacobiSVD<Matrix>(w->S * M * w->S_inv).singularValues()(0);
    b.deviation = weighted(plain, *w, Cu, n);
    if (centred) {
      double dev = weighted(*point, *w, Cu, n);
      for (size_t i = 0; i < derivatives.size(); ++i)
        dev += e.half_width(static_cast<Eigen::Index>(i)) * weighted(derivatives[i], *w, n);
      if (delay_slope) {
        // ∂M/∂d = E_n g (S_prev - C_u), g = e^{A (Ts - d)} B: rank one, the command's two parts
        // moving in opposite directions.
        const double right =
            Eigen::JacobiSVD<Matrix>(prev_minus_u * w->S_inv).singularValues()(0) * (1.0 + 1e-12);
        dev += g.h *
               (upper_norm2(w->S.leftCols(n) * delay_slope->first) +
                upper_norm2(w->S.leftCols(n).cwiseAbs() * delay_slope->second)) *
               right;
      }
      b.deviation = std::min(b.deviation, dev);
    }
    b.allowance = 1e-9 + 1e3 * static_cast<double>(N) * kEps * w->kappa;
    centre_proven = centre_proven || b.centre_norm + b.allowance < 1.0;
    b.certified = b.centre_norm + b.deviation + b.allowance < 1.0;
    if (b.certified) {
      b.method = CertificateMethod::kLyapunov;
      return b;
    }
    if (b.centre_norm + b.deviation < best.centre_norm + best.deviation) best = b;
  }
  if (variation == DelayVariation::kTimeVarying || !centre_proven) return best;
  // The plant rows' deviation, structured (docs/robust.md): each parameter's first-order term and
  // the delay's with their signs, the centre point's rounding, and the plain entrywise bound.
  const Matrix absCu = Cu.cwiseAbs();
  StructuredDeviation sd;
  sd.plain = (plain.R_x + plain.R_b * absCu) * (1.0 + 1e-12);
  sd.rest = Matrix::Zero(n, N);
  if (centred) {
    sd.rest = (point->R_x + point->R_b * absCu) * (1.0 + 1e-12);
    const Matrix I = Matrix::Identity(N, N);
    for (size_t i = 0; i < derivatives.size(); ++i) {
      const double hw = e.half_width(static_cast<Eigen::Index>(i));
      sd.terms.push_back({hw * derivatives[i].J_mid, hw * derivatives[i].R_J * (1.0 + 1e-12), I});
    }
    if (delay_slope)
      sd.terms.push_back({g.h * delay_slope->first, g.h * delay_slope->second * (1.0 + 1e-12), prev_minus_u});
  } else {
    sd.rest = sd.plain;
  }
  const ZeroExclusion zx = zero_exclusion(M, sd, n);
  best.perron_bound = zx.worst;
  best.arcs = zx.arcs;
  if (zx.certified) {
    best.certified = true;
    best.method = CertificateMethod::kZeroExclusion;
  }
  return best;
}

namespace {

// One level's search: corners, then branch and bound of the box |q_i| <= x. Counterexamples are
// recorded in `out` (the one of smallest level kept).
class LevelSearch {
 public:
  enum class Verdict { kCertified, kCounterexample, kUndecided };

  LevelSearch(const PlantFamily& f, const design::DigitalController& c, const CommandDelay& d,
              const RobustMarginOptions& o, RobustMargin& out)
      : f_(f), c_(c), d_(d), o_(o), out_(out), k_(f.parameters) {}

  Verdict run(double x) {
    ++out_.levels;
    if (o_.corners && k_ <= 16) {
      for (long mask = 0; mask < (1L << k_); ++mask) {
        Vector q(k_);
        for (Eigen::Index i = 0; i < k_; ++i) q(i) = (mask >> i) & 1 ? x : -x;
        if (unstable_at(q)) return Verdict::kCounterexample;
      }
    }
    const Vector w = weights(x);
    std::vector<std::pair<Vector, Vector>> stack{{Vector::Constant(k_, -x), Vector::Constant(k_, x)}};
    long used = 0;
    while (!stack.empty()) {
      auto [lo, hi] = std::move(stack.back());
      stack.pop_back();
      if (used >= o_.box_budget) return Verdict::kUndecided;
      ++used;
      ++out_.boxes;
      const BoxCertificate b = certify_box(f_.enclose(lo, hi), f_.C, c_, d_, o_.variation);
      if (b.method == CertificateMethod::kZeroExclusion) ++out_.zero_exclusion_boxes;
      if (b.certified) continue;
      const Vector mid = 0.5 * (lo + hi);
      if (unstable_at(mid)) return Verdict::kCounterexample;
      Eigen::Index split = 0;
      (((hi - lo).array() * w.array())).maxCoeff(&split);
      Vector hi_left = hi, lo_right = lo;
      hi_left(split) = lo_right(split) = mid(split);
      stack.emplace_back(lo_right, hi);
      stack.emplace_back(lo, hi_left);
    }
    return Verdict::kCertified;
  }

 private:
  double radius(const Vector& q, double delay) {
    ++out_.evaluations;
    const PlantFamily::Matrices m = f_.at(q);
    return point_loop(m.A, m.B, f_.C, c_, delay, d_.hi > 0).spectral_radius;
  }

  // True (and the counterexample recorded, moved along its ray towards q = 0 while it stays
  // unstable) when q's loop is unstable at one end of the delay interval.
  bool unstable_at(const Vector& q) {
    for (const double delay : {d_.lo, d_.hi}) {
      const double rho = radius(q, delay);
      if (!(rho > 1.0 + kUnstableBy)) continue;
      double lo = 0.0, hi = 1.0, rho_hi = rho;
      for (int i = 0; i < 30 && hi - lo > 1e-4; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double r = radius(mid * q, delay);
        if (r > 1.0 + kUnstableBy) {
          hi = mid;
          rho_hi = r;
        } else {
          lo = mid;
        }
      }
      const Vector at = hi * q;
      const double spread = at.cwiseAbs().maxCoeff();
      if (!out_.counterexample || spread < out_.counterexample->spread)
        out_.counterexample = Counterexample{at, delay, rho_hi, spread};
      return true;
    }
    return false;
  }

  // How much each parameter's side moves the loop: the deviation bound of the box with that side
  // alone at its full width (plus a floor, so that no side is never split).
  Vector weights(double x) {
    Vector w(k_);
    for (Eigen::Index i = 0; i < k_; ++i) {
      Vector lo = Vector::Zero(k_), hi = Vector::Zero(k_);
      lo(i) = -x;
      hi(i) = x;
      const double dev =
          certify_box(f_.enclose(lo, hi), f_.C, c_, d_, DelayVariation::kTimeVarying).deviation;
      w(i) = std::isfinite(dev) ? dev : 1.0;
    }
    return w.array() + 1e-3 * w.maxCoeff() + 1e-300;
  }

  const PlantFamily& f_;
  const design::DigitalController& c_;
  const CommandDelay& d_;
  const RobustMarginOptions& o_;
  RobustMargin& out_;
  Eigen::Index k_;
};

void check_options(const PlantFamily& f, const RobustMarginOptions& o) {
  if (f.parameters < 1 || !f.at || !f.enclose)
    throw InvalidArgument("robust_margin: the family needs parameters >= 1, `at` and `enclose`");
  if (!(std::isfinite(o.x_max) && o.x_max > 0))
    throw InvalidArgument(fmt::format("robust_margin: x_max is {}: it must be finite and > 0", o.x_max));
  if (!(std::isfinite(o.tolerance) && o.tolerance > 0))
    throw InvalidArgument(
        fmt::format("robust_margin: tolerance is {}: it must be finite and > 0", o.tolerance));
  if (o.box_budget < 1)
    throw InvalidArgument(
        fmt::format("robust_margin: box_budget is {}: it must be at least 1", o.box_budget));
}

}  // namespace

RobustMargin robust_margin(const PlantFamily& family, const design::DigitalController& c,
                           const CommandDelay& delay, const RobustMarginOptions& options) {
  check_options(family, options);
  check_delay(delay, c.Ts(), "robust_margin");
  RobustMargin out;
  const Vector zero = Vector::Zero(family.parameters);
  const BoxCertificate nominal =
      certify_box(family.enclose(zero, zero), family.C, c, delay, options.variation);
  out.nominal_spectral_radius = nominal.centre_spectral_radius;
  LevelSearch search(family, c, delay, options, out);
  if (!nominal.certified) {
    search.run(0.0);  // records the nominal plant as the counterexample when it is unstable
    return out;
  }
  out.nominal_stable = true;
  double lo = 0.0, hi = options.x_max;
  const auto not_certified = [&](double x, LevelSearch::Verdict v) {
    if (v == LevelSearch::Verdict::kUndecided && (!out.undecided || x < *out.undecided)) out.undecided = x;
    hi = x;
    if (out.counterexample) hi = std::max(lo, std::min(hi, out.counterexample->spread));
  };
  const LevelSearch::Verdict top = search.run(hi);
  if (top == LevelSearch::Verdict::kCertified) {
    out.guaranteed = hi;
    return out;
  }
  not_certified(hi, top);
  while (hi - lo > options.tolerance * hi) {
    const double mid = 0.5 * (lo + hi);
    const LevelSearch::Verdict v = search.run(mid);
    if (v == LevelSearch::Verdict::kCertified) {
      lo = mid;
    } else {
      not_certified(mid, v);
    }
  }
  out.guaranteed = lo;
  return out;
}

}  // namespace motobalance::sim
