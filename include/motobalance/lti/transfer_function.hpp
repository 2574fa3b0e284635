// SISO transfer functions num(s)/den(s) (or of z for discrete time).
#pragma once

#include <initializer_list>

#include "motobalance/lti/polynomial.hpp"
#include "motobalance/lti/timebase.hpp"

namespace motobalance::lti {

/// A SISO transfer function. The denominator is stored monic; leading zeros are trimmed.
/// Improper functions (deg num > deg den, e.g. an ideal PID) are allowed as building blocks of
/// interconnections; only a proper one has a state-space realization.
class TransferFunction {
 public:
  /// Throws InvalidArgument for a zero or non-finite denominator or a non-finite numerator.
  TransferFunction(const Polynomial& num, const Polynomial& den, Timebase timebase = {});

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
/// The same from coefficient lists, highest power first, as MATLAB's `tf([1 2], [1 3 2])`:
/// `tf({1, 2}, {1, 3, 2})` is (s + 2) / (s^2 + 3 s + 2), `tf({1}, {1, -0.5}, 0.1)` is
/// 1 / (z - 0.5) with Ts = 0.1 s. (A braced list must not be passed to the Polynomial overload:
/// Eigen reads two integers as the sizes of a matrix.) An empty numerator is 0. Throws as the
/// TransferFunction constructor (InvalidArgument for an empty or zero denominator).
TransferFunction tf(std::initializer_list<double> num, std::initializer_list<double> den, double Ts = 0.0);

}  // namespace motobalance::lti
