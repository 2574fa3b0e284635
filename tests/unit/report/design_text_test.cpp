// The CLI's renderings in report: the CSV of the traces ({:.10g}, as printf %.10g: 1e10 has 11
// digits, so it is 1e+10) and the aligned summary lines, against
// texts written out by hand.
#include "motobalance/report/design_text.hpp"

#include <gtest/gtest.h>

#include "motobalance/core/error.hpp"
#include "motobalance/report/csv.hpp"

namespace motobalance::report {
namespace {

study::ResponseResult trace(const std::string& name, std::vector<double> t, std::vector<double> y) {
  study::ResponseResult r;
  r.name = name;
  r.t = Eigen::Map<Vector>(t.data(), static_cast<Eigen::Index>(t.size()));
  r.y = Eigen::Map<Vector>(y.data(), static_cast<Eigen::Index>(y.size()));
  return r;
}

TEST(ReportCsv, OneColumnPerResponseTenDigits) {
  const std::string csv = responses_csv(
      {trace("impulse.theta", {0, 0.01}, {1.0 / 3.0, -2e-7}), trace("impulse.omega", {0, 0.01}, {12, 1e10})});
  EXPECT_EQ(csv, "t,impulse.theta,impulse.omega\n0,0.3333333333,12\n0.01,-2e-07,1e+10\n");
}

TEST(ReportCsv, RefusesNoResponsesAndDifferentGrids) {
  EXPECT_THROW(responses_csv({}), InvalidArgument);
  try {
    responses_csv({trace("a", {0, 1}, {0, 0}), trace("b", {0, 2}, {0, 0})});
    FAIL() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "--csv: response b is not on the grid of a");
  }
}

TEST(ReportDesignText, AlignedWeightsAndPoles) {
  EXPECT_EQ(aligned({{"K", "1"}, {"stability", "stable"}}), "  K         = 1\n  stability = stable\n");
  EXPECT_EQ(weights(Matrix::Constant(1, 1, 0.5)), "0.5");
  EXPECT_EQ(weights(Vector::LinSpaced(3, 1, 3).asDiagonal().toDenseMatrix()), "diag(1, 2, 3)");
  CVector p(3);
  p << Complex(-2, 1), Complex(-2, -1), Complex(-350, 1e-13);
  EXPECT_EQ(pole_list(p), "-2 + 1i, -2 - 1i, -350");
  EXPECT_EQ(pole_list(CVector()), "none");
}

}  // namespace
}  // namespace motobalance::report
