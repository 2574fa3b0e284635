// Steady-state Kalman filters by duality with the regulator Riccati equations.
#include "motobalance/design/kalman.hpp"

#include <fmt/format.h>

#include "detail.hpp"
#include "motobalance/analysis/controllability.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/design/riccati.hpp"

namespace motobalance::design {
namespace {

// Checks the noise model with its own names, so that errors speak of Qn/Rn/Nn, not of the dual
// regulator's weights.
void check_noise(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
                 const MatrixRef& Rn, const MatrixRef& Nn) {
  check::square("A", A);
  const Eigen::Index n = A.rows();
  if (G.rows() != n) throw DimensionError(fmt::format("G must have {} rows (as A), got {}", n, G.rows()));
  if (C.cols() != n) throw DimensionError(fmt::format("C must have {} columns (as A), got {}", n, C.cols()));
  if (C.rows() == 0) throw DimensionError("C must have at least one row");
  check::finite("G", G);
  check::finite("C", C);
  // [Qn Nn; Nn' Rn] in the noise's own coordinates; Rn p x p.
  detail::check_riccati_data(Matrix::Zero(G.cols(), G.cols()), Matrix::Zero(G.cols(), C.rows()), Qn, Rn, Nn,
                             "Qn", "Rn", "Nn");
}

// care or dare with the cross weight: the regulator's equation the filter's is the dual of.
using RegulatorEquation = RiccatiResult (*)(const MatrixRef&, const MatrixRef&, const MatrixRef&,
                                            const MatrixRef&, const MatrixRef&);

// The filter's Riccati equation is the regulator's on (A', C') with the weights G Qn G', Rn and
// G Nn; its failure is told in the filter's terms, since "(A, B)" in the regulator's message would
// mean (A', C').
RiccatiResult dual_riccati(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
                           const MatrixRef& Rn, const MatrixRef& Nn, RegulatorEquation solve) {
  check_noise(A, G, C, Qn, Rn, Nn);
  const Matrix GQG = detail::symmetrize(G * Qn * G.transpose());
  try {
    return solve(A.transpose(), C.transpose(), GQG, Rn, G * Nn);
  } catch (const NoSolution& e) {
    if (!analysis::is_controllable(A.transpose(), C.transpose())) {
      throw NoSolution(
          "kalman: no stabilizing filter gain: (A, C) is not observable, and a filter exists only when every "
          "unobservable mode is stable ((A, C) detectable)");
    }
    throw NoSolution(fmt::format(
        "kalman: no stabilizing filter gain (the regulator's equation on (A', C')): {}", e.what()));
  }
}

// The filter (LqeResult or DlqeResult) whose gain and covariance are the dual regulator's
// solution `r`: L = K', P = S, with the estimator's poles eig(A - L C).
template <class Filter>
Filter filter_of(const MatrixRef& A, const MatrixRef& C, const RiccatiResult& r) {
  Filter out;
  out.L = r.K.transpose();
  out.P = r.S;
  out.estimator_poles = detail::eigenvalues(A - out.L * C);
  out.residual = r.residual;
  return out;
}

}  // namespace

LqeResult lqe(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
              const MatrixRef& Rn) {
  return lqe(A, G, C, Qn, Rn, Matrix::Zero(G.cols(), C.rows()));
}

LqeResult lqe(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
              const MatrixRef& Rn, const MatrixRef& Nn) {
  return filter_of<LqeResult>(A, C, dual_riccati(A, G, C, Qn, Rn, Nn, &care));
}

DlqeResult dlqe(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
                const MatrixRef& Rn) {
  return dlqe(A, G, C, Qn, Rn, Matrix::Zero(G.cols(), C.rows()));
}

DlqeResult dlqe(const MatrixRef& A, const MatrixRef& G, const MatrixRef& C, const MatrixRef& Qn,
                const MatrixRef& Rn, const MatrixRef& Nn) {
  DlqeResult out = filter_of<DlqeResult>(A, C, dual_riccati(A, G, C, Qn, Rn, Nn, &dare));
  const Matrix W = detail::symmetrize(C * out.P * C.transpose() + Rn);
  // M = P C' W^{-1}  <=>  W M' = C P.
  out.M = W.ldlt().solve(C * out.P).transpose();
  out.Z = detail::symmetrize(out.P - out.M * C * out.P);
  return out;
}

namespace {

lti::StateSpace estimator_model(const lti::StateSpace& sys, const Matrix& L) {
  const Eigen::Index n = sys.nx(), m = sys.nu(), p = sys.ny();
  Matrix Be(n, m + p), Ce(p + n, n), De = Matrix::Zero(p + n, m + p);
  Be << sys.B() - L * sys.D(), L;
  Ce << sys.C(), Matrix::Identity(n, n);
  De.topLeftCorner(p, m) = sys.D();
  return lti::StateSpace(sys.A() - L * sys.C(), Be, Ce, De, sys.timebase());
}

}  // namespace

KalmanResult kalman(const lti::StateSpace& sys, const MatrixRef& Qn, const MatrixRef& Rn) {
  return kalman(sys, Qn, Rn, Matrix::Zero(sys.nx(), sys.ny()));
}

KalmanResult kalman(const lti::StateSpace& sys, const MatrixRef& Qn, const MatrixRef& Rn,
                    const MatrixRef& Nn) {
  const Matrix G = Matrix::Identity(sys.nx(), sys.nx());
  if (sys.is_discrete()) {
    DlqeResult d = dlqe(sys.A(), G, sys.C(), Qn, Rn, Nn);
    lti::StateSpace est = estimator_model(sys, d.L);
    return KalmanResult{std::move(d.L), std::move(d.M), std::move(d.P), std::move(d.estimator_poles),
                        d.residual,     std::move(est)};
  }
  LqeResult c = lqe(sys.A(), G, sys.C(), Qn, Rn, Nn);
  lti::StateSpace est = estimator_model(sys, c.L);
  return KalmanResult{std::move(c.L), Matrix(sys.nx(), 0), std::move(c.P), std::move(c.estimator_poles),
                      c.residual,     std::move(est)};
}

}  // namespace motobalance::design
