// `motobalance design hinfsyn` and `design mixsyn` as a user runs them: a plant file with a closed
// form optimum, the robot's minimum control effort (a closed form from its unstable pole), and the
// errors of bad files and options (exit status 2, the file and the key named).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_runner.hpp"
#include "support/oracle.hpp"

namespace {

namespace fs = std::filesystem;
using motobalance::Complex;
using motobalance::Matrix;
using motobalance::testing::matrix_of;
using motobalance::testing::run_cli;
using nlohmann::json;

fs::path write_plant(const std::string& name, const std::string& text) {
  const fs::path dir = motobalance::testing::fresh_temp_dir("motobalance_cli_hinf", name);
  const fs::path file = dir / "plant.toml";
  std::ofstream(file) << text;
  return file;
}

// ẋ = x + w1 + 2u, z = [x; u], y = x + w2 (tests/unit/design/hinfsyn_test.cpp solves its two
// scalar Riccati equations in closed form: the optimum is where XY = γ²).
const char* kScalarPlant =
    "[plant]\nname = \"scalar\"\nA = [[1.0]]\nB = [[1.0, 0.0, 2.0]]\nC = [[1.0], [0.0], [1.0]]\n"
    "D = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]\nnmeas = 1\nncon = 1\n";

double scalar_optimum() {
  const auto excess = [](double g) {
    const double gx = 4 - 1 / (g * g), gy = 1 - 1 / (g * g);
    return (1 + std::sqrt(1 + gx)) / gx * (1 + std::sqrt(1 + gy)) / gy - g * g;
  };
  double lo = 1 + 1e-12, hi = 100;
  for (int i = 0; i < 200; ++i) (excess(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  return hi;
}

TEST(CliHinfsyn, PlantFileReachesTheClosedFormOptimum) {
  const fs::path f = write_plant("scalar", kScalarPlant);
  const auto r = run_cli("design hinfsyn --plant " + f.string() + " --json", true);
  ASSERT_EQ(r.status, 0) << r.out;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["schema"], "motobalance.hinfsyn/1");
  const double want = scalar_optimum();
  EXPECT_NEAR(j["gamma_upper"].get<double>(), want, 1e-6 * want);
  EXPECT_LE(j["gamma_lower"].get<double>(), want * (1 + 1e-12));
  EXPECT_LE(j["closed_loop_norm"].get<double>(), j["gamma"].get<double>() * (1 + 1e-8));
  EXPECT_EQ(matrix_of(j["controller"]["A"]).rows(), 1);
  const auto t = run_cli("design hinfsyn --plant " + f.string() + " --gamma 3");
  ASSERT_EQ(t.status, 0) << t.out;
  EXPECT_NE(t.out.find("gamma             3"), std::string::npos) << t.out;
  const auto low = run_cli("design hinfsyn --plant " + f.string() + " --gamma 1.5");
  EXPECT_EQ(low.status, 2);
  EXPECT_NE(low.out.find("condition"), std::string::npos) << low.out;
}

// With W2 alone, ‖W2 K S‖∞ is smallest at |W2| / |G_s(p)| for a plant with one unstable pole p
// (G_s: the pole mirrored to −p), |G_s(p)| = |residue of G at p| / (2p): the least control effort
// that stabilizes (Glover 1986). From the model's A, B, C by an eigen-decomposition here.
TEST(CliMixsyn, ControlEffortAloneGivesTheMinimumEffortBound) {
  const auto m = run_cli("model --json", true);
  ASSERT_EQ(m.status, 0);
  const json model = json::parse(m.out);
  const Matrix A = matrix_of(model["A"]), B = matrix_of(model["B"]), C = matrix_of(model["C"]);
  const Eigen::EigenSolver<Matrix> es(A);
  Eigen::Index k = 0;
  es.eigenvalues().real().maxCoeff(&k);
  const double p = es.eigenvalues()(k).real();
  ASSERT_GT(p, 0);
  const Eigen::MatrixXcd V = es.eigenvectors(), W = V.inverse();  // rows of V⁻¹: left eigenvectors
  const Complex residue = (C.cast<Complex>() * V.col(k))(0) * (W.row(k) * B.cast<Complex>())(0);
  const double want = 0.05 * 2 * p / std::abs(residue);
  const auto r = run_cli("design mixsyn --w2 0.05 --json", true);
  ASSERT_EQ(r.status, 0) << r.out;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j["gamma_upper"].get<double>(), want, 2e-6 * want);
  EXPECT_EQ(j["weights"]["w2"]["gain"], 0.05);
}

TEST(CliHinfsyn, BadPlantFilesNameTheFileAndKey) {
  struct Case {
    const char* name;
    std::string text, expect;
  };
  const std::string base = kScalarPlant;
  const Case cases[] = {{"nmeas",
                         "[plant]\nA = [[1.0]]\nB = [[1.0, 0.0, 2.0]]\nC = [[1.0], [0.0], [1.0]]\nD = [[0.0, "
                         "0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]\nncon = 1\n",
                         "nmeas"},
                        {"shape",
                         "[plant]\nA = [[1.0, 0.0]]\nB = [[1.0, 0.0, 2.0]]\nC = [[1.0], [0.0], [1.0]]\nD = "
                         "[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]\nnmeas = 1\nncon = 1\n",
                         "[plant] A is 1x2"},
                        {"ts", base + "ts = -0.1\n", "[plant] ts"},
                        {"partition",
                         "[plant]\nA = [[1.0]]\nB = [[1.0, 0.0, 2.0]]\nC = [[1.0], [0.0], [1.0]]\nD = [[0.0, "
                         "0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]\nnmeas = 3\nncon = 1\n",
                         "[plant] nmeas is 3"},
                        {"unknown", base + "gain = 2\n", "gain"},
                        {"d12",
                         "[plant]\nA = [[1.0]]\nB = [[1.0, 0.0, 2.0]]\nC = [[1.0], [0.0], [1.0]]\nD = [[0.0, "
                         "0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]\nnmeas = 1\nncon = 1\n",
                         "D12"}};
  for (const Case& c : cases) {
    const fs::path f = write_plant(c.name, c.text);
    const auto r = run_cli("design hinfsyn --plant " + f.string());
    EXPECT_EQ(r.status, 2) << c.name << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.name << "\n" << r.out;
    EXPECT_NE(r.out.find(f.string()), std::string::npos) << c.name << "\n" << r.out;
  }
  const auto w = run_cli("design mixsyn --w1 2,1,3");
  EXPECT_EQ(w.status, 2);
  EXPECT_NE(w.out.find("--w1"), std::string::npos) << w.out;
  const auto none = run_cli("design mixsyn");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.out.find("--w1, --w2, --w3"), std::string::npos) << none.out;
}

}  // namespace
