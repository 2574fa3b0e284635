// Discrete redesign on the zero-order-hold model: dlqr, mapped-pole placement and observers, and
// the sampled Kalman filter with Van Loan's process-noise covariance.
#include "motobalance/design/redesign.hpp"

#include <fmt/format.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "detail.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/c2d.hpp"

namespace motobalance::design {

namespace {

lti::StateSpace zoh(const lti::StateSpace& sys, double Ts, const char* what) {
  lti::require_continuous(sys.timebase(), what);
  lti::check_sampling_time("Ts", Ts);
  return lti::c2d(sys, Ts, lti::C2dMethod::kZoh);
}

}  // namespace

CVector map_poles(const CVector& s_poles, double Ts) {
  lti::check_sampling_time("Ts", Ts);
  CVector z(s_poles.size());
  for (Eigen::Index i = 0; i < s_poles.size(); ++i) {
    if (!std::isfinite(s_poles(i).real()) || !std::isfinite(s_poles(i).imag())) {
      throw InvalidArgument(fmt::format("map_poles: pole {} is not finite", i));
    }
    z(i) = std::exp(s_poles(i) * Ts);
  }
  return z;
}

CVector map_poles(const Vector& s_poles, double Ts) {
  return map_poles(CVector(s_poles.cast<Complex>()), Ts);
}

LqrResult redesign_lqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R, double Ts) {
  return dlqr(zoh(sys, Ts, "redesign_lqr (the continuous plant)"), Q, R);
}

lti::StateSpace zoh_with_input_delay(const lti::StateSpace& sys, double Ts) {
  const lti::StateSpace Pd = zoh(sys, Ts, "zoh_with_input_delay (the continuous plant)");
  const Eigen::Index n = Pd.nx(), m = Pd.nu(), p = Pd.ny();
  Matrix A = Matrix::Zero(n + m, n + m), B = Matrix::Zero(n + m, m), C(p, n + m);
  A.topLeftCorner(n, n) = Pd.A();
  A.topRightCorner(n, m) = Pd.B();
  B.bottomRows(m).setIdentity();
  C << Pd.C(), Pd.D();
  return lti::StateSpace(A, B, C, Matrix::Zero(p, m), Pd.timebase());
}

LqrResult redesign_lqr_delayed(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R,
                               double Ts) {
  const lti::StateSpace Pa = zoh_with_input_delay(sys, Ts);
  const Eigen::Index n = sys.nx(), m = sys.nu();
  check::size("Q", Q, n, n);
  Matrix Qa = Matrix::Zero(n + m, n + m);
  Qa.topLeftCorner(n, n) = Q;
  return dlqr(Pa, Qa, R);
}

PlaceResult redesign_place(const lti::StateSpace& sys, const CVector& poles, double Ts) {
  const lti::StateSpace Pd = zoh(sys, Ts, "redesign_place (the continuous plant)");
  return place(Pd, map_poles(poles, Ts));
}

PlaceResult redesign_place(const lti::StateSpace& sys, const Vector& poles, double Ts) {
  return redesign_place(sys, CVector(poles.cast<Complex>()), Ts);
}

ObserverResult redesign_observer(const lti::StateSpace& sys, const CVector& poles, double Ts,
                                 EstimatorForm form) {
  const lti::StateSpace Pd = zoh(sys, Ts, "redesign_observer (the continuous plant)");
  const CVector z = map_poles(poles, Ts);
  if (form == EstimatorForm::kCurrent) return current_observer_gain(Pd, z);
  return observer_gain(Pd, z);
}

Matrix discrete_process_noise(const MatrixRef& A, const MatrixRef& G, const MatrixRef& Qn, double Ts) {
  check::square("A", A);
  const Eigen::Index n = A.rows();
  if (G.rows() != n) {
    throw DimensionError(
        fmt::format("discrete_process_noise: G is {} x {}, it needs n = {} rows", G.rows(), G.cols(), n));
  }
  check::size("Qn", Qn, G.cols(), G.cols());
  check::finite("A", A);
  check::finite("G", G);
  check::finite("Qn", Qn);
  check::symmetric_definite("Qn", Qn, false);
  lti::check_sampling_time("Ts", Ts);
  // Van Loan (1978): exp([[-A, W], [0, A']] Ts) = [[., F12], [0, F22]], Qd = F22' F12.
  const Matrix W = G * detail::symmetrize(Qn) * G.transpose();
  Matrix M = Matrix::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = -A * Ts;
  M.topRightCorner(n, n) = W * Ts;
  M.bottomRightCorner(n, n) = A.transpose() * Ts;
  const Matrix E = M.exp();
  const Matrix Qd = E.bottomRightCorner(n, n).transpose() * E.topRightCorner(n, n);
  return detail::symmetrize(Qd);
}

KalmdResult kalmd(const lti::StateSpace& sys, const MatrixRef& G, const MatrixRef& Qn, const MatrixRef& Rn,
                  double Ts) {
  const lti::StateSpace Pd = zoh(sys, Ts, "kalmd (the continuous plant)");
  check::size("Rn", Rn, sys.ny(), sys.ny());
  check::finite("Rn", Rn);
  Matrix Qd = discrete_process_noise(sys.A(), G, Qn, Ts);
  Matrix Rd = Rn / Ts;
  KalmanResult filter = kalman(Pd, Qd, Rd);
  return KalmdResult{std::move(Qd), std::move(Rd), std::move(filter)};
}

KalmdResult kalmd(const lti::StateSpace& sys, const MatrixRef& Qn, const MatrixRef& Rn, double Ts) {
  return kalmd(sys, Matrix::Identity(sys.nx(), sys.nx()), Qn, Rn, Ts);
}

}  // namespace motobalance::design
