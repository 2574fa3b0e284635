// hinfnorm against closed forms and GNU Octave's norm(sys, inf) (tests/oracle/data/hinf.json).
#include "motobalance/analysis/norms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "motobalance/core/error.hpp"
#include "support/oracle.hpp"

namespace motobalance::analysis {
namespace {

using lti::StateSpace;

// ω_n²/(s² + 2ζω_n s + ω_n²) peaks at 1/(2ζ√(1 − ζ²)) at ω_n √(1 − 2ζ²).
TEST(Hinfnorm, LightlyDampedOscillatorClosedForm) {
  const double wn = 2, zeta = 0.02;
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -wn * wn, -2 * zeta * wn;
  B << 0, 1;
  C << wn * wn, 0;
  const HinfNorm h = hinfnorm(StateSpace(A, B, C, Matrix::Zero(1, 1)));
  const double peak = 1 / (2 * zeta * std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(h.value, peak, 1e-9 * peak);
  EXPECT_NEAR(h.frequency, wn * std::sqrt(1 - 2 * zeta * zeta), 1e-4);
  EXPECT_LE(h.lower, peak * (1 + 1e-12));
  EXPECT_GE(h.upper, peak * (1 - 1e-12));
}

// 1/(z − 0.5) peaks at z = 1 (2) and k/(s + 1) + d at ω = 0 for d ≥ 0.
TEST(Hinfnorm, FirstOrderClosedForms) {
  const HinfNorm d =
      hinfnorm(StateSpace(Matrix::Constant(1, 1, 0.5), Matrix::Constant(1, 1, 1.0),
                          Matrix::Constant(1, 1, 1.0), Matrix::Zero(1, 1), lti::Timebase(0.1)));
  EXPECT_NEAR(d.value, 2.0, 4e-10);
  EXPECT_NEAR(d.frequency, 0.0, 1e-6);
  const HinfNorm c = hinfnorm(StateSpace(Matrix::Constant(1, 1, -1.0), Matrix::Constant(1, 1, 3.0),
                                         Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 0.5)));
  EXPECT_NEAR(c.value, 3.5, 8e-10);
  // A pure feedthrough (all-pass above): (s − 1)/(s + 1) has norm 1 at every frequency.
  const HinfNorm a = hinfnorm(StateSpace(Matrix::Constant(1, 1, -1.0), Matrix::Constant(1, 1, 1.0),
                                         Matrix::Constant(1, 1, -2.0), Matrix::Constant(1, 1, 1.0)));
  EXPECT_NEAR(a.value, 1.0, 1e-9);
}

TEST(Hinfnorm, UnstableIsInfiniteAndBadToleranceRefused) {
  const StateSpace u(Matrix::Constant(1, 1, 0.1), Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0),
                     Matrix::Zero(1, 1));
  EXPECT_TRUE(std::isinf(hinfnorm(u).value));
  EXPECT_THROW(hinfnorm(u, 0.0), InvalidArgument);
  EXPECT_THROW(hinfnorm(u, 0.5), InvalidArgument);
  const StateSpace d(Matrix::Constant(1, 1, -1.0), Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 1.0),
                     Matrix::Zero(1, 1), lti::Timebase(0.1));
  EXPECT_TRUE(std::isinf(hinfnorm(d).value));
}

TEST(Hinfnorm, AgreesWithOctave) {
  const nlohmann::json j = testing::load_oracle("hinf.json");
  for (const nlohmann::json& e : j["norms"]) {
    const StateSpace sys(testing::matrix_of(e["A"]), testing::matrix_of(e["B"]), testing::matrix_of(e["C"]),
                         testing::matrix_of(e["D"]), lti::Timebase(e["Ts"].get<double>()));
    const HinfNorm h = hinfnorm(sys);
    const double want = e["norm"];
    EXPECT_NEAR(h.value, want, 1e-9 * want) << e["name"];
    EXPECT_NEAR(sigma_max(sys, h.frequency), h.value, 1e-9 * want) << e["name"];
  }
}

}  // namespace
}  // namespace motobalance::analysis
