// The worst-case quadratic cost of a static gain over scenario plants, and its derivative-free
// minimization (Nelder-Mead with restarts; a feasibility phase on the spectral radius first).
#include "motobalance/design/minimax_gain.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "motobalance/core/check.hpp"
#include "motobalance/core/eig.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::design {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The feasibility phase ends below this fraction of the decay: the quadratic cost is finite there
// and takes over, pushing the radius further in.
constexpr double kFeasibleFraction = 1.0 - 1e-6;

double spectral_radius(const Matrix& F) {
  const CVector ev = eigenvalues(F);
  double r = 0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) r = std::max(r, std::abs(ev(i)));
  return r;
}

void check_scenario(const GainScenario& s, Eigen::Index i, const MatrixRef& R, const MatrixRef& X0,
                    const MatrixRef& K) {
  const std::string w = fmt::format("minimax_gain: scenario {}", i + 1);
  check::square(w + ": A", s.A);
  const Eigen::Index n = s.A.rows(), m = R.rows();
  check::size(w + ": B", s.B, n, m);
  check::size(w + ": C", s.C, K.cols(), n);
  check::size(w + ": Q", s.Q, n, n);
  check::size("minimax_gain: X0", X0, n, n);
  check::size("minimax_gain: K", K, m, s.C.rows());
}

// One Nelder-Mead search on f over y (K = K0 + diag(scale) y), from the simplex y0 + step e_j.
struct Search {
  Vector best;
  double value = kInf;
  int evaluations = 0, iterations = 0;
};

Search nelder_mead(const std::function<double(const Vector&)>& f, const Vector& y0, double step,
                   double tolerance, int budget, const std::function<bool(double)>& done_early) {
  const Eigen::Index d = y0.size();
  std::vector<Vector> x(static_cast<size_t>(d + 1), y0);
  std::vector<double> fx(static_cast<size_t>(d + 1));
  Search s;
  const auto eval = [&](const Vector& y) {
    ++s.evaluations;
    return f(y);
  };
  for (Eigen::Index j = 0; j < d; ++j) x[static_cast<size_t>(j + 1)](j) += step;
  for (size_t j = 0; j < x.size(); ++j) fx[j] = eval(x[j]);
  std::vector<size_t> order(x.size());
  while (true) {
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return fx[a] < fx[b]; });
    const size_t lo = order.front(), hi = order.back(), second = order[order.size() - 2];
    s.best = x[lo];
    s.value = fx[lo];
    if (done_early(fx[lo]) || s.evaluations >= budget) break;
    // Converged: the values agree to the tolerance (relative) or the simplex has collapsed.
    double diameter = 0;
    for (const Vector& v : x) diameter = std::max(diameter, (v - x[lo]).cwiseAbs().maxCoeff());
    if (std::isfinite(fx[hi]) && fx[hi] - fx[lo] <= tolerance * std::abs(fx[lo])) break;
    if (diameter < 1e-13) break;
    ++s.iterations;
    Vector centroid = Vector::Zero(d);
    for (size_t j = 0; j < x.size(); ++j)
      if (j != hi) centroid += x[j];
    centroid /= static_cast<double>(d);
    const Vector xr = centroid + (centroid - x[hi]);
    const double fr = eval(xr);
    if (fr < fx[lo]) {
      const Vector xe = centroid + 2.0 * (centroid - x[hi]);
      const double fe = eval(xe);
      if (fe < fr) {
        x[hi] = xe;
        fx[hi] = fe;
      } else {
        x[hi] = xr;
        fx[hi] = fr;
      }
      continue;
    }
    if (fr < fx[second]) {
      x[hi] = xr;
      fx[hi] = fr;
      continue;
    }
    // Contract: outside when the reflection beat the worst, inside otherwise.
    const bool outside = fr < fx[hi];
    const Vector xc =
        outside ? Vector(centroid + 0.5 * (xr - centroid)) : Vector(centroid + 0.5 * (x[hi] - centroid));
    const double fc = eval(xc);
    if (fc < (outside ? fr : fx[hi])) {
      x[hi] = xc;
      fx[hi] = fc;
      continue;
    }
    for (size_t j = 0; j < x.size(); ++j) {  // shrink towards the best
      if (j == lo) continue;
      x[j] = x[lo] + 0.5 * (x[j] - x[lo]);
      fx[j] = eval(x[j]);
    }
  }
  return s;
}

// scenario_cost without the size checks (minimax_gain checks every scenario once).
ScenarioCost cost_of(const GainScenario& s, const MatrixRef& R, const MatrixRef& X0, const MatrixRef& K,
                     double decay) {
  const Eigen::Index n = s.A.rows();
  const Matrix KC = K * s.C;
  const Matrix F = s.A - s.B * KC;
  ScenarioCost c;
  c.spectral_radius = spectral_radius(F);
  if (!(c.spectral_radius < decay)) {
    c.cost = kInf;
    return c;
  }
  // P = G'P G + W (G = F / decay) by its Kronecker form (the scenario plants have a few states):
  // vec(G'P G) = (G' ⊗ G') vec(P).
  const Matrix W = s.Q + KC.transpose() * R * KC;
  const Matrix Ft = F.transpose() / decay;  // the loop F / decay
  Matrix L = Matrix::Identity(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) L.block(i * n, j * n, n, n) -= Ft(i, j) * Ft;
  const Vector p = L.partialPivLu().solve(W.reshaped());
  const Matrix P = p.reshaped(n, n);
  c.cost = (X0 * P).trace();
  if (!std::isfinite(c.cost)) c.cost = kInf;
  return c;
}

}  // namespace

ScenarioCost scenario_cost(const GainScenario& s, const MatrixRef& R, const MatrixRef& X0, const MatrixRef& K,
                           double decay) {
  check_scenario(s, 0, R, X0, K);
  if (!(decay > 0.0 && decay <= 1.0))
    throw InvalidArgument(fmt::format("scenario_cost: decay = {} must lie in (0, 1]", decay));
  return cost_of(s, R, X0, K, decay);
}

MinimaxGainResult minimax_gain(const std::vector<GainScenario>& scenarios, const MatrixRef& R,
                               const MatrixRef& X0, const MatrixRef& K0, const MinimaxGainOptions& options) {
  if (scenarios.empty()) throw InvalidArgument("minimax_gain: no scenarios");
  check::square("minimax_gain: R", R);
  check::finite("minimax_gain: K0", K0);
  for (size_t i = 0; i < scenarios.size(); ++i)
    check_scenario(scenarios[i], static_cast<Eigen::Index>(i), R, X0, K0);
  if (!(options.max_evaluations > 0 && options.restarts >= 0 && options.tolerance > 0 &&
        options.initial_step > 0 && options.decay > 0 && options.decay <= 1))
    throw InvalidArgument(
        "minimax_gain: the options need max_evaluations > 0, restarts >= 0, tolerance > 0, "
        "initial_step > 0 and decay in (0, 1]");

  const Eigen::Index d = K0.size();
  Vector scale(d);
  for (Eigen::Index j = 0; j < d; ++j) scale(j) = K0.reshaped()(j) != 0.0 ? std::abs(K0.reshaped()(j)) : 1.0;
  const auto gain = [&](const Vector& y) {
    Matrix K = K0;
    K.reshaped() += scale.cwiseProduct(y);
    return K;
  };
  const auto evaluate = [&](const Matrix& K, Vector* costs, Vector* radii) {
    double worst = 0, worst_radius = 0;
    for (size_t i = 0; i < scenarios.size(); ++i) {
      const ScenarioCost c = cost_of(scenarios[i], R, X0, K, options.decay);
      worst = std::max(worst, c.cost);
      worst_radius = std::max(worst_radius, c.spectral_radius);
      if (costs) (*costs)(static_cast<Eigen::Index>(i)) = c.cost;
      if (radii) (*radii)(static_cast<Eigen::Index>(i)) = c.spectral_radius;
    }
    return std::pair{worst, worst_radius};
  };

  MinimaxGainResult r;
  const auto [start, start_radius] = evaluate(K0, nullptr, nullptr);
  r.start_objective = start;
  r.start_spectral_radius = start_radius;
  Vector y = Vector::Zero(d);
  int budget = options.max_evaluations;
  const double feasible = kFeasibleFraction * options.decay;
  if (!std::isfinite(start)) {
    // Phase 1: the worst spectral radius alone, until every scenario is below the decay.
    const Search s =
        nelder_mead([&](const Vector& v) { return evaluate(gain(v), nullptr, nullptr).second; }, y,
                    options.initial_step, 1e-12, budget, [&](double v) { return v < feasible; });
    r.feasibility_evaluations = s.evaluations;
    r.evaluations += s.evaluations;
    r.iterations += s.iterations;
    ++r.searches;
    budget -= s.evaluations;
    if (!(s.value < feasible)) {
      throw NoSolution(fmt::format(
          "minimax_gain: no gain tried brings every scenario's spectral radius below {:.6g} (the smallest "
          "worst radius found is {:.6g} after {} evaluations)",
          options.decay, s.value, s.evaluations));
    }
    y = s.best;
  }
  // Phase 2: the worst cost, restarted from the best point while the restarts improve it.
  const auto objective = [&](const Vector& v) { return evaluate(gain(v), nullptr, nullptr).first; };
  double best = objective(y);
  ++r.evaluations;
  --budget;
  for (int k = 0; k <= options.restarts && budget > d + 1; ++k) {
    const Search s = nelder_mead(objective, y, options.initial_step, options.tolerance, budget,
                                 [](double) { return false; });
    r.evaluations += s.evaluations;
    r.iterations += s.iterations;
    ++r.searches;
    budget -= s.evaluations;
    const bool improved = s.value < best - options.tolerance * std::abs(best);
    if (s.value < best) {
      best = s.value;
      y = s.best;
    }
    if (!improved && k > 0) break;
  }
  r.K = gain(y);
  r.costs.resize(static_cast<Eigen::Index>(scenarios.size()));
  r.spectral_radii.resize(r.costs.size());
  r.objective = evaluate(r.K, &r.costs, &r.spectral_radii).first;
  r.costs.maxCoeff(&r.worst);
  return r;
}

}  // namespace motobalance::design
