// Discrete redesign at a sampling period Ts of continuous designs: the same weights,
// poles or noise intensities applied to the zero-order-hold model of the plant, so that the gains
// are exact for the sampled plant instead of being continuous gains run by a sampler.
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/design/compensator.hpp"
#include "motobalance/design/kalman.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/design/observer.hpp"
#include "motobalance/design/place.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::design {

/// The z-plane image z = e^{s Ts} of s-plane poles (the map of the sampled plant's own poles
/// under a zero-order hold). Throws InvalidArgument unless Ts is finite and > 0 or for
/// non-finite poles.
CVector map_poles(const CVector& s_poles, double Ts);
/// map_poles of real poles.
CVector map_poles(const Vector& s_poles, double Ts);

/// dlqr on the zero-order-hold model of the continuous `sys` at Ts with the same Q and R:
/// minimizes sum_k x[k]'Q x[k] + u[k]'R u[k] for x[k+1] = Ad x[k] + Bd u[k],
/// (Ad, Bd) = lti::c2d(sys, Ts, kZoh). Scaling both weights by Ts (the Riemann sum of the
/// continuous cost) leaves K unchanged, so K tends to the continuous lqr gain as Ts -> 0.
/// This is NOT MATLAB's lqrd(A, B, Q, R, Ts), which minimizes the continuous cost
/// ∫ x'Q x + u'R u dt over the held input and so uses the sampled weights Qd, Rd and a cross
/// weight Nd (integrals of e^{A t} over one period) in dlqr; both gains tend to the continuous
/// lqr gain as Ts -> 0, but they differ at any finite Ts.
/// Sizes: Q n x n, R m x m. Throws TimebaseError when `sys` is discrete, InvalidArgument for a
/// bad Ts, and as dlqr.
LqrResult redesign_lqr(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R, double Ts);

/// The zero-order-hold model of the continuous `sys` at Ts with one sample of input delay, the
/// input held for a full period after it was computed: with ξ = [x; u_a] (n + m states, u_a the
/// input being applied),
///   ξ[k+1] = [[Ad, Bd], [0, 0]] ξ[k] + [0; I] u[k],   y = [C, D] ξ[k],
/// so the command u[k] computed at k is applied on [(k+1) Ts, (k+2) Ts) (Franklin, Powell &
/// Workman, "Digital Control of Dynamic Systems", 3rd ed., §4.3.4, a delay of one period).
/// Throws TimebaseError when `sys` is discrete, InvalidArgument for a bad Ts.
lti::StateSpace zoh_with_input_delay(const lti::StateSpace& sys, double Ts);

/// dlqr on zoh_with_input_delay(sys, Ts) with the state weight Q on x and none on the applied
/// input (Q_ξ = blkdiag(Q, 0), R on the new command): the gain K_ξ = [K_x, K_u] (m x (n + m))
/// of u[k] = -K_x x[k] - K_u u_a[k] for a controller that knows its one-sample computation
/// delay (it uses its previous command u_a[k] = u[k-1]). Throws as redesign_lqr.
LqrResult redesign_lqr_delayed(const lti::StateSpace& sys, const MatrixRef& Q, const MatrixRef& R, double Ts);

/// Pole placement on the zero-order-hold model at Ts with the continuous poles mapped by
/// z = e^{s Ts}: place(c2d(sys, Ts, kZoh), map_poles(poles, Ts)). Throws TimebaseError when
/// `sys` is discrete, InvalidArgument for a bad Ts, and as place.
PlaceResult redesign_place(const lti::StateSpace& sys, const CVector& poles, double Ts);
/// redesign_place with real poles.
PlaceResult redesign_place(const lti::StateSpace& sys, const Vector& poles, double Ts);

/// A discrete observer on the zero-order-hold model Pd = c2d(sys, Ts, kZoh) with the
/// continuous observer poles mapped by z = e^{s Ts}:
/// - kPredictor: L with eig(Ad - L C) = e^{poles Ts} (observer_gain), for
///   x̂[k+1] = Ad x̂ + Bd u + L (y - C x̂);
/// - kCurrent: the measurement-update gain M with eig(Ad - M C Ad) = e^{poles Ts}
///   (current_observer_gain), for design::compensator's current form.
/// Throws TimebaseError when `sys` is discrete, InvalidArgument for a bad Ts, and as
/// observer_gain / current_observer_gain.
ObserverResult redesign_observer(const lti::StateSpace& sys, const CVector& poles, double Ts,
                                 EstimatorForm form = EstimatorForm::kPredictor);

/// The covariance of the sampled effect of continuous white process noise over one period:
/// x' = A x + G w with E{w(t) w(s)'} = Qn δ(t - s) gives, at the sampling instants,
/// x[k+1] = e^{A Ts} x[k] + w_d[k] with
///   Qd = E{w_d w_d'} = ∫_0^Ts e^{A τ} G Qn G' e^{A' τ} dτ   (n x n, symmetric, PSD),
/// computed by Van Loan's method (C. F. Van Loan, "Computing integrals involving the matrix
/// exponential", IEEE Trans. Automatic Control 23(3), 1978): with
/// M = [[-A, G Qn G'], [0, A']] Ts, e^M = [[F11, F12], [0, F22]], F22 = e^{A' Ts} and
/// Qd = F22' F12 (symmetrized).
/// Sizes: A n x n, G n x q, Qn q x q (symmetric PSD). Throws DimensionError, InvalidArgument for
/// non-finite entries, Qn not symmetric PSD or a bad Ts.
Matrix discrete_process_noise(const MatrixRef& A, const MatrixRef& G, const MatrixRef& Qn, double Ts);

/// The discrete Kalman filter of a continuous plant sampled at Ts (MATLAB's kalmd).
///
/// - `Qd`: n x n process-noise covariance of the sampled model, discrete_process_noise(A, G, Qn, Ts).
/// - `Rd`: p x p measurement-noise covariance Rn / Ts: continuous white measurement noise of
///   intensity Rn averaged over one sampling period (an integrate-and-dump anti-aliasing
///   filter) has covariance Rn / Ts.
/// - `filter`: kalman(c2d(sys, Ts, kZoh), Qd, Rd) (dlqe with G = I): the predictor gain L, the
///   measurement-update gain M (for design::compensator's current form), the a priori
///   covariance P, the estimator poles and the filter model.
///
/// The intensities are those of the continuous design (thesis §5.2, eq. (5.1): G = I in the
/// overload without G). No cross-covariance between process and measurement noise.
struct KalmdResult {
  Matrix Qd;
  Matrix Rd;
  KalmanResult filter;
};

/// kalmd with the process noise on every state (G = I, as thesis eq. (5.1) and kalman()).
/// Sizes: Qn n x n, Rn p x p. Throws TimebaseError when `sys` is discrete, InvalidArgument for a
/// bad Ts, and as discrete_process_noise and dlqe (Rn must be symmetric positive definite).
KalmdResult kalmd(const lti::StateSpace& sys, const MatrixRef& Qn, const MatrixRef& Rn, double Ts);
/// kalmd with the process noise entering through G (n x q; Qn q x q).
KalmdResult kalmd(const lti::StateSpace& sys, const MatrixRef& G, const MatrixRef& Qn, const MatrixRef& Rn,
                  double Ts);

}  // namespace motobalance::design
