// The "hinf" design kind on the kit's robot: its weights recomputed from the robot and the
// specification, the loop's S, K S and T against the bounds the weights promise (frequency
// responses evaluated here), the reduction's cost, the Tustin emulation, and the errors of its keys.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "motobalance/analysis/norms.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/hinfsyn.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/sim/sampled_data.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/kinds/hinf.hpp"

namespace motobalance::study {
namespace {

using C = std::complex<double>;

// H(s) of a SISO model at a complex point.
C response(const lti::StateSpace& sys, C s) {
  const Eigen::Index n = sys.nx();
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - sys.A().cast<C>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(sys.B().cast<C>().col(0));
  return (sys.C().cast<C>() * x)(0) + sys.D()(0, 0);
}

ModelAnalysis kit_model() {
  plant::RobotSource kit;
  kit.name = "kit";
  kit.robot = plant::kit_rev2();
  return analyze_model(kit, RootLocusPolicy::kSkip);
}

HinfSpec spec() {
  HinfSpec s;
  s.ts = 0.01;
  s.lean_deg = 1.0;
  s.spread = 0.4;
  s.order = 3;
  return s;
}

DesignResult run_hinf(const HinfSpec& s, const ModelAnalysis& m) {
  DesignSpec d;
  d.id = "hinf";
  d.parameters = s;
  return run_design(d, m, {}, 0.01);
}

TEST(HinfKind, WeightsComeFromTheRobotAndTheSpecification) {
  const ModelAnalysis m = kit_model();
  const HinfWeights w = hinf_weights(spec(), m);
  // The unstable pole: the positive root of det(sI - A), by bisection here.
  const auto charpoly = [&](double s) { return (s * Matrix::Identity(3, 3) - m.sys.A()).determinant(); };
  double lo = 1.0, hi = 100.0;
  ASSERT_LT(charpoly(lo) * charpoly(hi), 0.0);
  for (int i = 0; i < 200; ++i) (charpoly(0.5 * (lo + hi)) * charpoly(lo) > 0 ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(w.unstable_pole, lo, 1e-9);
  EXPECT_NEAR(w.unstable_pole, 9.815, 1e-3);  // docs/robust.md
  const double tau = 0.005 + plant::kit_hardware().timing.computation_delay;
  EXPECT_DOUBLE_EQ(w.delay, tau);
  EXPECT_DOUBLE_EQ(w.nyquist, std::numbers::pi / 0.01);
  EXPECT_DOUBLE_EQ(w.v_max, 12.0);
  EXPECT_DOUBLE_EQ(w.w2, (std::numbers::pi / 180.0) / 12.0);
  EXPECT_DOUBLE_EQ(w.w1, 0.5);
  // W3 reaches 1 where the delay's relative error |e^{-jωτ} - 1| does.
  const lti::StateSpace W3 = design::makeweight(w.w3_dc, w.w3_wc, w.w3_hf);
  EXPECT_NEAR(std::abs(std::exp(C(0, -w.w3_wc * tau)) - 1.0), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(response(W3, C(0, w.w3_wc))), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(response(W3, C(0, 1e-6))), 0.4, 1e-6);
}

TEST(HinfKind, TheLoopMeetsTheBoundsOfItsWeights) {
  const ModelAnalysis m = kit_model();
  HinfSpec s = spec();
  s.order.reset();  // the synthesized controller: its level is γ
  const DesignResult r = run_hinf(s, m);
  const HinfDesign& d = *r.get_if<HinfDesign>();
  EXPECT_EQ(d.stability, analysis::Stability::kStable);
  EXPECT_GE(d.synthesis.gamma, 1.05 * d.optimum.gamma_upper * (1 - 1e-12));
  EXPECT_LE(d.optimum.gamma_upper - d.optimum.gamma_lower, 1e-6 * d.optimum.gamma_upper);
  const HinfWeights& w = d.weights;
  const lti::StateSpace W3 = design::makeweight(w.w3_dc, w.w3_wc, w.w3_hf);
  const double g = d.synthesis.gamma * (1 + 1e-6);
  double worst = 0;
  for (double om = 1e-2; om < 1e5; om *= 1.01) {
    const C G = response(m.sys, C(0, om)), K = response(d.controller, C(0, om));
    const C S = 1.0 / (1.0 + G * K), T = G * K * S;
    const double stacked =
        std::sqrt(std::norm(w.w1 * S) + std::norm(w.w2 * K * S) + std::norm(response(W3, C(0, om)) * T));
    worst = std::max(worst, stacked);
    ASSERT_LE(std::abs(S), g / w.w1) << om;
    ASSERT_LE(std::abs(K * S), g / w.w2) << om;
    ASSERT_LE(std::abs(T), g / std::abs(response(W3, C(0, om)))) << om;
  }
  EXPECT_LE(worst, g);
  EXPECT_GE(worst, 0.95 * d.synthesis.gamma);  // the grid comes near the level
  EXPECT_NEAR(d.weighted_norm, d.synthesis.closed_loop_norm, 1e-8 * d.synthesis.gamma);
}

TEST(HinfKind, TheReducedControllerCostsWithinItsBound) {
  const ModelAnalysis m = kit_model();
  const DesignResult r = run_hinf(spec(), m);
  const HinfDesign& d = *r.get_if<HinfDesign>();
  ASSERT_TRUE(d.reduction.has_value());
  EXPECT_EQ(d.controller.nx(), 3);
  EXPECT_EQ(d.synthesis.K.nx(), 4);
  EXPECT_EQ(d.stability, analysis::Stability::kStable);
  // ‖K - K_r‖∞ on a grid: one discarded Hankel value, so the error is the bound 2 σ_4 itself
  // (Glover 1984: equality when the discarded values are equal), reached at high frequency; the
  // unstable mode is kept, so the difference is that of the stable parts.
  ASSERT_EQ(d.reduction->hankel_sv.size(), 3);  // the synthesized K's stable part
  EXPECT_DOUBLE_EQ(d.reduction->error_bound, 2.0 * d.reduction->hankel_sv(2));
  double diff = 0;
  for (double om = 1e-2; om < 1e8; om *= 1.02)
    diff = std::max(diff, std::abs(response(d.synthesis.K, C(0, om)) - response(d.controller, C(0, om))));
  EXPECT_NEAR(diff, d.reduction->error_bound, 1e-4 * d.reduction->error_bound);
  // The weighted norm recomputed for the controller run.
  const lti::StateSpace P = design::augw(
      m.sys, lti::StateSpace(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, d.weights.w1)),
      lti::StateSpace(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, d.weights.w2)),
      design::makeweight(d.weights.w3_dc, d.weights.w3_wc, d.weights.w3_hf));
  EXPECT_NEAR(analysis::hinfnorm(lti::lft(P, d.controller, 1, 1)).value, d.weighted_norm,
              1e-8 * d.weighted_norm);
}

TEST(HinfKind, TheDigitalControllerIsTheTustinImageOfTheController) {
  const ModelAnalysis m = kit_model();
  const DesignResult r = run_hinf(spec(), m);
  const HinfDesign& d = *r.get_if<HinfDesign>();
  const double Ts = 0.01;
  const design::DigitalController c = digital_controller(d, m, Ts, sim::ComputationDelay::kNone);
  EXPECT_EQ(c.method, "hinf_tustin");
  EXPECT_FALSE(c.full_state());
  // Tustin: K_d(e^{jωTs}) = K(j (2/Ts) tan(ωTs/2)).
  for (double om : {0.3, 5.0, 40.0, 200.0}) {
    const C z = std::exp(C(0, om * Ts));
    const C kd = response(c.law, z), kc = response(d.controller, C(0, 2.0 / Ts * std::tan(om * Ts / 2)));
    EXPECT_LT(std::abs(kd - kc), 1e-9 * std::abs(kc)) << om;
  }
  const sim::SampledLoop loop = sim::sampled_loop(m.sys, c);
  double rho = 0;
  const CVector p = analysis::pole(loop.closed_loop);
  for (Eigen::Index i = 0; i < p.size(); ++i) rho = std::max(rho, std::abs(p(i)));
  EXPECT_LT(rho, 1.0);
}

TEST(HinfKind, BadKeysAreNamed) {
  const auto msg = [](const std::string& keys) {
    try {
      parse_designs("[[design]]\nid = \"h\"\nkind = \"hinf\"\n" + keys, "s.toml");
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string ok = "ts = 0.01\nlean_deg = 1\n";
  EXPECT_EQ(msg(ok), "no error");
  for (const auto& [keys, needle] : std::vector<std::pair<std::string, std::string>>{
           {"lean_deg = 1\n", "ts"},
           {"ts = 0.01\n", "lean_deg"},
           {ok + "spread = 1.2\n", "spread is 1.2"},
           {ok + "sensitivity_peak = 0.9\n", "sensitivity_peak is 0.9"},
           {ok + "gamma_factor = 0.5\n", "gamma_factor is 0.5"},
           {ok + "order = 0\n", "order must be"},
           {ok + "order = 2.5\n", "order must be"},
           {ok + "W1 = 3\n", "W1"}}) {
    const std::string m = msg(keys);
    EXPECT_NE(m.find("s.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("'h'"), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << keys << " -> " << m;
  }
  // A period whose delay leaves no bandwidth above the unstable pole, named at the run.
  HinfSpec slow = spec();
  slow.ts = 0.2;
  try {
    run_hinf(slow, kit_model());
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("ts is 0.2 s"), std::string::npos) << e.what();
  }
  // An order below the controller's unstable mode (the controller built in code: the parse
  // refuses 0 already).
  HinfSpec low = spec();
  low.order = 0;
  try {
    run_hinf(low, kit_model());
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("order is 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unstable"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motobalance::study
