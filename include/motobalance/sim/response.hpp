// Time responses of linear models on a uniform grid (MATLAB's impulse, step, initial, lsim),
// computed exactly at the grid points through the matrix exponential.
#pragma once

#include <optional>
#include <vector>

#include "motobalance/core/types.hpp"
#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"

namespace motobalance::sim {

/// The default grid step of impulse, step and initial for continuous models (seconds).
inline constexpr double kDefaultStep = 0.01;

/// A sampled response. With N = t.size(), n states and p outputs:
/// - `t`: the N sample times (seconds), increasing;
/// - `y[j]`: N x p, row k the outputs at t[k], for input channel j (impulse and step: one entry
///   per input, y.size() == m; initial and lsim: a single entry, y.size() == 1);
/// - `x[j]`: N x n, row k the states at t[k], for the same channels as `y`.
struct Response {
  Vector t;
  std::vector<Matrix> y;
  std::vector<Matrix> x;

  /// The samples of output `output` for channel `input` (a column of y[input]).
  /// Throws DimensionError for an index out of range.
  Vector output(Eigen::Index output, Eigen::Index input = 0) const;
  /// The samples of state `state` for channel `input`. Throws DimensionError when out of range.
  Vector state(Eigen::Index state, Eigen::Index input = 0) const;
};

/// How lsim interpolates the input samples between grid points of a continuous model.
enum class InputHold {
  /// u(t) = u[k] on [t_k, t_{k+1}) (zero-order hold).
  kZoh,
  /// u(t) linear between u[k] and u[k+1] (first-order, triangle hold).
  kFoh,
};

/// The largest number of grid points (window / dt + 1) a response of the command line or of a
/// study may have: 10^6 points of a 3-state response are tens of MB, so a typo in a step cannot
/// exhaust memory. (time_grid's own limit, 1e8, is the last guard of the library.)
inline constexpr double kMaxGridPoints = 1e6;

/// The grid 0 : dt : t_final (inclusive): t_k = k dt for k = 0..N-1, N = floor(t_final/dt) + 1,
/// where a ratio t_final/dt within 1e-9 (relative) of an integer counts as that integer, so
/// that 0:0.01:5 has 501 points. Throws InvalidArgument unless t_final is finite and >= 0 and
/// dt is finite and > 0, or when the grid would have 1e8 points or more.
Vector time_grid(double t_final, double dt);
/// N, the number of points of time_grid(t_final, dt), without building the grid. Throws as
/// time_grid.
Eigen::Index time_grid_size(double t_final, double dt);

/// Impulse response, one channel per input j (u_j an impulse, the other inputs zero, x(0-) = 0).
///
/// Continuous: the unit Dirac impulse, x(t) = e^{A t} B_j for t > 0 and y(t) = C e^{A t} B_j;
/// the samples at t_k = k dt are x_k = Phi^k B_j with Phi = e^{A dt}, so sample 0 is the
/// right limit x(0+) = B_j, y(0+) = C B_j. The feedthrough term D delta(t) has no sample value
/// and is left out (as MATLAB and Octave do).
/// Discrete (Ts > 0): MATLAB's convention since R2012a, the response to the unit-area pulse
/// u[0] = 1/Ts, u[k > 0] = 0: y[0] = D_j / Ts, x[0] = 0, x[k] = A^{k-1} B_j / Ts,
/// y[k] = C A^{k-1} B_j / Ts (k >= 1), so that it approximates the continuous impulse response.
/// (Octave's control package 3.4 returns the unscaled unit-sample response, Ts times this.)
///
/// `dt`: continuous models use `dt` (default kDefaultStep); discrete models always step by Ts,
/// and a given `dt` must equal Ts (relative tolerance 1e-9). The grid is time_grid(t_final, dt).
/// Throws InvalidArgument for a bad t_final or dt, TimebaseError for dt != Ts on a discrete model.
Response impulse(const lti::StateSpace& sys, double t_final, std::optional<double> dt = std::nullopt);

/// Unit step response, one channel per input j: u_j(t) = 1 for t >= 0, x(0) = 0.
/// Continuous: exact samples x_{k+1} = Phi x_k + Gamma B_j with Phi = e^{A dt} and
/// Gamma B = integral_0^dt e^{A s} ds B (both from one exponential of [[A, B], [0, 0]] dt);
/// y_k = C x_k + D_j. Discrete: x[k+1] = A x[k] + B_j, y[k] = C x[k] + D_j.
/// Grid and throws as impulse().
Response step(const lti::StateSpace& sys, double t_final, std::optional<double> dt = std::nullopt);

/// Free response from x(0) = x0 (n-vector), u = 0: x_k = Phi^k x0 (continuous, Phi = e^{A dt}) or
/// A^k x0 (discrete), y_k = C x_k. One channel. Grid and throws as impulse(); DimensionError
/// unless x0 has n entries, InvalidArgument for non-finite x0.
Response initial(const lti::StateSpace& sys, const VectorRef& x0, double t_final,
                 std::optional<double> dt = std::nullopt);

/// Response to sampled inputs: row k of `u` (N x m) is u(t_k) on the grid `t` (N points,
/// uniformly spaced, relative tolerance 1e-9 on the spacing, any start time), x(t_0) = x0.
///
/// Continuous, exact for inputs that follow the chosen hold between the samples:
/// - InputHold::kFoh (the default, linear interpolation, as Octave's lsim; MATLAB chooses
///   between zoh and foh from the smoothness of u): with h the spacing and
///   e^{M h} for M = [[A, B, 0], [0, 0, I/h], [0, 0, 0]] holding Phi, Gamma1 = integral_0^h e^{As} ds B
///   and Gamma2 = (1/h) integral_0^h e^{As} (h - s) ds B,
///   x_{k+1} = Phi x_k + Gamma1 u_k + Gamma2 (u_{k+1} - u_k);
/// - InputHold::kZoh: x_{k+1} = Phi x_k + Gamma1 u_k.
/// y_k = C x_k + D u_k. Discrete: x[k+1] = A x[k] + B u[k] (the spacing must equal Ts; `hold`
/// does not apply).
/// Returns one channel. Throws DimensionError when u is not N x m or x0 not n; InvalidArgument
/// for an empty, non-finite or non-uniform (or non-increasing) grid, non-finite u or x0;
/// TimebaseError when a discrete model's grid spacing is not Ts.
Response lsim(const lti::StateSpace& sys, const MatrixRef& u, const VectorRef& t, const VectorRef& x0,
              InputHold hold = InputHold::kFoh);
/// lsim from x(t_0) = 0.
Response lsim(const lti::StateSpace& sys, const MatrixRef& u, const VectorRef& t,
              InputHold hold = InputHold::kFoh);

/// The same on the controllable canonical realization ss(g) (states are its states).
Response impulse(const lti::TransferFunction& g, double t_final, std::optional<double> dt = std::nullopt);
Response step(const lti::TransferFunction& g, double t_final, std::optional<double> dt = std::nullopt);

}  // namespace motobalance::sim
