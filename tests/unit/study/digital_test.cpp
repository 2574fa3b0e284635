// The digital implementation of the study (every design at Ts): against GNU Octave's sampled-data
// loops (tests/oracle/sampled_reference.m), the thesis's printed (3.6)/(3.7), and analytic facts.
#include "motobalance/study/digital.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/core/parallel.hpp"
#include "motobalance/sim/metrics.hpp"
#include "motobalance/sim/response.hpp"
#include "motobalance/study/reproduction.hpp"
#include "support/oracle.hpp"

namespace motobalance::study {
namespace {

using testing::complex_of;
using testing::matrix_of;
using testing::multiset_rel_diff;
using testing::rel_diff;

Reproduction run(const std::string& robot, const ReproduceOptions& o = {}) {
  return reproduce(plant::load_robot_file(testing::kSourceDir + "/robots/" + robot + ".toml"),
                   builtin_thesis_study(), "built-in", o);
}

struct Entry {
  const DesignResult* design;
  const DigitalResult* digital;
};

std::map<std::string, Entry> by_id(const Reproduction& r) {
  std::map<std::string, Entry> out;
  for (size_t i = 0; i < r.designs.size(); ++i)
    out[r.designs[i].spec.id] = Entry{&r.designs[i], &r.digital[i]};
  return out;
}

void expect_ts_max(const SampledResult& s, const nlohmann::json& ref, const std::string& what) {
  ASSERT_TRUE(s.Ts_max_searched) << what;
  if (ref.is_null()) {
    EXPECT_FALSE(s.Ts_max.has_value()) << what << ": " << s.Ts_max.value_or(-1);
  } else {
    ASSERT_TRUE(s.Ts_max.has_value()) << what;
    EXPECT_NEAR(*s.Ts_max / ref.get<double>(), 1.0, 2e-4) << what;  // the bisection's resolution is 1e-4
  }
}

void expect_loop(const SampledResult& s, const nlohmann::json& e, const std::string& tag, double tol,
                 const std::string& what) {
  const double rho = e["spectral_radius"][tag].get<double>();
  EXPECT_NEAR(s.spectral_radius, rho, tol * rho) << what << " " << tag;
  EXPECT_LT(multiset_rel_diff(s.poles, complex_of(e["loop_poles"][tag])), 10 * tol) << what << " " << tag;
}

class DigitalOracle : public ::testing::TestWithParam<std::string> {};

// The study's own designs, run digitally, against Octave's loops built from Octave's gains.
TEST_P(DigitalOracle, SampledLoopsRedesignsAndTsMaxMatchOctave) {
  const Reproduction r = run(GetParam());
  const nlohmann::json s = testing::load_oracle("sampled_" + GetParam() + ".json");
  ASSERT_EQ(r.ts, s["Ts"].get<double>());
  const auto ids = by_id(r);
  const nlohmann::json& ds = s["designs"];
  int checked = 0;
  for (const std::string id : {"lqr.case1", "lqr.case3", "place.case1", "place.case4"}) {
    const DigitalResult& g = *ids.at(id).digital;
    const nlohmann::json& e = ds["state_feedback." + id];
    EXPECT_EQ(g.discrete.method, "state_feedback_zoh");
    expect_loop(g.discrete, e, "none", 1e-8, id);
    expect_loop(g.discrete_delay1, e, "one_sample", 1e-8, id);
    expect_ts_max(g.discrete, e["ts_max"]["none"], id);
    expect_ts_max(g.discrete_delay1, e["ts_max"]["one_sample"], id + " delay");
    // The redesign: dlqr / placement of e^{s Ts} on the ZOH model.
    const nlohmann::json& x = ds["redesign." + id];
    ASSERT_TRUE(g.redesign.has_value()) << id << ": " << g.redesign_note;
    EXPECT_LT(rel_diff(g.redesign->K, matrix_of(x["K"])), 1e-8) << id;
    expect_loop(g.redesign->discrete, x, "none", 1e-7, "redesign " + id);
    expect_loop(g.redesign->discrete_delay1, x, "one_sample", 1e-7, "redesign " + id);
    if (id.rfind("lqr", 0) == 0) {
      const nlohmann::json& a = ds["redesign_delayed." + id];
      ASSERT_TRUE(g.redesign->delay_aware.has_value()) << id;
      EXPECT_LT(rel_diff(g.redesign->K_delay_aware, matrix_of(a["K"])), 1e-8) << id;
      expect_loop(*g.redesign->delay_aware, a, "one_sample", 1e-7, "delay-aware " + id);
    } else {
      EXPECT_FALSE(g.redesign->delay_aware.has_value()) << id;
    }
    ++checked;
  }
  for (const auto& [id, key] : std::map<std::string, std::string>{
           {"pd.tuned", "pid.pd.tuned.backward_euler"}, {"pid.trial", "pid.pid.trial.backward_euler"}}) {
    const DigitalResult& g = *ids.at(id).digital;
    EXPECT_EQ(g.discrete.method, "pid_backward_euler");
    expect_loop(g.discrete, ds[key], "none", 1e-9, id);
    expect_loop(g.discrete_delay1, ds[key], "one_sample", 1e-9, id);
    expect_ts_max(g.discrete, ds[key]["ts_max"]["none"], id);
    EXPECT_FALSE(g.redesign.has_value());
    ++checked;
  }
  {
    const std::string id = "compensator.place.case1.x10";
    const DigitalResult& g = *ids.at(id).digital;
    EXPECT_EQ(g.discrete.method, "compensator_tustin");
    const nlohmann::json& e = ds["emulated.compensator.place.case1.x10.tustin"];
    expect_loop(g.discrete, e, "none", 1e-8, id);
    expect_loop(g.discrete_delay1, e, "one_sample", 1e-8, id);
    expect_ts_max(g.discrete, e["ts_max"]["none"], id);
    // The 10x observer's mapped poles sit near z = 0 and its gain is large: 1e-6 (oracle README).
    const nlohmann::json& x = ds["redesign.compensator.place.case1.x10.predictor"];
    ASSERT_TRUE(g.redesign.has_value()) << g.redesign_note;
    EXPECT_LT(rel_diff(g.redesign->L, matrix_of(x["L"])), 1e-6);
    expect_loop(g.redesign->discrete, x, "none", 1e-6, "redesign " + id);
    ++checked;
  }
  {
    // kalmd with the same intensities: the predictor gain L of the discrete Kalman filter.
    const DigitalResult& g = *ids.at("lqg.case1").digital;
    ASSERT_TRUE(g.redesign.has_value()) << g.redesign_note;
    EXPECT_LT(rel_diff(g.redesign->L, matrix_of(s["kalmd"]["lqg.case1"]["L"])), 1e-8);
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

INSTANTIATE_TEST_SUITE_P(Robots, DigitalOracle,
                         ::testing::Values("arduino-kit-rev2", "thesis-printed", "appendix-geometry",
                                           "heavy-wheel"));

// §3.2 on the printed matrices: (3.6) and (3.7) to the printed digits; every pole of H(z) is
// e^{s Ts} of a continuous closed-loop pole; (3.7) has no pole on the unit circle and the PID run
// digitally is stable, so "the PID loses stability in discrete time" does not hold.
TEST(DigitalThesis, EquationsThreeSixAndSevenAndWhatTheyShow) {
  const Reproduction r = run("thesis-printed");
  const auto ids = by_id(r);
  for (const std::string id : {"pd.tuned", "pid.trial"}) {
    const DigitalResult& g = *ids.at(id).digital;
    ASSERT_TRUE(g.thesis_c2d.has_value()) << id;
    const ThesisC2dResult& t = *g.thesis_c2d;
    EXPECT_EQ(t.comparisons.size(), static_cast<size_t>(t.H.num().size() + t.H.den().size())) << id;
    for (const Comparison& c : t.comparisons) EXPECT_TRUE(c.within_rounding) << id << " " << c.quantity;
    CVector mapped(t.continuous_poles.size());
    for (Eigen::Index i = 0; i < mapped.size(); ++i) mapped(i) = std::exp(t.continuous_poles(i) * t.spec.Ts);
    EXPECT_LT(multiset_rel_diff(t.poles, mapped), 1e-10) << id;
    // |z| = e^{Re(s) Ts}, the magnitudes sorted both ways.
    std::vector<double> a(t.pole_magnitudes.begin(), t.pole_magnitudes.end()), b;
    for (auto p : t.continuous_poles) b.push_back(std::exp(p.real() * t.spec.Ts));
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12) << id;
    // The claim is judged at the thesis's Ts (0.01 s), whatever the study's Ts.
    EXPECT_EQ(t.sampled.Ts, t.spec.Ts);
  }
  const ThesisC2dResult& pd = *ids.at("pd.tuned").digital->thesis_c2d;
  EXPECT_GT(pd.pole_magnitudes.maxCoeff(), 1.0 + 1e-4);  // the PD loop is unstable already (+0.0206)
  const ThesisC2dResult& pid = *ids.at("pid.trial").digital->thesis_c2d;
  EXPECT_LT(pid.pole_magnitudes.maxCoeff(), 1.0 - 1e-5);  // -0.0029 +- 0.05i: |z| = 0.99997
  const DigitalResult& g = *ids.at("pid.trial").digital;
  EXPECT_EQ(g.discrete.stability, analysis::Stability::kStable);
  ASSERT_TRUE(g.discrete.Ts_max.has_value());
  EXPECT_GT(*g.discrete.Ts_max, 0.01);
  EXPECT_EQ(pid.sampled.stability, analysis::Stability::kStable);
  EXPECT_EQ(pid.spec.thesis_verdict, "unstable");
  bool stated = false;
  for (const Finding& f : r.digital_findings) {
    const auto* t = f.get<finding::ThesisC2d>();
    stated =
        stated || (t != nullptr && f.where == "§3.2, eq. (3.7)" && !t->thesis_holds &&
                   t->thesis_verdict == "unstable" && t->sampled.stability == analysis::Stability::kStable);
  }
  EXPECT_TRUE(stated);
  // With another study Ts the verdict on the thesis's claim is still the one at 0.01 s.
  ReproduceOptions o;
  o.ts = 0.09;
  const Reproduction slow = run("thesis-printed", o);
  const ThesisC2dResult& pid_slow = *by_id(slow).at("pid.trial").digital->thesis_c2d;
  EXPECT_EQ(pid_slow.sampled.Ts, 0.01);
  EXPECT_EQ(pid_slow.sampled.stability, analysis::Stability::kStable);
}

// Redesigned placement puts the ZOH loop's poles exactly at z = e^{s Ts}; the redesigned loops'
// responses start where the continuous impulse puts the plant (x(0+) = B).
TEST(DigitalThesis, RedesignsHitTheMappedPolesAndStartAtB) {
  const Reproduction r = run("arduino-kit-rev2");
  const auto ids = by_id(r);
  for (const std::string id : {"place.case1", "place.case2", "place.case3", "place.case4", "place.case5"}) {
    const Entry& e = ids.at(id);
    ASSERT_TRUE(e.digital->redesign.has_value()) << id;
    CVector mapped(e.design->spec.get<PlaceSpec>().poles.size());
    for (Eigen::Index i = 0; i < mapped.size(); ++i)
      mapped(i) = std::exp(e.design->spec.get<PlaceSpec>().poles(i) * r.ts);
    EXPECT_LT(multiset_rel_diff(e.digital->redesign->discrete.poles, mapped), 1e-9) << id;
    const auto& resp = e.digital->redesign->discrete.responses;
    ASSERT_EQ(resp.size(), 3u) << id;
    const char* names[] = {"impulse.theta", "impulse.theta_dot", "impulse.omega"};
    for (Eigen::Index k = 0; k < 3; ++k) {
      EXPECT_EQ(resp[k].name, names[k]);
      EXPECT_EQ(resp[k].y(0), r.model.sys.B()(k, 0)) << id << " " << names[k];  // x(0+) = B
      EXPECT_NEAR(resp[k].t(1) - resp[k].t(0), r.ts, 1e-15);
    }
    ASSERT_NE(r.model.sys.B()(1, 0), 0.0);
  }
  // LQG, eq. (5.19) in discrete time: x(0) = x0 and e(0) = e0 (x̂(0) = x0 - e0).
  for (const std::string id : {"lqg.case1", "lqg.case2"}) {
    const Entry& e = ids.at(id);
    ASSERT_TRUE(e.digital->redesign.has_value()) << id << ": " << e.digital->redesign_note;
    const auto& resp = e.digital->redesign->discrete.responses;
    ASSERT_EQ(resp.size(), 6u);
    for (Eigen::Index k = 0; k < 3; ++k) {
      EXPECT_EQ(resp[k].y(0), e.design->spec.get<LqgSpec>().x0(k)) << id << " " << resp[k].name;
      EXPECT_NEAR(resp[3 + k].y(0), e.design->spec.get<LqgSpec>().e0(k), 1e-15)
          << id << " " << resp[3 + k].name;
    }
    // e = x - x̂ decays with the Kalman filter's poles: after the window it is far below e0.
    EXPECT_LT(std::abs(resp[3].y(resp[3].y.size() - 1)), 1e-3 * e.design->spec.get<LqgSpec>().e0(0)) << id;
  }
  // A continuous loop with poles beyond the Nyquist frequency is named with its numbers.
  bool named = false;
  for (const Finding& f : r.digital_findings) {
    const auto* b = f.get<finding::BeyondNyquist>();
    if (b == nullptr) continue;
    EXPECT_DOUBLE_EQ(b->nyquist, M_PI / r.ts);
    for (const auto& d : b->designs) {
      EXPECT_GT(d.fastest_pole, M_PI / r.ts) << d.id;
      named = named || d.id == "lqr.case1";
    }
  }
  EXPECT_TRUE(named);
}

// The sampling period is a parameter: --ts changes every loop; a bad value is refused.
TEST(DigitalThesis, SamplingPeriodIsAParameter) {
  ReproduceOptions o;
  o.ts = 0.002;
  const Reproduction fast = run("arduino-kit-rev2", o);
  EXPECT_EQ(fast.ts, 0.002);
  ASSERT_EQ(fast.digital.size(), fast.designs.size());
  for (const DigitalResult& g : fast.digital) {
    EXPECT_EQ(g.discrete.Ts, 0.002);
    EXPECT_EQ(g.discrete_delay1.Ts, 0.002);
  }
  // lqr.case1 (poles to -348 rad/s) fails at 100 Hz but works at 500 Hz (Ts_max = 5.5 ms).
  const auto ids = by_id(fast);
  EXPECT_EQ(ids.at("lqr.case1").digital->discrete.stability, analysis::Stability::kStable);
  EXPECT_EQ(by_id(run("arduino-kit-rev2")).at("lqr.case1").digital->discrete.stability,
            analysis::Stability::kUnstable);
  for (double bad : {0.0, -0.01, std::nan(""), 1e-300, 20.0}) {
    o.ts = bad;
    EXPECT_THROW(run("arduino-kit-rev2", o), InvalidArgument) << bad;
  }
  std::string text(builtin_thesis_study());
  const auto at = text.find("ts = 0.01");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "ts = 0.0");
  EXPECT_THROW(reproduce(plant::builtin_robot(), text, "s.toml"), ParseError);
  // A Ts above the default search range extends it: Ts_max is searched beyond the study's Ts.
  o.ts = 0.3;
  const Reproduction slow = run("arduino-kit-rev2", o);
  EXPECT_EQ(slow.ts_max_options.ts_hi, 0.6);
}

// At the bottom of the Ts range (1e-6 s) a 5 s window has 5e6 samples per signal: the responses
// are measured over all of them and kept as thin traces, and they follow the continuous loop
// (the ZOH at 1 us is the continuous feedback to O(|s| Ts)).
TEST(DigitalThesis, MicrosecondSamplingMeasuresEverySampleAndKeepsThinTraces) {
  const Reproduction r = run("arduino-kit-rev2");
  const auto ids = by_id(r);
  const Entry& e = ids.at("lqr.case3");
  const DigitalResult g = digital_implementation(*e.design, r.model, {}, 1e-6, r.ts_max_options);
  const Matrix& A = r.model.sys.A();
  const Matrix& B = r.model.sys.B();
  const lti::StateSpace cl(A - B * e.design->summary().K, B, Matrix::Identity(3, 3), Matrix::Zero(3, 1));
  const sim::Response fine = sim::impulse(cl, e.design->spec.window, 1e-4);
  for (const std::vector<ResponseResult>* responses :
       {&g.discrete.responses, &g.redesign->discrete.responses}) {
    ASSERT_EQ(responses->size(), 3u);
    for (Eigen::Index i = 0; i < 3; ++i) {
      const ResponseResult& x = (*responses)[static_cast<size_t>(i)];
      EXPECT_EQ(x.t.size(), 2001) << x.name;
      EXPECT_NEAR(x.t(x.t.size() - 1), 5.0, 1e-12) << x.name;
      // Every sample counts: the extremes bound the trace's.
      EXPECT_LE(x.metrics.min, x.y.minCoeff()) << x.name;
      EXPECT_GE(x.metrics.max, x.y.maxCoeff()) << x.name;
      const sim::ResponseMetrics c = sim::response_metrics(fine.t, fine.output(i));
      const double scale = std::max(std::abs(c.min), std::abs(c.max));
      EXPECT_NEAR(x.metrics.min, c.min, 1e-3 * scale) << x.name;
      EXPECT_NEAR(x.metrics.max, c.max, 1e-3 * scale) << x.name;
      EXPECT_NEAR(x.metrics.peak_time, c.peak_time, 2e-4) << x.name;
      ASSERT_TRUE(x.metrics.settling_time && c.settling_time) << x.name;
      EXPECT_NEAR(*x.metrics.settling_time, *c.settling_time, 1e-3) << x.name;
    }
  }
}

// The study's Ts_max (coarse points first) is the point-by-point scan's, for every design of
// every robot, with and without the delay.
TEST(DigitalThesis, TsMaxOfTheCoarseScanIsThePointByPointOne) {
  for (const std::string robot : {"arduino-kit-rev2", "thesis-printed", "appendix-geometry", "heavy-wheel"}) {
    const Reproduction r = run(robot);
    sim::TsMaxOptions each = r.ts_max_options;
    each.coarse_stride = 1;
    std::map<std::string, DigitalResult> done;
    for (size_t i = 0; i < r.designs.size(); ++i) {
      const DesignResult& d = r.designs[i];
      const DigitalResult slow = digital_implementation(d, r.model, done, r.ts, each);
      const DigitalResult& fast = r.digital[i];
      EXPECT_EQ(fast.discrete.Ts_max.value_or(-1), slow.discrete.Ts_max.value_or(-1))
          << robot << " " << d.spec.id;
      EXPECT_EQ(fast.discrete_delay1.Ts_max.value_or(-1), slow.discrete_delay1.Ts_max.value_or(-1))
          << robot << " " << d.spec.id;
      done.emplace(d.spec.id, slow);
    }
  }
}

// The Ts_max searches run on worker threads; their results do not depend on how many.
TEST(DigitalThesis, TsMaxDoesNotDependOnTheThreadCount) {
  ReproduceOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const Reproduction a = run("arduino-kit-rev2", one), b = run("arduino-kit-rev2", three);
  ASSERT_EQ(a.digital.size(), b.digital.size());
  int searched = 0;
  for (size_t i = 0; i < a.digital.size(); ++i) {
    for (const auto& [x, y] : {std::pair{&a.digital[i].discrete, &b.digital[i].discrete},
                               std::pair{&a.digital[i].discrete_delay1, &b.digital[i].discrete_delay1}}) {
      EXPECT_TRUE(x->Ts_max_searched && y->Ts_max_searched) << a.digital[i].id;
      EXPECT_EQ(x->Ts_max.value_or(-1), y->Ts_max.value_or(-1)) << a.digital[i].id;
      searched += x->Ts_max.has_value();
    }
  }
  EXPECT_GT(searched, 20);
}

// The cached ZOH models are sim::zoh_model's, to the bit, also when threads ask for the same
// periods at once; a loop built on them is the loop built on the continuous plant.
TEST(DigitalThesis, ZohModelsAreTheZohModelsOfThePlant) {
  const Reproduction r = run("arduino-kit-rev2");
  const ZohModels zoh(r.model.sys);
  const Vector periods = sim::log_grid(1e-5, 0.1, 40);
  std::vector<std::optional<lti::StateSpace>> got(2 * static_cast<size_t>(periods.size()));
  ParallelJobs jobs(got.size(), 4, [&](std::size_t k) {
    got[k] = zoh.at(periods(static_cast<Eigen::Index>(k) % periods.size()));
  });
  jobs.wait();
  for (size_t k = 0; k < got.size(); ++k) {
    const lti::StateSpace want =
        sim::zoh_model(r.model.sys, periods(static_cast<Eigen::Index>(k) % periods.size()));
    ASSERT_TRUE(got[k].has_value()) << k;
    EXPECT_EQ(got[k]->A(), want.A()) << k;
    EXPECT_EQ(got[k]->B(), want.B()) << k;
    EXPECT_EQ(got[k]->C(), want.C()) << k;
    EXPECT_EQ(got[k]->ts(), want.ts()) << k;
  }
  for (const DesignResult& d : r.designs) {
    const auto a = sampled_design_loop(d, r.model, 0.004, sim::ComputationDelay::kOneSample);
    const auto b = sampled_design_loop(d, r.model, 0.004, sim::ComputationDelay::kOneSample, &zoh);
    EXPECT_EQ(a.spectral_radius, b.spectral_radius) << d.spec.id;
  }
}

TEST(DigitalThesis, BadThesisC2dEntriesAreNamed) {
  const auto msg = [](const std::string& c2d) {
    try {
      parse_designs("[[design]]\nid = \"a\"\nkind = \"pid\"\nKp = -1\nthesis_c2d = " + c2d + "\n", "s.toml");
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string ok = "equation = \"(x)\", thesis_verdict = \"stable\", ";
  EXPECT_NE(msg("{ " + ok + "Ts = 0.01, num = [\"1\"], den = [\"1\"], tz = 1 }").find("tz"),
            std::string::npos);
  EXPECT_NE(msg("{ " + ok + "Ts = 0, num = [\"1\"], den = [\"1\"] }").find("Ts"), std::string::npos);
  EXPECT_NE(msg("{ " + ok + "Ts = 5, num = [\"1\"], den = [\"1\"] }").find("[1e-06, 1]"), std::string::npos);
  EXPECT_NE(msg("{ " + ok + "Ts = 0.01, den = [\"1\"] }").find("num"), std::string::npos);
  EXPECT_NE(msg("{ Ts = 0.01, num = [\"1\"], den = [\"1\"] }").find("equation"), std::string::npos);
  EXPECT_NE(msg("{ equation = \"(x)\", thesis_verdict = \"fine\", Ts = 0.01, num = [\"1\"], den = [\"1\"] }")
                .find("thesis_c2d.thesis_verdict is 'fine': it must be stable, marginal or unstable"),
            std::string::npos);
  for (const std::string verdict : {"marginal", "unstable"}) {  // every word of the contract is taken
    EXPECT_EQ(msg("{ equation = \"(x)\", thesis_verdict = \"" + verdict +
                  "\", Ts = 0.01, num = [\"1\"], den = [\"1\"] }"),
              "")
        << verdict;
  }
  EXPECT_NE(msg("3").find("thesis_c2d"), std::string::npos);
  EXPECT_EQ(msg("{ " + ok + "Ts = 0.01, num = [\"1\"], den = [\"1\", \"2\"] }"), "");
}

// Two controllers are the same when every number the simulator, the analysis and the exporter read
// is the same bit for bit.
void expect_same_controller(const design::DigitalController& a, const design::DigitalController& b,
                            const std::string& what) {
  EXPECT_EQ(a.form.index(), b.form.index()) << what;
  EXPECT_TRUE(a.form == b.form) << what;  // every number of the form's law (design::operator==)
  EXPECT_EQ(a.method, b.method) << what;
  EXPECT_EQ(a.delay, b.delay) << what;
  EXPECT_EQ(a.full_state(), b.full_state()) << what;
  EXPECT_EQ(a.Ts(), b.Ts()) << what;
  EXPECT_EQ(a.law.A(), b.law.A()) << what;
  EXPECT_EQ(a.law.B(), b.law.B()) << what;
  EXPECT_EQ(a.law.C(), b.law.C()) << what;
  EXPECT_EQ(a.law.D(), b.law.D()) << what;
}

// digital_controllers, from the design results alone, gives each design's controllers as the
// reproduction at that Ts does: both gains of every design (the compensators and LQG regulators
// take K from their controller design's redesign at the same Ts), at two periods.
TEST(DigitalControllers, AreTheReproductionsControllersAtEachPeriod) {
  const Reproduction base = run("arduino-kit-rev2");
  for (const double Ts : {0.005, 0.002}) {
    ReproduceOptions o;
    o.ts = Ts;
    const Reproduction r = run("arduino-kit-rev2", o);
    ASSERT_EQ(r.digital.size(), base.designs.size());
    int redesigns = 0;
    for (const DigitalResult& d : r.digital) {
      const std::string what = fmt::format("{} at Ts = {} s", d.id, Ts);
      const DigitalControllers c = digital_controllers(base.designs, base.model, d.id, Ts);
      EXPECT_EQ(c.id, d.id);
      EXPECT_EQ(c.Ts, Ts);
      ASSERT_EQ(c.continuous.has_value(), d.controller.has_value()) << what;
      if (d.controller) {
        expect_same_controller(*c.continuous, *d.controller, what + " (continuous)");
        EXPECT_EQ(c.get(Gains::kContinuous), &*c.continuous);
      }
      ASSERT_EQ(c.redesign.has_value(), d.redesign.has_value()) << what << ": " << c.redesign_note;
      EXPECT_EQ(c.redesign_note, d.redesign_note) << what;
      if (d.redesign) {
        ++redesigns;
        expect_same_controller(c.redesign->controller, d.redesign->controller, what + " (redesign)");
        EXPECT_EQ(c.get(Gains::kRedesign), &c.redesign->controller);
        EXPECT_EQ(c.redesign->discrete.spectral_radius, d.redesign->discrete.spectral_radius) << what;
      } else {
        EXPECT_EQ(c.get(Gains::kRedesign), nullptr) << what;
      }
    }
    // The kit's study has redesigns of every kind that has one (placement, LQR, compensators, LQG).
    EXPECT_GE(redesigns, 4) << Ts;
  }
  EXPECT_THROW(digital_controllers(base.designs, base.model, "no.such.design", 0.005), InvalidArgument);
  EXPECT_THROW(digital_controllers(base.designs, base.model, base.designs.front().spec.id, 2.0),
               InvalidArgument);
}

// The words of the gains choice are the contract's, both ways; any other word is refused by name.
TEST(DigitalControllers, GainsWordsAreTheContracts) {
  EXPECT_EQ(to_string(Gains::kContinuous), "continuous");
  EXPECT_EQ(to_string(Gains::kRedesign), "redesign");
  EXPECT_EQ(parse_gains("continuous"), Gains::kContinuous);
  EXPECT_EQ(parse_gains("redesign"), Gains::kRedesign);
  EXPECT_EQ(parse_gains("Redesign"), std::nullopt);
  EXPECT_EQ(parse_gains(""), std::nullopt);
  try {
    gains_option("discrete");
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "--gains is 'discrete': it must be continuous or redesign");
  }
}

// export --design's path (run_designs + design_digital) computes one design and its controller
// design only; its result is the reproduction's entry for that design, number for number.
TEST(DigitalControllers, DesignDigitalIsTheReproductionsEntry) {
  const plant::RobotSource robot =
      plant::load_robot_file(testing::kSourceDir + "/robots/arduino-kit-rev2.toml");
  ReproduceOptions o;
  o.ts = 0.004;
  const Reproduction r = reproduce(robot, builtin_thesis_study(), "built-in", o);
  const StudyDesigns s = run_designs(robot, builtin_thesis_study(), "built-in", o);
  ASSERT_EQ(s.designs.size(), r.designs.size());
  for (const DigitalResult& want : r.digital) {
    const DigitalResult got = design_digital(s, want.id);
    EXPECT_EQ(got.discrete.spectral_radius, want.discrete.spectral_radius) << want.id;
    EXPECT_EQ(got.discrete.Ts_max, want.discrete.Ts_max) << want.id;
    EXPECT_EQ(got.discrete_delay1.Ts_max, want.discrete_delay1.Ts_max) << want.id;
    ASSERT_EQ(got.redesign.has_value(), want.redesign.has_value()) << want.id;
    EXPECT_EQ(got.redesign_note, want.redesign_note) << want.id;
    if (want.redesign) {
      EXPECT_EQ(got.redesign->K, want.redesign->K) << want.id;
      EXPECT_EQ(got.redesign->L, want.redesign->L) << want.id;
    }
  }
  try {
    design_digital(s, "lqr.case9");
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_TRUE(
        std::string(e.what()).starts_with("--design: 'lqr.case9' is not a design of built-in (one of: "))
        << e.what();
  }
}

// The redesign of one design on its own: a PID says why it has none; a compensator whose
// controller's redesign is not given says which one it lacks; an LQR's is dlqr's.
TEST(DigitalControllers, RedesignAtNamesWhyThereIsNone) {
  const Reproduction r = run("arduino-kit-rev2");
  for (const DesignResult& d : r.designs) {
    const RedesignOutcome x = redesign_at(d, r.model, {}, 0.01);
    if (d.spec.is<PidSpec>()) {
      ASSERT_TRUE(std::holds_alternative<std::string>(x)) << d.spec.id;
      EXPECT_TRUE(std::get<std::string>(x).starts_with("a PID has no discrete redesign rule")) << d.spec.id;
    } else if (d.spec.is<CompensatorSpec>() || d.spec.is<LqgSpec>()) {
      ASSERT_TRUE(std::holds_alternative<std::string>(x)) << d.spec.id;
      EXPECT_EQ(std::get<std::string>(x),
                fmt::format("the controller {} has no digital result to take K from", d.spec.controller()));
    } else if (d.spec.is<LqrSpec>()) {
      ASSERT_TRUE(std::holds_alternative<RedesignResult>(x)) << d.spec.id;
      EXPECT_EQ(std::get<RedesignResult>(x).discrete.method, "dlqr");
    }
  }
}

}  // namespace
}  // namespace motobalance::study
