// Response metrics of sampled signals: extremes, peak time, interpolated settling time, and the
// step-response figures.
#include "motobalance/sim/metrics.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::sim {

namespace {

void check_signal(const VectorRef& t, const VectorRef& y, double y_final, double band) {
  if (t.size() != y.size() || t.size() == 0) {
    throw DimensionError(
        fmt::format("response metrics: t has {} samples and y has {}; both must be equal and non-empty",
                    t.size(), y.size()));
  }
  check::finite("response metrics: t", t);
  check::finite("response metrics: y", y);
  check::finite("response metrics: y_final", y_final);
  for (Eigen::Index k = 0; k + 1 < t.size(); ++k) {
    if (!(t(k + 1) > t(k))) {
      throw InvalidArgument(
          fmt::format("response metrics: t must be strictly increasing (t({}) = {}, t({}) = {})", k + 1, t(k),
                      k + 2, t(k + 1)));
    }
  }
  if (!(band > 0.0 && band < 1.0)) {
    throw InvalidArgument(fmt::format("response metrics: band is {}: it must lie in (0, 1)", band));
  }
}

double sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// The first time the linear interpolant of r reaches `level` (r increasing towards it), from
// sample `from` on; nullopt if it never does. Sets `index` to the sample at or after the crossing.
std::optional<double> first_reach(const VectorRef& t, const Vector& r, double level, Eigen::Index from,
                                  Eigen::Index& index) {
  for (Eigen::Index k = from; k < r.size(); ++k) {
    if (r(k) >= level) {
      index = k;
      if (k == 0 || r(k - 1) >= level) return t(k);
      return t(k - 1) + (t(k) - t(k - 1)) * (level - r(k - 1)) / (r(k) - r(k - 1));
    }
  }
  return std::nullopt;
}

std::optional<double> settling_unchecked(const VectorRef& t, const VectorRef& y, double y_final,
                                         double band) {
  const Vector d = (y.array() - y_final).abs().matrix();
  const double b = band * d.maxCoeff();
  Eigen::Index k = d.size() - 1;
  while (k >= 0 && !(d(k) > b)) --k;
  if (k < 0) return t(0);
  if (k == d.size() - 1) return std::nullopt;
  const double s = sign(y(k) - y_final);
  return t(k) + (t(k + 1) - t(k)) * (d(k) - b) / (d(k) - s * (y(k + 1) - y_final));
}

ResponseMetrics metrics_unchecked(const VectorRef& t, const VectorRef& y, double y_final, double band) {
  Eigen::Index peak = 0;
  y.cwiseAbs().maxCoeff(&peak);  // Eigen returns the first maximal index
  return ResponseMetrics{y.minCoeff(), y.maxCoeff(), t(peak), settling_unchecked(t, y, y_final, band)};
}

}  // namespace

std::optional<double> settling_time(const VectorRef& t, const VectorRef& y, double y_final, double band) {
  check_signal(t, y, y_final, band);
  return settling_unchecked(t, y, y_final, band);
}

ResponseMetrics response_metrics(const VectorRef& t, const VectorRef& y, double y_final, double band) {
  check_signal(t, y, y_final, band);
  return metrics_unchecked(t, y, y_final, band);
}

ResponseMetrics response_metrics(const Response& r, Eigen::Index output, Eigen::Index input, double y_final,
                                 double band) {
  return response_metrics(r.t, r.output(output, input), y_final, band);
}

StepMetrics step_metrics(const VectorRef& t, const VectorRef& y, double y_final, double band) {
  check_signal(t, y, y_final, band);
  StepMetrics m{metrics_unchecked(t, y, y_final, band), y_final, std::nullopt, 0.0, 1.0 - y_final};
  const double rise = y_final - y(0);
  if (rise == 0.0) return m;
  const Vector r = ((y.array() - y(0)) / rise).matrix();  // 0 at the start, 1 at the final value
  Eigen::Index i10 = 0, i90 = 0;
  const std::optional<double> t10 = first_reach(t, r, 0.1, 0, i10);
  if (t10) {
    const std::optional<double> t90 = first_reach(t, r, 0.9, i10, i90);
    if (t90) m.rise_time = *t90 - *t10;
  }
  m.overshoot_percent = 100.0 * std::max(0.0, r.maxCoeff() - 1.0);
  return m;
}

}  // namespace motobalance::sim
