// Series, parallel and feedback interconnections (state-space and transfer-function forms).
#include "motobalance/lti/interconnect.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/error.hpp"

namespace motobalance::lti {

namespace {

Matrix blkdiag(const Matrix& a, const Matrix& b) {
  Matrix r = Matrix::Zero(a.rows() + b.rows(), a.cols() + b.cols());
  r.topLeftCorner(a.rows(), a.cols()) = a;
  r.bottomRightCorner(b.rows(), b.cols()) = b;
  return r;
}

void check_sign(int sign) {
  if (sign != 1 && sign != -1)
    throw InvalidArgument(fmt::format("feedback sign is {}: it must be +1 or -1", sign));
}

void check_gain(double k) {
  if (!std::isfinite(k)) throw InvalidArgument(fmt::format("the gain k is {}: it must be finite", k));
}

StateSpace scale_output(const StateSpace& a, double k) {
  check_gain(k);
  return StateSpace(a.A(), a.B(), k * a.C(), k * a.D(), a.timebase());
}

TransferFunction scale_output(const TransferFunction& a, double k) {
  check_gain(k);
  return TransferFunction(k * a.num(), a.den(), a.timebase());
}

}  // namespace

StateSpace series(const StateSpace& g1, const StateSpace& g2) {
  require_same_timebase(g1.timebase(), g2.timebase(), "series");
  if (g1.ny() != g2.nu()) {
    throw DimensionError(
        fmt::format("series: the first model has {} outputs but the second {} inputs", g1.ny(), g2.nu()));
  }
  Matrix A = blkdiag(g1.A(), g2.A());
  A.bottomLeftCorner(g2.nx(), g1.nx()) = g2.B() * g1.C();
  Matrix B(g1.nx() + g2.nx(), g1.nu());
  B << g1.B(), g2.B() * g1.D();
  Matrix C(g2.ny(), g1.nx() + g2.nx());
  C << g2.D() * g1.C(), g2.C();
  return StateSpace(A, B, C, g2.D() * g1.D(), g1.timebase());
}

StateSpace parallel(const StateSpace& g1, const StateSpace& g2) {
  require_same_timebase(g1.timebase(), g2.timebase(), "parallel");
  if (g1.nu() != g2.nu() || g1.ny() != g2.ny()) {
    throw DimensionError(fmt::format("parallel: models of {}x{} and {}x{} (outputs x inputs) do not match",
                                     g1.ny(), g1.nu(), g2.ny(), g2.nu()));
  }
  Matrix B(g1.nx() + g2.nx(), g1.nu());
  B << g1.B(), g2.B();
  Matrix C(g1.ny(), g1.nx() + g2.nx());
  C << g1.C(), g2.C();
  return StateSpace(blkdiag(g1.A(), g2.A()), B, C, g1.D() + g2.D(), g1.timebase());
}

StateSpace feedback(const StateSpace& g, const StateSpace& h, int sign) {
  check_sign(sign);
  require_same_timebase(g.timebase(), h.timebase(), "feedback");
  if (h.nu() != g.ny() || h.ny() != g.nu()) {
    throw DimensionError(fmt::format("feedback: G is {}x{} (outputs x inputs), so H must be {}x{}, got {}x{}",
                                     g.ny(), g.nu(), g.nu(), g.ny(), h.ny(), h.nu()));
  }
  const double s = sign;
  const Eigen::Index p = g.ny(), nx = g.nx() + h.nx();
  const Matrix M = Matrix::Identity(p, p) - s * g.D() * h.D();
  Eigen::FullPivLU<Matrix> lu(M);
  if (!lu.isInvertible()) {
    throw NoSolution("feedback: I - sign * D_G * D_H is singular, the algebraic loop has no solution");
  }
  // y = Cy x + Dy r,  u = Cu x + Du r  (x = [xG; xH]).
  Matrix Cy0(p, nx);
  Cy0 << g.C(), s * g.D() * h.C();
  // (Eigen's solve with an empty right-hand side binds a reference to null: a static loop has none.)
  const Matrix Cy = nx > 0 ? Matrix(lu.solve(Cy0)) : Matrix(p, 0);
  const Matrix Dy = lu.solve(g.D());
  Matrix Cu(g.nu(), nx);
  Cu << Matrix::Zero(g.nu(), g.nx()), s * h.C();
  Cu += s * h.D() * Cy;
  const Matrix Du = Matrix::Identity(g.nu(), g.nu()) + s * h.D() * Dy;
  Matrix A = blkdiag(g.A(), h.A());
  A.topRows(g.nx()) += g.B() * Cu;
  A.bottomRows(h.nx()) += h.B() * Cy;
  Matrix B(nx, g.nu());
  B << g.B() * Du, h.B() * Dy;
  return StateSpace(A, B, Cy, Dy, g.timebase());
}

StateSpace feedback(const StateSpace& g, double k, int sign) {
  check_sign(sign);
  check_gain(k);
  if (g.ny() != g.nu()) {
    throw DimensionError(fmt::format(
        "feedback through a scalar gain needs as many outputs as inputs, got {}x{}", g.ny(), g.nu()));
  }
  return feedback(g, ss(k * Matrix::Identity(g.ny(), g.ny()), g.ts()), sign);
}

TransferFunction series(const TransferFunction& g1, const TransferFunction& g2) {
  require_same_timebase(g1.timebase(), g2.timebase(), "series");
  return TransferFunction(poly_mul(g1.num(), g2.num()), poly_mul(g1.den(), g2.den()), g1.timebase());
}

TransferFunction parallel(const TransferFunction& g1, const TransferFunction& g2) {
  require_same_timebase(g1.timebase(), g2.timebase(), "parallel");
  return TransferFunction(poly_add(poly_mul(g1.num(), g2.den()), poly_mul(g2.num(), g1.den())),
                          poly_mul(g1.den(), g2.den()), g1.timebase());
}

TransferFunction feedback(const TransferFunction& g, const TransferFunction& h, int sign) {
  check_sign(sign);
  require_same_timebase(g.timebase(), h.timebase(), "feedback");
  // G / (1 - sign G H) = nG dH / (dG dH - sign nG nH).
  const Polynomial den =
      poly_add(poly_mul(g.den(), h.den()), -static_cast<double>(sign) * poly_mul(g.num(), h.num()));
  if (poly_trim(den).cwiseAbs().maxCoeff() == 0.0) {
    throw NoSolution("feedback: 1 - sign * G * H is identically zero");
  }
  return TransferFunction(poly_mul(g.num(), h.den()), den, g.timebase());
}

TransferFunction feedback(const TransferFunction& g, double k, int sign) {
  check_gain(k);
  return feedback(g, TransferFunction(Polynomial::Constant(1, k), Polynomial::Ones(1), g.timebase()), sign);
}

StateSpace operator*(const StateSpace& a, const StateSpace& b) { return series(b, a); }
StateSpace operator+(const StateSpace& a, const StateSpace& b) { return parallel(a, b); }
StateSpace operator-(const StateSpace& a, const StateSpace& b) { return parallel(a, -b); }
StateSpace operator-(const StateSpace& a) { return scale_output(a, -1.0); }
StateSpace operator*(double k, const StateSpace& a) { return scale_output(a, k); }
StateSpace operator*(const StateSpace& a, double k) { return scale_output(a, k); }

TransferFunction operator*(const TransferFunction& a, const TransferFunction& b) { return series(b, a); }
TransferFunction operator+(const TransferFunction& a, const TransferFunction& b) { return parallel(a, b); }
TransferFunction operator-(const TransferFunction& a, const TransferFunction& b) { return parallel(a, -b); }
TransferFunction operator-(const TransferFunction& a) { return scale_output(a, -1.0); }
TransferFunction operator*(double k, const TransferFunction& a) { return scale_output(a, k); }
TransferFunction operator*(const TransferFunction& a, double k) { return scale_output(a, k); }

StateSpace lft(const StateSpace& P, const StateSpace& K, Eigen::Index nmeas, Eigen::Index ncon) {
  require_same_timebase(P.timebase(), K.timebase(), "lft");
  if (nmeas < 0 || ncon < 0 || nmeas > P.ny() || ncon > P.nu() || K.nu() != nmeas || K.ny() != ncon) {
    throw DimensionError(fmt::format(
        "lft: P is {} x {} and K {} x {}, which does not fit nmeas = {} measurements and ncon = {} controls",
        P.ny(), P.nu(), K.ny(), K.nu(), nmeas, ncon));
  }
  const Eigen::Index n = P.nx(), nk = K.nx(), m1 = P.nu() - ncon, p1 = P.ny() - nmeas;
  const Matrix B1 = P.B().leftCols(m1), B2 = P.B().rightCols(ncon);
  const Matrix C1 = P.C().topRows(p1), C2 = P.C().bottomRows(nmeas);
  const Matrix D11 = P.D().topLeftCorner(p1, m1), D12 = P.D().topRightCorner(p1, ncon);
  const Matrix D21 = P.D().bottomLeftCorner(nmeas, m1), D22 = P.D().bottomRightCorner(nmeas, ncon);
  // u = M (C_K x_K + D_K (C2 x + D21 w)), M = (I − D_K D22)⁻¹; y = C2 x + D21 w + D22 u.
  const Matrix W = Matrix::Identity(ncon, ncon) - K.D() * D22;
  const Eigen::FullPivLU<Matrix> lu(W);
  if (ncon > 0 && !lu.isInvertible())
    throw NoSolution("lft: I - D_K D22 is singular: the loop is not well posed");
  const Matrix M = ncon > 0 ? Matrix(lu.inverse()) : Matrix(0, 0);
  const Matrix N = Matrix::Identity(nmeas, nmeas) + D22 * M * K.D();  // y's share of y itself
  Matrix A(n + nk, n + nk), B(n + nk, m1), C(p1, n + nk);
  A << P.A() + B2 * M * K.D() * C2, B2 * M * K.C(), K.B() * N * C2, K.A() + K.B() * D22 * M * K.C();
  B << B1 + B2 * M * K.D() * D21, K.B() * N * D21;
  C << C1 + D12 * M * K.D() * C2, D12 * M * K.C();
  const Matrix D = D11 + D12 * M * K.D() * D21;
  return StateSpace(A, B, C, D, P.timebase());
}

}  // namespace motobalance::lti
