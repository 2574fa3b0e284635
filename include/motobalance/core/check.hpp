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
/// Throws InvalidArgument if any entry of `m` is NaN or infinite.
void finite(std::string_view name, const MatrixRef& m);
/// Throws InvalidArgument unless `value` is finite.
void finite(std::string_view name, double value);
/// Throws InvalidArgument unless `value` is finite and > 0.
void positive(std::string_view name, double value);
/// Throws InvalidArgument unless `m` is symmetric (relative tolerance 1e-10) and positive
/// semidefinite (`strict` = false) or positive definite (`strict` = true).
void symmetric_definite(std::string_view name, const MatrixRef& m, bool strict);

}  // namespace motobalance::check
