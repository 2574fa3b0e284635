// The study's designs against GNU Octave (tests/oracle/design_reference.m, response_reference.m):
// gains, observer and Kalman gains, and response metrics, on every shipped robot.
#include "motobalance/study/designs.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/study/reproduction.hpp"
#include "support/oracle.hpp"

namespace motobalance::study {
namespace {

using testing::matrix_of;
using testing::rel_diff;

// The findings of `r` (chapters 3-5) of kind T, in order.
template <class T>
std::vector<const Finding*> of_kind(const Reproduction& r) {
  std::vector<const Finding*> out;
  for (const Finding& f : r.findings)
    if (f.get<T>() != nullptr) out.push_back(&f);
  return out;
}

// The data of `f`, of kind T.
template <class T>
const T& data(const Finding* f) {
  return *f->get<T>();
}

// The built-in study on robots/thesis-printed.toml, the robot of the thesis's printed values.
Reproduction thesis_printed() {
  return reproduce(plant::load_robot_file(testing::kSourceDir + "/robots/thesis-printed.toml"),
                   builtin_thesis_study(), "built-in");
}

class DesignOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(DesignOracle, GainsAndMetricsMatchOctave) {
  const std::string robot = GetParam();
  const auto design = testing::load_oracle("design_" + robot + ".json");
  const auto response = testing::load_oracle("response_" + robot + ".json");
  const Reproduction r = reproduce(plant::load_robot_file(testing::kSourceDir + "/robots/" + robot + ".toml"),
                                   builtin_thesis_study(), "built-in");
  int checked = 0;
  for (const DesignResult& d : r.designs) {
    const std::string& id = d.spec.id;
    const std::string short_id = id.substr(id.find('.') + 1);  // "case1", "place.case4.x5", ...
    nlohmann::json ref;
    // The designs the oracle has (not the 2x and 1x observers of the text).
    const auto at = [&](const char* group, const std::string& key) {
      return design[group].contains(key) ? design[group][key] : nlohmann::json();
    };
    if (d.spec.is<PlaceSpec>()) ref = at("place", short_id);
    if (d.spec.is<LqrSpec>()) ref = at("lqr", short_id);
    if (d.spec.is<CompensatorSpec>()) ref = at("observers", short_id);
    if (d.spec.is<LqgSpec>()) ref = at("kalman", id);
    if (ref.is_null()) continue;
    EXPECT_LT(rel_diff(d.summary().K, matrix_of(ref["K"])), 1e-9) << id;
    // The oracle places observers at N x the computed controller poles, as the designs do.
    const Matrix L = d.summary().L;
    if (L.size() > 0) {
      // The fastest observers have gains ~1e9; placement there agrees to ~1e-10 relative.
      EXPECT_LT(rel_diff(L, matrix_of(ref["L"])), 1e-8) << id;
    }
    const std::vector<ResponseResult>& responses = d.responses;
    if (response["metrics"].contains(id)) {
      for (const auto& x : responses) {
        const auto& m = response["metrics"][id];
        if (!m.contains(x.name)) continue;
        const auto& mm = m[x.name];
        const double scale = std::max(std::abs(mm["min"].get<double>()), std::abs(mm["max"].get<double>()));
        EXPECT_NEAR(x.metrics.min, mm["min"].get<double>(), 1e-8 * scale) << id << " " << x.name;
        EXPECT_NEAR(x.metrics.max, mm["max"].get<double>(), 1e-8 * scale) << id << " " << x.name;
        EXPECT_NEAR(x.metrics.peak_time, mm["peak_time"].get<double>(), 1e-12) << id << " " << x.name;
        if (mm["settling_time"].is_null()) {
          EXPECT_FALSE(x.metrics.settling_time) << id << " " << x.name;
        } else {
          ASSERT_TRUE(x.metrics.settling_time) << id << " " << x.name;
          EXPECT_NEAR(*x.metrics.settling_time, mm["settling_time"].get<double>(), 1e-6)
              << id << " " << x.name;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20);
}

INSTANTIATE_TEST_SUITE_P(Robots, DesignOracle,
                         ::testing::Values("arduino-kit-rev2", "appendix-geometry", "heavy-wheel",
                                           "thesis-printed"));

TEST(StudyDesigns, ThesisPrintedReproducesTheLqrAndPlacementGains) {
  const Reproduction r = thesis_printed();
  for (const DesignResult& d : r.designs) {
    if (!d.spec.is<LqrSpec>() && d.spec.id != "place.case1") continue;
    for (const Comparison& c : d.comparisons) {
      if (c.quantity.rfind("K", 0) == 0) {
        EXPECT_TRUE(c.within_rounding || c.truncated) << d.spec.id << " " << c.quantity;
      }
    }
  }
}

TEST(StudyDesigns, PdLoopsAreUnstableAndPidHasThePrintedPoles) {
  const Reproduction r = thesis_printed();
  for (const DesignResult& d : r.designs) {
    if (d.spec.id == "pd.tuned") {
      EXPECT_EQ(d.summary().stability, analysis::Stability::kUnstable);
      EXPECT_NEAR(d.summary().closed_loop_poles(0).real(), 0.020642,
                  1e-6);  // the s = 0 pole of the print moved right
    }
    if (d.spec.id == "pid.trial") {
      EXPECT_EQ(d.summary().stability, analysis::Stability::kStable);
    }
  }
  // Ku is the gain of the real root's crossing at s = 0 (printed -7760).
  ASSERT_TRUE(r.ziegler_nichols.Ku);
  EXPECT_NEAR(*r.ziegler_nichols.Ku, -7762.116, 1e-3);
}

// The findings of chapters 3-5 as data, against numbers computed here: 1 + K G(0) = 0 for the
// crossing at s = 0, Bryson's 1 / max^2, the pole the PD test above pins, counts of the comparisons.
TEST(StudyDesigns, DesignFindingsCarryTheirNumbers) {
  const Reproduction r = thesis_printed();
  const auto zn = of_kind<finding::ZieglerNichols>(r);
  ASSERT_EQ(zn.size(), 1u);
  const finding::ZieglerNichols& z = data<finding::ZieglerNichols>(zn[0]);
  EXPECT_EQ(z.printed_Ku, "-7760");
  EXPECT_EQ(z.printed_Pu, "0.07");
  const Matrix& A = r.model.sys.A();
  const double G0 = (-r.model.sys.C() * A.inverse() * r.model.sys.B())(0, 0);
  ASSERT_GE(z.crossings.size(), 1u);
  EXPECT_NEAR(z.crossings[0].gain, -1.0 / G0, 1e-6 * std::abs(1.0 / G0));
  EXPECT_EQ(z.crossings[0].frequency, 0.0);
  ASSERT_GE(z.stabilizing.size(), 1u);
  for (const auto& g : z.stabilizing) {  // (-inf, Ku)
    EXPECT_EQ(g.lower, -INFINITY);
    EXPECT_NEAR(g.upper, -1.0 / G0, 1e-6 * std::abs(1.0 / G0));
  }
  ASSERT_TRUE(z.boundary_period);
  for (const Complex s : z.boundary_poles) {
    if (s.imag() > 1) {
      EXPECT_NEAR(*z.boundary_period, 2 * M_PI / s.imag(), 1e-12);
    }
  }
  EXPECT_EQ(z.boundary_poles.size(), 3u);
  EXPECT_NEAR(*z.boundary_period, 0.0709, 1e-4);  // the thesis measured 0.07
  // pd.tuned: the s = 0 pole of the print moved right (the PD test above), not stable.
  bool pd_tuned = false;
  for (const Finding* f : of_kind<finding::NotStable>(r)) {
    if (f->where.rfind("pd.tuned (", 0) != 0) continue;
    pd_tuned = true;
    const auto& v = data<finding::NotStable>(f);
    EXPECT_EQ(v.stability, analysis::Stability::kUnstable);
    EXPECT_NEAR(v.rightmost.real(), 0.020642, 1e-6);
    EXPECT_FALSE(v.integrator_meets_zero);
    EXPECT_EQ(v.poles.size(), 3u);
    EXPECT_EQ(f->refs, std::vector<std::string>{"§3.1.2.2, Figure 3.4"});
  }
  EXPECT_TRUE(pd_tuned);
  // The slow poles: time constant 1 / |Re p| of a closed-loop pole slower than 0.05 1/s.
  const auto slow = of_kind<finding::SlowPole>(r);
  EXPECT_EQ(slow.size(), 3u);
  for (const Finding* f : slow) {
    const Complex p = data<finding::SlowPole>(f).pole;
    EXPECT_LT(std::abs(p.real()), 0.05);
    EXPECT_NEAR(data<finding::SlowPole>(f).time_constant * std::abs(p.real()), 1.0, 1e-12);
  }
  // Each design with values beyond rounding has its count, which is counted here again.
  size_t designs_off = 0;
  for (const DesignResult& d : r.designs) {
    int off = 0;
    for (const Comparison& c : d.comparisons) off += !c.within_rounding && !c.truncated;
    if (off == 0) continue;
    ++designs_off;
    const std::string where = d.spec.id + " (";
    for (const Finding* f : of_kind<finding::NotReproduced>(r)) {
      if (f->where.rfind(where, 0) != 0) continue;
      EXPECT_EQ(data<finding::NotReproduced>(f).off, off) << d.spec.id;
      EXPECT_EQ(data<finding::NotReproduced>(f).count, static_cast<std::int64_t>(d.comparisons.size()))
          << d.spec.id;
    }
  }
  EXPECT_EQ(of_kind<finding::NotReproduced>(r).size(), designs_off);
  // Bryson (4.24)-(4.27): Q = diag(1 / 0.1^2, 1 / 2^2, 1 / 300^2), R = 1 / 12^2; used as printed.
  const auto rounded = of_kind<finding::BrysonRounded>(r);
  const auto hand = of_kind<finding::BrysonHandR>(r);
  ASSERT_EQ(rounded.size(), 1u);
  ASSERT_EQ(hand.size(), 1u);
  const auto& br = data<finding::BrysonRounded>(rounded[0]);
  const auto& bh = data<finding::BrysonHandR>(hand[0]);
  for (const auto* rule_Q : {&br.rule_Q, &bh.rule_Q}) {
    EXPECT_DOUBLE_EQ((*rule_Q)[0], 100.0);
    EXPECT_DOUBLE_EQ((*rule_Q)[1], 0.25);
    EXPECT_DOUBLE_EQ((*rule_Q)[2], 1.0 / 90000.0);
  }
  EXPECT_EQ(br.Q[2], 1e-5);
  EXPECT_EQ(bh.Q[2], 1e-5);
  EXPECT_DOUBLE_EQ(br.rule_R, 1.0 / 144.0);
  EXPECT_EQ(br.R, 0.0069);
  EXPECT_EQ(bh.R, 0.000069);
  EXPECT_EQ(hand[0]->where.rfind("lqr.case3 (", 0), 0u);
  EXPECT_EQ(of_kind<finding::FactorOfTen>(r).size(), 0u);
}

// A printed value ten times the computed one is named as a misplaced decimal point.
TEST(StudyDesigns, AFactorOfTenIsAFinding) {
  const std::string pid = "[[design]]\nid = \"p\"\nkind = \"pid\"\nKp = -4657\nKi = -130000\nKd = -41.3\n";
  const Reproduction plain = reproduce(plant::builtin_robot(), pid, "s.toml");
  const double peak = plain.designs[0].responses[0].metrics.max;
  const std::string printed = fmt::format("{:.4g}", 10 * peak);
  const Reproduction r =
      reproduce(plant::builtin_robot(),
                pid + "[design.printed]\n\"impulse.theta.max\" = \"" + printed + "\"\n", "s.toml");
  const auto tens = of_kind<finding::FactorOfTen>(r);
  ASSERT_EQ(tens.size(), 1u);
  EXPECT_EQ(data<finding::FactorOfTen>(tens[0]).printed, printed);
  EXPECT_EQ(data<finding::FactorOfTen>(tens[0]).computed, peak);
  EXPECT_NEAR(data<finding::FactorOfTen>(tens[0]).ratio, 0.1, 1e-4);
  EXPECT_TRUE(tens[0]->refs.empty());  // the design names no place in the thesis
}

TEST(StudyDesigns, ExactKitModelHasAMarginalPidAndNoStabilizingProportionalGain) {
  const Reproduction r = reproduce(plant::builtin_robot(), builtin_thesis_study(), "built-in");
  EXPECT_FALSE(r.ziegler_nichols.Ku);
  EXPECT_TRUE(r.ziegler_nichols.stabilizing.empty());
  for (const DesignResult& d : r.designs) {
    // The plant's zero at s = 0 meets the integrator: a closed-loop pole at the origin.
    if (d.spec.id == "pid.zn") {
      EXPECT_EQ(d.summary().stability, analysis::Stability::kMarginal);
    }
  }
}

// The observer gain of C = [1 0 0] in closed form: det(sI - A + LC) = s^3 + (l1 - a33) s^2 +
// (l2 - a21 - a33 l1) s + a33 (a21 - l2) - a23 (a31 - l3), matched to prod(s - p) (independent of
// place()).
Matrix observer_gain_by_coefficients(const Matrix& A, const CVector& p) {
  const Complex c2 = -(p(0) + p(1) + p(2));
  const Complex c1 = p(0) * p(1) + p(0) * p(2) + p(1) * p(2);
  const Complex c0 = -p(0) * p(1) * p(2);
  const double a21 = A(1, 0), a23 = A(1, 2), a31 = A(2, 0), a33 = A(2, 2);
  Matrix L(3, 1);
  L(0) = c2.real() + a33;
  L(1) = c1.real() + a21 + a33 * L(0);
  L(2) = a31 - (a33 * (a21 - L(1)) - c0.real()) / a23;
  return L;
}

// Tables 4.12 and 4.14: the thesis's computation, the observer at its printed poles (N x its
// rounded controller poles), reproduces the printed L digits and is what the L rows compare; the
// design itself (N x the computed poles) has an L 0.1-2 % larger.
TEST(StudyDesigns, PrintedPolesObserverReproducesThePrintedL) {
  const Reproduction r = thesis_printed();
  const Matrix& A = r.model.sys.A();
  // Printed L of Tables 4.12 (5x) and 4.14 (5x) with half a unit of the last printed digit.
  const struct {
    const char* id;
    double L[3], half[3];
  } cases[] = {{"compensator.lqr.case1.x5", {1831, 168990, 203310000}, {0.5, 5, 5000}},
               {"compensator.lqr.case3.x5", {411, 32743, 6763300}, {0.5, 0.5, 50}}};
  for (const auto& k : cases) {
    const DesignResult* d = nullptr;
    for (const auto& x : r.designs)
      if (x.spec.id == k.id) d = &x;
    ASSERT_NE(d, nullptr) << k.id;
    ASSERT_TRUE(d->spec.get<CompensatorSpec>().printed_poles_variant);
    const auto& typed = std::get<CompensatorDesign>(d->design);
    ASSERT_TRUE(typed.printed_poles);
    const Matrix& Lp = typed.printed_poles->observer.L;
    const Matrix by_hand = observer_gain_by_coefficients(A, typed.printed_poles->poles);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(Lp(i), by_hand(i), 1e-9 * std::abs(by_hand(i))) << k.id << " L(" << i + 1 << ")";
      EXPECT_NEAR(Lp(i), k.L[i], k.half[i]) << k.id << " L(" << i + 1 << ")";
    }
    int rows = 0;
    for (const Comparison& c : d->comparisons) {
      if (c.quantity.rfind("L(", 0) == 0) {
        EXPECT_NE(c.quantity.find("at the printed poles"), std::string::npos) << c.quantity;
        EXPECT_TRUE(c.within_rounding) << k.id << " " << c.quantity;
        ++rows;
      }
    }
    EXPECT_EQ(rows, 3) << k.id;
    // The design: N x the computed controller poles.
    const Matrix exact_by_hand = observer_gain_by_coefficients(A, 5.0 * d->summary().controller_poles);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(d->summary().L(i), exact_by_hand(i), 1e-9 * std::abs(exact_by_hand(i)));
      const double rel = d->summary().L(i) / Lp(i) - 1.0;
      EXPECT_GT(rel, 0.001) << k.id;  // the computed poles are faster: the design's L is larger
      EXPECT_LT(rel, 0.02) << k.id;
      EXPECT_GT(std::abs(d->summary().L(i) - k.L[i]), k.half[i]) << k.id;  // not the print
    }
  }
  // Octave, place(A', C', N * printed poles)' (this thesis-printed model): 1831.03, 168988, 2.03307e8.
  bool said = false, said_101 = false;
  for (const Finding& f : r.findings) {
    if (const auto* o = f.get<finding::PrintedPolesObserver>();
        o != nullptr && f.where.rfind("compensator.lqr.case1.x5", 0) == 0) {
      said = o->L_reproduced;
      EXPECT_EQ(o->factor, 5.0);
      // L.i: the variant's L, the design's, and their ratio, as computed here.
      const auto& typed = std::get<CompensatorDesign>(
          std::find_if(r.designs.begin(), r.designs.end(), [](const DesignResult& x) {
            return x.spec.id == "compensator.lqr.case1.x5";
          })->design);
      ASSERT_EQ(o->L.size(), 3u);
      for (Eigen::Index n = 0; n < 3; ++n) {
        const auto& x = o->L[static_cast<size_t>(n)];
        EXPECT_EQ(x.printed_poles, typed.printed_poles->observer.L(n));
        EXPECT_NEAR(x.relative, x.design / x.printed_poles - 1.0, 1e-15);
      }
    }
    if (const auto* g = f.get<finding::PrintedPolesNotNTimes>();
        g != nullptr && f.where.rfind("compensator.lqr.case3.x5", 0) == 0) {
      for (const auto& x : g->off) {  // Table 4.14 prints -101 for 5 x -20.3
        if (std::abs(x.n_times - Complex(-101.5, 0)) < 1e-9 && std::abs(x.printed - Complex(-101, 0)) < 1e-12)
          said_101 = true;
      }
    }
  }
  EXPECT_TRUE(said);
  EXPECT_TRUE(said_101);
}

// Printed values are optional: a compensator that asks for the thesis's printed-poles variant but
// gives no printed observer poles is designed as usual, without the variant.
TEST(StudyDesigns, PrintedPolesVariantWithoutPrintedPolesIsLeftOut) {
  const std::string text =
      "[study]\nname = \"s\"\ngrid = 0.01\nts = 0.01\n"
      "[[design]]\nid = \"p\"\nkind = \"place\"\npoles = [-10, -20, -30]\nwindow = 1.0\n"
      "[[design]]\nid = \"c\"\nkind = \"compensator\"\ncontroller = \"p\"\nobserver_factor = 5\n"
      "printed_poles_variant = true\nwindow = 1.0\n";
  const Reproduction r = reproduce(plant::builtin_robot(), text, "s.toml");
  ASSERT_EQ(r.designs.size(), 2u);
  const auto& typed = std::get<CompensatorDesign>(r.designs[1].design);
  EXPECT_FALSE(typed.printed_poles.has_value());
  EXPECT_LT((r.designs[1].summary().observer_poles - 5.0 * r.designs[1].summary().controller_poles).norm(),
            1e-9);
}

// §4.7.1-§4.7.2 and appendix .5: the slower observers the thesis also ran, with the angles it
// printed in the text (degrees).
TEST(StudyDesigns, TheSlowerObserversOfTheTextAreInTheStudy) {
  const Reproduction r = thesis_printed();
  const auto find = [&](const std::string& id) -> const DesignResult& {
    for (const auto& d : r.designs)
      if (d.spec.id == id) return d;
    throw std::runtime_error("no design " + id);
  };
  const auto deg = [&](const DesignResult& d, bool max) {
    return (max ? d.responses[0].metrics.max : d.responses[0].metrics.min) * 180.0 / M_PI;
  };
  // The printed angles: rounded or cut off after the printed digits, except two minima.
  EXPECT_EQ(std::trunc(deg(find("compensator.place.case4.x2"), true)), 105);       // 105.68
  EXPECT_EQ(std::trunc(10 * deg(find("compensator.place.case3.x2"), true)), 218);  // 21.858
  EXPECT_NEAR(deg(find("compensator.place.case3.x2"), false), -8.84, 0.01);        // printed -8.7
  EXPECT_EQ(std::round(deg(find("compensator.place.case3.x1"), true)), 12);        // 12.1
  EXPECT_NEAR(deg(find("compensator.place.case3.x1"), false), -5.21, 0.01);        // printed -5.16
  // Appendix .5: the thesis's observer at -694, -19.34 +- 0.28i (2 x the printed -347,
  // -9.67 +- 0.14i), its angles 21.4° and -8.5°; the design at 2 x the computed poles.
  const DesignResult& lqr = find("compensator.lqr.case1.x2");
  const auto& variant = std::get<CompensatorDesign>(lqr.design).printed_poles;
  ASSERT_TRUE(variant);
  const double to_deg = 180.0 / M_PI;
  EXPECT_NEAR(variant->theta.metrics.max * to_deg, 21.4, 0.05);
  EXPECT_EQ(std::trunc(10 * variant->theta.metrics.min * to_deg), -85);  // -8.599
  EXPECT_NEAR(deg(lqr, true), 21.45, 0.01);                              // the design's: 21.451
  CVector appendix(3);
  appendix << Complex(-694, 0), Complex(-19.34, 0.28), Complex(-19.34, -0.28);
  const Matrix by_hand = observer_gain_by_coefficients(r.model.sys.A(), appendix);
  EXPECT_LT((variant->observer.L - by_hand).norm(), 1e-9 * by_hand.norm());
  const Matrix design_by_hand =
      observer_gain_by_coefficients(r.model.sys.A(), 2.0 * lqr.summary().controller_poles);
  EXPECT_LT((lqr.summary().L - design_by_hand).norm(), 1e-9 * design_by_hand.norm());
  // Observers 1x and 2x as fast as the controller: N x the controller poles.
  const DesignResult& x1 = find("compensator.place.case3.x1");
  for (Eigen::Index i = 0; i < 3; ++i)
    EXPECT_NEAR(std::abs(x1.summary().observer_poles(i) - x1.summary().controller_poles(i)), 0, 1e-12);
  for (const char* id : {"compensator.place.case4.x2", "compensator.place.case3.x2",
                         "compensator.place.case3.x1", "compensator.lqr.case1.x2"}) {
    EXPECT_EQ(find(id).summary().stability, analysis::Stability::kStable) << id;
    EXPECT_FALSE(find(id).comparisons.empty()) << id;
  }
}

// Tables 4.2-5.3 and §3.1: the degree rows against their radian cells, "Stability at: 0" and
// "Error goes to 0" against the final values, θ̇'s peak time "≈ 0", pd.zn's rise time.
TEST(StudyDesigns, DegreeCellsFinalValuesAndRiseTime) {
  const Reproduction r = thesis_printed();
  // 2.95 rad = 169.0°, -0.0299 rad = -1.713°, 0.801 rad = 45.89°; every other degree cell agrees.
  const auto contradictions = of_kind<finding::DegreeCell>(r);
  ASSERT_EQ(contradictions.size(), 3u);
  const struct {
    const char* where;
    const char* quantity;
    const char* deg;
    const char* rad;
    double rad_value, half_unit;
  } expected[] = {{"lqr.case2", "impulse.theta.min", "-1.65", "-0.0299", -0.0299, 0.00005},
                  {"compensator.place.case4.x5", "impulse.theta.max", "160", "2.95", 2.95, 0.005},
                  {"compensator.place.case3.x8", "impulse.theta.max", "45.3", "0.801", 0.801, 0.0005}};
  for (size_t i = 0; i < 3; ++i) {
    const Finding& f = *contradictions[i];
    const auto& v = data<finding::DegreeCell>(&f);
    const auto& e = expected[i];
    EXPECT_EQ(f.where.rfind(std::string(e.where) + " (", 0), 0u) << f.where;
    EXPECT_EQ(v.quantity, e.quantity);
    EXPECT_EQ(v.printed_deg, e.deg);
    EXPECT_EQ(v.printed_rad, e.rad);
    EXPECT_NEAR(v.rad_in_deg, e.rad_value * 180 / M_PI, 1e-12);
    EXPECT_NEAR(v.deg_lo, (e.rad_value - e.half_unit) * 180 / M_PI, 1e-12);
    EXPECT_NEAR(v.deg_hi, (e.rad_value + e.half_unit) * 180 / M_PI, 1e-12);
    EXPECT_FALSE(f.refs.empty());
  }
  const auto rise = of_kind<finding::RiseTimeIsPeakTime>(r);
  ASSERT_EQ(rise.size(), 1u);
  EXPECT_EQ(rise[0]->where.rfind("pd.zn (", 0), 0u);
  EXPECT_EQ(data<finding::RiseTimeIsPeakTime>(rise[0]).response, "impulse.theta");
  EXPECT_EQ(data<finding::RiseTimeIsPeakTime>(rise[0]).printed, "0.02");
  EXPECT_EQ(data<finding::RiseTimeIsPeakTime>(rise[0]).peak_time, 0.02);
  size_t finals = 0, degrees = 0, settled = 0;
  for (const DesignResult& d : r.designs) {
    for (const Comparison& c : d.comparisons) {
      if (c.quantity.find("(deg)") != std::string::npos) ++degrees;
      if (c.quantity.find("final value") == std::string::npos) continue;
      ++finals;
      settled += c.within_rounding ? 1 : 0;
      // The value at the end of the window, judged against 2 % of the largest |y|.
      const std::string name = c.quantity.substr(0, c.quantity.find(" final value"));
      for (const auto& x : d.responses) {
        if (x.name != name) continue;
        EXPECT_EQ(c.computed, x.y(x.y.size() - 1)) << d.spec.id << " " << name;
        EXPECT_EQ(c.within_rounding, std::abs(x.y(x.y.size() - 1)) <= 0.02 * x.y.cwiseAbs().maxCoeff());
      }
    }
    if (d.spec.id == "pd.zn") {
      // 10-90 % of the rise to the peak -0.0078 at 0.02 s, interpolated between grid points.
      const ResponseResult& th = d.responses[0];
      const double p = th.y(2), t10 = (0.1 * p - th.y(0)) / (th.y(1) - th.y(0)) * 0.01;
      const double t90 = th.y(1) / p >= 0.9 ? (0.9 * p - th.y(0)) / (th.y(1) - th.y(0)) * 0.01
                                            : 0.01 + (0.9 * p - th.y(1)) / (th.y(2) - th.y(1)) * 0.01;
      ASSERT_EQ(th.metrics.peak_time, 0.02);
      for (const Comparison& c : d.comparisons) {
        if (c.quantity == "impulse.theta rise_time") {
          EXPECT_NEAR(c.computed, t90 - t10, 1e-12);
        }
      }
      EXPECT_NEAR(data<finding::RiseTimeIsPeakTime>(rise[0]).rise_time, t90 - t10, 1e-12);
    }
    if (d.spec.is<PlaceSpec>() || d.spec.is<LqrSpec>()) {
      for (const Comparison& c : d.comparisons) {
        if (c.quantity == "impulse.theta_dot peak_time") {
          EXPECT_EQ(c.computed, 0.0) << d.spec.id;
        }
      }
    }
  }
  // 37 "Stability at: 0" cells and 6 "Error goes to 0: yes"; only LQG's ω error is still outside
  // the band at 4 s (it decays with the estimator's slowest pole).
  EXPECT_EQ(finals, 43u);
  EXPECT_EQ(settled, 41u);
  // 46 table cells, 0.6° and -1.74° of the text, the 7 angles of the slower observers, LQG's θ
  // extremes in degrees (Tables 5.2-5.3) and pid.pidtune's phase margin.
  EXPECT_EQ(degrees, 46u + 2u + 7u + 4u + 1u);
}

// A response that ends at 0 in the window of a loop that is not stable is said to be so.
TEST(StudyDesigns, AFinalValueOfAMarginalLoopIsAFinding) {
  // On the exact kit model the PID's integrator meets the plant's zero at s = 0 (marginal).
  const Reproduction r =
      reproduce(plant::builtin_robot(),
                "[[design]]\nid = \"p\"\nkind = \"pid\"\nKp = -4657\nKi = -130000\n"
                "Kd = -41.3\nwindow = 3.0\n[design.printed]\n\"impulse.theta.final\" = \"0\"\n",
                "s.toml");
  ASSERT_EQ(r.designs[0].summary().stability, analysis::Stability::kMarginal);
  ASSERT_TRUE(r.designs[0].comparisons[0].within_rounding);
  const auto hidden = of_kind<finding::FinalValueHidesLoop>(r);
  ASSERT_EQ(hidden.size(), 1u);
  EXPECT_EQ(data<finding::FinalValueHidesLoop>(hidden[0]).stability, analysis::Stability::kMarginal);
  EXPECT_EQ(data<finding::FinalValueHidesLoop>(hidden[0]).window, 3.0);
  EXPECT_EQ(data<finding::FinalValueHidesLoop>(hidden[0]).responses,
            std::vector<std::string>{"impulse.theta"});
  // The marginal pole is the integrator on the plant's zero at s = 0, and it is said so.
  const auto not_stable = of_kind<finding::NotStable>(r);
  ASSERT_EQ(not_stable.size(), 1u);
  EXPECT_TRUE(data<finding::NotStable>(not_stable[0]).integrator_meets_zero);
  EXPECT_LT(std::abs(data<finding::NotStable>(not_stable[0]).rightmost), 1e-9);
}

// Inputs the thesis does not state are marked as inferred, with the reason: pidtune's targets and
// the 5 s windows of the placement and compensator cases (appendix: t = 0:Ts:5 for LQR only).
TEST(StudyDesigns, InferredInputsAreMarked) {
  const std::vector<DesignSpec> specs = parse_designs(std::string(builtin_thesis_study()), "built-in");
  size_t windows = 0;
  for (const DesignSpec& d : specs) {
    const bool unstated_window = d.is<PlaceSpec>() || d.is<CompensatorSpec>();
    EXPECT_EQ(d.inferred.count("window"), unstated_window ? 1u : 0u) << d.id;
    windows += d.inferred.count("window");
    EXPECT_EQ(d.inferred.count("pidtune"), d.id == "pid.pidtune" ? 1u : 0u) << d.id;
    for (const auto& [key, why] : d.inferred) EXPECT_FALSE(why.empty()) << d.id << " " << key;
  }
  EXPECT_EQ(windows, 5u + 19u);
}

TEST(StudyDesigns, BadDesignsAreNamed) {
  const auto msg = [](const std::string& text) {
    try {
      parse_designs(text, "s.toml");
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg("[[design]]\nid = \"a\"\nkind = \"magic\"\n").find("magic"), std::string::npos);
  EXPECT_NE(msg("[[design]]\nid = \"a\"\nkind = \"place\"\n").find("poles"), std::string::npos);
  EXPECT_NE(msg("[[design]]\nid = \"a\"\nkind = \"pid\"\nKq = 1\n").find("Kq"), std::string::npos);
  EXPECT_NE(msg("[[design]]\nid = \"c\"\nkind = \"compensator\"\ncontroller = \"x\"\nobserver_factor = 5\n")
                .find("'x'"),
            std::string::npos);
  EXPECT_NE(msg("[[design]]\nid = \"a\"\nkind = \"pid\"\n[[design]]\nid = \"a\"\nkind = \"pid\"\n")
                .find("duplicate"),
            std::string::npos);
  EXPECT_NE(msg("[[design]]\nid = \"a\"\nkind = \"pid\"\nwindow = -1\n").find("window"), std::string::npos);
  const std::string place = "[[design]]\nid = \"p\"\nkind = \"place\"\npoles = [-1, -2, -3]\n";
  EXPECT_NE(msg(place + "inferred = { Q = \"guess\" }\n").find("inferred: unknown key 'Q'"),
            std::string::npos);
  EXPECT_NE(msg(place + "inferred = { poles = \"\" }\n").find("inferred.poles must say why"),
            std::string::npos);
  EXPECT_NE(msg(place + "inferred = { window = \"a guess\" }\n").find("the design does not give window"),
            std::string::npos);
  EXPECT_NE(msg(place + "[[design]]\nid = \"c\"\nkind = \"compensator\"\ncontroller = \"p\"\n"
                        "observer_factor = 5\nprinted_poles_variant = 1\n")
                .find("printed_poles_variant must be true or false"),
            std::string::npos);
}

// A spec's kind is the alternative of its parameters; a gain given as it is runs as the same
// state feedback as the placement that produced it.
TEST(StudyDesigns, KindFollowsTheParametersAndAGivenGainIsItsLoop) {
  plant::RobotSource kit;
  kit.name = "kit";
  kit.robot = plant::kit_rev2();
  const ModelAnalysis m = analyze_model(kit);
  DesignSpec place;
  place.id = "p";
  place.parameters = PlaceSpec{(CVector(3) << Complex(-30, 0), Complex(-5, 4), Complex(-5, -4)).finished()};
  EXPECT_TRUE(place.is<PlaceSpec>());
  EXPECT_EQ(place.controller(), "");
  const DesignResult p = run_design(place, m, {}, 0.01);
  DesignSpec given;
  given.id = "g";
  given.parameters = GainSpec{p.summary().K};
  EXPECT_TRUE(given.is<GainSpec>());
  EXPECT_EQ(given.kind_name(), "state_feedback");
  const DesignResult g = run_design(given, m, {}, 0.01);
  EXPECT_TRUE(std::holds_alternative<GivenGain>(g.design));
  ASSERT_EQ(g.summary().controller_poles.size(), 3);
  for (Eigen::Index i = 0; i < 3; ++i)
    EXPECT_EQ(g.summary().controller_poles(i), p.summary().controller_poles(i));
  ASSERT_EQ(g.responses.size(), p.responses.size());
  EXPECT_EQ(g.responses[0].metrics.max, p.responses[0].metrics.max);
  DesignSpec bad = given;
  bad.parameters = GainSpec{Matrix::Ones(1, 2)};
  EXPECT_THROW(run_design(bad, m, {}, 0.01), DimensionError);
  DesignSpec observer;
  observer.parameters = CompensatorSpec{"p", 5.0};
  EXPECT_EQ(observer.controller(), "p");
}

TEST(StudyDesigns, UncontrollablePlacementIsNoSolution) {
  plant::RobotSource s;
  s.name = "uncontrollable";
  s.matrices =
      plant::LinearMatrices{Matrix::Identity(3, 3) * -1.0, (Matrix(3, 1) << 1, 0, 0).finished(),
                            (Matrix(1, 3) << 1, 1, 1).finished(), Matrix::Zero(1, 1), Matrix::Zero(3, 0)};
  const ModelAnalysis m = analyze_model(s);
  DesignSpec d;
  d.id = "p";
  d.parameters = PlaceSpec{CVector::Constant(3, Complex(-2, 0))};
  EXPECT_THROW(run_design(d, m, {}, 0.01), NoSolution);
}

}  // namespace
}  // namespace motobalance::study
