// Findings phrased by report from their values: hand-made findings against sentences written out
// by hand, the text kind carried as it is, the JSON of the data, and a missing value refused.
#include "motobalance/report/findings.hpp"

#include <gtest/gtest.h>

#include "motobalance/core/error.hpp"

namespace motobalance::report {
namespace {

using study::Finding;
using study::FindingKind;
using study::LoopVerdict;

LoopVerdict loop(double rho, analysis::Stability s, std::optional<double> ts_max) {
  LoopVerdict v;
  v.spectral_radius = rho;
  v.stability = s;
  v.Ts_max_searched = true;
  v.Ts_max = ts_max;
  v.ts_lo = 1e-6;
  v.ts_hi = 0.1;
  return v;
}

TEST(ReportFindings, TextKindIsCarriedAsItIs) {
  const Finding f{"§3.1.2, Ziegler-Nichols", "Any sentence."};
  EXPECT_EQ(f.kind, FindingKind::kText);
  EXPECT_EQ(finding_text(f), "Any sentence.");
  const nlohmann::json j = finding_json(f);
  EXPECT_EQ(j["kind"], "text");
  EXPECT_EQ(j["where"], "§3.1.2, Ziegler-Nichols");
  EXPECT_EQ(j["text"], "Any sentence.");
  EXPECT_TRUE(j["values"].empty());
}

TEST(ReportFindings, LostDesignsArePhrasedFromTheirItems) {
  Finding f{"Digital implementation at Ts = 0.005 s"};
  f.kind = FindingKind::kLostBySampling;
  f.values.add("Ts", 0.005);
  study::FindingItem a{"lqr.case1"}, b{"pid.x"};
  a.values.add("loop", loop(1.23456, analysis::Stability::kUnstable, 0.00312345));
  b.values.add("loop", loop(1.5, analysis::Stability::kUnstable, std::nullopt));
  f.items = {a, b};
  EXPECT_EQ(
      finding_text(f),
      "Stable in continuous time but not as digital controllers at Ts = 0.005 s: lqr.case1 (rho = 1.235, "
      "Ts_max = 0.003123 s); pid.x (rho = 1.5, Ts_max = none (not stable at the smallest period searched, "
      "1e-06 s)).");
  const nlohmann::json j = finding_json(f);
  EXPECT_EQ(j["kind"], "digital.lost_by_sampling");
  EXPECT_EQ(j["items"][0]["id"], "lqr.case1");
  EXPECT_EQ(j["items"][0]["values"]["loop"]["Ts_max"], 0.00312345);
  EXPECT_TRUE(j["items"][1]["values"]["loop"]["Ts_max"].is_null());
}

TEST(ReportFindings, CountsComplexAndLoopValuesInJson) {
  Finding f{"Digital implementation at Ts = 0.01 s"};
  f.kind = FindingKind::kDigitalSummary;
  f.refs = {"§3.2"};
  f.values.add("Ts", 0.01)
      .add("designs", std::int64_t{12})
      .add("continuous_stable", std::int64_t{11})
      .add("sampled_stable", std::int64_t{9})
      .add("delay_stable", std::int64_t{7});
  EXPECT_EQ(
      finding_text(f),
      "Of 12 designs, 11 are stable in continuous time, 9 as sampled-data loops at Ts = 0.01 s (continuous "
      "gains, no delay) and 7 with one sample of computation delay.");
  const std::string dumped = finding_json(f)["values"]["designs"].dump();
  EXPECT_EQ(dumped, "12");  // a count, not 12.0
  EXPECT_EQ(finding_json(f)["refs"][0], "§3.2");
  study::FindingValues v;
  LoopVerdict none;
  none.realizable = false;
  none.note = "Tustin pole at z = inf";
  none.spectral_radius = std::nan("");
  v.add("z", Complex(0.5, -0.25)).add("loop", none);
  Finding g{"x"};
  g.values = v;
  const nlohmann::json j = finding_json(g);
  EXPECT_EQ(j["values"]["z"], nlohmann::json::array({0.5, -0.25}));
  EXPECT_TRUE(j["values"]["loop"]["spectral_radius"].is_null());
  EXPECT_EQ(sampled_verdict_text(none), "not realizable (Tustin pole at z = inf)");
}

TEST(ReportFindings, TsMaxInWords) {
  LoopVerdict v = loop(0.9, analysis::Stability::kStable, 0.1);
  EXPECT_EQ(ts_max_text(v), ">= 0.1 s (stable over the whole range searched)");
  EXPECT_EQ(sampled_verdict_text(v), "spectral radius 0.900000, stable");
  v.Ts_max_searched = false;
  EXPECT_EQ(ts_max_text(v), "not searched");
}

TEST(ReportFindings, MissingOrMistypedValuesAreRefused) {
  Finding f{"Digital implementation at Ts = 0.01 s"};
  f.kind = FindingKind::kDigitalSummary;
  f.values.add("Ts", 0.01);
  EXPECT_THROW(finding_text(f), InvalidArgument);
  EXPECT_THROW(f.values.add("Ts", 0.02), InvalidArgument);
  EXPECT_THROW(f.values.count("Ts"), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::report
