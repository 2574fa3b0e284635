// Strict parsing of the numeric command-line options (numbers, lists, complex lists) and the
// checks every design command shares. Each error is an InvalidArgument that names the option.
#pragma once

#include <string>
#include <string_view>

#include "motobalance/core/types.hpp"
#include "motobalance/sim/response.hpp"

namespace motobalance::cli {

/// The largest number of grid points a response may have (window / dt + 1), so that a typo in
/// --dt cannot exhaust memory: the study files' limit too.
inline constexpr double kMaxSamples = sim::kMaxGridPoints;

/// One real number: the whole of `text` (surrounding blanks allowed) in C locale notation
/// ("-9.835", "1e-7", "+2"). Throws InvalidArgument naming `option` for an empty text, trailing
/// characters, an out-of-range value, NaN or infinity.
double parse_number(std::string_view option, std::string_view text);

/// A comma-separated list of real numbers ("1, 1e-4, -3"), each as parse_number. Throws
/// InvalidArgument naming `option` for an empty list or entry, a bad number, and, when
/// `count` >= 0, a number of entries other than `count`.
Vector parse_numbers(std::string_view option, std::string_view text, Eigen::Index count = -1);

/// One complex number: "a", "bi", "a+bi", "a-bi" (also "i", "-i", "a+i"; 'j' may stand for
/// 'i'). Throws InvalidArgument naming `option` when the text is not of this form or a part is
/// not a finite number.
Complex parse_complex(std::string_view option, std::string_view text);

/// A comma-separated list of complex numbers ("-9.67+0.14i, -9.67-0.14i, -350"), each as
/// parse_complex. With `count` >= 0 the list must have exactly `count` entries. With
/// `conjugate_pairs` every non-real entry must have its conjugate in the list (relative
/// distance 1e-10), as the poles of a real system do. Throws InvalidArgument naming `option`.
CVector parse_complex_numbers(std::string_view option, std::string_view text, Eigen::Index count = -1,
                              bool conjugate_pairs = true);

/// Throws InvalidArgument "OPTION is V: it must be positive" (check::positive) unless `value` is
/// finite and > 0.
void require_positive(std::string_view option, double value);

/// Throws InvalidArgument naming `option` unless every entry is finite and > 0 (`strict`) or
/// >= 0 (not `strict`).
void require_positive(std::string_view option, const Vector& values, bool strict);

/// The response grid of --window and --dt: both finite and > 0, --dt at most --window (two samples
/// at least), and at most kMaxSamples points.
/// Throws InvalidArgument naming the option at fault.
void check_grid(double window, double dt);

/// A square matrix with `diagonal` on its diagonal (the diagonal weights of --Q, --Qn, ...).
Matrix diagonal_matrix(const Vector& diagonal);

}  // namespace motobalance::cli
