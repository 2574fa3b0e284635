// Series, parallel and feedback interconnection of models on the same timebase, and MATLAB's
// operators for them: C * G (series, G first), G1 + G2 (parallel), -G, G1 - G2, k * G.
#pragma once

#include "motobalance/lti/state_space.hpp"
#include "motobalance/lti/transfer_function.hpp"

namespace motobalance::lti {

/// y = G2 G1 u: the output of `g1` drives `g2`. States ordered [x1; x2].
/// Throws DimensionError if g1.ny() != g2.nu(), TimebaseError on mixed timebases.
StateSpace series(const StateSpace& g1, const StateSpace& g2);
/// y = (G1 + G2) u. States [x1; x2].
StateSpace parallel(const StateSpace& g1, const StateSpace& g2);
/// Closed loop of G with H in the feedback path: u_G = r + sign * H y, y = G u_G.
/// `sign` = -1 (default) is negative feedback, as MATLAB's feedback(G, H). States [xG; xH].
/// Throws NoSolution when I - sign D_G D_H is singular (algebraic loop without solution),
/// InvalidArgument for a sign other than +1 or -1, DimensionError when H is not ny(G) inputs by
/// nu(G) outputs, TimebaseError on mixed timebases.
StateSpace feedback(const StateSpace& g, const StateSpace& h, int sign = -1);
/// Feedback through the static gain k I, MATLAB's feedback(G, k[, sign]): feedback(g, ss(k I), sign).
/// feedback(L, 1) is unity NEGATIVE feedback, L / (1 + L) for SISO; feedback(L, 1, +1) is
/// unity positive feedback. (The second argument is the gain, not the sign: feedback(L, -1) is
/// positive feedback, as in MATLAB.) Throws DimensionError unless G has as many outputs as inputs,
/// InvalidArgument for a non-finite k or a bad sign, NoSolution as feedback above.
StateSpace feedback(const StateSpace& g, double k, int sign = -1);

/// The lower linear fractional transformation F_l(P, K), MATLAB's lft(P, K): P's last `nmeas`
/// outputs y drive K, whose outputs are P's last `ncon` inputs u = K y (positive feedback, as
/// hinfsyn's controllers are defined); the result maps P's other inputs w to its other outputs z.
/// States [x_P; x_K]. Throws DimensionError when K is not ncon x nmeas or the partition does not
/// fit P, NoSolution when I − D_K D22 is singular (the loop is not well posed), TimebaseError on
/// mixed timebases.
StateSpace lft(const StateSpace& P, const StateSpace& K, Eigen::Index nmeas, Eigen::Index ncon);

/// The same operations on SISO transfer functions (polynomial arithmetic; no cancellation).
/// feedback throws NoSolution when 1 - sign G H is identically zero.
TransferFunction series(const TransferFunction& g1, const TransferFunction& g2);
TransferFunction parallel(const TransferFunction& g1, const TransferFunction& g2);
TransferFunction feedback(const TransferFunction& g, const TransferFunction& h, int sign = -1);
/// Feedback through the static gain k: g / (1 - sign k g), MATLAB's feedback(G, k[, sign]);
/// feedback(L, 1) = L / (1 + L). Throws InvalidArgument for a non-finite k or a bad sign.
TransferFunction feedback(const TransferFunction& g, double k, int sign = -1);

/// MATLAB's model arithmetic. Every operator keeps all states (no cancellation, no minimal
/// realization) and throws as the function it names.
///
/// - `a * b` = series(b, a): b first, its output drives a, so the transfer matrix is the product
///   A(s) B(s) in the written order (MATLAB `C * G` = series(G, C)); states [x_b; x_a].
/// - `a + b` = parallel(a, b), states [x_a; x_b]; `a - b` = parallel(a, -b).
/// - `-a`: the output negated (C and D, or the numerator).
/// - `k * a`, `a * k`: the output scaled by the scalar k (C and D, or the numerator), no states
///   added; k must be finite (InvalidArgument).
/// So MATLAB's unity-feedback loop `feedback(C*G, 1)` reads `feedback(C * G, 1)` here.
StateSpace operator*(const StateSpace& a, const StateSpace& b);
StateSpace operator+(const StateSpace& a, const StateSpace& b);
StateSpace operator-(const StateSpace& a, const StateSpace& b);
StateSpace operator-(const StateSpace& a);
StateSpace operator*(double k, const StateSpace& a);
StateSpace operator*(const StateSpace& a, double k);
TransferFunction operator*(const TransferFunction& a, const TransferFunction& b);
TransferFunction operator+(const TransferFunction& a, const TransferFunction& b);
TransferFunction operator-(const TransferFunction& a, const TransferFunction& b);
TransferFunction operator-(const TransferFunction& a);
TransferFunction operator*(double k, const TransferFunction& a);
TransferFunction operator*(const TransferFunction& a, double k);

}  // namespace motobalance::lti
