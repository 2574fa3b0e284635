// Shared test data for the design tests: the thesis's motorcycle, seeded random systems and the
// Octave reference files (tests/oracle/data/design_*.json).
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "motobalance/core/types.hpp"

namespace motobalance::design::testing {

/// The rounded matrices of thesis appendix .2 (states [theta, theta_dot, omega], input V_m).
struct Motorcycle {
  Matrix A{{0.0, 1.0, 0.0}, {96.524, 0.0, 0.0194}, {-96.524, 0.0, -0.667}};
  Matrix B{{0.0}, {-1.0235}, {34.7743}};
  Matrix C{{1.0, 0.0, 0.0}};
  Matrix D{{0.0}};
};

/// Seeded generator of dense random test problems.
class RandomSystems {
 public:
  explicit RandomSystems(unsigned seed) : gen_(seed) {}
  Matrix normal(Eigen::Index rows, Eigen::Index cols) {
    Matrix M(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = dist_(gen_);
    return M;
  }
  /// A symmetric positive definite matrix M M' + delta I.
  Matrix spd(Eigen::Index n, double delta = 0.1) {
    const Matrix M = normal(n, n);
    return M * M.transpose() + delta * Matrix::Identity(n, n);
  }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }

 private:
  std::mt19937 gen_;
  std::normal_distribution<double> dist_{0.0, 1.0};
};

/// Reads tests/oracle/data/<name>.json, or nothing when the file is not there (the Octave data
/// come from the branch `oracle`).
inline std::optional<nlohmann::json> oracle(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::path(MOTOBALANCE_SOURCE_DIR) / "tests" / "oracle" / "data" / (name + ".json");
  std::ifstream in(p);
  if (!in) return std::nullopt;
  return nlohmann::json::parse(in);
}

/// A JSON array of rows as a matrix.
inline Matrix to_matrix(const nlohmann::json& j) {
  const auto rows = static_cast<Eigen::Index>(j.size());
  const auto cols = rows > 0 ? static_cast<Eigen::Index>(j[0].size()) : 0;
  Matrix M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index k = 0; k < cols; ++k)
      M(i, k) = j[static_cast<size_t>(i)][static_cast<size_t>(k)].get<double>();
  return M;
}

/// A JSON array of [re, im] pairs as a complex vector.
inline CVector to_cvector(const nlohmann::json& j) {
  CVector v(static_cast<Eigen::Index>(j.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const auto& e = j[static_cast<size_t>(i)];
    v(i) = Complex(e[0].get<double>(), e[1].get<double>());
  }
  return v;
}

/// ||X - Y||_F / ||Y||_F.
inline double rel_diff(const MatrixRef& X, const MatrixRef& Y) { return (X - Y).norm() / Y.norm(); }

/// True when every eigenvalue of the symmetric M is >= -tol * ||M||.
inline bool is_psd(const MatrixRef& M, double tol = 1e-12) {
  const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (M + M.transpose()));
  return es.eigenvalues().minCoeff() >= -tol * std::max(1.0, M.norm());
}

/// Eigenvalues of M after Osborne balancing by powers of 2 (D^{-1} M D with rows and columns of
/// equal 1-norms off the diagonal): a test-side check independent of the library's LAPACK
/// eigenvalue routine, accurate on closed loops with gains of 1e9 next to entries of 1.
inline CVector balanced_eigenvalues(const MatrixRef& M) {
  Matrix W = M;
  const Eigen::Index n = W.rows();
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = W.col(i).cwiseAbs().sum() - std::abs(W(i, i));
      const double r = W.row(i).cwiseAbs().sum() - std::abs(W(i, i));
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      const double g0 = r / 2.0, g1 = r * 2.0;
      double cc = c;
      while (cc < g0) cc *= 4.0, f *= 2.0;
      while (cc >= g1) cc /= 4.0, f /= 2.0;
      if (f != 1.0 && (c * f + r / f) < 0.95 * (c + r)) {
        W.col(i) *= f;
        W.row(i) /= f;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return Eigen::EigenSolver<Matrix>(W, false).eigenvalues();
}

/// True when every value of `a` has a partner in `b` within rel * max(1, |a|) (greedy matching).
inline bool same_multiset(const CVector& a, const CVector& b, double rel) {
  if (a.size() != b.size()) return false;
  std::vector<bool> used(static_cast<size_t>(b.size()), false);
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    Eigen::Index best = -1;
    double bd = INFINITY;
    for (Eigen::Index j = 0; j < b.size(); ++j) {
      if (used[static_cast<size_t>(j)]) continue;
      const double d = std::abs(a(i) - b(j));
      if (d < bd) {
        bd = d;
        best = j;
      }
    }
    if (best < 0 || bd > rel * std::max(1.0, std::abs(a(i)))) return false;
    used[static_cast<size_t>(best)] = true;
  }
  return true;
}

}  // namespace motobalance::design::testing
