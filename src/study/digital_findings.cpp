// Findings of §3.2 and of the digital implementation, as data computed from the digital results
// (report::finding_text phrases them).
#include <fmt/format.h>

#include <cmath>

#include "motobalance/analysis/stability.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::study {

namespace {

// The thesis's H(z) against the sampled-data loop; its poles within 1e-3 of the unit circle, each
// with the continuous closed-loop pole it is the image of.
Finding thesis_c2d_finding(const DigitalResult& g) {
  const ThesisC2dResult& t = *g.thesis_c2d;
  finding::ThesisC2d v{.equation = t.spec.equation,
                       .Ts = t.spec.Ts,
                       .thesis_verdict = t.spec.thesis_verdict,
                       .c2d_verdict = analysis::classify(t.poles, t.H.timebase()),
                       .sampled = loop_verdict(t.sampled),
                       .thesis_holds = t.spec.thesis_verdict == analysis::to_string(t.sampled.stability),
                       .study_Ts = g.Ts,
                       .discrete = loop_verdict(g.discrete),
                       .discrete_delay1 = loop_verdict(g.discrete_delay1)};
  for (Eigen::Index i = 0; i < t.poles.size(); ++i) {
    if (std::abs(t.pole_magnitudes(i) - 1.0) > 1e-3) continue;
    // The continuous pole this z-plane pole is the image of: z = e^{s Ts}.
    Eigen::Index k = 0;
    double best = INFINITY;
    for (Eigen::Index j = 0; j < t.continuous_poles.size(); ++j) {
      const double e = std::abs(std::exp(t.continuous_poles(j) * t.spec.Ts) - t.poles(i));
      if (e < best) best = e, k = j;
    }
    const double d = t.pole_magnitudes(i) - 1.0;
    using finding::UnitCircle;
    v.near_unit_circle.push_back({.index = static_cast<std::size_t>(i) + 1,
                                  .z = t.poles(i),
                                  .abs_z = t.pole_magnitudes(i),
                                  .abs_z_minus_1 = d,
                                  .circle = std::abs(d) <= analysis::kStabilityTolerance ? UnitCircle::kOn
                                            : d > 0 ? UnitCircle::kOutside
                                                    : UnitCircle::kInside,
                                  .s = t.continuous_poles(k)});
  }
  return Finding{fmt::format("§3.2, eq. {}", t.spec.equation),
                 std::move(v),
                 {"§3.2", fmt::format("eq. {}", t.spec.equation)}};
}

// A finding of the digital implementation at `ts`.
Finding at_ts(double ts, FindingData data) {
  return Finding{fmt::format("Digital implementation at Ts = {} s", ts), std::move(data), {"§3.2"}};
}

}  // namespace

LoopVerdict loop_verdict(const SampledResult& s) {
  return LoopVerdict{s.realizable,      s.note,   s.spectral_radius, s.stability,
                     s.Ts_max_searched, s.Ts_max, s.ts_lo,           s.ts_hi};
}

std::vector<Finding> digital_findings(const Reproduction& r) {
  std::vector<Finding> out;
  for (size_t i = 0; i < r.designs.size() && i < r.digital.size(); ++i) {
    if (r.digital[i].thesis_c2d) out.push_back(thesis_c2d_finding(r.digital[i]));
  }
  const auto n = static_cast<std::int64_t>(r.designs.size());
  finding::LostBySampling lost{.Ts = r.ts};
  finding::LostByDelay delay_lost{.Ts = r.ts};
  finding::BeyondNyquist too_fast{.Ts = r.ts, .nyquist = M_PI / r.ts, .sampling_frequency = 1.0 / r.ts};
  finding::Redesigns redesigns{.Ts = r.ts, .designs = n};
  finding::DelayAwareRedesigns aware{.Ts = r.ts};
  finding::DigitalSummary summary{.Ts = r.ts, .designs = n};
  for (size_t i = 0; i < r.designs.size() && i < r.digital.size(); ++i) {
    const DesignResult& d = r.designs[i];
    const DigitalResult& g = r.digital[i];
    const bool cs = d.summary().stability == analysis::Stability::kStable;
    summary.continuous_stable += cs;
    summary.sampled_stable += g.discrete.stability == analysis::Stability::kStable;
    summary.delay_stable += g.discrete_delay1.stability == analysis::Stability::kStable;
    if (cs && g.discrete.stability != analysis::Stability::kStable) {
      lost.designs.push_back({d.spec.id, loop_verdict(g.discrete)});
    } else if (cs && g.discrete_delay1.stability != analysis::Stability::kStable) {
      delay_lost.designs.push_back({d.spec.id, loop_verdict(g.discrete_delay1)});
    }
    if (g.fastest_pole > too_fast.nyquist)
      too_fast.designs.push_back({d.spec.id, g.fastest_pole, g.fastest_pole * r.ts});
    redesigns.pids += d.spec.is<PidSpec>();
    if (g.redesign) {
      ++redesigns.redesigned;
      redesigns.redesign_stable += g.redesign->discrete.stability == analysis::Stability::kStable;
    } else if (!d.spec.is<PidSpec>()) {
      redesigns.not_redesigned.push_back({d.spec.id, g.redesign_note});
    }
    const auto& x = g.redesign;
    if (x && x->delay_aware)
      aware.designs.push_back({d.spec.id, loop_verdict(x->discrete_delay1), loop_verdict(*x->delay_aware)});
  }
  out.push_back(at_ts(r.ts, summary));
  if (!lost.designs.empty()) out.push_back(at_ts(r.ts, std::move(lost)));
  if (!delay_lost.designs.empty()) out.push_back(at_ts(r.ts, std::move(delay_lost)));
  if (!too_fast.designs.empty()) out.push_back(at_ts(r.ts, std::move(too_fast)));
  out.push_back(at_ts(r.ts, std::move(redesigns)));
  if (!aware.designs.empty()) out.push_back(at_ts(r.ts, std::move(aware)));
  return out;
}

}  // namespace motobalance::study
