// H∞ synthesis by the two Riccati equations of Glover & Doyle ("State-space formulae for all
// stabilizing controllers that satisfy an H∞ norm bound and relations to risk sensitivity",
// Systems & Control Letters 11, 1988), for the general D11, and the γ-iteration.
#include "motobalance/design/hinfsyn.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "detail.hpp"
#include "motobalance/analysis/norms.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/eig.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/bilinear.hpp"
#include "motobalance/lti/interconnect.hpp"

namespace motobalance::design {
namespace {

using Index = Eigen::Index;

// The block sizes: n states, m1 disturbances w, m2 controls u, p1 errors z, p2 measurements y.
struct Partition {
  Index n = 0, m1 = 0, m2 = 0, p1 = 0, p2 = 0;
};

// The plant after the changes of variables that give D12 = [0; I] and D21 = [0 I]: z and w by
// orthogonal matrices (which keep every norm), u = TU ũ and ỹ = TY y. The controller of the
// normalized plant K̃ gives K = TU K̃ TY.
struct Normalized {
  Partition k;
  Matrix A, B1, B2, C1, C2, D11, D22, TU, TY;
};

Partition partition_of(const lti::StateSpace& P, Index nmeas, Index ncon) {
  Partition k{P.nx(), P.nu() - ncon, ncon, P.ny() - nmeas, nmeas};
  if (ncon < 1 || nmeas < 1 || k.m1 < 0 || k.p1 < 0 || k.m2 > k.p1 || k.p2 > k.m1) {
    throw DimensionError(fmt::format(
        "hinfsyn: a plant with {} inputs and {} outputs cannot have ncon = {} controls and nmeas = {} "
        "measurements (needed: ncon, nmeas >= 1, ncon <= outputs - nmeas, nmeas <= inputs - ncon)",
        P.nu(), P.ny(), ncon, nmeas));
  }
  return k;
}

// The rank test of D12 and D21: the smallest singular value against the largest and the unit (a
// D12 of 1e-14 is as singular as 0 for a plant of unit scale).
bool rank_deficient(const Vector& sv) {
  return sv.size() == 0 || !(sv(sv.size() - 1) > 1e-10 * std::max(1.0, sv(0)));
}

Normalized normalize(const lti::StateSpace& P, const Partition& k) {
  Normalized q;
  q.k = k;
  const Matrix& D = P.D();
  const Eigen::JacobiSVD<Matrix> s12(D.topRightCorner(k.p1, k.m2), Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (rank_deficient(s12.singularValues())) {
    throw NoSolution(fmt::format(
        "hinfsyn: D12 (the controls' direct feed to the errors z) does not have full column rank (singular "
        "values {}): the problem is singular; weight every control in z (e.g. W2 in mixsyn)",
        fmt::join(s12.singularValues(), ", ")));
  }
  const Eigen::JacobiSVD<Matrix> s21(D.bottomLeftCorner(k.p2, k.m1),
                                     Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (rank_deficient(s21.singularValues())) {
    throw NoSolution(fmt::format(
        "hinfsyn: D21 (the disturbances' direct feed to the measurements y) does not have full row rank "
        "(singular values {}): the problem is singular; let a disturbance act on every measurement",
        fmt::join(s21.singularValues(), ", ")));
  }
  // z̃ = Uzᵀ z with the left singular vectors of D12's range last; w = Vw w̃ likewise for D21.
  Matrix Uz(k.p1, k.p1), Vw(k.m1, k.m1);
  Uz << s12.matrixU().rightCols(k.p1 - k.m2), s12.matrixU().leftCols(k.m2);
  Vw << s21.matrixV().rightCols(k.m1 - k.p2), s21.matrixV().leftCols(k.p2);
  q.TU = s12.matrixV() * s12.singularValues().cwiseInverse().asDiagonal();
  q.TY = s21.singularValues().cwiseInverse().asDiagonal() * s21.matrixU().transpose();
  q.A = P.A();
  q.B1 = P.B().leftCols(k.m1) * Vw;
  q.B2 = P.B().rightCols(k.m2) * q.TU;
  q.C1 = Uz.transpose() * P.C().topRows(k.p1);
  q.C2 = q.TY * P.C().bottomRows(k.p2);
  q.D11 = Uz.transpose() * D.topLeftCorner(k.p1, k.m1) * Vw;
  q.D22 = q.TY * D.bottomRightCorner(k.p2, k.m2) * q.TU;
  return q;
}

// P12 and P21 must have no invariant zero on the imaginary axis (the unit circle for a discrete
// plant, whose zeros the bilinear map puts on the axis).
void check_axis_zeros(const lti::StateSpace& Pc, const Partition& k, bool discrete) {
  const auto check = [&](const lti::StateSpace& sub, const char* name) {
    const CVector z = analysis::zero(sub);
    for (Index i = 0; i < z.size(); ++i) {
      if (std::abs(z(i).real()) > 1e-9 * (1.0 + std::abs(z(i)))) continue;
      const Complex shown = discrete ? (1.0 + z(i)) / (1.0 - z(i)) : z(i);
      throw NoSolution(
          fmt::format("hinfsyn: {} has the invariant zero {:.6g}{:+.6g}i on the {}: no controller "
                      "can reach a finite optimum (the problem is singular)",
                      name, shown.real(), shown.imag(), discrete ? "unit circle" : "imaginary axis"));
    }
  };
  const Matrix& B = Pc.B();
  const Matrix& C = Pc.C();
  const Matrix& D = Pc.D();
  check(lti::StateSpace(Pc.A(), B.rightCols(k.m2), C.topRows(k.p1), D.topRightCorner(k.p1, k.m2)),
        "P12 = (A, B2, C1, D12)");
  check(lti::StateSpace(Pc.A(), B.leftCols(k.m1), C.bottomRows(k.p2), D.bottomLeftCorner(k.p2, k.m1)),
        "P21 = (A, B1, C2, D21)");
}

double sigma_max(const Matrix& M) {
  return M.size() == 0 ? 0.0 : Eigen::JacobiSVD<Matrix>(M).singularValues()(0);
}

// Condition 1's bound: max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ]) of the normalized D11.
double parrott_bound(const Normalized& q) {
  const Partition& k = q.k;
  return std::max(sigma_max(q.D11.topRows(k.p1 - k.m2)), sigma_max(q.D11.leftCols(k.m1 - k.p2)));
}

// The Riccati solutions and gains of one level: F = [F1; F2] (m1 + m2 rows), L = [L1 L2]
// (p1 + p2 columns); `failed` names the first condition that does not hold ("" when all do).
struct Level {
  std::string failed;
  Matrix X, Y, F, L;
};

bool semidefinite(const Matrix& S) {
  if (S.size() == 0) return true;
  const double lo = Eigen::SelfAdjointEigenSolver<Matrix>(S, Eigen::EigenvaluesOnly).eigenvalues()(0);
  return lo >= -1e-10 * std::max(1.0, S.norm());
}

// One of the two H∞ Riccati equations, A'S + SA − (SB + N) R⁻¹ (B'S + N') + Q = 0 with
// R = DᵀD − diag(γ²I_scaled, 0): its stabilizing solution S ≥ 0 and gain R⁻¹(B'S + N'), or nullopt
// with `failed` naming the condition. The first `scaled` inputs are scaled by 1/γ (T = diag(I/γ, I)),
// which brings R to unit scale and leaves S as it is (the gain is T times the scaled one's).
struct Riccati {
  Matrix S, gain;
};
struct Condition {
  int number;
  const char* name;
};
std::optional<Riccati> riccati(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& D,
                               const Matrix& N, Index scaled, double gamma, Condition c,
                               std::string& failed) {
  Matrix R = D.transpose() * D;
  R.topLeftCorner(scaled, scaled) -= gamma * gamma * Matrix::Identity(scaled, scaled);
  Vector t = Vector::Ones(B.cols());
  t.head(scaled).setConstant(1.0 / gamma);
  const auto T = t.asDiagonal();
  try {
    const RiccatiResult r =
        detail::care_indefinite(A, B * T, Q, T * R * T, N * T, fmt::format("hinfsyn {}", c.name));
    if (!semidefinite(r.S)) {
      failed = fmt::format("condition {}: {} is not positive semidefinite at gamma = {:.9g}", c.number,
                           c.name, gamma);
      return std::nullopt;
    }
    return Riccati{r.S, T * r.K};
  } catch (const NoSolution& e) {
    failed = fmt::format(
        "condition {}: the {} Riccati equation has no stabilizing solution at gamma = {:.9g} ({})", c.number,
        c.name, gamma, e.what());
    return std::nullopt;
  }
}

Level conditions(const Normalized& q, double gamma) {
  const Partition& k = q.k;
  Level v;
  const double bound = parrott_bound(q);
  if (!(gamma > bound)) {
    v.failed = fmt::format(
        "condition 1: gamma = {:.9g} is not above max(sv[D1111 D1112], sv[D1111' D1121']) = {:.9g}", gamma,
        bound);
    return v;
  }
  Matrix B(k.n, k.m1 + k.m2), C(k.p1 + k.p2, k.n), D1(k.p1, k.m1 + k.m2), Dd(k.p1 + k.p2, k.m1);
  // D1• = [D11 D12] and D•1 = [D11; D21] of the normalized plant.
  B << q.B1, q.B2;
  C << q.C1, q.C2;
  D1.leftCols(k.m1) = q.D11;
  D1.rightCols(k.m2) << Matrix::Zero(k.p1 - k.m2, k.m2), Matrix::Identity(k.m2, k.m2);  // D12 = [0; I]
  Dd << q.D11, Matrix::Zero(k.p2, k.m1 - k.p2), Matrix::Identity(k.p2, k.p2);           // D21 = [0 I]
  // X from (A, [B1 B2], C1ᵀC1, D1•ᵀD1• − diag(γ²I, 0), C1ᵀD1•); Y from the dual data.
  std::optional<Riccati> x =
      riccati(q.A, B, q.C1.transpose() * q.C1, D1, q.C1.transpose() * D1, k.m1, gamma, {2, "X"}, v.failed);
  if (!x) return v;
  v.X = x->S;
  v.F = -x->gain;
  std::optional<Riccati> y = riccati(q.A.transpose(), C.transpose(), q.B1 * q.B1.transpose(), Dd.transpose(),
                                     q.B1 * Dd.transpose(), k.p1, gamma, {3, "Y"}, v.failed);
  if (!y) return v;
  v.Y = y->S;
  v.L = -y->gain.transpose();
  const CVector ev = eigenvalues(v.X * v.Y);
  const double rho = ev.size() == 0 ? 0.0 : ev.cwiseAbs().maxCoeff();
  if (!(rho < gamma * gamma)) {
    v.failed = fmt::format("condition 4: the spectral radius of XY, {:.9g}, is not below gamma^2 = {:.9g}",
                           rho, gamma * gamma);
  }
  return v;
}

// The central controller of the normalized plant with D22 = 0 (Glover & Doyle's formulas with the
// coupling Z = I − γ⁻²YX on the output side, as SLICOT's SB10RD arranges them), then D22's loop
// and the changes of u and y undone: the controller of the plant `q` came from.
lti::StateSpace central(const Normalized& q, const Level& v, double gamma) {
  const Partition& k = q.k;
  const Index nd1 = k.p1 - k.m2, nd2 = k.m1 - k.p2;
  const double g2 = gamma * gamma;
  const Matrix D1111 = q.D11.topLeftCorner(nd1, nd2), D1112 = q.D11.topRightCorner(nd1, k.p2);
  const Matrix D1121 = q.D11.bottomLeftCorner(k.m2, nd2), D1122 = q.D11.bottomRightCorner(k.m2, k.p2);
  Matrix Dk = -D1122;
  if (nd1 > 0 && nd2 > 0) {
    const Matrix G = g2 * Matrix::Identity(nd1, nd1) - D1111 * D1111.transpose();
    Dk -= D1121 * D1111.transpose() * G.ldlt().solve(D1112);
  }
  const Matrix F12 = v.F.middleRows(nd2, k.p2), F2 = v.F.bottomRows(k.m2);
  const Matrix L12 = v.L.middleCols(nd1, k.m2), L2 = v.L.rightCols(k.p2);
  const Matrix Z = Matrix::Identity(k.n, k.n) - v.Y * v.X / g2;
  const Eigen::PartialPivLU<Matrix> zt(Z.transpose());
  // W = (C2 + F12) Z⁻¹, solved as Z⁻ᵀ (C2 + F12)ᵀ.
  const Matrix W = zt.solve((q.C2 + F12).transpose()).transpose();
  const Matrix Ck = zt.solve(F2.transpose()).transpose() - Dk * W;
  Matrix C(k.p1 + k.p2, k.n);
  C << q.C1, q.C2;
  const Matrix Ak = q.A + v.L * C + (q.B2 + L12) * Ck;
  const Matrix Bk = -L2 + (q.B2 + L12) * Dk;
  // D22: u = K0 (y − D22 u), so with M = (I + Dk D22)⁻¹ the loop's controller is
  // (Ak − Bk D22 M Ck, Bk (I − D22 M Dk), M Ck, M Dk).
  const Matrix M = (Matrix::Identity(k.m2, k.m2) + Dk * q.D22).inverse();
  const Matrix A = Ak - Bk * q.D22 * M * Ck;
  const Matrix Bl = Bk * (Matrix::Identity(k.p2, k.p2) - q.D22 * M * Dk);
  return lti::StateSpace(A, Bl * q.TY, q.TU * M * Ck, q.TU * M * Dk * q.TY);
}

// The checked level: the conditions, the controller on P's timebase, its loop stable with a norm
// within γ. nullopt with `why` set when the level fails.
struct Problem {
  const lti::StateSpace& P;
  Index nmeas, ncon;
  Normalized q;  // of the continuous plant (P itself or its bilinear image)
};

std::optional<HinfsynResult> try_level(const Problem& pr, double gamma, std::string& why) {
  const Level v = conditions(pr.q, gamma);
  if (!v.failed.empty()) {
    why = v.failed;
    return std::nullopt;
  }
  HinfsynResult r;
  try {
    const lti::StateSpace Kc = central(pr.q, v, gamma);
    r.K = pr.P.is_discrete() ? lti::unit_bilinear_to_discrete(Kc, pr.P.ts()) : Kc;
    r.closed_loop = lti::lft(pr.P, r.K, pr.nmeas, pr.ncon);
  } catch (const Error& e) {
    why = fmt::format("the central controller at gamma = {:.9g} cannot be formed ({})", gamma, e.what());
    return std::nullopt;
  }
  r.closed_loop_norm = analysis::hinfnorm(r.closed_loop, 1e-10).value;
  if (!(r.closed_loop_norm <= gamma * (1.0 + 1e-8))) {
    why = fmt::format("the central controller's loop at gamma = {:.9g} is {} (H-infinity norm {:.9g})", gamma,
                      std::isinf(r.closed_loop_norm) ? "unstable" : "above gamma", r.closed_loop_norm);
    return std::nullopt;
  }
  r.gamma = gamma;
  r.X = v.X;
  r.Y = v.Y;
  return r;
}

void check_data(const lti::StateSpace& P) {
  if (!P.A().allFinite() || !P.B().allFinite() || !P.C().allFinite() || !P.D().allFinite()) {
    throw InvalidArgument("hinfsyn: the plant has a non-finite entry");
  }
}

Problem problem_of(const lti::StateSpace& P, Index nmeas, Index ncon) {
  check_data(P);
  const Partition k = partition_of(P, nmeas, ncon);
  const lti::StateSpace Pc = P.is_discrete() ? lti::unit_bilinear_to_continuous(P) : P;
  check_axis_zeros(Pc, k, P.is_discrete());
  return Problem{P, nmeas, ncon, normalize(Pc, k)};
}

}  // namespace

HinfsynResult hinfsyn_at(const lti::StateSpace& P, Eigen::Index nmeas, Eigen::Index ncon, double gamma) {
  if (!(std::isfinite(gamma) && gamma > 0.0)) {
    throw InvalidArgument(fmt::format("hinfsyn: gamma = {} must be finite and > 0", gamma));
  }
  const Problem pr = problem_of(P, nmeas, ncon);
  std::string why;
  std::optional<HinfsynResult> r = try_level(pr, gamma, why);
  if (!r) throw NoSolution("hinfsyn: no controller at this level: " + why);
  r->gamma_lower = parrott_bound(pr.q);
  r->gamma_upper = gamma;
  r->iterations = 1;
  return *std::move(r);
}

HinfsynResult hinfsyn(const lti::StateSpace& P, Eigen::Index nmeas, Eigen::Index ncon,
                      const HinfsynOptions& options) {
  if (!(options.tolerance >= 1e-12 && options.tolerance <= 0.5) ||
      !(std::isfinite(options.gamma_max) && options.gamma_max > 0.0)) {
    throw InvalidArgument(
        fmt::format("hinfsyn: tolerance {} must lie in [1e-12, 0.5] and gamma_max {} be > 0",
                    options.tolerance, options.gamma_max));
  }
  const Problem pr = problem_of(P, nmeas, ncon);
  int tried = 0;
  std::string why;
  const auto feasible = [&](double gamma) {
    ++tried;
    const Level v = conditions(pr.q, gamma);
    why = v.failed;
    return v.failed.empty();
  };
  // The optimum's bracket on the four conditions, which decide existence: up from the bound (or
  // 1) by factors of 4 to a feasible level, down by factors of 4 while there is no lower bound,
  // then geometric bisection.
  double lo = parrott_bound(pr.q);
  double hi = lo > 0.0 ? 2.0 * lo : 1.0;
  for (;;) {
    hi = std::min(hi, options.gamma_max);
    if (feasible(hi)) break;
    if (hi >= options.gamma_max) {
      throw NoSolution(fmt::format("hinfsyn: no level up to gamma_max = {:.6g} meets the conditions: {}",
                                   options.gamma_max, why));
    }
    lo = std::max(lo, hi);
    hi *= 4.0;
  }
  for (int down = 0; lo == 0.0 && down < 60; ++down) {
    if (!feasible(hi / 4.0)) {
      lo = hi / 4.0;
      break;
    }
    hi /= 4.0;
  }
  // Every level down to 4^-60 of the first feasible: the optimum is 0 to working precision (w does
  // not reach z through any stabilizing loop), and the bracket is [0, hi].
  while (lo > 0.0 && hi - lo > options.tolerance * hi) {
    const double mid = std::sqrt(lo * hi);
    (feasible(mid) ? hi : lo) = mid;
  }
  // The controller: the central one at the bracket's top, its loop checked; where rounding leaves
  // that loop a little above the level (close to the optimum the central controller is badly
  // conditioned), the level is raised by 1e-6, 4e-6, ... of it until the loop meets it.
  for (int k = 0; k <= 10; ++k) {
    const double gamma = hi * (1.0 + (k == 0 ? 0.0 : 1e-6 * std::pow(4.0, k - 1)));
    ++tried;
    std::optional<HinfsynResult> r = try_level(pr, gamma, why);
    if (!r) continue;
    r->gamma_lower = lo;
    r->gamma_upper = hi;
    r->iterations = tried;
    return *std::move(r);
  }
  throw NoSolution(
      fmt::format("hinfsyn: the conditions hold at gamma = {:.9g}, but no central controller up to 26 % "
                  "above it has a loop "
                  "that meets its level: {}",
                  hi, why));
}

lti::StateSpace augw(const lti::StateSpace& G, const std::optional<lti::StateSpace>& W1,
                     const std::optional<lti::StateSpace>& W2, const std::optional<lti::StateSpace>& W3) {
  const Index ny = G.ny(), nu = G.nu();
  const auto fits = [&](const std::optional<lti::StateSpace>& W, Index inputs, const char* name) {
    if (!W) return;
    lti::require_same_timebase(G.timebase(), W->timebase(), "augw");
    if (W->nu() != inputs) {
      throw DimensionError(fmt::format("augw: {} has {} inputs, G needs {}", name, W->nu(), inputs));
    }
  };
  fits(W1, ny, "W1");
  fits(W2, nu, "W2");
  fits(W3, ny, "W3");
  const auto part = [&](const std::optional<lti::StateSpace>& W, Index inputs) {
    return W ? *W
             : lti::StateSpace(Matrix(0, 0), Matrix(0, inputs), Matrix(0, 0), Matrix(0, inputs),
                               G.timebase());
  };
  const lti::StateSpace w1 = part(W1, ny), w2 = part(W2, nu), w3 = part(W3, ny);
  const Index n = G.nx(), n1 = w1.nx(), n2 = w2.nx(), n3 = w3.nx(), nt = n + n1 + n2 + n3;
  const Index q1 = w1.ny(), q2 = w2.ny(), q3 = w3.ny();
  // e = w − (Cg x + Dg u); W1 on e, W2 on u, W3 on G u = Cg x + Dg u.
  Matrix A = Matrix::Zero(nt, nt), B = Matrix::Zero(nt, ny + nu), C = Matrix::Zero(q1 + q2 + q3 + ny, nt),
         D = Matrix::Zero(q1 + q2 + q3 + ny, ny + nu);
  A.block(0, 0, n, n) = G.A();
  B.block(0, ny, n, nu) = G.B();
  A.block(n, 0, n1, n) = -w1.B() * G.C();
  A.block(n, n, n1, n1) = w1.A();
  B.block(n, 0, n1, ny) = w1.B();
  B.block(n, ny, n1, nu) = -w1.B() * G.D();
  A.block(n + n1, n + n1, n2, n2) = w2.A();
  B.block(n + n1, ny, n2, nu) = w2.B();
  A.block(n + n1 + n2, 0, n3, n) = w3.B() * G.C();
  A.block(n + n1 + n2, n + n1 + n2, n3, n3) = w3.A();
  B.block(n + n1 + n2, ny, n3, nu) = w3.B() * G.D();
  C.block(0, 0, q1, n) = -w1.D() * G.C();
  C.block(0, n, q1, n1) = w1.C();
  D.block(0, 0, q1, ny) = w1.D();
  D.block(0, ny, q1, nu) = -w1.D() * G.D();
  C.block(q1, n + n1, q2, n2) = w2.C();
  D.block(q1, ny, q2, nu) = w2.D();
  C.block(q1 + q2, 0, q3, n) = w3.D() * G.C();
  C.block(q1 + q2, n + n1 + n2, q3, n3) = w3.C();
  D.block(q1 + q2, ny, q3, nu) = w3.D() * G.D();
  C.block(q1 + q2 + q3, 0, ny, n) = -G.C();
  D.block(q1 + q2 + q3, 0, ny, ny).setIdentity();
  D.block(q1 + q2 + q3, ny, ny, nu) = -G.D();
  return lti::StateSpace(A, B, C, D, G.timebase());
}

lti::StateSpace makeweight(double dc, double wc, double hf) {
  const bool finite = std::isfinite(dc) && std::isfinite(wc) && std::isfinite(hf);
  if (!(finite && dc > 0 && wc > 0 && hf > 0 && ((dc > 1 && hf < 1) || (dc < 1 && hf > 1)))) {
    throw InvalidArgument(fmt::format(
        "makeweight: dc = {}, wc = {}, hf = {}: each must be finite and > 0, with dc > 1 > hf or dc < 1 < hf",
        dc, wc, hf));
  }
  const double b = wc * std::sqrt((1 - hf * hf) / (dc * dc - 1));
  return lti::StateSpace(Matrix::Constant(1, 1, -b), Matrix::Constant(1, 1, 1.0),
                         Matrix::Constant(1, 1, b * (dc - hf)), Matrix::Constant(1, 1, hf));
}

HinfsynResult mixsyn(const lti::StateSpace& G, const std::optional<lti::StateSpace>& W1,
                     const std::optional<lti::StateSpace>& W2, const std::optional<lti::StateSpace>& W3,
                     const HinfsynOptions& options) {
  return hinfsyn(augw(G, W1, W2, W3), G.ny(), G.nu(), options);
}

}  // namespace motobalance::design
