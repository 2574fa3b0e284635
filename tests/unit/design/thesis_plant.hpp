// The plant of the thesis's chapter 3 for tests: the rounded matrices of appendix .2 (the ones
// the thesis computed with, robots/thesis-printed.toml), through lti::ss and lti::tf.
#pragma once

#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/state_space.hpp"

namespace motobalance::testing {

inline lti::StateSpace thesis_plant_ss() {
  Matrix A(3, 3), B(3, 1), C(1, 3), D(1, 1);
  A << 0.0, 1.0, 0.0, 96.524, 0.0, 0.0194, -96.524, 0.0, -0.667;
  B << 0.0, -1.0235, 34.7743;
  C << 1.0, 0.0, 0.0;
  D << 0.0;
  return lti::ss(A, B, C, D);
}

inline lti::TransferFunction thesis_plant() { return lti::tf(thesis_plant_ss()); }

}  // namespace motobalance::testing
