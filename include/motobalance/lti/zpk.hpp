// SISO zero-pole-gain models k * prod(s - z_i) / prod(s - p_j).
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/timebase.hpp"

namespace motobalance::lti {

/// Zeros, poles and gain; complex values come in conjugate pairs so that the model is real.
class Zpk {
 public:
  /// Throws InvalidArgument for non-finite values or complex values that are not closed under
  /// conjugation (tolerance 1e-9 relative).
  Zpk(CVector zeros, CVector poles, double gain, Timebase timebase = {});

  const CVector& zeros() const { return zeros_; }
  const CVector& poles() const { return poles_; }
  double gain() const { return gain_; }
  const Timebase& timebase() const { return timebase_; }
  double ts() const { return timebase_.ts(); }
  Complex operator()(Complex x) const;

 private:
  CVector zeros_, poles_;
  double gain_;
  Timebase timebase_;
};

/// MATLAB-style factory.
Zpk zpk(const CVector& zeros, const CVector& poles, double gain, double Ts = 0.0);

}  // namespace motobalance::lti
