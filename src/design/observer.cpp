// Observer gains by duality with pole placement.
#include "motobalance/design/observer.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/analysis/controllability.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/design/place.hpp"

namespace motobalance::design {
namespace {

// `pair` names the observer's question, e.g. "(A, C)": place's own message would speak of the
// controllability of the dual pair (A', C') as "(A, B)".
ObserverResult dual(const MatrixRef& At, const MatrixRef& Ct, const CVector& poles, const char* pair) {
  try {
    PlaceResult r = place(At, Ct, poles);
    return ObserverResult{r.K.transpose(), std::move(r.achieved_poles), r.max_relative_error};
  } catch (const NoSolution&) {
    if (!analysis::is_controllable(At, Ct)) {
      throw NoSolution(
          fmt::format("observer: {} is not observable, so the observer poles cannot all be placed", pair));
    }
    throw;
  }
}

void check_output_matrix(const MatrixRef& A, const MatrixRef& C) {
  check::square("A", A);
  if (C.cols() != A.rows()) {
    throw DimensionError(fmt::format("C must have {} columns (as A), got {}", A.rows(), C.cols()));
  }
}

}  // namespace

ObserverResult observer_gain(const MatrixRef& A, const MatrixRef& C, const CVector& poles) {
  check_output_matrix(A, C);
  return dual(A.transpose(), C.transpose(), poles, "(A, C)");
}
ObserverResult observer_gain(const MatrixRef& A, const MatrixRef& C, const Vector& poles) {
  return observer_gain(A, C, CVector(poles.cast<Complex>()));
}
ObserverResult observer_gain(const lti::StateSpace& sys, const CVector& poles) {
  return observer_gain(sys.A(), sys.C(), poles);
}

ObserverResult current_observer_gain(const MatrixRef& A, const MatrixRef& C, const CVector& poles) {
  check_output_matrix(A, C);
  const Matrix CA = C * A;
  return dual(A.transpose(), CA.transpose(), poles, "(A, C A)");
}
ObserverResult current_observer_gain(const lti::StateSpace& sys, const CVector& poles) {
  lti::require_discrete(sys.timebase(), "current_observer_gain");
  return current_observer_gain(sys.A(), sys.C(), poles);
}

CVector faster_poles(const CVector& poles, double N) {
  check::positive("N", N);
  return N * poles;
}

CVector faster_poles(const CVector& poles, double N, const lti::Timebase& timebase) {
  if (timebase.is_continuous()) return faster_poles(poles, N);
  check::positive("N", N);
  CVector out(poles.size());
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const Complex z = poles(i);
    if (z.imag() != 0.0) {
      out(i) = std::pow(z, N);  // principal branch: conjugate pairs stay conjugate
    } else if (z.real() >= 0.0 || N == std::round(N)) {
      out(i) = Complex(std::pow(z.real(), N), 0.0);
    } else {
      throw InvalidArgument(
          fmt::format("faster_poles: the negative real z-plane pole {:.6g} has no real image under z^N for "
                      "non-integer N = {}",
                      z.real(), N));
    }
  }
  return out;
}

}  // namespace motobalance::design
