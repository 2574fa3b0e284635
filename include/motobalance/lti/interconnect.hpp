// Series, parallel and feedback interconnection of models on the same timebase.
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
/// Unity feedback: feedback(g, I). Throws DimensionError unless G has as many outputs as inputs.
StateSpace feedback(const StateSpace& g, int sign = -1);

/// The same operations on SISO transfer functions (polynomial arithmetic; no cancellation).
/// feedback throws NoSolution when 1 - sign G H is identically zero.
TransferFunction series(const TransferFunction& g1, const TransferFunction& g2);
TransferFunction parallel(const TransferFunction& g1, const TransferFunction& g2);
TransferFunction feedback(const TransferFunction& g, const TransferFunction& h, int sign = -1);

}  // namespace motobalance::lti
