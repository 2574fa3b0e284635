// A fixed-structure static gain tuned for the worst case over a set of discrete scenario plants
// (the idea of MATLAB's systune/hinfstruct with a quadratic cost): u = -K C_i x on every plant
// x[k+1] = A_i x[k] + B_i u[k], K minimizing max_i trace(X0 P_i(K)), P_i the discrete Lyapunov
// solution of scenario i's closed loop with the stage cost x'Q_i x + u'R u, every closed loop
// required Schur stable. Derivative-free (Nelder-Mead with restarts), deterministic.
#pragma once

#include <vector>

#include "motobalance/core/types.hpp"

namespace motobalance::design {

/// One scenario: x[k+1] = A x[k] + B u[k], u = -K C x (C selects what the gain sees), the stage
/// cost x'Q x + u'R u (R common to every scenario).
struct GainScenario {
  Matrix A, B, C, Q;
};

/// The optimizer's settings.
struct MinimaxGainOptions {
  int max_evaluations = 4000;  ///< objective evaluations over all restarts
  int restarts = 4;            ///< fresh simplices around the best point after the first search
  /// A search stops when the simplex's objective values lie within this relative spread.
  double tolerance = 1e-10;
  /// The first simplex's steps, relative to each entry of the start (an entry of 0: this step).
  double initial_step = 0.1;
  /// The decay rate every loop must beat, in (0, 1]: each scenario's cost is that of the loop
  /// F / decay, i.e. Σ_k decay^(-2k) (x'Q x + u'R u) (Anderson and Moore's prescribed degree of
  /// stability), finite only when ρ(F) < decay; 1 is the plain cost.
  double decay = 1.0;
};

/// The cost of one scenario under K: trace(X0 P), P = G'P G + Q + C'K'R K C, G = F / decay,
/// F = A - B K C; +inf when ρ(F) >= decay (with decay = 1: when F is not Schur stable).
struct ScenarioCost {
  double cost = 0;
  double spectral_radius = 0;  ///< ρ(F), of the loop itself
};

/// Scenario `s`'s cost under `K` with the initial-state covariance X0 (n x n, n the plant's
/// states) and the input weight R. Throws DimensionError for sizes that do not fit.
/// Throws InvalidArgument for a decay outside (0, 1].
ScenarioCost scenario_cost(const GainScenario& s, const MatrixRef& R, const MatrixRef& X0, const MatrixRef& K,
                           double decay = 1.0);

/// The result of minimax_gain.
struct MinimaxGainResult {
  Matrix K;                          ///< the gain found (m x p)
  double objective = 0;              ///< max_i cost_i(K)
  double start_objective = 0;        ///< max_i cost_i(K0) (+inf when K0 destabilizes a scenario)
  double start_spectral_radius = 0;  ///< max_i ρ_i(K0)
  Eigen::Index worst = 0;            ///< the scenario of the largest cost at K
  Vector costs;                      ///< cost_i(K), one per scenario
  Vector spectral_radii;             ///< ρ_i(K), one per scenario
  int evaluations = 0;               ///< objective evaluations (the feasibility phase included)
  int iterations = 0;  ///< Nelder-Mead iterations (reflections, expansions, contractions, shrinks)
  int searches = 0;    ///< Nelder-Mead searches run (1 + the restarts that improved or ran)
  /// Evaluations spent first on the worst spectral radius alone, when K0 left a scenario unstable.
  int feasibility_evaluations = 0;
};

/// Minimizes max_i scenario_cost(s_i, R, X0, K) over K (m x p) from K0 (docs/robust.md, "The
/// robust_sf design kind"): Nelder-Mead on the entries of K scaled by K0's, restarted from the best
/// point with a fresh simplex `restarts` times. When K0 leaves a scenario at ρ >= decay (for
/// decay = 1: unstable), the worst spectral radius is minimized first until every scenario is
/// below (1 - 1e-6) decay. Throws InvalidArgument for no scenarios, sizes that do not fit or bad
/// options, NoSolution when no gain tried brings every scenario below the decay.
MinimaxGainResult minimax_gain(const std::vector<GainScenario>& scenarios, const MatrixRef& R,
                               const MatrixRef& X0, const MatrixRef& K0,
                               const MinimaxGainOptions& options = {});

}  // namespace motobalance::design
