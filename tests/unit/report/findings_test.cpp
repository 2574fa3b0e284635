// Findings phrased by report from their values: hand-made findings against sentences written out
// by hand, the text kind carried as it is, the JSON of the data, and a missing value refused.
#include "motobalance/report/findings.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

// Tables 4.12, 4.14: the design's observer beside the thesis's at its printed poles, and printed
// observer poles that are not N x the printed controller poles.
TEST(ReportFindings, PrintedPolesObserversFromTheirItems) {
  Finding f{"compensator.x (Table 4.12)"};
  f.kind = FindingKind::kPrintedPolesObserver;
  f.values.add("factor", 5.0).add("printed_poles", "-1735, -48.35 + 0.7i").add("L_reproduced", true);
  f.values.add("theta_min", -0.1)
      .add("theta_max", 0.5)
      .add("variant_theta_min", -0.2)
      .add("variant_theta_max", 0.6);
  f.items.push_back({"pole.1", study::FindingValues().add("design", Complex(-1739.5, 0))});
  f.items.push_back({"pole.2", study::FindingValues().add("design", Complex(-48.38, 0.71))});
  f.items.push_back(
      {"L.1",
       study::FindingValues().add("printed_poles", 1831.03).add("design", 1835.6).add("relative", 0.0025)});
  EXPECT_EQ(
      finding_text(f),
      "The thesis placed this observer at its printed poles -1735, -48.35 + 0.7i (5 x its printed, rounded "
      "controller poles); this design places it at 5 x the computed controller poles (-1739.5, -48.38 + "
      "0.71i). At the printed poles L = [1831.03], which reproduces the printed L: the thesis computed its L "
      "this way (the table's L rows compare that computation); at the computed poles L = [1835.6] (+0.25 % "
      "relative to the printed-poles L), and the impulse response of θ spans [-0.1, 0.5] rad instead of "
      "[-0.2, 0.6] rad at the printed poles.");
  Finding g{"compensator.y (Table 4.14)"};
  g.kind = FindingKind::kPrintedPolesNotNTimes;
  g.values.add("factor", 5.0).add("controller", "lqr.case3").add("L_reproduced", false);
  g.items.push_back({"off.3", study::FindingValues()
                                  .add("printed", Complex(-101, 0))
                                  .add("controller_pole", Complex(-20.3, 0))
                                  .add("n_times", Complex(-101.5, 0))});
  g.items.push_back({"L.1", study::FindingValues().add("at_n_times", 411.78)});
  EXPECT_EQ(
      finding_text(g),
      "Printed observer poles that are not 5 x the printed controller poles of lqr.case3: -101 (not 5 x "
      "-20.3 = -101.5). With 5 x the printed controller poles L would be [411.78].");
  EXPECT_EQ(finding_json(g)["kind"], "design.printed_poles_not_n_times");
  g.values = study::FindingValues();
  EXPECT_THROW(finding_text(g), InvalidArgument);  // its values are missing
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

study::FindingItem item(std::string id,
                        std::initializer_list<std::pair<const char*, study::FindingValue>> v) {
  study::FindingItem out{std::move(id)};
  for (const auto& [name, value] : v) out.values.add(name, value);
  return out;
}

Finding design_finding(FindingKind kind) {
  Finding f{"pd.zn (§3.1.2.2, Figure 3.3)"};
  f.kind = kind;
  f.refs = {"§3.1.2.2, Figure 3.3"};
  return f;
}

TEST(ReportFindings, ZieglerNicholsFromItsCrossingsAndBoundaryPoles) {
  Finding f{"§3.1.2, Ziegler-Nichols"};
  f.kind = FindingKind::kZieglerNichols;
  f.values.add("printed_Ku", std::string("-7760"))
      .add("printed_Pu", std::string("0.07"))
      .add("reason", std::string("a real root passes through s = 0"))
      .add("boundary_period", 0.0709256);
  f.items = {item("crossing.1", {{"gain", -7762.1162}, {"frequency", 0.0}}),
             item("crossing.2", {{"gain", 1234.5678}, {"frequency", 12.345678}}),
             item("stabilizing.1", {{"lower", -INFINITY}, {"upper", -7762.1162}}),
             item("boundary_pole.1", {{"s", Complex(0, 0)}}),
             item("boundary_pole.2", {{"s", Complex(-0.3335, 88.5882)}}),
             item("boundary_pole.3", {{"s", Complex(-0.3335, -88.5882)}})};
  EXPECT_EQ(finding_text(f),
            "The thesis reports Ku = -7760 and Pu = 0.07 s. Computed exactly on this model (u = -K y): the "
            "roots of the proportional loop cross the imaginary axis at K = -7762.12 at w = 0 rad/s; K = "
            "1234.57 at w = 12.346 rad/s; proportional gains that stabilize the loop: (-inf, -7762.12). A "
            "real root passes through s = 0. Closed-loop poles at the boundary gain: 0, -0.3335 + 88.588i, "
            "-0.3335 - 88.588i; the lightly damped pair has period 0.070926 s, which is what the thesis "
            "measured as Pu from the peaks of an impulse response.");
  // Without a print, crossings or a boundary: the sentence says so.
  Finding g{"§3.1.2, Ziegler-Nichols"};
  g.kind = FindingKind::kZieglerNichols;
  g.values.add("reason", std::string("no gain stabilizes the loop."));
  EXPECT_EQ(finding_text(g),
            "Computed exactly on this model (u = -K y): the roots of the proportional loop cross the "
            "imaginary axis at no gain; proportional gains that stabilize the loop: none. No gain stabilizes "
            "the loop.");
  EXPECT_EQ(finding_json(f)["kind"], "design.ziegler_nichols");
  EXPECT_EQ(finding_json(f)["items"][4]["values"]["s"], nlohmann::json::array({-0.3335, 88.5882}));
}

TEST(ReportFindings, NotStableSlowPoleAndWindow) {
  Finding f = design_finding(FindingKind::kNotStable);
  f.values.add("stability", std::string("unstable"))
      .add("rightmost", Complex(0.0206421, 0))
      .add("integrator_meets_zero", false);
  f.items = {item("p1", {{"s", Complex(0.0206421, 0)}}), item("p2", {{"s", Complex(-5.5, 80.25)}}),
             item("p3", {{"s", Complex(-5.5, -80.25)}})};
  EXPECT_EQ(finding_text(f),
            "The closed loop is unstable, not stable as the thesis concludes: its rightmost pole is 0.020642 "
            "(every pole: 0.020642, -5.5 + 80.25i, -5.5 - 80.25i).");
  Finding g = design_finding(FindingKind::kNotStable);
  g.values.add("stability", std::string("marginal"))
      .add("rightmost", Complex(0, 0))
      .add("integrator_meets_zero", true);
  g.items = {item("p1", {{"s", Complex(0, 0)}})};
  EXPECT_EQ(finding_text(g),
            "The closed loop is marginal, not stable as the thesis concludes: its rightmost pole is 0 (every "
            "pole: 0). The pole at s = 0 is the PID's integrator meeting the plant's zero at s = 0 (chapter "
            "2): it cancels in θ(s), so the angle's impulse response looks settled, but the integrator state "
            "and the wheel speed never return to zero.");
  Finding s = design_finding(FindingKind::kSlowPole);
  s.values.add("pole", Complex(-0.0028785, 0.050334)).add("time_constant", 347.40316).add("window", 3.0);
  EXPECT_EQ(finding_text(s),
            "Stable, but with a slow pole -0.0028785 + 0.050334i (time constant 347 s): the 3 s window shows "
            "a settled response while this mode has barely started to decay; the robot must stand for "
            "minutes.");
  Finding w = design_finding(FindingKind::kFinalValueHidesLoop);
  w.values.add("window", 4.0).add("stability", std::string("marginal"));
  w.items = {study::FindingItem{"impulse.theta"}, study::FindingItem{"impulse.omega"}};
  EXPECT_EQ(finding_text(w),
            "impulse.theta, impulse.omega end within the 2 % band about 0 at the end of the 4 s window, as "
            "the thesis's \"stability at 0\" says, but the loop is marginal: the window hides it.");
  EXPECT_EQ(finding_json(w)["kind"], "design.final_value_hides_loop");
}

TEST(ReportFindings, PrintedValuesOffDegreeCellsAndRiseTime) {
  Finding f = design_finding(FindingKind::kNotReproduced);
  f.values.add("off", std::int64_t{2})
      .add("count", std::int64_t{9})
      .add("worst.quantity", std::string("impulse.theta settling_time"))
      .add("worst.printed", std::string("0.37"))
      .add("worst.computed", 0.4123456789);
  EXPECT_EQ(finding_text(f),
            "2 of 9 printed values are not reproduced within rounding; the largest difference is "
            "impulse.theta settling_time: printed 0.37, computed 0.412346.");
  Finding none = design_finding(FindingKind::kNotReproduced);
  none.values.add("off", std::int64_t{1})
      .add("count", std::int64_t{1})
      .add("worst.quantity", std::string("impulse.theta settling_time"))
      .add("worst.printed", std::string("0.37"))
      .add("worst.computed", std::nan(""));
  EXPECT_EQ(finding_text(none),
            "1 of 1 printed values are not reproduced within rounding; the largest difference is "
            "impulse.theta settling_time: printed 0.37, computed none (does not settle).");
  Finding ten = design_finding(FindingKind::kFactorOfTen);
  ten.values.add("quantity", std::string("K(1,3)"))
      .add("printed", std::string("-0.37"))
      .add("computed", -0.0371234)
      .add("ratio", 0.100334);
  EXPECT_EQ(
      finding_text(ten),
      "K(1,3): printed -0.37, computed -0.03712: a factor of ten, most likely a misplaced decimal point "
      "in the thesis.");
  Finding deg = design_finding(FindingKind::kDegreeCell);
  deg.values.add("quantity", std::string("impulse.theta.max"))
      .add("printed_deg", std::string("160"))
      .add("printed_rad", std::string("2.95"))
      .add("rad_in_deg", 2.95 * 180 / M_PI)
      .add("deg_lo", 2.945 * 180 / M_PI)
      .add("deg_hi", 2.955 * 180 / M_PI);
  EXPECT_EQ(finding_text(deg),
            "The degree cell of impulse.theta.max contradicts its own radian cell: printed 160° beside 2.95 "
            "rad = 169° (168.7° to 169.3° within the radian cell's rounding).");
  Finding rise = design_finding(FindingKind::kRiseTimeIsPeakTime);
  rise.values.add("response", std::string("impulse.theta"))
      .add("printed", std::string("0.02"))
      .add("peak_time", 0.02)
      .add("rise_time", 0.0123456);
  EXPECT_EQ(finding_text(rise),
            "The printed rise time 0.02 s of impulse.theta is its peak time (0.02 s, the time from 0 to the "
            "peak); its 10-90 % rise time is 0.0123 s.");
  EXPECT_EQ(finding_json(rise)["refs"][0], "§3.1.2.2, Figure 3.3");
}

TEST(ReportFindings, BrysonAgainstTheWeightsUsed) {
  Finding f = design_finding(FindingKind::kBrysonRounded);
  f.values.add("rule.Q11", 100.0)
      .add("rule.Q22", 0.25)
      .add("rule.Q33", 1.0 / 90000)
      .add("rule.R", 1.0 / 144)
      .add("Q11", 100.0)
      .add("Q22", 0.25)
      .add("Q33", 1e-5)
      .add("R", 0.0069);
  EXPECT_EQ(
      finding_text(f),
      "Bryson's rule with these maxima gives Q = diag(100, 0.25, 1.11111e-05) and R = 0.00694444; the "
      "thesis computes with Q = diag(100, 0.25, 1e-05), R = 0.0069 (eqs. (4.26)-(4.28) round them), and "
      "so does this study to reproduce it.");
  Finding g = design_finding(FindingKind::kBrysonHandR);
  g.values.add("rule.Q11", 100.0)
      .add("rule.Q22", 0.25)
      .add("rule.Q33", 1.0 / 90000)
      .add("Q11", 100.0)
      .add("Q22", 0.25)
      .add("Q33", 1e-5)
      .add("R", 0.000069);
  EXPECT_EQ(
      finding_text(g),
      "Bryson's rule with these maxima gives Q = diag(100, 0.25, 1.11111e-05); the thesis computes with "
      "Q = diag(100, 0.25, 1e-05) (eq. (4.28) rounds it) and an R = 6.9e-05 chosen by hand, not by the "
      "rule (§4.5: r is \"reduced\" while Q stays), and so does this study to reproduce it.");
  EXPECT_EQ(finding_json(g)["kind"], "design.bryson_hand_r");
  EXPECT_FALSE(finding_json(g)["values"].contains("rule.R"));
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
