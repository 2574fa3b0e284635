// Impulse responses of the thesis's state-feedback closed loops (Tables 4.1-4.3) and the Octave
// reference samples of tests/oracle (when present).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "motobalance/lti/state_space.hpp"
#include "motobalance/sim/metrics.hpp"
#include "motobalance/sim/response.hpp"

namespace motobalance::sim {
namespace {

// A value printed with `digits` significant figures.
void expect_printed(double actual, double printed, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(printed))) - (digits - 1));
  EXPECT_LE(std::abs(actual - printed), 0.5 * unit + 1e-15) << "actual " << actual << ", printed " << printed;
}

// The thesis's rounded matrices (appendix .2; robots/thesis-printed.toml).
struct Plant {
  Matrix A{3, 3}, B{3, 1};
  Plant() {
    A << 0, 1, 0, 96.524, 0, 0.0194, -96.524, 0, -0.667;
    B << 0, -1.0235, 34.7743;
  }
};

// The closed loop x' = (A - B K) x + B u with all three states as outputs.
lti::StateSpace closed_loop(const Plant& p, const Matrix& K) {
  return lti::ss(p.A - p.B * K, p.B, Matrix::Identity(3, 3), Matrix::Zero(3, 1));
}

// Table 4.1 case 4 as printed: K = [-3607, -486, -11.1]; Table 4.2 case 4: negative max angle
// -0.00645 rad, positive max 0.002 rad, peak time 0.02 s, settling time 0.294 s; Table 4.3 case 4:
// theta_dot extreme -1.02 rad/s at t = 0, settling 0.0917 s.
TEST(ThesisImpulse, PlaceCase4PrintedGains) {
  const Plant p;
  Matrix K(1, 3);
  K << -3607, -486, -11.1;
  const Response r = impulse(closed_loop(p, K), 5.0);
  ASSERT_EQ(r.t.size(), 501);
  const ResponseMetrics theta = response_metrics(r, 0);
  EXPECT_DOUBLE_EQ(theta.peak_time, 0.02);
  expect_printed(theta.max, 0.002, 1);
  ASSERT_TRUE(theta.settling_time.has_value());
  expect_printed(*theta.settling_time, 0.294, 3);
  // Two figures do not match Table 4.2/4.3 with the printed gains: min theta is -0.0063706 rad
  // (printed -0.00645) and the theta_dot settling time 0.09254 s (printed 0.0917). The printed K
  // places the poles at -65.7 and -23.2 +- 3.3i instead of -60, -30, -20 (the gain K2 for those
  // poles is -482.6, printed -486); the exact gains (next test) reproduce both printed values.
  // Octave (impulse() on the same matrices, response_metrics.m) gives -0.006370590029 and
  // 0.09253861609; pinned here so that the discrepancy stays documented instead of being hidden
  // by a loose tolerance.
  EXPECT_NEAR(theta.min, -0.006370590029, 1e-11);
  const ResponseMetrics theta_dot = response_metrics(r, 1);
  expect_printed(theta_dot.min, -1.02, 3);
  EXPECT_EQ(theta_dot.peak_time, 0.0);
  ASSERT_TRUE(theta_dot.settling_time.has_value());
  EXPECT_NEAR(*theta_dot.settling_time, 0.09253861609, 1e-9);
}

// The gains that place A - B K exactly at Table 4.1's case 4 poles {-60, -30, -20}, by
// Ackermann's formula K = [0 0 1] ctrb(A, B)^{-1} phi(A), phi(s) = (s + 60)(s + 30)(s + 20).
TEST(ThesisImpulse, PlaceCase4ExactGains) {
  const Plant p;
  Matrix ctrb(3, 3);
  ctrb << p.B, p.A * p.B, p.A * p.A * p.B;
  const Matrix I = Matrix::Identity(3, 3);
  const Matrix phi = p.A * p.A * p.A + 110 * p.A * p.A + 3600 * p.A + 36000 * I;
  const Matrix K = Eigen::RowVector3d(0, 0, 1) * ctrb.inverse() * phi;
  // Table 4.1 prints these gains as -3607, -486, -11.1: K1 = -3607.85 is truncated rather than
  // rounded, K3 = -11.06 rounds to -11.1, and K2 = -482.6 does not match the printed -486.
  EXPECT_NEAR(K(0, 0), -3607, 1.0);
  expect_printed(K(0, 1), -482.6, 4);
  expect_printed(K(0, 2), -11.1, 3);
  const Response r = impulse(closed_loop(p, K), 5.0);
  const ResponseMetrics theta = response_metrics(r, 0);
  expect_printed(theta.min, -0.00645, 3);
  expect_printed(theta.max, 0.002, 1);
  EXPECT_DOUBLE_EQ(theta.peak_time, 0.02);
  ASSERT_TRUE(theta.settling_time.has_value());
  expect_printed(*theta.settling_time, 0.294, 3);
  const ResponseMetrics theta_dot = response_metrics(r, 1);
  expect_printed(*theta_dot.settling_time, 0.0917, 3);
}

Matrix json_matrix(const nlohmann::json& rows) {
  Matrix M(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.at(0).size()));
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index k = 0; k < M.cols(); ++k) M(i, k) = rows.at(i).at(k).get<double>();
  return M;
}

// Octave reference (tests/oracle/response_reference.m): impulse samples of theta and theta_dot
// of the closed loops (A - BK, B) on t = 0:0.01:5, with the metrics of docs/contract.md.
TEST(OracleImpulse, SamplesAndMetricsMatchOctave) {
  const std::filesystem::path dir = std::filesystem::path(MOTOBALANCE_SOURCE_DIR) / "tests/oracle/data";
  int checked = 0;
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << "no Octave reference data in " << dir;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("response_", 0) != 0 || entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    const nlohmann::json j = nlohmann::json::parse(in);
    const double step = j.at("grid").at("step").get<double>();
    const auto count = j.at("grid").at("count").get<Eigen::Index>();
    for (const auto& [id, c] : j.at("impulse").items()) {
      const auto& cl = c.at("closed_loop");
      Matrix Cy = Matrix::Zero(2, 3);
      Cy(0, 0) = Cy(1, 1) = 1.0;
      const lti::StateSpace s =
          lti::ss(json_matrix(cl.at("A")), json_matrix(cl.at("B")), Cy, Matrix::Zero(2, 1));
      const Response r = impulse(s, step * static_cast<double>(count - 1), step);
      ASSERT_EQ(r.t.size(), count) << name << " " << id;
      for (auto [key, out] : {std::pair{"impulse.theta", 0}, std::pair{"impulse.theta_dot", 1}}) {
        const auto& samples = c.at("samples").at(key);
        double worst = 0.0;
        for (Eigen::Index k = 0; k < count; ++k) {
          worst = std::max(worst,
                           std::abs(r.y[0](k, out) - samples.at(static_cast<std::size_t>(k)).get<double>()));
        }
        EXPECT_LE(worst, 1e-9) << name << " " << id << " " << key;
        const auto& m = c.at("metrics").at(key);
        const ResponseMetrics ours = response_metrics(r, out);
        EXPECT_NEAR(ours.min, m.at("min").get<double>(), 1e-9) << name << " " << id << " " << key;
        EXPECT_NEAR(ours.max, m.at("max").get<double>(), 1e-9) << name << " " << id << " " << key;
        EXPECT_NEAR(ours.peak_time, m.at("peak_time").get<double>(), 1e-12)
            << name << " " << id << " " << key;
        if (m.at("settling_time").is_null()) {
          EXPECT_FALSE(ours.settling_time.has_value()) << name << " " << id << " " << key;
        } else {
          ASSERT_TRUE(ours.settling_time.has_value()) << name << " " << id << " " << key;
          EXPECT_NEAR(*ours.settling_time, m.at("settling_time").get<double>(), 1e-9)
              << name << " " << id << " " << key;
        }
      }
      ++checked;
    }
  }
  // One file per robot of robots/, two closed loops each: a missing file fails, never skips.
  EXPECT_EQ(checked, 8) << "Octave response reference data missing in " << dir;
}

}  // namespace
}  // namespace motobalance::sim
