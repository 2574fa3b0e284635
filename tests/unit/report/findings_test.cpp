// Findings phrased by report from their typed values: hand-made findings against sentences written
// out by hand, the text kind carried as it is, the JSON each kind writes from its field list, and the
// kinds' ids against the schema's list.
#include "motobalance/report/findings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <utility>

#include "support/oracle.hpp"

namespace motobalance::report {
namespace {

using study::Finding;
using study::LoopVerdict;
namespace finding = study::finding;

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

// Tables 4.12, 4.14: the design's observer beside the thesis's at its printed poles, and printed
// observer poles that are not N x the printed controller poles.
TEST(ReportFindings, PrintedPolesObserversFromTheirItems) {
  finding::PrintedPolesObserver o{
      .factor = 5.0, .printed_poles = "-1735, -48.35 + 0.7i", .L_reproduced = true};
  o.theta = {.theta_min = -0.1, .theta_max = 0.5, .variant_theta_min = -0.2, .variant_theta_max = 0.6};
  o.poles = {Complex(-1739.5, 0), Complex(-48.38, 0.71)};
  o.L = {{.printed_poles = 1831.03, .design = 1835.6, .relative = 0.0025}};
  const Finding f{"compensator.x (Table 4.12)", o};
  EXPECT_EQ(
      finding_text(f),
      "The thesis placed this observer at its printed poles -1735, -48.35 + 0.7i (5 x its printed, rounded "
      "controller poles); this design places it at 5 x the computed controller poles (-1739.5, -48.38 + "
      "0.71i). At the printed poles L = [1831.03], which reproduces the printed L: the thesis computed its L "
      "this way (the table's L rows compare that computation); at the computed poles L = [1835.6] (+0.25 % "
      "relative to the printed-poles L), and the impulse response of θ spans [-0.1, 0.5] rad instead of "
      "[-0.2, 0.6] rad at the printed poles.");
  const nlohmann::json j = finding_json(f);
  EXPECT_EQ(j["values"]["theta_min"], -0.1);
  EXPECT_EQ(j["items"][1]["id"], "pole.2");
  EXPECT_EQ(j["items"][2]["id"], "L.1");
  EXPECT_EQ(j["items"][2]["values"]["relative"], 0.0025);
  o.theta.reset();  // without an impulse response of θ its span is neither phrased nor written
  EXPECT_FALSE(finding_json(Finding{"x", o})["values"].contains("theta_min"));
  EXPECT_EQ(finding_text(o).find("θ"), std::string::npos);

  finding::PrintedPolesNotNTimes g{.factor = 5.0, .controller = "lqr.case3", .L_reproduced = false};
  g.off = {{.index = 3,
            .printed = Complex(-101, 0),
            .controller_pole = Complex(-20.3, 0),
            .n_times = Complex(-101.5, 0)}};
  g.L_at_n_times = {411.78};
  EXPECT_EQ(
      finding_text(g),
      "Printed observer poles that are not 5 x the printed controller poles of lqr.case3: -101 (not 5 x "
      "-20.3 = -101.5). With 5 x the printed controller poles L would be [411.78].");
  const nlohmann::json k = finding_json(Finding{"compensator.y (Table 4.14)", g});
  EXPECT_EQ(k["kind"], "design.printed_poles_not_n_times");
  EXPECT_EQ(k["items"][0]["id"], "off.3");  // its place among the printed poles, not in the list
  EXPECT_EQ(k["items"][0]["values"]["n_times"], nlohmann::json::array({-101.5, 0.0}));
  EXPECT_EQ(k["items"][1]["id"], "L.1");
  EXPECT_EQ(k["values"],
            nlohmann::json({{"factor", 5.0}, {"controller", "lqr.case3"}, {"L_reproduced", false}}));
}

TEST(ReportFindings, TextKindIsCarriedAsItIs) {
  const Finding f{"§3.1.2, Ziegler-Nichols", finding::Text{"Any sentence."}};
  EXPECT_EQ(f.kind(), "text");
  EXPECT_EQ(finding_text(f), "Any sentence.");
  const nlohmann::json j = finding_json(f);
  EXPECT_EQ(j["kind"], "text");
  EXPECT_EQ(j["where"], "§3.1.2, Ziegler-Nichols");
  EXPECT_EQ(j["text"], "Any sentence.");
  EXPECT_TRUE(j["values"].empty());
  EXPECT_TRUE(j["items"].empty());
  // A finding made without data is of kind text.
  EXPECT_EQ(Finding{"x"}.kind(), "text");
}

TEST(ReportFindings, LostDesignsArePhrasedFromTheirItems) {
  finding::LostBySampling v{.Ts = 0.005};
  v.designs = {{"lqr.case1", loop(1.23456, analysis::Stability::kUnstable, 0.00312345)},
               {"pid.x", loop(1.5, analysis::Stability::kUnstable, std::nullopt)}};
  const Finding f{"Digital implementation at Ts = 0.005 s", v};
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
  // With one sample of delay: the same data, another kind and sentence.
  const finding::LostByDelay d{.Ts = 0.005, .designs = v.designs};
  EXPECT_EQ(finding_json(Finding{"x", d})["kind"], "digital.lost_by_delay");
  EXPECT_EQ(finding_text(d).rfind("Stable at Ts = 0.005 s without delay but not with one sample", 0), 0u);
}

TEST(ReportFindings, CountsComplexAndLoopValuesInJson) {
  const finding::DigitalSummary v{
      .Ts = 0.01, .designs = 12, .continuous_stable = 11, .sampled_stable = 9, .delay_stable = 7};
  const Finding f{"Digital implementation at Ts = 0.01 s", v, {"§3.2"}};
  EXPECT_EQ(
      finding_text(f),
      "Of 12 designs, 11 are stable in continuous time, 9 as sampled-data loops at Ts = 0.01 s (continuous "
      "gains, no delay) and 7 with one sample of computation delay.");
  const std::string dumped = finding_json(f)["values"]["designs"].dump();
  EXPECT_EQ(dumped, "12");  // a count, not 12.0
  EXPECT_EQ(finding_json(f)["refs"][0], "§3.2");
  LoopVerdict none;
  none.realizable = false;
  none.note = "Tustin pole at z = inf";
  none.spectral_radius = std::nan("");
  finding::ThesisC2d t{.equation = "(3.7)", .Ts = 0.01, .thesis_verdict = "unstable", .sampled = none};
  t.near_unit_circle = {{.index = 2,
                         .z = Complex(0.5, -0.25),
                         .abs_z = 0.559,
                         .abs_z_minus_1 = -0.441,
                         .circle = finding::UnitCircle::kInside,
                         .s = Complex(-1, 2)}};
  const nlohmann::json j = finding_json(Finding{"x", t});
  EXPECT_EQ(j["items"][0]["id"], "z2");
  EXPECT_EQ(j["items"][0]["values"]["z"], nlohmann::json::array({0.5, -0.25}));
  EXPECT_EQ(j["items"][0]["values"]["circle"], "inside");
  EXPECT_TRUE(j["values"]["sampled"]["spectral_radius"].is_null());
  EXPECT_EQ(j["values"]["c2d_verdict"], "unstable");
  EXPECT_EQ(sampled_verdict_text(none), "not realizable (Tustin pole at z = inf)");
}

TEST(ReportFindings, TsMaxInWords) {
  LoopVerdict v = loop(0.9, analysis::Stability::kStable, 0.1);
  EXPECT_EQ(ts_max_text(v), ">= 0.1 s (stable over the whole range searched)");
  EXPECT_EQ(sampled_verdict_text(v), "spectral radius 0.900000, stable");
  v.Ts_max_searched = false;
  EXPECT_EQ(ts_max_text(v), "not searched");
}

TEST(ReportFindings, ZieglerNicholsFromItsCrossingsAndBoundaryPoles) {
  finding::ZieglerNichols v{.printed_Ku = "-7760",
                            .printed_Pu = "0.07",
                            .reason = "a real root passes through s = 0",
                            .boundary_period = 0.0709256};
  v.crossings = {{-7762.1162, 0.0}, {1234.5678, 12.345678}};
  v.stabilizing = {{-INFINITY, -7762.1162}};
  v.boundary_poles = {Complex(0, 0), Complex(-0.3335, 88.5882), Complex(-0.3335, -88.5882)};
  const Finding f{"§3.1.2, Ziegler-Nichols", v};
  EXPECT_EQ(finding_text(f),
            "The thesis reports Ku = -7760 and Pu = 0.07 s. Computed exactly on this model (u = -K y): the "
            "roots of the proportional loop cross the imaginary axis at K = -7762.12 at w = 0 rad/s; K = "
            "1234.57 at w = 12.346 rad/s; proportional gains that stabilize the loop: (-inf, -7762.12). A "
            "real root passes through s = 0. Closed-loop poles at the boundary gain: 0, -0.3335 + 88.588i, "
            "-0.3335 - 88.588i; the lightly damped pair has period 0.070926 s, which is what the thesis "
            "measured as Pu from the peaks of an impulse response.");
  // Without a print, crossings or a boundary: the sentence says so.
  const finding::ZieglerNichols g{.reason = "no gain stabilizes the loop."};
  EXPECT_EQ(finding_text(g),
            "Computed exactly on this model (u = -K y): the roots of the proportional loop cross the "
            "imaginary axis at no gain; proportional gains that stabilize the loop: none. No gain stabilizes "
            "the loop.");
  // Only Pu printed, and the step could not run.
  const finding::ZieglerNichols e{.printed_Pu = "0.07", .reason = "", .error = "the plant has no input"};
  EXPECT_EQ(finding_text(e),
            "The thesis reports Pu = 0.07 s. Not computed on this model: the plant has no input.");
  const nlohmann::json j = finding_json(f);
  EXPECT_EQ(j["kind"], "design.ziegler_nichols");
  EXPECT_EQ(j["items"][0]["id"], "crossing.1");
  EXPECT_EQ(j["items"][2]["id"], "stabilizing.1");
  EXPECT_EQ(j["items"][2]["values"]["lower"].dump(), "null");  // -inf, written as null
  EXPECT_EQ(j["items"][4]["id"], "boundary_pole.2");
  EXPECT_EQ(j["items"][4]["values"]["s"], nlohmann::json::array({-0.3335, 88.5882}));
  EXPECT_FALSE(j["values"].contains("error"));
  EXPECT_FALSE(finding_json(Finding{"x", g})["values"].contains("printed_Ku"));
  EXPECT_EQ(finding_json(Finding{"x", e})["values"]["error"], "the plant has no input");
}

TEST(ReportFindings, NotStableSlowPoleAndWindow) {
  const finding::NotStable f{.stability = analysis::Stability::kUnstable,
                             .rightmost = Complex(0.0206421, 0),
                             .integrator_meets_zero = false,
                             .poles = {Complex(0.0206421, 0), Complex(-5.5, 80.25), Complex(-5.5, -80.25)}};
  EXPECT_EQ(finding_text(f),
            "The closed loop is unstable, not stable as the thesis concludes: its rightmost pole is 0.020642 "
            "(every pole: 0.020642, -5.5 + 80.25i, -5.5 - 80.25i).");
  EXPECT_EQ(finding_json(Finding{"x", f})["items"][2]["id"], "p3");
  const finding::NotStable g{.stability = analysis::Stability::kMarginal,
                             .rightmost = Complex(0, 0),
                             .integrator_meets_zero = true,
                             .poles = {Complex(0, 0)}};
  EXPECT_EQ(finding_text(g),
            "The closed loop is marginal, not stable as the thesis concludes: its rightmost pole is 0 (every "
            "pole: 0). The pole at s = 0 is the PID's integrator meeting the plant's zero at s = 0 (chapter "
            "2): it cancels in θ(s), so the angle's impulse response looks settled, but the integrator state "
            "and the wheel speed never return to zero.");
  EXPECT_EQ(finding_json(Finding{"x", g})["values"]["stability"], "marginal");
  const finding::SlowPole s{.pole = Complex(-0.0028785, 0.050334), .time_constant = 347.40316, .window = 3.0};
  EXPECT_EQ(finding_text(s),
            "Stable, but with a slow pole -0.0028785 + 0.050334i (time constant 347 s): the 3 s window shows "
            "a settled response while this mode has barely started to decay; the robot must stand for "
            "minutes.");
  const finding::FinalValueHidesLoop w{.window = 4.0,
                                       .stability = analysis::Stability::kMarginal,
                                       .responses = {"impulse.theta", "impulse.omega"}};
  EXPECT_EQ(finding_text(w),
            "impulse.theta, impulse.omega end within the 2 % band about 0 at the end of the 4 s window, as "
            "the thesis's \"stability at 0\" says, but the loop is marginal: the window hides it.");
  const nlohmann::json j = finding_json(Finding{"x", w});
  EXPECT_EQ(j["kind"], "design.final_value_hides_loop");
  EXPECT_EQ(j["items"][1], nlohmann::json({{"id", "impulse.omega"}, {"values", nlohmann::json::object()}}));
}

TEST(ReportFindings, PrintedValuesOffDegreeCellsAndRiseTime) {
  finding::NotReproduced f{.off = 2,
                           .count = 9,
                           .worst_quantity = "impulse.theta settling_time",
                           .worst_printed = "0.37",
                           .worst_computed = 0.4123456789};
  EXPECT_EQ(finding_text(f),
            "2 of 9 printed values are not reproduced within rounding; the largest difference is "
            "impulse.theta settling_time: printed 0.37, computed 0.412346.");
  EXPECT_EQ(finding_json(Finding{"x", f})["values"]["worst.quantity"], "impulse.theta settling_time");
  f.off = 1, f.count = 1, f.worst_computed = std::nan("");
  EXPECT_EQ(finding_text(f),
            "1 of 1 printed values are not reproduced within rounding; the largest difference is "
            "impulse.theta settling_time: printed 0.37, computed none (does not settle).");
  EXPECT_EQ(finding_json(Finding{"x", f})["values"]["worst.computed"].dump(), "null");
  const finding::FactorOfTen ten{
      .quantity = "K(1,3)", .printed = "-0.37", .computed = -0.0371234, .ratio = 0.100334};
  EXPECT_EQ(
      finding_text(ten),
      "K(1,3): printed -0.37, computed -0.03712: a factor of ten, most likely a misplaced decimal point "
      "in the thesis.");
  const finding::DegreeCell deg{.quantity = "impulse.theta.max",
                                .printed_deg = "160",
                                .printed_rad = "2.95",
                                .rad_in_deg = 2.95 * 180 / M_PI,
                                .deg_lo = 2.945 * 180 / M_PI,
                                .deg_hi = 2.955 * 180 / M_PI};
  EXPECT_EQ(finding_text(deg),
            "The degree cell of impulse.theta.max contradicts its own radian cell: printed 160° beside 2.95 "
            "rad = 169° (168.7° to 169.3° within the radian cell's rounding).");
  const finding::RiseTimeIsPeakTime rise{
      .response = "impulse.theta", .printed = "0.02", .peak_time = 0.02, .rise_time = 0.0123456};
  EXPECT_EQ(finding_text(rise),
            "The printed rise time 0.02 s of impulse.theta is its peak time (0.02 s, the time from 0 to the "
            "peak); its 10-90 % rise time is 0.0123 s.");
  EXPECT_EQ(finding_json(Finding{"pd.zn (§3.1.2.2, Figure 3.3)", rise, {"§3.1.2.2, Figure 3.3"}})["refs"][0],
            "§3.1.2.2, Figure 3.3");
}

TEST(ReportFindings, BrysonAgainstTheWeightsUsed) {
  const finding::BrysonRounded f{
      .rule_Q = {100.0, 0.25, 1.0 / 90000}, .rule_R = 1.0 / 144, .Q = {100.0, 0.25, 1e-5}, .R = 0.0069};
  EXPECT_EQ(
      finding_text(f),
      "Bryson's rule with these maxima gives Q = diag(100, 0.25, 1.11111e-05) and R = 0.00694444; the "
      "thesis computes with Q = diag(100, 0.25, 1e-05), R = 0.0069 (eqs. (4.26)-(4.28) round them), and "
      "so does this study to reproduce it.");
  const finding::BrysonHandR g{.rule_Q = {100.0, 0.25, 1.0 / 90000}, .Q = {100.0, 0.25, 1e-5}, .R = 0.000069};
  EXPECT_EQ(
      finding_text(g),
      "Bryson's rule with these maxima gives Q = diag(100, 0.25, 1.11111e-05); the thesis computes with "
      "Q = diag(100, 0.25, 1e-05) (eq. (4.28) rounds it) and an R = 6.9e-05 chosen by hand, not by the "
      "rule (§4.5: r is \"reduced\" while Q stays), and so does this study to reproduce it.");
  const nlohmann::json j = finding_json(Finding{"x", g});
  EXPECT_EQ(j["kind"], "design.bryson_hand_r");
  EXPECT_FALSE(j["values"].contains("rule.R"));
  EXPECT_EQ(j["values"]["rule.Q33"], 1.0 / 90000);
  EXPECT_EQ(j["values"]["Q33"], 1e-5);
  EXPECT_EQ(finding_json(Finding{"x", f})["values"]["rule.R"], 1.0 / 144);
}

TEST(ReportFindings, ChapterTwoWorstEntriesWhenThereAreSome) {
  finding::PrintedProvenance v{.I_w_C = 8.6875e-5,
                               .I_r_B = 4.5e-4,
                               .table_off = 3,
                               .table_count = 5,
                               .table_worst = finding::Worst{"B(3)", "34.7743", 34.803, 0.0834},
                               .appendix_off = 0,
                               .appendix_count = 5,
                               .appendix_truncated = 2};
  const nlohmann::json j = finding_json(Finding{"x", v});
  EXPECT_EQ(j["values"]["table.worst.printed"], "34.7743");
  EXPECT_EQ(j["values"]["table.worst.percent"], 0.0834);
  EXPECT_FALSE(j["values"].contains("appendix.worst.quantity"));
  EXPECT_EQ(j["values"]["appendix.truncated"], 2);
  EXPECT_NE(finding_text(v).find("3 of 5 differ beyond rounding for Table 2.1 (worst B(3): printed 34.7743, "
                                 "computed 34.803 (+0.0834 %)); for appendix .1 0 of 5 differ, and 2 are"),
            std::string::npos);
  const finding::PrintedDeviations d{.group = "eq_2_14",
                                     .robot = "kit",
                                     .off = 1,
                                     .count = 12,
                                     .worst = finding::Worst{"A(2,3)", "0.0194", 0.01951, 0.567}};
  EXPECT_EQ(finding_text(d),
            "for kit: 1 of 12 values differ beyond the printed rounding (largest relative deviation A(2,3): "
            "printed 0.0194, computed 0.01951 (+0.567 %)); they follow from the matrices, see the findings "
            "above");
  EXPECT_EQ(finding_json(Finding{"x", d})["values"]["group"], "eq_2_14");
}

// A finding of every kind, its data default-made, as JSON: {where, text, kind, refs, values, items}.
template <std::size_t... I>
std::vector<nlohmann::json> every_kind_json(std::index_sequence<I...>) {
  return {finding_json(Finding{"x", std::variant_alternative_t<I, study::FindingData>{}})...};
}

// Every kind has its own id, and the ids are the schema's list of kinds (a kind added to the
// variant without its schema entry, or the other way round, fails here).
TEST(ReportFindings, KindIdsAreTheSchemasList) {
  const std::vector<std::string_view> ids = study::finding_kinds();
  EXPECT_EQ(ids.size(), 25u);
  std::ifstream in(testing::kSourceDir + "/docs/schemas/reproduction.schema.json");
  ASSERT_TRUE(in);
  const nlohmann::json schema = nlohmann::json::parse(in);
  const auto listed =
      schema["$defs"]["finding"]["properties"]["kind"]["enum"].get<std::vector<std::string>>();
  std::vector<std::string> ours(ids.begin(), ids.end());
  EXPECT_EQ(ours, listed);
  EXPECT_EQ(std::set<std::string>(ours.begin(), ours.end()).size(), ours.size());
  // Each kind writes its own id and the keys of the schema's finding, its values an object.
  const auto all = every_kind_json(std::make_index_sequence<std::variant_size_v<study::FindingData>>());
  ASSERT_EQ(all.size(), ids.size());
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i]["kind"], ours[i]);
    EXPECT_EQ(all[i].size(), 6u) << ours[i];
    EXPECT_TRUE(all[i]["values"].is_object()) << ours[i];
    EXPECT_TRUE(all[i]["items"].is_array()) << ours[i];
  }
}

}  // namespace
}  // namespace motobalance::report
