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
            fmt::format("{}({}, {}) is {}: every entry must be finite", name, i + 1, j + 1, m(i, j)));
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
  if (m.size() == 0) return;
  // Relative tests: a weight of 1e-20 is as definite as one of 1, only its scale differs.
  const double scale = m.cwiseAbs().maxCoeff();
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > kSymmetryTolerance * scale) {
    throw InvalidArgument(
        fmt::format("{} is not symmetric (relative test, tolerance {:g} x its largest |entry|)", name,
                    kSymmetryTolerance));
  }
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues().minCoeff();
  const double big = eig.eigenvalues().cwiseAbs().maxCoeff();
  const double rel = static_cast<double>(m.rows()) * kDefinitenessTolerance;
  if (strict ? !(lo > rel * big) : lo < -rel * big) {
    throw InvalidArgument(fmt::format(
        "{} is not positive {}definite: its smallest eigenvalue {:.6g} is {} {:g} x its largest |eigenvalue| "
        "{:.6g} (relative test)",
        name, strict ? "" : "semi", lo, strict ? "not above" : "below", strict ? rel : -rel, big));
  }
}

}  // namespace motobalance::check
