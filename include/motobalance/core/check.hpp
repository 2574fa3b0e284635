// Argument checks at the library boundary. Each throws a typed error naming the argument.
#pragma once

#include <string_view>

#include "motobalance/core/error.hpp"
#include "motobalance/core/types.hpp"

namespace motobalance::check {

/// Throws DimensionError unless `m` is rows x cols.
void size(std::string_view name, const MatrixRef& m, Eigen::Index rows, Eigen::Index cols);
/// Throws DimensionError unless `m` is square.
void square(std::string_view name, const MatrixRef& m);
/// Throws InvalidArgument if any entry of `m` is NaN or infinite, naming it `name(i, j)` (1-based).
void finite(std::string_view name, const MatrixRef& m);
/// Throws InvalidArgument unless `value` is finite.
void finite(std::string_view name, double value);
/// Throws InvalidArgument unless `value` is finite and > 0.
void positive(std::string_view name, double value);
/// Relative tolerance of symmetric_definite's symmetry test: |m - m'| <= 1e-10 max |m_ij|.
inline constexpr double kSymmetryTolerance = 1e-10;
/// Relative tolerance of its definiteness test, per row: the smallest eigenvalue must exceed
/// n 1e-14 max |lambda| (definite) or be at least -n 1e-14 max |lambda| (semidefinite).
inline constexpr double kDefinitenessTolerance = 1e-14;
/// Throws InvalidArgument unless `m` is square, finite, symmetric and positive semidefinite
/// (`strict` = false) or positive definite (`strict` = true), by the relative tests above (so
/// the scale of `m` does not matter: 1e-20 I is definite). Messages index entries from 1.
void symmetric_definite(std::string_view name, const MatrixRef& m, bool strict);

}  // namespace motobalance::check
