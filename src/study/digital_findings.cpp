// Findings of §3.2 and of the digital implementation, as data computed from the digital results
// (report::finding_text phrases them).
#include <fmt/format.h>

#include <cmath>

#include "motobalance/analysis/stability.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::study {

namespace {

std::int64_t count(int n) { return n; }

// Values: equation, Ts (the thesis's), thesis_verdict (its word), c2d_verdict (what the poles of
// its H(z) make it), sampled (the loop the robot would run at the thesis's Ts), thesis_holds, and
// at the study's Ts: study_Ts, discrete, discrete_delay1. Items: the poles of H(z) within 1e-3 of
// the unit circle, each with z, abs_z, abs_z_minus_1, circle ("on", "inside", "outside": beyond
// analysis::kStabilityTolerance) and s, the continuous closed-loop pole it is the image of.
Finding thesis_c2d_finding(const DigitalResult& g) {
  const ThesisC2dResult& t = *g.thesis_c2d;
  Finding f{fmt::format("§3.2, eq. {}", t.spec.equation)};
  f.kind = FindingKind::kThesisC2d;
  f.refs = {"§3.2", fmt::format("eq. {}", t.spec.equation)};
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
    FindingItem item{fmt::format("z{}", i + 1)};
    item.values.add("z", t.poles(i))
        .add("abs_z", t.pole_magnitudes(i))
        .add("abs_z_minus_1", d)
        .add("circle", std::string(std::abs(d) <= analysis::kStabilityTolerance ? "on"
                                   : d > 0                                      ? "outside"
                                                                                : "inside"))
        .add("s", t.continuous_poles(k));
    f.items.push_back(std::move(item));
  }
  const analysis::Stability c2d_verdict = analysis::classify(t.poles, t.H.timebase());
  const std::string sampled = analysis::to_string(t.sampled.stability);
  f.values.add("equation", t.spec.equation)
      .add("Ts", t.spec.Ts)
      .add("thesis_verdict", t.spec.thesis_verdict)
      .add("c2d_verdict", analysis::to_string(c2d_verdict))
      .add("sampled", loop_verdict(t.sampled))
      .add("thesis_holds", t.spec.thesis_verdict == sampled)
      .add("study_Ts", g.Ts)
      .add("discrete", loop_verdict(g.discrete))
      .add("discrete_delay1", loop_verdict(g.discrete_delay1));
  return f;
}

Finding at_ts(FindingKind kind, double ts) {
  Finding f{fmt::format("Digital implementation at Ts = {} s", ts)};
  f.kind = kind;
  f.refs = {"§3.2"};
  f.values.add("Ts", ts);
  return f;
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
  // Items: lost (id, loop: without delay), delay_lost (id, loop: with delay), too_fast (id,
  // fastest_pole rad/s, pole_Ts = |s| Ts), not_redesigned (id, note), aware (id, ignoring, knowing).
  Finding lost = at_ts(FindingKind::kLostBySampling, r.ts);
  Finding delay_lost = at_ts(FindingKind::kLostByDelay, r.ts);
  Finding too_fast = at_ts(FindingKind::kBeyondNyquist, r.ts);
  Finding redesigns = at_ts(FindingKind::kRedesigns, r.ts);
  Finding aware = at_ts(FindingKind::kDelayAwareRedesigns, r.ts);
  const double nyquist = M_PI / r.ts;
  int continuous_stable = 0, sampled_stable = 0, delay_stable = 0, redesigned = 0, redesign_stable = 0,
      pids = 0;
  for (size_t i = 0; i < r.designs.size() && i < r.digital.size(); ++i) {
    const DesignResult& d = r.designs[i];
    const DigitalResult& g = r.digital[i];
    const bool cs = d.summary().stability == analysis::Stability::kStable;
    continuous_stable += cs;
    sampled_stable += g.discrete.stability == analysis::Stability::kStable;
    delay_stable += g.discrete_delay1.stability == analysis::Stability::kStable;
    if (cs && g.discrete.stability != analysis::Stability::kStable) {
      FindingItem item{d.spec.id};
      item.values.add("loop", loop_verdict(g.discrete));
      lost.items.push_back(std::move(item));
    } else if (cs && g.discrete_delay1.stability != analysis::Stability::kStable) {
      FindingItem item{d.spec.id};
      item.values.add("loop", loop_verdict(g.discrete_delay1));
      delay_lost.items.push_back(std::move(item));
    }
    if (g.fastest_pole > nyquist) {
      FindingItem item{d.spec.id};
      item.values.add("fastest_pole", g.fastest_pole).add("pole_Ts", g.fastest_pole * r.ts);
      too_fast.items.push_back(std::move(item));
    }
    pids += d.spec.is<PidSpec>();
    if (g.redesign) {
      ++redesigned;
      redesign_stable += g.redesign->discrete.stability == analysis::Stability::kStable;
    } else if (!d.spec.is<PidSpec>()) {
      FindingItem item{d.spec.id};
      item.values.add("note", g.redesign_note);
      redesigns.items.push_back(std::move(item));
    }
    const auto& x = g.redesign;
    if (x && x->delay_aware) {
      FindingItem item{d.spec.id};
      item.values.add("ignoring", loop_verdict(x->discrete_delay1))
          .add("knowing", loop_verdict(*x->delay_aware));
      aware.items.push_back(std::move(item));
    }
  }
  const auto n = static_cast<std::int64_t>(r.designs.size());
  Finding summary = at_ts(FindingKind::kDigitalSummary, r.ts);
  summary.values.add("designs", n)
      .add("continuous_stable", count(continuous_stable))
      .add("sampled_stable", count(sampled_stable))
      .add("delay_stable", count(delay_stable));
  out.push_back(std::move(summary));
  if (!lost.items.empty()) out.push_back(std::move(lost));
  if (!delay_lost.items.empty()) out.push_back(std::move(delay_lost));
  if (!too_fast.items.empty()) {
    too_fast.values.add("nyquist", nyquist).add("sampling_frequency", 1.0 / r.ts);
    out.push_back(std::move(too_fast));
  }
  redesigns.values.add("designs", n)
      .add("redesigned", count(redesigned))
      .add("pids", count(pids))
      .add("redesign_stable", count(redesign_stable));
  out.push_back(std::move(redesigns));
  if (!aware.items.empty()) out.push_back(std::move(aware));
  return out;
}

}  // namespace motobalance::study
