// `motobalance design` and `motobalance simulate` as a user runs them, on the thesis's rounded
// matrices (robots/thesis-printed.toml), checked against the thesis's printed values, the GNU
// Octave reference data (tests/oracle/data/*_thesis-printed.json) and analytic properties.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/oracle.hpp"

namespace {

namespace fs = std::filesystem;
using motobalance::CVector;
using motobalance::Matrix;
using motobalance::Vector;
using motobalance::testing::complex_of;
using motobalance::testing::kSourceDir;
using motobalance::testing::load_oracle;
using motobalance::testing::matrix_of;
using motobalance::testing::multiset_rel_diff;
using motobalance::testing::rel_diff;
using nlohmann::json;

const std::string kRobot = " --robot " + kSourceDir + "/robots/thesis-printed.toml";

using motobalance::testing::CliRun;

// Runs the CLI; stderr joins stdout unless `stdout_only` (for output that must parse as JSON).
CliRun run(const std::string& args, bool stdout_only = false) {
  return motobalance::testing::run_cli(args, stdout_only);
}

json run_json(const std::string& args) {
  const CliRun r = run(args + " --json", true);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.out;
  return json::parse(r.out);
}

fs::path temp_dir(const std::string& name) {
  return motobalance::testing::fresh_temp_dir("motobalance_cli_design", name);
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<double> csv_row(const std::string& line) {
  std::vector<double> v;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
  return v;
}

// A number printed by the thesis, within one unit of its last printed digit (the thesis both
// rounds and truncates).
void expect_printed(double value, const std::string& printed, const std::string& what) {
  const auto dot = printed.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  EXPECT_NEAR(value, std::stod(printed), std::pow(10.0, -decimals)) << what << " printed " << printed;
}

// Metrics of a response against the Octave reference (docs/contract.md, "Response names and metrics").
void expect_metrics(const json& got, const json& ref, const std::string& what) {
  for (const char* key : {"min", "max", "peak_time"}) {
    EXPECT_NEAR(got[key].get<double>(), ref[key].get<double>(),
                1e-7 * std::max(1e-12, std::abs(ref[key].get<double>())) + 1e-15)
        << what << " " << key;
  }
  if (ref["settling_time"].is_null()) {
    EXPECT_TRUE(got["settling_time"].is_null()) << what;
  } else {
    EXPECT_NEAR(got["settling_time"].get<double>(), ref["settling_time"].get<double>(), 1e-6) << what;
  }
}

std::string full(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// "k1,k2,k3" of a 1 x n gain with every digit.
std::string gain_list(const Matrix& K) {
  std::string s;
  for (Eigen::Index i = 0; i < K.cols(); ++i) {
    if (i > 0) s += ',';
    s += full(K(0, i));
  }
  return s;
}

const json& design_oracle() {
  static const json j = load_oracle("design_thesis-printed.json");
  return j;
}
const json& response_oracle() {
  static const json j = load_oracle("response_thesis-printed.json");
  return j;
}
Matrix plant(const char* key) { return matrix_of(design_oracle()["plant"][key]); }

TEST(CliDesign, LqrQIdentityGivesTheThesisGainOfEq423) {
  const json j = run_json("design lqr --Q 1,1,1 --R 0.01" + kRobot);
  EXPECT_EQ(j["schema"], "motobalance.design/1");
  EXPECT_EQ(j["kind"], "lqr");
  const Matrix K = matrix_of(j["K"]);
  ASSERT_EQ(K.cols(), 3);
  // Thesis eq. (4.23): K = [-6758.2, -698, -10].
  expect_printed(K(0, 0), "-6758.2", "K1");
  expect_printed(K(0, 1), "-698", "K2");
  expect_printed(K(0, 2), "-10", "K3");
  const json& ref = design_oracle()["lqr"]["case1"];
  EXPECT_LT(rel_diff(K, matrix_of(ref["K"])), 1e-9);
  EXPECT_LT(multiset_rel_diff(complex_of(j["closed_loop_poles"]), complex_of(ref["closed_loop_poles"])),
            1e-9);
  EXPECT_EQ(matrix_of(j["Q"]), Matrix::Identity(3, 3));
  EXPECT_EQ(j["R"][0][0].get<double>(), 0.01);
  EXPECT_EQ(j["stability"], "stable");
  const json& metrics = response_oracle()["metrics"]["lqr.case1"];
  for (const char* r : {"impulse.theta", "impulse.theta_dot"})
    expect_metrics(j["responses"][r], metrics[r], r);
  EXPECT_TRUE(j["responses"].contains("impulse.omega"));
}

TEST(CliDesign, LqrBrysonRuleWeightsAreTheInverseSquares) {
  // Bryson (eqs. (4.24)-(4.27)): Q = diag(1/0.1^2, 1/2^2, 1/300^2), R = 1/12^2.
  const json j = run_json("design lqr --bryson-x-max 0.1,2,300 --bryson-u-max 12" + kRobot);
  const Matrix Q = matrix_of(j["Q"]);
  EXPECT_NEAR(Q(0, 0), 100.0, 1e-12);
  EXPECT_NEAR(Q(1, 1), 0.25, 1e-15);
  EXPECT_NEAR(Q(2, 2), 1.0 / 90000.0, 1e-18);
  EXPECT_EQ(Q(0, 1), 0.0);
  EXPECT_NEAR(j["R"][0][0].get<double>(), 1.0 / 144.0, 1e-17);
  // An explicit --R overrides Bryson's; with the thesis's rounded Q this is lqr.case3 (eq. (4.30)).
  const json c3 = run_json("design lqr --Q 100,0.25,1e-5 --R 0.000069" + kRobot);
  const Matrix K3 = matrix_of(c3["K"]);
  EXPECT_LT(rel_diff(K3, matrix_of(design_oracle()["lqr"]["case3"]["K"])), 1e-9);
  expect_printed(K3(0, 0), "-1391.8", "K1");
  expect_printed(K3(0, 1), "-93.5", "K2");
  expect_printed(K3(0, 2), "-0.4", "K3");
  const json b = run_json("design lqr --bryson-x-max 0.1,2,300 --R 0.000069" + kRobot);
  EXPECT_NEAR(b["R"][0][0].get<double>(), 0.000069, 1e-19);
  EXPECT_NEAR(b["Q"][2][2].get<double>(), 1.0 / 90000.0, 1e-18);
}

TEST(CliDesign, PlaceGivesTheThesisGainAndThePolesAsked) {
  const json j = run_json("design place --poles -9.835,-9.816,-0.6475" + kRobot);
  const Matrix K = matrix_of(j["K"]);
  // Table 4.1 case 1 (the thesis prints [-200.9, -20.46, -0.037]; Octave's place gives -20.4677).
  EXPECT_NEAR(K(0, 0), -200.9, 0.05);
  EXPECT_NEAR(K(0, 1), -20.47, 0.005);
  EXPECT_NEAR(K(0, 2), -0.0379, 0.00005);
  EXPECT_LT(rel_diff(K, matrix_of(design_oracle()["place"]["case1"]["K"])), 1e-9);
  expect_metrics(j["responses"]["impulse.theta"],
                 response_oracle()["metrics"]["place.case1"]["impulse.theta"], "impulse.theta");
  EXPECT_EQ(j["stability"], "stable");
}

TEST(CliDesign, PlaceTakesComplexPolesAndMatchesAckermann) {
  const json j = run_json("design place --poles=-9.67+0.14i,-9.67-0.14i,-350" + kRobot);
  const Matrix K = matrix_of(j["K"]);
  // Ackermann: K = [0 0 1] ctrb^{-1} phi(A), phi(s) = (s + 350)((s + 9.67)^2 + 0.14^2).
  const Matrix A = plant("A"), B = plant("B");
  Matrix ctrb(3, 3);
  ctrb << B, A * B, A * A * B;
  const double a2 = 350 + 2 * 9.67, a1 = 2 * 9.67 * 350 + 9.67 * 9.67 + 0.14 * 0.14,
               a0 = 350 * (9.67 * 9.67 + 0.14 * 0.14);
  const Matrix I = Matrix::Identity(3, 3);
  const Matrix phi = A * A * A + a2 * A * A + a1 * A + a0 * I;
  const Matrix K_ack = Eigen::RowVector3d(0, 0, 1) * ctrb.inverse() * phi;
  EXPECT_LT(rel_diff(K, K_ack), 1e-8);
  CVector asked(3);
  asked << motobalance::Complex(-350, 0), motobalance::Complex(-9.67, 0.14),
      motobalance::Complex(-9.67, -0.14);
  EXPECT_LT(multiset_rel_diff(complex_of(j["closed_loop_poles"]), asked), 1e-9);
  EXPECT_EQ(j["poles"].size(), 3u);
}

TEST(CliDesign, ObserverFromEachKindOfController) {
  // Luenberger observer 5 times faster than placement case 1 (Tables 4.10-4.11).
  const json& ref = design_oracle()["observers"]["place.case1.x5"];
  const json j = run_json("design observer --controller-poles -9.835,-9.816,-0.6475 --factor 5" + kRobot);
  EXPECT_EQ(j["kind"], "compensator");
  EXPECT_LT(rel_diff(matrix_of(j["L"]), matrix_of(ref["L"])), 1e-8);
  EXPECT_LT(multiset_rel_diff(complex_of(j["observer_poles"]), complex_of(ref["observer_poles"])), 1e-10);
  EXPECT_EQ(j["closed_loop_poles"].size(), 6u);
  EXPECT_EQ(j["controller_design"]["kind"], "place");
  const json& metrics = response_oracle()["metrics"]["compensator.place.case1.x5"];
  expect_metrics(j["responses"]["impulse.theta"], metrics["impulse.theta"], "impulse.theta");
  // The same controller given as an LQR, or as K directly: the observer of lqr.case1 x 8.
  const json& ref_lqr = design_oracle()["observers"]["lqr.case1.x8"];
  const json a = run_json("design observer --Q 1,1,1 --R 0.01 --factor 8" + kRobot);
  const json b =
      run_json("design observer --K " + gain_list(matrix_of(ref_lqr["K"])) + " --factor 8" + kRobot);
  for (const json* d : {&a, &b}) {
    EXPECT_LT(rel_diff(matrix_of((*d)["L"]), matrix_of(ref_lqr["L"])), 1e-7);
    // eig(A - LC) are the asked observer poles (property of the gain printed).
    const Matrix A = plant("A"), C = plant("C");
    const CVector achieved = (A - matrix_of((*d)["L"]) * C).eigenvalues();
    EXPECT_LT(multiset_rel_diff(achieved, complex_of(ref_lqr["observer_poles"])), 1e-6);
  }
  EXPECT_EQ(b["controller_design"]["id"], "given");
}

TEST(CliDesign, KalmanGivesTheFilterOfEq517) {
  const json j = run_json("design kalman --Qn 1e-5,1e-4,1e-4 --Rn 1e-7" + kRobot);
  const json& ref = design_oracle()["kalman"]["lqg.case1"];
  const Matrix L = matrix_of(j["L"]);
  EXPECT_LT(rel_diff(L, matrix_of(ref["L"])), 1e-9);
  EXPECT_LT(rel_diff(matrix_of(j["P"]), matrix_of(ref["P"])), 1e-9);
  EXPECT_LT(multiset_rel_diff(complex_of(j["estimator_poles"]), complex_of(ref["estimator_poles"])), 1e-9);
  // Thesis Table 5.2: L = [22.25, 197.73, -175.61].
  expect_printed(L(0, 0), "22.25", "L1");
  expect_printed(L(1, 0), "197.73", "L2");
  expect_printed(L(2, 0), "-175.61", "L3");
  EXPECT_EQ(j["stability"], "stable");
  const CliRun text = run("design kalman --Qn 1e-5,1e-4,1e-4 --Rn 1e-7" + kRobot);
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("estimator poles"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("P "), std::string::npos) << text.out;
}

TEST(CliDesign, LqgInitialResponseMatchesOctave) {
  const json j = run_json(
      "design lqg --Q 100,0.25,1e-5 --R 0.000069 --Qn 1e-5,1e-4,1e-4 --Rn 1e-7 --x0 0.05,0.1,0 "
      "--e0 0.1,0.1,0.1 --window 4" +
      kRobot);
  const json& ref = response_oracle()["lqg"]["lqg.case1"];
  EXPECT_LT(rel_diff(matrix_of(j["K"]), matrix_of(ref["K"])), 1e-9);
  EXPECT_LT(rel_diff(matrix_of(j["L"]), matrix_of(ref["L"])), 1e-9);
  EXPECT_EQ(j["closed_loop_poles"].size(), 6u);
  ASSERT_EQ(j["responses"].size(), 6u);
  for (const auto& [name, metrics] : ref["metrics"].items())
    expect_metrics(j["responses"][name], metrics, name);
  // Table 5.2 prints theta's peak time 0.03 s (its extremes, 3.38 and -1.48 deg, are not what
  // Octave computes either: 3.42 and -1.53 deg).
  EXPECT_NEAR(j["responses"]["initial.theta"]["peak_time"].get<double>(), 0.03, 1e-12);
}

TEST(CliDesign, PidClosedLoopPolesAreTheRootsOfTheCharacteristicPolynomial) {
  const json j = run_json("design pid --Kp -280 --Ki -60 --Kd -23" + kRobot);
  const CVector poles = complex_of(j["closed_loop_poles"]);
  ASSERT_EQ(poles.size(), 4);
  // 1 + G C = 0 with G = n/d, C = (Kd s^2 + Kp s + Ki)/s: s d(s) + n(s)(Kd s^2 + Kp s + Ki) = 0.
  const json model = load_oracle("model_thesis-printed.json");
  const json& tf = model["tf"];
  const auto polyval = [](const json& c, motobalance::Complex s) {
    motobalance::Complex v = 0;
    for (const auto& x : c) v = v * s + x.get<double>();
    return v;
  };
  const json C = json::array({-23.0, -280.0, -60.0});
  for (auto p : poles) {
    const motobalance::Complex r = p * polyval(tf["den"], p) + polyval(tf["num"], p) * polyval(C, p);
    EXPECT_LT(std::abs(r), 1e-9 * std::max(1.0, std::pow(std::abs(p), 4))) << p;
  }
  // The thesis's Figure 3.6 poles, each within one unit of its last printed digit.
  const std::vector<std::pair<std::string, std::string>> printed{
      {"-12", "6.6"}, {"-12", "-6.6"}, {"-0.0029", "0.05"}, {"-0.0029", "-0.05"}};
  for (const auto& [re, im] : printed) {
    const motobalance::Complex q(std::stod(re), std::stod(im));
    Eigen::Index k = 0;
    (poles.array() - q).abs().minCoeff(&k);
    expect_printed(poles(k).real(), re, "pole " + re + " " + im);
    expect_printed(poles(k).imag(), im, "pole " + re + " " + im);
  }
  EXPECT_EQ(j["Kp"].get<double>(), -280.0);
  EXPECT_EQ(j["responses"].size(), 1u);
}

TEST(CliDesign, CsvHasTheGridAndTheOctaveSamples) {
  const fs::path d = temp_dir("csv");
  const fs::path csv = d / "lqr.csv";
  const CliRun r = run("design lqr --Q 1,1,1 --R 0.01 --csv " + csv.string() + kRobot);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto lines = lines_of(csv);
  ASSERT_EQ(lines.size(), 502u);  // header + 0:0.01:5
  EXPECT_EQ(lines[0], "t,impulse.theta,impulse.theta_dot,impulse.omega");
  const json& samples = response_oracle()["impulse"]["lqr.case1"]["samples"]["impulse.theta"];
  ASSERT_EQ(samples.size(), 501u);
  double worst = 0, scale = 0;
  for (size_t k = 0; k < 501; ++k) {
    const auto row = csv_row(lines[k + 1]);
    ASSERT_EQ(row.size(), 4u);
    EXPECT_NEAR(row[0], 0.01 * static_cast<double>(k), 1e-12);
    worst = std::max(worst, std::abs(row[1] - samples[k].get<double>()));
    scale = std::max(scale, std::abs(samples[k].get<double>()));
  }
  EXPECT_LT(worst, 1e-8 * scale);
  // A window of 2 s at 0.005 s: 401 samples.
  const CliRun r2 = run("simulate --K -6758.2,-698,-10 --window 2 --dt 0.005 --csv " + csv.string() + kRobot);
  ASSERT_EQ(r2.status, 0) << r2.out;
  EXPECT_EQ(lines_of(csv).size(), 402u);
}

TEST(CliDesign, SimulateAGainReproducesTheDesignAndTheMatrixExponential) {
  const json& ref = design_oracle()["lqr"]["case1"];
  const Matrix K = matrix_of(ref["K"]);
  const json j = run_json("simulate --K " + gain_list(K) + kRobot);
  EXPECT_EQ(j["schema"], "motobalance.simulation/1");
  EXPECT_EQ(j["kind"], "state_feedback");
  EXPECT_EQ(j["excitation"], "impulse");
  const json& metrics = response_oracle()["metrics"]["lqr.case1"];
  for (const char* r : {"impulse.theta", "impulse.theta_dot"})
    expect_metrics(j["responses"][r], metrics[r], r);
  // Free response from x0: the row at t = 1 s is e^{(A - BK) 1} x0.
  const fs::path d = temp_dir("sim");
  const CliRun r = run("simulate --K " + gain_list(K) + " --initial --x0 0.05,0.1,0 --csv " +
                       (d / "x.csv").string() + kRobot);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto lines = lines_of(d / "x.csv");
  ASSERT_EQ(lines.size(), 502u);
  EXPECT_EQ(lines[0], "t,initial.theta,initial.theta_dot,initial.omega");
  const Matrix A = plant("A"), B = plant("B");
  const Vector x0 = Eigen::Vector3d(0.05, 0.1, 0);
  EXPECT_EQ(csv_row(lines[1]), (std::vector<double>{0, 0.05, 0.1, 0}));
  for (int k : {10, 100}) {
    const Vector x = Matrix((A - B * K) * (0.01 * k)).exp() * x0;
    const auto row = csv_row(lines[static_cast<size_t>(k) + 1]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(row[static_cast<size_t>(i) + 1], x(i), 1e-7 * x.norm());
  }
  // PID gains: the same loop as design pid.
  const json p = run_json("simulate --Kp -280 --Ki -60 --Kd -23" + kRobot);
  const json q = run_json("design pid --Kp -280 --Ki -60 --Kd -23" + kRobot);
  EXPECT_EQ(p["closed_loop_poles"], q["closed_loop_poles"]);
  EXPECT_EQ(p["responses"], q["responses"]);
}

TEST(CliDesign, TextShowsGainsPolesAndWhetherResponsesSettle) {
  const CliRun r = run("design lqr --Q 1,1,1 --R 0.01" + kRobot);
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* s : {"Q", "diag(1, 1, 1)", "K", "-6758.2", "closed-loop poles", "stability", "stable",
                        "impulse.theta", "settling time", "peak time"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  }
  // No feedback: the open loop diverges (pole at +9.8), still outside the band at the end.
  const CliRun u = run("simulate --K 0,0,0 --window 1" + kRobot);
  ASSERT_EQ(u.status, 0) << u.out;
  EXPECT_NE(u.out.find("unstable"), std::string::npos) << u.out;
  EXPECT_NE(u.out.find("does not settle in the window"), std::string::npos) << u.out;
}

TEST(CliDesignErrors, BadInputsExitTwoNamingTheOptionAndWriteNothing) {
  const fs::path d = temp_dir("errors");
  const fs::path csv = d / "out.csv";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"design place --poles -9.835,-9.816", "--poles"},                 // n = 3 poles
      {"design place --poles -9.835,-9.816,abc", "--poles"},             // not a number
      {"design place --poles -9.67+0.14i,-9.67+0.14i,-350", "--poles"},  // no conjugate
      {"design place --poles -1,-2,-3,-4", "--poles"},
      {"design place --poles -1,-1,-2", "--poles"},  // repeated more than rank(B) = 1 times
      {"design observer --controller-poles -1,-1,-2 --factor 3", "--controller-poles"},
      {"design place --poles 0x10,-1,-2", "--poles"},
      {"design lqr --Q 1,1,nan --R 0.01", "--Q"},
      {"design lqr --Q 1,1 --R 0.01", "--Q"},
      {"design lqr --Q 1,1,1x --R 0.01", "--Q"},
      {"design lqr --Q 1,-1,1 --R 0.01", "--Q"},
      {"design lqr --Q 1,1,1 --R 0", "--R"},
      {"design lqr --Q 1,1,1", "--R"},
      {"design lqr --Q 1,1,1 --R 0.01 --dt 0", "--dt"},
      {"design lqr --Q 1,1,1 --R 0.01 --dt -0.01", "--dt"},
      {"design lqr --Q 1,1,1 --R 0.01 --window -5", "--window"},
      {"design lqr --Q 1,1,1 --R 0.01 --window inf", "--window"},
      {"design lqr --Q 1,1,1 --bryson-x-max 0.1,2,300 --R 0.01", "--bryson-x-max"},
      {"design observer --factor 5", "--K"},
      {"design observer --K 1,2,3 --Q 1,1,1 --R 1 --factor 5", "--K"},
      {"design observer --K -6758.2,-698,-10 --factor 0", "--factor"},
      {"design observer --K -6758.2,-698 --factor 5", "--K"},
      {"design kalman --Qn 1e-5,1e-4,1e-4 --Rn -1", "--Rn"},
      {"design lqg --K -6758.2,-698,-10 --Qn 1e-5,1e-4,1e-4 --Rn 1e-7 --x0 0,0 --e0 0,0,0", "--x0"},
      {"design pid --Tf 0.1", "--Kp"},
      {"design pid --Kp -256 --Tf -1", "--Tf"},
      {"design pid --Kp 1e999", "--Kp"},
      {"simulate --K 1,2,3 --Kp 4", "--K"},
      {"simulate", "--K"},
      {"simulate --K 1,2,3 --initial", "--initial"},
      {"simulate --K 1,2,3 --impulse --x0 0,0,0", "--x0"},
      {"simulate --Kp -256 --x0 0,0,0", "--x0"},
      {"simulate --K 1,2,3 --initial --x0 0,0,0,0", "--x0"},
  };
  for (const auto& [args, option] : cases) {
    const bool kalman = args.rfind("design kalman", 0) == 0;  // no responses, so no --csv
    const CliRun r = run(args + (kalman ? "" : " --csv " + csv.string()) + kRobot);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(option), std::string::npos) << args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(csv)) << args;
  }
  // An uncontrollable or unsolvable problem is an error too (lqr needs R > 0: checked above);
  // a CSV into a folder that does not exist fails and prints nothing else.
  const CliRun w = run("design lqr --Q 1,1,1 --R 0.01 --csv " + (d / "no" / "x.csv").string() + kRobot);
  EXPECT_EQ(w.status, 2) << w.out;
  EXPECT_NE(w.out.find("--csv"), std::string::npos) << w.out;
  EXPECT_EQ(w.out.find("Design:"), std::string::npos) << w.out;
  for (const auto& e : fs::directory_iterator(d)) ADD_FAILURE() << "left behind: " << e.path();
}

TEST(CliDesign, EveryCommandHasHelpWithAnExample) {
  for (const char* cmd : {"design", "design pid", "design place", "design lqr", "design observer",
                          "design kalman", "design lqg", "simulate"}) {
    const CliRun r = run(std::string(cmd) + " --help");
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("Examples"), std::string::npos) << cmd << "\n" << r.out;
  }
}

}  // namespace

namespace {

// --ts: the design run as a digital controller, against Octave's sampled-data loops
// (tests/oracle/data/sampled_thesis-printed.json, same Q, R and Ts).
TEST(CliDigital, DesignAndSimulateAtASamplingPeriod) {
  const json s = load_oracle("sampled_thesis-printed.json");
  const json j = run_json("design lqr --Q 1,1,1 --R 0.01 --ts 0.01" + kRobot);
  const json& ref = s["designs"]["state_feedback.lqr.case1"];
  const double rho = ref["spectral_radius"]["none"].get<double>();
  EXPECT_NEAR(j["discrete"]["spectral_radius"].get<double>(), rho, 1e-8 * rho);
  EXPECT_EQ(j["discrete"]["stability"], "unstable");  // poles to -348 rad/s, beyond pi / Ts
  EXPECT_NEAR(j["discrete"]["Ts_max"].get<double>() / ref["ts_max"]["none"].get<double>(), 1.0, 2e-4);
  EXPECT_LT(rel_diff(matrix_of(j["redesign"]["K"]), matrix_of(s["designs"]["redesign.lqr.case1"]["K"])),
            1e-8);
  EXPECT_LT(rel_diff(matrix_of(j["redesign"]["delay_aware"]["K"]),
                     matrix_of(s["designs"]["redesign_delayed.lqr.case1"]["K"])),
            1e-8);
  // The PID as it would run: backward Euler, stable at 100 Hz on the printed model.
  const json& pr = s["designs"]["pid.pid.trial.backward_euler"];
  const json p = run_json("simulate --Kp -280 --Ki -60 --Kd -23 --window 3 --ts 0.01" + kRobot);
  EXPECT_EQ(p["discrete"]["method"], "pid_backward_euler");
  EXPECT_NEAR(p["discrete"]["spectral_radius"].get<double>(), pr["spectral_radius"]["none"].get<double>(),
              1e-12);
  EXPECT_TRUE(p["redesign"].is_null());
  const CliRun text = run("design place --poles -20,-30,-60 --ts 0.01" + kRobot);
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("As a digital controller at Ts = 0.01 s"), std::string::npos);
  EXPECT_NE(text.out.find("place_mapped_poles"), std::string::npos);
  for (const char* bad : {"0", "-0.01", "x"}) {
    const CliRun r = run(std::string("design lqr --Q 1,1,1 --R 0.01 --ts ") + bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.out.find("--ts"), std::string::npos) << r.out;
  }
}

}  // namespace
