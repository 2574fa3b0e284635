// Reading the GNU Octave reference data of tests/oracle/data (see tests/oracle/README.md).
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "motobalance/core/types.hpp"

namespace motobalance::testing {

inline const std::string kSourceDir = MOTOBALANCE_SOURCE_DIR;

inline nlohmann::json load_oracle(const std::string& file) {
  std::ifstream in(kSourceDir + "/tests/oracle/data/" + file);
  if (!in) throw std::runtime_error("missing oracle file " + file);
  return nlohmann::json::parse(in);
}

/// Arrays of rows -> Matrix ([] is 0x0).
inline Matrix matrix_of(const nlohmann::json& j) {
  if (j.empty()) return Matrix(0, 0);
  Matrix m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index k = 0; k < m.cols(); ++k)
      m(i, k) = j[static_cast<size_t>(i)][static_cast<size_t>(k)].get<double>();
  return m;
}

/// Flat array -> Vector.
inline Vector vector_of(const nlohmann::json& j) {
  Vector v(static_cast<Eigen::Index>(j.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = j[static_cast<size_t>(i)].get<double>();
  return v;
}

/// [[re, im], ...] -> CVector.
inline CVector complex_of(const nlohmann::json& j) {
  CVector v(static_cast<Eigen::Index>(j.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    v(i) = Complex(j[static_cast<size_t>(i)][0].get<double>(), j[static_cast<size_t>(i)][1].get<double>());
  }
  return v;
}

/// ||a - b|| / max(||b||, floor): relative difference with a floor for matrices near zero.
inline double rel_diff(const Matrix& a, const Matrix& b, double floor = 1e-300) {
  return (a - b).norm() / std::max(b.norm(), floor);
}

/// Largest distance from an element of `a` to its partner in `b` (greedy multiset matching),
/// relative to max |b|.
inline double multiset_rel_diff(const CVector& a, const CVector& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(static_cast<size_t>(b.size()), false);
  double worst = 0, scale = 1e-300;
  for (auto x : b) scale = std::max(scale, std::abs(x));
  for (auto x : a) {
    Eigen::Index best = -1;
    for (Eigen::Index i = 0; i < b.size(); ++i) {
      if (!used[static_cast<size_t>(i)] && (best < 0 || std::abs(x - b(i)) < std::abs(x - b(best)))) best = i;
    }
    used[static_cast<size_t>(best)] = true;
    worst = std::max(worst, std::abs(x - b(best)));
  }
  return worst / scale;
}

}  // namespace motobalance::testing
