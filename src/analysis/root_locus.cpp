// Root locus: closed-loop poles of 1 + k G(s) = 0 over a gain grid, matched into branches.
#include "motobalance/analysis/root_locus.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/eig.hpp"
#include "motobalance/lti/zeros.hpp"

namespace motobalance::analysis {

namespace {

CVector closed_loop_poles(const lti::StateSpace& sys, double k) {
  const double d = sys.D()(0, 0);
  const Matrix Acl = sys.A() - (k / (1.0 + k * d)) * sys.B() * sys.C();
  return eigenvalues(Acl);
}

// Reorders `next` so that next(i) continues branch i of `prev` (min total distance; exhaustive for
// small orders, greedy beyond).
CVector match(const CVector& prev, const CVector& next) {
  const auto n = static_cast<size_t>(prev.size());
  std::vector<size_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  CVector out(prev.size());
  if (n <= 7) {
    std::vector<size_t> best = perm;
    double best_cost = std::numeric_limits<double>::infinity();
    do {
      double c = 0;
      for (size_t i = 0; i < n && c < best_cost; ++i)
        c += std::abs(prev(static_cast<Eigen::Index>(i)) - next(static_cast<Eigen::Index>(perm[i])));
      if (c < best_cost) {
        best_cost = c;
        best = perm;
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    for (size_t i = 0; i < n; ++i)
      out(static_cast<Eigen::Index>(i)) = next(static_cast<Eigen::Index>(best[i]));
    return out;
  }
  const std::vector<Eigen::Index> m = nearest_match(prev, next);
  for (size_t i = 0; i < n; ++i) out(static_cast<Eigen::Index>(i)) = next(m[i]);
  return out;
}

}  // namespace

RootLocus rlocus(const lti::StateSpace& sys, const Vector& gains) {
  lti::require_siso(sys, "rlocus");
  RootLocus rl{gains, CMatrix(sys.nx(), gains.size())};
  for (Eigen::Index j = 0; j < gains.size(); ++j) {
    CVector p = closed_loop_poles(sys, gains(j));
    rl.poles.col(j) = j == 0 ? sort_desc_real(p) : match(rl.poles.col(j - 1), p);
  }
  return rl;
}

RootLocus rlocus(const lti::StateSpace& sys) {
  lti::require_siso(sys, "rlocus");
  const lti::MarkovLead lead = lti::markov_lead(sys.A(), sys.B(), sys.C(), sys.D());
  if (lead.relative_degree < 0) return rlocus(sys, Vector::LinSpaced(2, 0.0, 1.0));  // G = 0
  // Scale of the plot: the largest pole or zero magnitude.
  double radius = 1.0;
  for (auto p : pole(sys)) radius = std::max(radius, std::abs(p));
  for (auto z : zero(sys)) radius = std::max(radius, std::abs(z));
  const double r = std::max<double>(1.0, static_cast<double>(lead.relative_degree));
  const double g = std::max(std::abs(lead.gain), 1e-300);
  // Asymptotic branches grow like (k |g|)^(1/r): stop when they are ~10x the plot radius.
  const double kmax = std::pow(10.0 * radius, r) / g;
  const double kmin = kmax * 1e-9;
  std::vector<double> k{0.0};
  const int base = 300;
  for (int i = 0; i <= base; ++i) k.push_back(kmin * std::pow(kmax / kmin, static_cast<double>(i) / base));
  // Refine where the poles jump by more than 2 % of the radius between neighbouring gains.
  for (int pass = 0; pass < 6; ++pass) {
    std::vector<double> refined{k.front()};
    CVector prev = sort_desc_real(closed_loop_poles(sys, k.front()));
    bool changed = false;
    for (size_t i = 1; i < k.size(); ++i) {
      CVector next = match(prev, closed_loop_poles(sys, k[i]));
      if ((next - prev).cwiseAbs().maxCoeff() > 0.02 * radius && refined.size() < 20000) {
        refined.push_back(0.5 * (k[i - 1] + k[i]));
        changed = true;
      }
      refined.push_back(k[i]);
      prev = next;
    }
    k.swap(refined);
    if (!changed) break;
  }
  return rlocus(sys, Eigen::Map<const Vector>(k.data(), static_cast<Eigen::Index>(k.size())));
}

}  // namespace motobalance::analysis
