// Boundary checks with messages that name the argument and the offending value.
#include "motobalance/core/check.hpp"

#include <fmt/format.h>

#include <cmath>

namespace motobalance::check {

void size(std::string_view name, const MatrixRef& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) {
    throw DimensionError(fmt::format("{} must be {}x{}, got {}x{}", name, rows, cols, m.rows(), m.cols()));
  }
}

void square(std::string_view name, const MatrixRef& m) {
  if (m.rows() != m.cols()) {
    throw DimensionError(fmt::format("{} must be square, got {}x{}", name, m.rows(), m.cols()));
  }
}

void finite(std::string_view name, const MatrixRef& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) {
        throw InvalidArgument(
            fmt::format("{}({}, {}) is {}: every entry must be finite", name, i, j, m(i, j)));
      }
    }
  }
}

void finite(std::string_view name, double value) {
  if (!std::isfinite(value)) {
    throw InvalidArgument(fmt::format("{} is {}: it must be finite", name, value));
  }
}

void positive(std::string_view name, double value) {
  finite(name, value);
  if (!(value > 0.0)) {
    throw InvalidArgument(fmt::format("{} is {}: it must be positive", name, value));
  }
}

void symmetric_definite(std::string_view name, const MatrixRef& m, bool strict) {
  square(name, m);
  finite(name, m);
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-10 * scale) {
    throw InvalidArgument(fmt::format("{} must be symmetric", name));
  }
  if (m.size() == 0) return;
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues().minCoeff();
  const double tol = static_cast<double>(m.rows()) * 1e-14 * scale;
  if (strict ? !(lo > tol) : lo < -tol) {
    throw InvalidArgument(fmt::format("{} must be positive {}definite (smallest eigenvalue {:.6g})", name,
                                      strict ? "" : "semi", lo));
  }
}

}  // namespace motobalance::check
