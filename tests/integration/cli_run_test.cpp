// run: one design on the simulated robot from a given lean. The outcome and the samples are those
// of the library's simulator called directly with the same controller, profile and state; bad
// options exit 2 and write no CSV.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/robot_controller.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/robot/robot_sim.hpp"
#include "motobalance/study/reproduction.hpp"
#include "motobalance/study/verdict.hpp"
#include "support/cli_runner.hpp"
#include "support/oracle.hpp"
#include "support/studies.hpp"

namespace {

namespace fs = std::filesystem;
using namespace motobalance;

constexpr double kDeg = 0.017453292519943295;

std::string read(const fs::path& p) { return motobalance::testing::read_text(p); }

std::vector<std::vector<double>> csv_rows(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// The same run without the command: the thesis study's continuous lqr.case2 gains at 0.01 s, the
// kit robot, the ideal profile, run by robot::simulate_robot from [theta0, 0, 0].
robot::RobotRun direct_run(double theta0, double horizon) {
  const plant::RobotSource robot = plant::builtin_robot();
  study::ReproduceOptions ro;
  ro.ts = 0.01;
  const study::Reproduction r =
      study::reproduce(robot, study::builtin_thesis_study(), "built-in thesis study", ro);
  const study::DigitalResult* d = nullptr;
  for (const auto& x : r.digital)
    if (x.id == "lqr.case2") d = &x;
  EXPECT_NE(d, nullptr);
  const robot::RobotProfile p = robot::ideal_profile(robot.robot->V_max, 0.01);
  robot::RobotController c(*d->controller, p.v_max);
  robot::RobotRunOptions o;
  o.record_trajectory = true;
  return robot::simulate_robot<float>(plant::Motorcycle(*robot.robot), p, c, Eigen::Vector3d(theta0, 0, 0),
                                      horizon, robot::RobotNoise::stream_key(1, 0), o);
}

TEST(CliRun, SmallLeanBalancesLargeLeanFallsAsTheSimulatorSays) {
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_cli_run", "outcome");
  for (const double lean_deg : {2.0, 11.0}) {
    const std::string csv = (d / fmt::format("run{}.csv", lean_deg)).string();
    const std::string args = fmt::format(
        "run --design lqr.case2 --gains continuous --theta-deg {} --horizon 5 --csv {}", lean_deg, csv);
    const auto text = motobalance::testing::run_cli(args);
    ASSERT_EQ(text.status, 0) << text.out;
    const auto js = motobalance::testing::run_cli(args + " --json", true);
    ASSERT_EQ(js.status, 0) << js.out;
    const nlohmann::json j = nlohmann::json::parse(js.out);
    EXPECT_EQ(j["schema"], "motobalance.run/1");

    // 5 s: the outcome is decided over the last 2 s, so the run from 2° must settle by t = 3 s.
    const robot::RobotRun want = direct_run(lean_deg * kDeg, 5.0);
    const std::string outcome = robot::to_string(want.summary.outcome);
    EXPECT_EQ(outcome, lean_deg < 5 ? "balanced" : "fell") << lean_deg;  // the two cases the test is for
    EXPECT_EQ(j["outcome"], outcome);
    EXPECT_NE(text.out.find("outcome: " + outcome), std::string::npos) << text.out;
    if (want.summary.fell_at) {
      EXPECT_EQ(j["summary"]["fell_at"].get<double>(), *want.summary.fell_at);
      EXPECT_NE(text.out.find(fmt::format("fell at t = {:.4g} s", *want.summary.fell_at)), std::string::npos);
    } else {
      EXPECT_TRUE(j["summary"]["fell_at"].is_null());
    }
    EXPECT_EQ(j["summary"]["peak_voltage"].get<double>(), want.summary.peak_voltage);

    std::string header;
    const auto rows = csv_rows(read(csv), &header);
    EXPECT_EQ(header, "t,theta,theta_dot,omega,u,measured_theta,measured_theta_dot,measured_omega");
    ASSERT_EQ(rows.size(), want.trajectory->t.size());
    // The first row is the initial state, as given on the command line.
    ASSERT_EQ(rows.front().size(), 8u);
    EXPECT_EQ(rows.front()[0], 0.0);
    EXPECT_NEAR(rows.front()[1], lean_deg * kDeg, 5e-10 * lean_deg * kDeg);  // 10 significant digits
    EXPECT_EQ(rows.front()[2], 0.0);
    EXPECT_EQ(rows.front()[3], 0.0);
    // The last sample and command are the direct run's (10 significant digits in the CSV).
    const size_t n = rows.size() - 1;
    EXPECT_NEAR(rows[n][1], want.trajectory->theta[n], 1e-9 * std::abs(want.trajectory->theta[n]) + 1e-15);
    EXPECT_NEAR(rows[n][4], want.trajectory->command[n],
                1e-9 * std::abs(want.trajectory->command[n]) + 1e-15);
  }
}

TEST(CliRun, InitialRateAndWheelSpeedAreTheFirstRow) {
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_cli_run", "state");
  const std::string csv = (d / "run.csv").string();
  const auto r = motobalance::testing::run_cli(
      "run --design lqr.case2 --theta-deg -1 --theta-dot 5 --omega 20 --horizon 0.5 --profile kit --seed 4 "
      "--csv " +
      csv);
  ASSERT_EQ(r.status, 0) << r.out;
  std::string header;
  const auto rows = csv_rows(read(csv), &header);
  ASSERT_FALSE(rows.empty());
  EXPECT_NEAR(rows.front()[1], -1.0 * kDeg, 1e-12);
  EXPECT_NEAR(rows.front()[2], 5.0 * kDeg, 1e-12);
  EXPECT_EQ(rows.front()[3], 20.0);
  EXPECT_EQ(rows.size(), 50u);  // 0.5 s at 0.01 s
  EXPECT_NE(r.out.find("kit profile"), std::string::npos) << r.out;
}

TEST(CliRun, FigureIsAPngOrAnSvg) {
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_cli_run", "figure");
  for (const std::string ext : {"png", "svg"}) {
    const fs::path fig = d / ("run." + ext);
    const auto r = motobalance::testing::run_cli(
        "run --design lqr.case2 --theta-deg 3 --horizon 1 --figure " + fig.string());
    ASSERT_EQ(r.status, 0) << r.out;
    const std::string bytes = read(fig);
    if (ext == "png") {
      EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    } else {
      EXPECT_NE(bytes.find("<svg"), std::string::npos);
    }
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 2);  // nothing else left
}

TEST(CliRun, BadOptionsExitTwoAndWriteNothing) {
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_cli_run", "bad");
  const std::string bad = (d / "bad.csv").string();
  const std::string src = motobalance::testing::kSourceDir;
  const std::string base = "run --csv " + bad + " ";
  for (const std::string& args :
       {base + "--theta-deg 2", base + "--design nope --theta-deg 2",
        base + "--design lqr.case2 --gains sideways --theta-deg 2", base + "--design lqr.case2",
        base + "--design lqr.case2 --theta-deg 12", base + "--design lqr.case2 --theta-deg -15",
        base + "--design lqr.case2 --theta-deg nan", base + "--design lqr.case2 --theta-deg 2 --profile moon",
        base + "--design lqr.case2 --theta-deg 2 --horizon 0",
        base + "--design lqr.case2 --theta-deg 2 --seed -1",
        base + "--design lqr.case2 --theta-deg 2 --ts 0.0001",
        base + "--design lqr.case2 --theta-deg 2 --profile kit --ts 0.001",
        base + "--design pid.zn --gains redesign --theta-deg 2",
        base + "--design lqr.case2 --theta-deg 2 --robot " + src + "/robots/thesis-printed.toml",
        base + "--design lqr.case2 --theta-deg 2 --figure " + (d / "run.pdf").string()}) {
    const auto r = motobalance::testing::run_cli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(bad)) << args;
    EXPECT_FALSE(fs::exists(d / "run.pdf")) << args;
  }
  // An output that is an input is refused, and left as it was.
  const fs::path robot = d / "robot.toml";
  fs::copy_file(fs::path(src) / "robots/arduino-kit-rev2.toml", robot);
  const std::string before = read(robot);
  const auto r = motobalance::testing::run_cli("run --design lqr.case2 --theta-deg 2 --robot " +
                                               robot.string() + " --csv " + robot.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(read(robot), before);
}

// The verdict's own run from 2° (its `from_2deg`), under the kit profile with its noise: run_variant
// with the same study, profile, period, horizon and seed gives the same run, variant by variant.
TEST(RunVariant, RepeatsTheVerdictsRunFromTwoDegrees) {
  const std::string study_text = motobalance::testing::lqr_case2_study("run test");
  const plant::RobotSource robot = plant::builtin_robot();
  study::VerdictOptions vo;
  vo.profile = "kit";
  vo.horizon = 3.0;
  vo.seed = 7;
  vo.seeds = 2;
  vo.roa.resolution = 0.5 * kDeg;
  const study::Verdict v = study::verdict(robot, study_text, "run test", vo);
  ASSERT_EQ(v.designs.size(), 2u);  // continuous and redesign
  for (const study::VerdictDesign& d : v.designs) {
    study::RunOptions ro;
    ro.design = d.id;
    ro.gains = d.gains;
    ro.profile = "kit";
    ro.horizon = 3.0;
    ro.seed = 7;
    ro.x0 = Eigen::Vector3d(2.0 * kDeg, 0, 0);
    const study::RunResult r = study::run_variant(robot, study_text, "run test", ro);
    const robot::RobotSummary& a = r.run.summary;
    const robot::RobotSummary& b = d.from_2deg;
    EXPECT_EQ(a.outcome, b.outcome) << study::to_string(d.gains);
    EXPECT_EQ(a.fell_at, b.fell_at) << study::to_string(d.gains);
    EXPECT_EQ(a.peak_voltage, b.peak_voltage) << study::to_string(d.gains);
    EXPECT_EQ(a.rms_voltage, b.rms_voltage) << study::to_string(d.gains);
    EXPECT_EQ(a.final_state.theta, b.final_state.theta) << study::to_string(d.gains);
    EXPECT_EQ(r.run.trajectory->measured_theta, d.trajectory_2deg.measured_theta)
        << study::to_string(d.gains);  // same noise
    // Another seed is another noise stream.
    ro.seed = 8;
    EXPECT_NE(study::run_variant(robot, study_text, "run test", ro).run.trajectory->measured_theta,
              d.trajectory_2deg.measured_theta)
        << study::to_string(d.gains);
  }
}

}  // namespace

// A failing band the earlier 0.1° scan stepped over (ideal profile, 100 Hz): the thesis study's lqr.case1
// redesign falls from 5.55° and 5.56° but recovers from 5.54° and again from 5.57° to 5.60°. The
// old scan every 0.1° tried 5.5° and 5.6°, both recover, and stepped over the band; the 0.01° grid
// of robot::region_of_attraction tries 5.55° (the verdict reports roa 5.54°, first failure 5.55°,
// an island [5.57°, 5.60°]).
TEST(RunVariant, TheThesisLqrCase1RedesignFallsInsideABandTheOldScanSteppedOver) {
  const plant::RobotSource robot = plant::builtin_robot();
  const auto outcome = [&](double lean_deg) {
    study::RunOptions ro;
    ro.design = "lqr.case1";
    ro.gains = study::Gains::kRedesign;
    ro.x0 = Eigen::Vector3d(lean_deg * kDeg, 0, 0);
    return study::run_variant(robot, study::builtin_thesis_study(), "thesis", ro).run.summary.outcome;
  };
  using robot::RobotOutcome;
  EXPECT_EQ(outcome(5.5), RobotOutcome::kBalanced);
  EXPECT_EQ(outcome(5.6), RobotOutcome::kBalanced);
  EXPECT_EQ(outcome(5.54), RobotOutcome::kBalanced);
  EXPECT_EQ(outcome(5.55), RobotOutcome::kFell);
  EXPECT_EQ(outcome(5.56), RobotOutcome::kFell);
  EXPECT_EQ(outcome(5.57), RobotOutcome::kBalanced);
}

// The search itself on that loop (robot::region_of_attraction with the verdict's run, scans
// stopped at 5.62° to keep the test short): it stops below the band and lists the island.
TEST(RunVariant, TheGridSearchFindsTheBandOfTheThesisLqrCase1Redesign) {
  const plant::RobotSource robot = plant::builtin_robot();
  study::ReproduceOptions o;
  o.ts = 0.01;
  const study::Reproduction r = study::reproduce(robot, study::builtin_thesis_study(), "thesis", o);
  const study::DigitalResult* d = nullptr;
  for (const auto& x : r.digital)
    if (x.id == "lqr.case1") d = &x;
  ASSERT_TRUE(d != nullptr && d->redesign.has_value());
  const plant::Motorcycle m(*robot.robot);
  const robot::RobotProfile p = robot::ideal_profile(robot.robot->V_max, 0.01);
  const auto recovers = [&](double theta0, std::uint64_t stream) {
    robot::RobotController c(d->redesign->controller, p.v_max);
    return robot::simulate_robot<float>(m, p, c, Eigen::Vector3d(theta0, 0, 0), 10.0,
                                        robot::RobotNoise::stream_key(1, stream))
               .summary.outcome == robot::RobotOutcome::kBalanced;
  };
  robot::RoaOptions ro;
  ro.upper_bound = 5.62 * kDeg;
  const robot::RegionOfAttraction a = robot::region_of_attraction(recovers, ro);
  EXPECT_NEAR(a.roa, 5.54 * kDeg, 1e-12);
  EXPECT_NEAR(a.first_failure, 5.55 * kDeg, 1e-12);
  ASSERT_EQ(a.islands.size(), 1u);
  EXPECT_NEAR(a.islands[0].first, 5.57 * kDeg, 1e-12);
  EXPECT_NEAR(a.islands[0].second, 5.60 * kDeg, 1e-12);
}
