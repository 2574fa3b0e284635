// Poles (eigenvalues), invariant zeros (the reduced system pencil, lti::invariant_zeros), DC gain.
#include "motobalance/analysis/poles_zeros.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "motobalance/core/eig.hpp"
#include "motobalance/lti/polynomial.hpp"
#include "motobalance/lti/zeros.hpp"

namespace motobalance::analysis {

CVector sort_desc_real(CVector v) {
  std::vector<Complex> tmp(v.data(), v.data() + v.size());
  std::stable_sort(tmp.begin(), tmp.end(), [](Complex a, Complex b) {
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = tmp[static_cast<size_t>(i)];
  return v;
}

std::vector<Eigen::Index> nearest_match(const CVector& targets, const CVector& candidates) {
  std::vector<bool> used(static_cast<size_t>(candidates.size()), false);
  std::vector<Eigen::Index> out(static_cast<size_t>(targets.size()), -1);
  for (Eigen::Index i = 0; i < targets.size(); ++i) {
    Eigen::Index best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < candidates.size(); ++j) {
      if (used[static_cast<size_t>(j)]) continue;
      const double d = std::abs(targets(i) - candidates(j));
      if (best < 0 || d < best_d) {
        best = j;
        best_d = d;
      }
    }
    if (best < 0) break;
    used[static_cast<size_t>(best)] = true;
    out[static_cast<size_t>(i)] = best;
  }
  return out;
}

CVector pole(const lti::StateSpace& sys) {
  if (sys.nx() == 0) return CVector(0);
  return sort_desc_real(eigenvalues(sys.A()));  // balanced dgeev
}

CVector pole(const lti::TransferFunction& g) { return sort_desc_real(lti::poly_roots(g.den())); }
CVector pole(const lti::Zpk& g) { return sort_desc_real(g.poles()); }

CVector zero(const lti::StateSpace& sys) {
  return sort_desc_real(lti::invariant_zeros(sys.A(), sys.B(), sys.C(), sys.D()));
}

CVector zero(const lti::TransferFunction& g) {
  if (g.num().cwiseAbs().maxCoeff() == 0.0) return CVector(0);
  return sort_desc_real(lti::poly_roots(g.num()));
}
CVector zero(const lti::Zpk& g) { return sort_desc_real(g.zeros()); }

Matrix dcgain(const lti::StateSpace& sys) {
  const Eigen::Index n = sys.nx();
  // Continuous: D - C A^{-1} B; discrete: D + C (I - A)^{-1} B.
  const Matrix M = sys.is_discrete() ? Matrix(Matrix::Identity(n, n) - sys.A()) : Matrix(-sys.A());
  Eigen::FullPivLU<Matrix> lu(M);
  if (n > 0 && !lu.isInvertible()) {
    return Matrix::Constant(sys.ny(), sys.nu(), std::numeric_limits<double>::infinity());
  }
  if (n == 0) return sys.D();
  return sys.D() + sys.C() * lu.solve(sys.B());
}

}  // namespace motobalance::analysis
