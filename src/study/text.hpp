// Number formatting for the findings' text (private to the study layer).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "motobalance/core/types.hpp"

namespace motobalance::study::detail {

/// "a" for a real number (imaginary part below 1e-12 relative), "a + bi" / "a - bi" otherwise,
/// 5 significant digits.
inline std::string complex_text(Complex z) {
  if (std::abs(z.imag()) < 1e-12 * std::max(1.0, std::abs(z))) return fmt::format("{:.5g}", z.real());
  return fmt::format("{:.5g} {} {:.5g}i", z.real(), z.imag() < 0 ? "-" : "+", std::abs(z.imag()));
}

}  // namespace motobalance::study::detail
