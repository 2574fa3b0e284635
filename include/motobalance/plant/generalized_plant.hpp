// A generalized plant file: the model P of an H∞ problem with its partition (docs/contract.md,
// "Generalized plant files").
#pragma once

#include <string>

#include "motobalance/lti/state_space.hpp"

namespace motobalance::plant {

/// P with inputs [w; u] (u its last `ncon`) and outputs [z; y] (y its last `nmeas`).
struct GeneralizedPlant {
  std::string name;
  lti::StateSpace P{Matrix(0, 0), Matrix(0, 0), Matrix(0, 0), Matrix(0, 0)};
  Eigen::Index nmeas = 0, ncon = 0;
};

/// Reads a [plant] table: A (n x n), B (n x m), C (p x n), D (p x m) as arrays of rows (a plant
/// without states has no A, B, C: write D alone), nmeas and ncon (whole numbers >= 1, nmeas < p,
/// ncon < m), optional ts (s; 0 or absent: continuous; > 0: discrete) and name. Throws ParseError
/// "`origin`: [plant] <key> ..." for a missing, unknown or malformed key, a shape that does not
/// fit, a partition out of range or a negative or non-finite ts.
GeneralizedPlant read_generalized_plant(const std::string& text, const std::string& origin);

}  // namespace motobalance::plant
