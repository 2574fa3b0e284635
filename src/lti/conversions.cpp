// Conversions between ss, tf and zpk. ss -> tf goes through poles and zeros (eig and the reduced
// system pencil), never through the characteristic polynomial of A computed by Faddeev-like
// recursions.
#include "motobalance/lti/conversions.hpp"

#include <fmt/format.h>

#include "motobalance/core/eig.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/zeros.hpp"

namespace motobalance::lti {

namespace {

StateSpace channel(const StateSpace& sys, Eigen::Index output, Eigen::Index input) {
  if (output < 0 || output >= sys.ny() || input < 0 || input >= sys.nu()) {
    throw DimensionError(
        fmt::format("channel (output {}, input {}) out of range for a model with {} outputs "
                    "and {} inputs",
                    output, input, sys.ny(), sys.nu()));
  }
  return StateSpace(sys.A(), sys.B().col(input), sys.C().row(output), sys.D().block(output, input, 1, 1),
                    sys.timebase());
}

}  // namespace

Zpk ss2zpk(const StateSpace& sys, Eigen::Index output, Eigen::Index input) {
  const StateSpace s = channel(sys, output, input);
  const MarkovLead lead = markov_lead(s.A(), s.B(), s.C(), s.D());
  CVector poles = s.nx() > 0 ? eigenvalues(s.A()) : CVector(0);
  // G = 0 has no zeros to speak of; otherwise exactly n - r finite ones (same reduction).
  CVector zeros = lead.relative_degree < 0 ? CVector(0) : invariant_zeros(s.A(), s.B(), s.C(), s.D());
  return Zpk(zeros, poles, lead.gain, s.timebase());
}

TransferFunction ss2tf(const StateSpace& sys, Eigen::Index output, Eigen::Index input) {
  return zpk2tf(ss2zpk(sys, output, input));
}

StateSpace tf2ss(const TransferFunction& g) {
  if (!g.is_proper()) {
    throw InvalidArgument(
        fmt::format("an improper transfer function (numerator degree {} > denominator degree "
                    "{}) has no state-space realization",
                    g.num().size() - 1, g.den().size() - 1));
  }
  const Eigen::Index n = g.order();
  // Numerator padded to n + 1 coefficients; den is monic.
  Polynomial b = Polynomial::Zero(n + 1);
  b.tail(g.num().size()) = g.num();
  const Polynomial& a = g.den();
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 1), C(1, n), D(1, 1);
  D(0, 0) = b(0);
  for (Eigen::Index j = 0; j < n; ++j) {
    A(0, j) = -a(j + 1);
    C(0, j) = b(j + 1) - a(j + 1) * b(0);
  }
  if (n > 1) A.bottomLeftCorner(n - 1, n - 1).setIdentity();
  if (n > 0) B(0, 0) = 1.0;
  return StateSpace(A, B, C, D, g.timebase());
}

Zpk tf2zpk(const TransferFunction& g) {
  const bool zero_num = g.num().cwiseAbs().maxCoeff() == 0.0;
  return Zpk(zero_num ? CVector(0) : poly_roots(g.num()), poly_roots(g.den()), zero_num ? 0.0 : g.num()(0),
             g.timebase());
}

TransferFunction zpk2tf(const Zpk& g) {
  Polynomial num = g.gain() * poly_from_roots(g.zeros());
  if (g.gain() == 0.0) num = Polynomial::Zero(1);
  return TransferFunction(num, poly_from_roots(g.poles()), g.timebase());
}

StateSpace zpk2ss(const Zpk& g) { return tf2ss(zpk2tf(g)); }

TransferFunction tf(const StateSpace& sys) {
  require_siso(sys, "tf");
  return ss2tf(sys);
}
TransferFunction tf(const Zpk& g) { return zpk2tf(g); }
Zpk zpk(const StateSpace& sys) {
  require_siso(sys, "zpk");
  return ss2zpk(sys);
}
Zpk zpk(const TransferFunction& g) { return tf2zpk(g); }
StateSpace ss(const TransferFunction& g) { return tf2ss(g); }
StateSpace ss(const Zpk& g) { return zpk2ss(g); }

}  // namespace motobalance::lti
