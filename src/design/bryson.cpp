// Bryson's rule: inverse-square weights of the acceptable extremes.
#include "motobalance/design/bryson.hpp"

#include <fmt/format.h>

#include "motobalance/core/check.hpp"

namespace motobalance::design {
namespace {

Matrix inverse_square_diagonal(const Vector& v, const char* name) {
  if (v.size() == 0) throw DimensionError(fmt::format("{} must have at least one entry", name));
  for (Eigen::Index i = 0; i < v.size(); ++i) check::positive(fmt::format("{}({})", name, i + 1), v(i));
  return v.cwiseAbs2().cwiseInverse().asDiagonal();
}

}  // namespace

BrysonWeights bryson(const Vector& max_abs_state, const Vector& max_abs_input) {
  return BrysonWeights{inverse_square_diagonal(max_abs_state, "max_abs_state"),
                       inverse_square_diagonal(max_abs_input, "max_abs_input")};
}

}  // namespace motobalance::design
