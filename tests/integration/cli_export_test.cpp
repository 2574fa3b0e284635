// export: the header holds exactly the floats the simulator runs (parsed back bit for bit), the
// same inputs give the same bytes, and bad requests exit 2 without writing.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "motobalance/design/lqr.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/embedded_params.hpp"
#include "motobalance/robot/firmware_header.hpp"
#include "support/cli_runner.hpp"
#include "support/header_floats.hpp"
#include "support/oracle.hpp"

namespace {

using motobalance::testing::printed_floats;
using motobalance::testing::same_bits;

namespace fs = std::filesystem;
using namespace motobalance;

TEST(FirmwareHeader, PrintsTheSimulatorsFloatsExactly) {
  const plant::LinearMatrices lm = plant::Motorcycle(plant::kit_rev2()).linearize();
  const Matrix Q = Eigen::Vector3d(100.0, 0.25, 1e-5).asDiagonal();
  const Matrix K = design::lqr(lm.A, lm.B, Q, Matrix::Constant(1, 1, 0.0069)).K;
  const design::DigitalController c = design::realize_state_feedback(K, 0.01);
  const robot::FirmwareSource s{"kit", "study", "lqr.case2", "continuous", 1, 2};
  const std::string h = robot::firmware_header(c, 12.0, s);
  EXPECT_EQ(h, robot::firmware_header(c, 12.0, s));  // deterministic
  const auto p = robot::embedded_state_feedback<float, 3>(c, 12.0);
  const std::vector<float> v = printed_floats(h);
  ASSERT_EQ(v.size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_bits(v[size_t(i)], p.K[i])) << i;
  EXPECT_TRUE(same_bits(v[3], p.v_max));
  EXPECT_NE(h.find("typedef motobalance::embedded::StateFeedback<float, 3> Controller;"), std::string::npos);
  EXPECT_NE(h.find("kMeasured = 3"), std::string::npos);
}

TEST(CliExport, SameInputsSameBytesAndErrorsWriteNothing) {
  const fs::path d = motobalance::testing::fresh_temp_dir("motobalance_cli_export", "run");
  const auto read = [](const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string a = (d / "a.h").string(), b = (d / "b.h").string();
  for (const std::string& out : {a, b}) {
    const auto r = motobalance::testing::run_cli("export --design lqg.case1 --gains redesign --out " + out);
    ASSERT_EQ(r.status, 0) << r.out;
  }
  EXPECT_EQ(read(a), read(b));
  EXPECT_NE(read(a).find("ObserverCompensator<float, 3, 1>"), std::string::npos);
  const std::string bad = (d / "bad.h").string();
  for (const std::string& args :
       {"export --design nope --out " + bad, "export --design lqr.case1 --gains sideways --out " + bad,
        "export --design pid.zn --gains redesign --out " + bad,
        "export --design lqr.case1 --robot " + std::string(motobalance::testing::kSourceDir) +
            "/robots/thesis-printed.toml --out " + bad}) {
    const auto r = motobalance::testing::run_cli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(bad)) << args;
  }
}

}  // namespace
