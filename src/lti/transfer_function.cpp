// TransferFunction and Zpk construction and evaluation.
#include "motobalance/lti/transfer_function.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/check.hpp"
#include "motobalance/lti/zpk.hpp"

namespace motobalance::lti {

TransferFunction::TransferFunction(const Polynomial& num, const Polynomial& den, Timebase timebase)
    : timebase_(timebase) {
  check::finite("num", num);
  check::finite("den", den);
  if (den.size() == 0 || den.cwiseAbs().maxCoeff() == 0.0) {
    throw InvalidArgument("den is the zero polynomial: a transfer function needs a non-zero denominator");
  }
  den_ = poly_trim(den);
  num_ = num.size() == 0 ? Polynomial(Polynomial::Zero(1)) : poly_trim(num);
  const double lead = den_(0);
  den_ /= lead;
  num_ /= lead;
}

Complex TransferFunction::operator()(Complex x) const { return poly_eval(num_, x) / poly_eval(den_, x); }

TransferFunction tf(const Polynomial& num, const Polynomial& den, double Ts) {
  return TransferFunction(num, den, Timebase(Ts));
}

TransferFunction tf(std::initializer_list<double> num, std::initializer_list<double> den, double Ts) {
  const auto to_polynomial = [](std::initializer_list<double> c) {
    Polynomial p(static_cast<Eigen::Index>(c.size()));
    Eigen::Index i = 0;
    for (const double v : c) p(i++) = v;
    return p;
  };
  return tf(to_polynomial(num), to_polynomial(den), Ts);
}

namespace {

void check_conjugate_closed(const char* name, const CVector& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v(i).real()) || !std::isfinite(v(i).imag())) {
      throw InvalidArgument(fmt::format("{}[{}] is not finite", name, i));
    }
    if (v(i).imag() == 0.0) continue;
    const double tol = 1e-9 * std::max(1.0, std::abs(v(i)));
    bool found = false;
    for (Eigen::Index j = 0; j < v.size() && !found; ++j) {
      found = j != i && std::abs(v(j) - std::conj(v(i))) <= tol;
    }
    if (!found) {
      throw InvalidArgument(fmt::format("{}[{}] = {}{:+}i has no complex-conjugate partner", name, i,
                                        v(i).real(), v(i).imag()));
    }
  }
}

}  // namespace

Zpk::Zpk(CVector zeros, CVector poles, double gain, Timebase timebase)
    : zeros_(std::move(zeros)), poles_(std::move(poles)), gain_(gain), timebase_(timebase) {
  check::finite("gain", gain_);
  check_conjugate_closed("zeros", zeros_);
  check_conjugate_closed("poles", poles_);
}

Complex Zpk::operator()(Complex x) const {
  Complex v = gain_;
  for (auto z : zeros_) v *= x - z;
  for (auto p : poles_) v /= x - p;
  return v;
}

Zpk zpk(const CVector& zeros, const CVector& poles, double gain, double Ts) {
  return Zpk(zeros, poles, gain, Timebase(Ts));
}

}  // namespace motobalance::lti
