// Stability verdicts from pole locations.
#include "motobalance/analysis/stability.hpp"

#include <algorithm>
#include <limits>

namespace motobalance::analysis {

double stability_abscissa(const CVector& poles, const lti::Timebase& timebase) {
  double v = -std::numeric_limits<double>::infinity();
  for (auto p : poles) v = std::max(v, timebase.is_discrete() ? std::abs(p) : p.real());
  return v;
}

Stability classify(const CVector& poles, const lti::Timebase& timebase, double tol) {
  if (poles.size() == 0) return Stability::kStable;
  const double boundary = timebase.is_discrete() ? 1.0 : 0.0;
  const double v = stability_abscissa(poles, timebase);
  if (v > boundary + tol) return Stability::kUnstable;
  if (v >= boundary - tol) return Stability::kMarginal;
  return Stability::kStable;
}

std::string to_string(Stability s) { return name_of(kStabilityNames, s); }

}  // namespace motobalance::analysis
