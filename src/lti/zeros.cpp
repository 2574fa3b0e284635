// Transmission zeros by the QZ algorithm on the Rosenbrock pencil.
#include "motobalance/lti/zeros.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "motobalance/core/error.hpp"

namespace motobalance::lti {

MarkovLead markov_lead(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D) {
  if (D(0, 0) != 0.0) return {0, D(0, 0)};
  const Eigen::Index n = A.rows();
  const double na = std::max(A.norm(), 1e-300);
  Matrix CA = C;
  double scale = C.norm() * B.norm();
  for (Eigen::Index r = 1; r <= n; ++r) {
    const double m = (CA * B)(0, 0);
    if (std::abs(m) > 1e-12 * scale) return {r, m};
    CA = CA * A;
    scale *= na;
  }
  return {-1, 0.0};
}

CVector rosenbrock_zeros(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D) {
  const Eigen::Index n = A.rows(), m = B.cols(), p = C.rows();
  if (p != m) {
    throw DimensionError(
        fmt::format("transmission zeros need a square system, got {} outputs x {} inputs", p, m));
  }
  Eigen::Index expected = -1;
  if (m == 1) {
    const MarkovLead lead = markov_lead(A, B, C, D);
    if (lead.relative_degree < 0) return CVector(0);  // G = 0: no finite zeros to speak of
    expected = n - lead.relative_degree;
  }
  if (n == 0 || expected == 0) return CVector(0);
  Matrix P(n + m, n + m), E = Matrix::Zero(n + m, n + m);
  P << A, B, C, D;
  E.topLeftCorner(n, n).setIdentity();
  Eigen::GeneralizedEigenSolver<Matrix> qz(P, E, false);
  const auto& alpha = qz.alphas();
  const auto& beta = qz.betas();
  const Eigen::Index k = alpha.size();
  // Chordal distance from infinity: |beta| / hypot(|alpha|, |beta|).
  std::vector<double> fin(static_cast<size_t>(k));
  for (Eigen::Index i = 0; i < k; ++i) {
    fin[static_cast<size_t>(i)] =
        std::abs(beta(i)) / std::max(std::hypot(std::abs(alpha(i)), std::abs(beta(i))), 1e-300);
  }
  std::vector<Eigen::Index> order(static_cast<size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return fin[static_cast<size_t>(a)] > fin[static_cast<size_t>(b)];
  });
  std::vector<Complex> out;
  for (Eigen::Index j = 0; j < k; ++j) {
    const Eigen::Index i = order[static_cast<size_t>(j)];
    const bool keep = expected >= 0 ? j < expected : fin[static_cast<size_t>(i)] > 1e-10;
    if (keep) out.push_back(alpha(i) / beta(i));
  }
  CVector z(static_cast<Eigen::Index>(out.size()));
  for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = out[static_cast<size_t>(i)];
  // Conjugate pairs computed separately may differ in the last bits; make them exact conjugates.
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (std::abs(z(i).imag()) <= 1e-12 * std::abs(z(i))) z(i) = z(i).real();
  }
  return z;
}

}  // namespace motobalance::lti
