// Text formatting of numbers, polynomials and models for people (reports and the CLI).
#pragma once

#include <string>

#include "motobalance/core/types.hpp"
#include "motobalance/lti/transfer_function.hpp"
#include "motobalance/lti/zpk.hpp"

namespace motobalance::report {

/// 0 when |v| <= 1e-12 scale (floating-point residue of an exact zero), v otherwise. For display only.
double chop(double v, double scale);
/// Element-wise chop of real and imaginary parts against `scale`.
CVector chop(const CVector& v, double scale);

/// Shortest form with `digits` significant digits ("96.513", "-1.0230", "8.68e-05").
std::string num(double v, int digits = 5);
/// "a + bi" / "a - bi" / "a", each part with `digits` significant digits; "a" when |b| is below
/// half a unit in the last digit printed for |c| (it would not be seen at that precision).
std::string complex(Complex c, int digits = 5);
/// "-1.023 s - 0.007996" (highest power first, in variable `var`); coefficients below 1e-12 of the
/// largest one are shown as exact zeros.
std::string poly(const Vector& p, const std::string& var = "s", int digits = 5);
/// "(num) / (den)" on one line.
std::string transfer_function(const lti::TransferFunction& g, int digits = 5);
/// "k (s + z1) / ((s - p1)(s + p2)...)"; roots chopped against the largest pole or zero.
std::string zpk(const lti::Zpk& g, int digits = 5);
/// Rows of a matrix as "[a, b; c, d]".
std::string matrix(const Matrix& m, int digits = 5);

}  // namespace motobalance::report
