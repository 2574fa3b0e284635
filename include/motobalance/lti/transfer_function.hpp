// SISO transfer functions num(s)/den(s) (or of z for discrete time).
#pragma once

#include "motobalance/lti/polynomial.hpp"
#include "motobalance/lti/timebase.hpp"

namespace motobalance::lti {

/// A SISO transfer function. The denominator is stored monic; leading zeros are trimmed.
/// Improper functions (deg num > deg den, e.g. an ideal PID) are allowed as building blocks of
/// interconnections; only a proper one has a state-space realization.
class TransferFunction {
 public:
  /// Throws InvalidArgument for a zero or non-finite denominator or a non-finite numerator.
  TransferFunction(Polynomial num, Polynomial den, Timebase timebase = {});

  const Polynomial& num() const { return num_; }
  const Polynomial& den() const { return den_; }
  const Timebase& timebase() const { return timebase_; }
  double ts() const { return timebase_.ts(); }
  bool is_discrete() const { return timebase_.is_discrete(); }
  /// G(x) at a complex point.
  Complex operator()(Complex x) const;
  /// Order = degree of the denominator.
  Eigen::Index order() const { return den_.size() - 1; }
  /// deg num <= deg den.
  bool is_proper() const { return num_.size() <= den_.size(); }

 private:
  Polynomial num_, den_;
  Timebase timebase_;
};

/// MATLAB-style factory: `tf(num, den)` continuous, `tf(num, den, Ts)` discrete.
TransferFunction tf(const Polynomial& num, const Polynomial& den, double Ts = 0.0);

}  // namespace motobalance::lti
