// The verdict: the study function on a small study (repeatable, the same whatever the thread
// count, the contract's step condition) and the command's errors (exit 2, nothing written).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/monte_carlo_limits.hpp"
#include "motobalance/robot/robot_controller.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/study/verdict.hpp"
#include "support/cli_runner.hpp"
#include "support/oracle.hpp"
#include "support/studies.hpp"

namespace {

namespace fs = std::filesystem;
using namespace motobalance;
using motobalance::testing::CliRun;

constexpr double kDeg = 0.017453292519943295;

// Two designs of the thesis study: the LQR of §4.5 (printed weights) and a placement.
const std::string kStudy = motobalance::testing::lqr_case2_study("verdict test") + R"(
[[design]]
id = "place.case1"
kind = "place"
poles = [[-9.6, 0], [-15, 0], [-20, 0]]
)";

plant::RobotSource kit() {
  plant::RobotSource s;
  s.name = "kit";
  s.origin = "built-in";
  s.robot = plant::kit_rev2();
  return s;
}

// Runs of 5 s: the outcome is decided over the last 2 s, so a run from 2° has 3 s to settle.
study::VerdictOptions quick() {
  study::VerdictOptions o;
  o.horizon = 5.0;
  o.roa.resolution = 0.5 * kDeg;
  o.seeds = 20;
  return o;
}

// The limits are the runs' plant's: under the kit profile the power chain's 1 A current limit
// (static asin(K_t · 1 A / (g B_1)) = 3.939°) and, beside the from-rest limit, the one with the runs'
// dead start (0 V for the 2.4 ms computation delay); the ideal profile keeps the 12 V limits of
// docs/robot-simulation.md and has no dead start.
TEST(Verdict, LimitsAreThoseOfThePlantTheRunsUse) {
  study::VerdictOptions o = quick();
  o.profile = "kit";
  o.seeds = 1;
  o.roa.resolution = 1.0 * kDeg;
  plant::RobotSource r = kit();
  r.hardware.timing.computation_delay = 0.0024;  // the 100 kHz bus's delay, without jitter
  r.hardware.timing.computation_jitter = 0.0;
  r.scenarios.clear();
  const study::Verdict k = study::verdict(r, kStudy, "test", o);
  const plant::RobotParameters p = plant::kit_rev2();
  EXPECT_NEAR(k.limits.static_limit, std::asin(p.K_t * 1.0 / (p.g * (p.m_r * p.l_AB + p.m_w * p.l_AC))),
              1e-12);
  ASSERT_TRUE(k.limits.from_rest && k.limits.from_rest_dead_start);
  EXPECT_NEAR(*k.limits.from_rest / kDeg, 3.938, 0.002);
  EXPECT_NEAR(*k.limits.from_rest_dead_start / kDeg, 3.846, 0.002);
  EXPECT_LT(*k.limits.from_rest_dead_start, *k.limits.from_rest);
  for (const auto& d : k.designs) EXPECT_LE(d.roa.roa, *k.limits.from_rest_dead_start + 0.01 * kDeg) << d.id;

  EXPECT_FALSE(k.limits.from_rest_is_upper_bound);
  // A driver that shuts down at its limit: the limits are flagged as upper bounds.
  r.hardware.power.driver_overcurrent = plant::DriverOvercurrent::kShutdown;
  EXPECT_TRUE(study::verdict(r, kStudy, "test", o).limits.from_rest_is_upper_bound);

  const study::Verdict i = study::verdict(kit(), kStudy, "test", quick());
  EXPECT_NEAR(i.limits.static_limit / kDeg, 7.308, 0.001);
  ASSERT_TRUE(i.limits.from_rest.has_value());
  EXPECT_NEAR(*i.limits.from_rest / kDeg, 6.856, 0.001);
  EXPECT_FALSE(i.limits.from_rest_dead_start.has_value());
}

TEST(Verdict, RepeatableWhateverTheThreadsAndBelowTheStaticLimit) {
  study::VerdictOptions one = quick(), two = quick();
  one.threads = 1;
  two.threads = 2;
  const study::Verdict a = study::verdict(kit(), kStudy, "test", one);
  const study::Verdict b = study::verdict(kit(), kStudy, "test", two);
  ASSERT_EQ(a.designs.size(), 4u);  // each design: continuous gains and redesign
  for (size_t k = 0; k < a.designs.size(); ++k) {
    EXPECT_EQ(a.designs[k].id, b.designs[k].id);
    EXPECT_EQ(a.designs[k].roa.roa, b.designs[k].roa.roa);
    EXPECT_EQ(a.designs[k].from_2deg.rms_voltage, b.designs[k].from_2deg.rms_voltage);
    EXPECT_GT(a.designs[k].roa.roa, 2.0 * kDeg) << a.designs[k].id;
    EXPECT_LT(a.designs[k].roa.roa, a.limits.static_limit) << a.designs[k].id;
    EXPECT_EQ(a.designs[k].from_2deg.outcome, robot::RobotOutcome::kBalanced);
  }
  // The static limit, asin(K_t V_max / R_m / (g B_1)), from Table 2.1 by hand: 7.31°.
  const double B1 = 0.2948 * 0.065 + 0.0695 * 0.13;
  EXPECT_NEAR(a.limits.static_limit, std::asin(0.019 * 12.0 / 6.48 / (9.81 * B1)), 1e-12);
  ASSERT_TRUE(a.recommended.has_value());
  // The limits: no loop recovers from beyond the from-rest limit, which lies below the static one.
  ASSERT_TRUE(a.limits.from_rest.has_value());
  EXPECT_LT(*a.limits.from_rest, a.limits.static_limit);
  for (const auto& d : a.designs) EXPECT_LE(d.roa.roa, *a.limits.from_rest) << d.id;

  // Without the sensitivity table (what `motobalance export` runs): the same designs, ranking and
  // recommendation, and no table.
  study::VerdictOptions lean = quick();
  lean.sensitivity = false;
  const study::Verdict c = study::verdict(kit(), kStudy, "test", lean);
  EXPECT_FALSE(a.sensitivity.empty());
  EXPECT_TRUE(c.sensitivity.empty());
  EXPECT_EQ(c.recommended, a.recommended);
  ASSERT_EQ(c.designs.size(), a.designs.size());
  for (size_t k = 0; k < a.designs.size(); ++k) {
    EXPECT_EQ(c.designs[k].id, a.designs[k].id);
    EXPECT_EQ(c.designs[k].roa.roa, a.designs[k].roa.roa);
    EXPECT_EQ(c.designs[k].worst_roa, a.designs[k].worst_roa);
  }
  EXPECT_EQ(c.why, a.why);
}

// A Monte Carlo per variant: every robot counted, the interval around the fraction, the same
// numbers on one thread and on two.
TEST(Verdict, MonteCarloPerVariantIsRepeatable) {
  study::VerdictOptions one = quick(), two = quick();
  one.monte_carlo = two.monte_carlo = 8;
  one.threads = 1;
  two.threads = 2;
  const study::Verdict a = study::verdict(kit(), kStudy, "test", one);
  const study::Verdict b = study::verdict(kit(), kStudy, "test", two);
  for (size_t k = 0; k < a.designs.size(); ++k) {
    ASSERT_TRUE(a.designs[k].monte_carlo && b.designs[k].monte_carlo);
    const auto& m = *a.designs[k].monte_carlo;
    EXPECT_EQ(m.robots, 8);
    EXPECT_EQ(m.balanced + m.fell + m.drifting + m.limit_cycle, 8);
    EXPECT_LE(m.interval.low, m.balanced_fraction);
    EXPECT_GE(m.interval.high, m.balanced_fraction);
    EXPECT_EQ(m.balanced, b.designs[k].monte_carlo->balanced);
    // The robots start over the whole lean range the variant claims: ±max(2°, its ROA).
    const double lean = std::max(2.0 * kDeg, a.designs[k].roa.roa);
    EXPECT_DOUBLE_EQ(m.theta0_max, lean);
    double largest = 0.0;
    for (const robot::MonteCarloRun& run : m.runs) largest = std::max(largest, std::abs(run.theta0));
    EXPECT_LE(largest, lean);
    if (a.designs[k].roa.roa > 3.0 * kDeg) {
      EXPECT_GT(largest, 2.0 * kDeg) << a.designs[k].id;  // beyond the old ±2°
    }
    EXPECT_EQ(m.up, m.balanced + m.limit_cycle);
  }
}

// The Monte Carlo's physical bound on lqr.case2 at ±40 % under the kit profile: without spread a
// robot's own limit is the verdict's nominal limit with the runs' dead start (computed by the verdict
// from its own profile), and no robot counted beyond its own limit stays up under either variant,
// which no design could beat; the bound and the counts come from the runs.
TEST(Verdict, NoRobotBeyondItsOwnLimitStaysUpUnderLqrCase2) {
  study::VerdictOptions o = quick();
  o.profile = "kit";
  o.seeds = 1;
  o.roa.resolution = 0.25 * kDeg;
  o.monte_carlo = 48;
  o.spread = 0.4;
  o.sensitivity = false;
  plant::RobotSource r = kit();
  r.scenarios.clear();
  const study::Verdict v = study::verdict(r, motobalance::testing::lqr_case2_study("bound test"), "test", o);
  ASSERT_TRUE(v.limits.from_rest_dead_start.has_value());
  // Both searches bracket the same limit, 3.911° (the robot's capped at 3.93°, above it, the
  // verdict's below the static limit): their lower ends agree to the resolution.
  robot::MonteCarloOptions still;
  still.robots = 3;
  still.spread = 0.0;
  still.theta0_max = 3.93 * kDeg;
  const robot::RobotProfile kit_profile = robot::kit_profile(r.hardware, r.robot->V_max, o.ts, o.substeps);
  for (std::uint64_t i = 0; i < 3; ++i) {
    const robot::FromRestLimit l = robot::monte_carlo_limit(*r.robot, kit_profile, still, i);
    EXPECT_FALSE(l.capped);
    EXPECT_LE(std::abs(l.theta0 - *v.limits.from_rest_dead_start), robot::LimitOptions{}.resolution);
  }
  long beyond = 0;
  ASSERT_EQ(v.designs.size(), 2u);
  for (const study::VerdictDesign& d : v.designs) {
    ASSERT_TRUE(d.monte_carlo && d.monte_carlo->bound) << d.id;
    const robot::MonteCarloBound& b = *d.monte_carlo->bound;
    long counted = 0;
    for (const robot::MonteCarloRun& run : d.monte_carlo->runs) {
      if (!run.beyond_limit) continue;
      ++counted;
      EXPECT_FALSE(robot::stays_up(run.outcome))
          << d.id << " " << study::to_string(d.gains) << " from " << run.theta0 / kDeg << "°";
    }
    EXPECT_EQ(b.beyond_limit, counted);
    EXPECT_EQ(b.within_limit + b.beyond_limit, 48);
    EXPECT_LE(d.monte_carlo->up_fraction, b.fraction);
    beyond += counted;
  }
  EXPECT_GT(beyond, 0);  // leans up to the variant's ROA reach beyond the weaker robots' limits
}

// docs/contract.md, "Verdict": the integration step is fine enough when halving it moves the ROA by
// < 0.005°. The ROA lies on the search's grid, so the edge itself is bisected here to 1e-4°
// between the ROA and the first failure, under the verdict's step and under half of it.
TEST(Verdict, HalvingTheStepMovesTheRegionOfAttractionByLessThanTheContractAllows) {
  const study::VerdictOptions o = quick();
  const study::Verdict a = study::verdict(kit(), kStudy, "test", o);
  const plant::Motorcycle m(*kit().robot);
  for (const study::VerdictDesign& d : a.designs) {
    double edge[2];
    for (int half = 0; half < 2; ++half) {
      const robot::RobotProfile p = robot::ideal_profile(kit().robot->V_max, o.ts, o.substeps * (1 + half));
      const auto recovers = [&](double theta0) {
        robot::RobotController c(d.controller, p.v_max);
        return robot::stays_up(
            robot::simulate_robot<float>(m, p, c, Eigen::Vector3d(theta0, 0, 0), o.horizon, 1)
                .summary.outcome);
      };
      double good = d.roa.roa, bad = d.roa.first_failure;
      ASSERT_TRUE(recovers(good)) << d.id << " " << half;
      ASSERT_FALSE(recovers(bad)) << d.id << " " << half;
      while (bad - good > 1e-4 * kDeg) {
        const double mid = 0.5 * (good + bad);
        (recovers(mid) ? good : bad) = mid;
      }
      edge[half] = good;
    }
    EXPECT_LT(std::abs(edge[0] - edge[1]), 0.005 * kDeg) << d.id << " " << study::to_string(d.gains);
  }
}

TEST(Verdict, BadOptionsAndModelsAreRefused) {
  study::VerdictOptions o = quick();
  o.profile = "lab";
  EXPECT_THROW(study::verdict(kit(), kStudy, "test", o), InvalidArgument);
  o = quick();
  o.horizon = -1;
  EXPECT_THROW(study::verdict(kit(), kStudy, "test", o), InvalidArgument);
  o = quick();
  o.ts = 0;
  EXPECT_THROW(study::verdict(kit(), kStudy, "test", o), InvalidArgument);
  o = quick();
  o.spread = 1.0;
  EXPECT_THROW(study::verdict(kit(), kStudy, "test", o), InvalidArgument);
  o = quick();
  o.monte_carlo = -1;
  EXPECT_THROW(study::verdict(kit(), kStudy, "test", o), InvalidArgument);
  plant::RobotSource model = kit();
  model.matrices = plant::Motorcycle(*model.robot).linearize();
  model.robot.reset();
  EXPECT_THROW(study::verdict(model, kStudy, "test", quick()), InvalidArgument);
}

// With scenarios the recommendation is the variant of the widest worst case, and a variant is
// left out of the scenarios only when its nominal region of attraction (an upper bound of its worst
// case) is below the best worst case: running every one picks the same.
TEST(Verdict, ScenariosPickTheBestWorstCaseAndPruneOnlyWhatCannotWin) {
  plant::RobotSource r = kit();
  r.scenarios = {{"coulomb_friction", {0.003}}, {"computation_delay", {0.0038}}};
  study::VerdictOptions o = quick();
  o.profile = "kit";
  o.seeds = 2;
  o.horizon = 6.0;  // the kit's noisy loop needs a few seconds to settle from a large lean
  const study::Verdict v = study::verdict(r, kStudy, "test", o);
  ASSERT_EQ(v.scenarios.size(), 2u);
  EXPECT_EQ(v.scenarios[0].name, "coulomb_friction = 0.003");
  ASSERT_TRUE(v.recommended);
  double best = -1.0;
  for (const study::VerdictDesign& d : v.designs) {
    if (d.scenarios.empty()) continue;
    ASSERT_EQ(d.scenarios.size(), 2u);
    double worst = d.roa.roa;
    for (const study::ScenarioRun& s : d.scenarios)
      if (s.run) worst = std::min(worst, s.roa.roa);
    EXPECT_EQ(d.worst_roa, worst) << d.id;
    if (d.scenarios_complete) best = std::max(best, worst);
    if (!d.scenarios_complete) {
      EXPECT_LT(d.worst_roa, v.designs[*v.recommended].worst_roa) << d.id;  // stopped: it could not win
    }
  }
  EXPECT_EQ(v.designs[*v.recommended].worst_roa, best);
  for (const study::VerdictDesign& d : v.designs) {
    if (d.scenarios.empty() && d.scenarios_note.find("below the best") != std::string::npos) {
      EXPECT_LT(d.roa.roa, best) << d.id;
    }
  }
  // Friction costs region of attraction (it brakes the wheel that rights the robot).
  const study::VerdictDesign& b = v.designs[*v.recommended];
  ASSERT_TRUE(b.scenarios_complete && b.scenarios[0].run);
  EXPECT_LT(b.scenarios[0].roa.roa, b.roa.roa);
  o.all_scenarios = true;
  const study::Verdict all = study::verdict(r, kStudy, "test", o);
  ASSERT_TRUE(all.recommended);
  EXPECT_EQ(all.designs[*all.recommended].id, b.id);
  EXPECT_EQ(all.designs[*all.recommended].gains, b.gains);
  // Every hardware number is listed with its source, the scenario values beside it.
  ASSERT_FALSE(v.hardware.empty());
  for (const study::HardwareNumber& h : v.hardware) {
    EXPECT_FALSE(h.source.kind.empty()) << h.key;
    if (h.key == "coulomb_friction") {
      EXPECT_EQ(h.scenario_values, std::vector<double>{0.003});
    }
  }
}

// A push on the running loop: a larger delay tolerates a smaller push (the kit profile's numbers
// of the best variant).
TEST(Verdict, RunningLoopPushToleranceFallsWithTheDelay) {
  plant::RobotSource r = kit();
  r.scenarios.clear();
  study::VerdictOptions o = quick();
  o.profile = "kit";
  o.seeds = 2;
  o.horizon = 7.0;
  const study::Verdict v = study::verdict(r, kStudy, "test", o);
  ASSERT_FALSE(v.sensitivity.empty());
  const study::Sensitivity& s = v.sensitivity.front();
  ASSERT_EQ(s.push_by_delay.size(), s.delays.size());
  ASSERT_TRUE(s.push_by_delay.front() && s.push_by_delay.back());
  EXPECT_EQ(s.delays.front(), 0.0);
  EXPECT_EQ(s.delays.back(), o.ts);
  EXPECT_GT(*s.push_by_delay.front(), *s.push_by_delay.back() + 2 * study::kPushResolution);
  EXPECT_GT(*s.push_by_delay.back(), 0.0);
}

// A coarse encoder makes the kit's loop chatter near upright (the measured wheel speed jumps by
// 2π / (12 Ts) = 52 rad/s): the robot stays up, so the region of attraction stays near the nominal
// one. Counting only settled runs gave about 0.1° here, from rate jitter near the 1°/s threshold.
TEST(Verdict, ALimitCycleNearUprightCountsAsStayingUp) {
  plant::RobotSource r = kit();
  r.scenarios = {{"encoder_cpr", {12}}};
  study::VerdictOptions o = quick();
  o.profile = "kit";
  o.seeds = 5;
  o.horizon = 6.0;
  const study::Verdict v = study::verdict(r, kStudy, "test", o);
  ASSERT_TRUE(v.recommended);
  const study::VerdictDesign& b = v.designs[*v.recommended];
  ASSERT_TRUE(b.scenarios_complete && b.scenarios.size() == 1 && b.scenarios[0].run);
  EXPECT_GT(b.roa.roa, 3.0 * kDeg);
  EXPECT_GT(b.scenarios[0].roa.roa, 0.75 * b.roa.roa);
  EXPECT_TRUE(robot::stays_up(robot::RobotOutcome::kLimitCycle));
  EXPECT_FALSE(robot::stays_up(robot::RobotOutcome::kDrifting));
}

TEST(CliVerdict, ErrorsExitTwoAndWriteNothing) {
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_cli_verdict", "errors");
  const std::string json = (d / "v.json").string();
  for (const std::string& args : {"verdict --profile lab --json " + json,
                                  "verdict --horizon 0 --json " + json, "verdict --ts -1 --json " + json,
                                  "verdict --robot " + std::string(motobalance::testing::kSourceDir) +
                                      "/robots/thesis-printed.toml --json " + json}) {
    const CliRun r = motobalance::testing::run_cli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("motobalance: error: ", 0), 0u) << r.out;
    EXPECT_FALSE(fs::exists(json)) << args;
  }
}

// The chapter and the JSON of a small study, written together; the JSON has the contract's keys.
TEST(CliVerdict, WritesTheChapterAndTheContractJson) {
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_cli_verdict", "chapter");
  const fs::path study = d / "study.toml";
  std::ofstream(study) << kStudy;
  const std::string args = "verdict --study " + study.string() + " --horizon 2 --no-figures --out " +
                           (d / "rep").string() + " --json " + (d / "v.json").string();
  const CliRun r = motobalance::testing::run_cli(args);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(d / "rep" / "verdict.md"));
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(d / "v.json"));
  EXPECT_EQ(j["schema"], "motobalance.verdict/1");
  for (const char* key : {"robot", "ts", "profile", "horizon", "limits", "designs", "recommended"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["designs"].size(), 4u);
  for (const char* key : {"id", "gains", "K", "spectral_radius", "roa_deg", "from_2deg", "margins"})
    EXPECT_TRUE(j["designs"][0].contains(key)) << key;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(d / "rep" / "verdict.json")), j);
}

// With a Monte Carlo the chapter has the physical bound's table, one row per variant, and the JSON
// its `bound`, whose count of robots beyond their limit is that of the lean bins.
TEST(CliVerdict, TheChapterShowsTheMonteCarlosBound) {
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_cli_verdict", "bound");
  const fs::path study = d / "study.toml";
  std::ofstream(study) << motobalance::testing::lqr_case2_study("bound");
  const std::string args = "verdict --study " + study.string() +
                           " --horizon 2 --monte-carlo 24 --spread 0.4 --no-figures --out " +
                           (d / "rep").string() + " --json " + (d / "v.json").string();
  const CliRun r = motobalance::testing::run_cli(args);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(d / "v.json"));
  std::ifstream in(d / "rep" / "verdict.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("The Monte Carlo's physical bound"), std::string::npos);
  ASSERT_EQ(j["designs"].size(), 2u);
  for (const nlohmann::json& v : j["designs"]) {
    const nlohmann::json& mc = v["monte_carlo"];
    long in_bins = 0;
    for (const nlohmann::json& bin : mc["by_initial_lean"]) in_bins += bin["beyond_limit"].get<long>();
    EXPECT_EQ(mc["bound"]["beyond_limit"].get<long>(), in_bins);
    EXPECT_NE(
        md.find(fmt::format("| {} | {} | {:.2f} | {} of 24 |", v["id"].get<std::string>(),
                            v["gains"].get<std::string>(), mc["theta0_max_deg"].get<double>(), in_bins)),
        std::string::npos)
        << md;
  }
}

// scripts/reproduce.sh's sequence, twice: the chapter inside the report does not stop the next
// reproduction from replacing the report.
TEST(CliVerdict, TheChapterInsideTheReportIsReplacedWithIt) {
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_cli_verdict", "twice");
  const fs::path study = d / "study.toml";
  std::ofstream(study) << kStudy;
  const std::string rep = (d / "report").string();
  for (int run = 0; run < 2; ++run) {
    const CliRun a =
        motobalance::testing::run_cli("reproduce --no-figures --study " + study.string() + " --out " + rep);
    ASSERT_EQ(a.status, 0) << a.out;
    const CliRun b = motobalance::testing::run_cli("verdict --study " + study.string() +
                                                   " --horizon 1 --no-figures --out " + rep + "/real-robot");
    ASSERT_EQ(b.status, 0) << b.out;
  }
  EXPECT_TRUE(fs::exists(d / "report" / "real-robot" / "verdict.md"));
}

}  // namespace
