// Writing polynomials in the tests.
#pragma once

#include <initializer_list>

#include "motobalance/lti/polynomial.hpp"

namespace motobalance::testing {

/// The polynomial with coefficients `c` in the library's order, highest power first:
/// poly({1, 3, 2, 0}) is s³ + 3s² + 2s.
inline lti::Polynomial poly(std::initializer_list<double> c) {
  lti::Polynomial p(static_cast<Eigen::Index>(c.size()));
  Eigen::Index i = 0;
  for (double v : c) p(i++) = v;
  return p;
}

}  // namespace motobalance::testing
