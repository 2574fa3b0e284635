// The "robust_sf" design kind on the kit's robot: the scenarios it tunes over, every scenario's
// loop recomputed through the guaranteed margin's own loop (sim::delayed_sampled_loop of the
// design's digital controller on the scaled robot), the objective against the start, the limit of
// a vanishing box, and the errors of its keys.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/design/redesign.hpp"
#include "motobalance/plant/parameter_box.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/robot/robust_margin.hpp"
#include "motobalance/sim/robust_margin.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/kinds/robust_sf.hpp"

namespace motobalance::study {
namespace {

ModelAnalysis kit_model(double delay, double jitter) {
  plant::RobotSource kit;
  kit.name = "kit";
  kit.robot = plant::kit_rev2();
  kit.hardware.timing.computation_delay = delay;
  kit.hardware.timing.computation_jitter = jitter;
  return analyze_model(kit, RootLocusPolicy::kSkip);
}

// lqr.case2's Bryson maxima (studies/robust.toml).
RobustSfSpec spec(double spread) {
  RobustSfSpec s;
  s.ts = 0.01;
  s.spread = spread;
  s.weights.bryson_x_max = Vector(3);
  s.weights.bryson_x_max << 0.1, 2.0, 300.0;
  s.weights.bryson_u_max = Vector::Constant(1, 12.0);
  s.options.max_evaluations = 400;
  s.options.restarts = 1;
  return s;
}

DesignResult run_sf(const RobustSfSpec& s, const ModelAnalysis& m) {
  DesignSpec d;
  d.id = "robust_sf";
  d.parameters = s;
  return run_design(d, m, {}, 0.01);
}

TEST(RobustSfKind, TheScenariosAreTheBoxCornersAndTheNominalAtBothDelays) {
  const std::vector<RobustSfScenario> s = robust_sf_scenarios(0.3, 0.001, 0.002);
  ASSERT_EQ(s.size(), 2u * (256u + 1u));
  for (const RobustSfScenario& x : s) {
    ASSERT_EQ(x.q.size(), plant::kSpreadParameters);
    const bool nominal = x.q.isZero(0.0);
    if (!nominal) {
      EXPECT_DOUBLE_EQ(x.q.cwiseAbs().minCoeff(), 0.3);
    }
    EXPECT_TRUE(x.delay == 0.001 || x.delay == 0.002);
  }
  EXPECT_EQ(robust_sf_scenarios(0.3, 0.001, 0.001).size(), 257u);
}

TEST(RobustSfKind, EveryScenarioIsStableAndTheWorstCostFallsFromTheStart) {
  const ModelAnalysis m = kit_model(0.0007, 0.0004);
  const RobustSfSpec s = spec(0.4);
  const DesignResult r = run_sf(s, m);
  const RobustSfDesign& d = *r.get_if<RobustSfDesign>();
  EXPECT_DOUBLE_EQ(d.delay_lo, 0.0007);
  EXPECT_DOUBLE_EQ(d.delay_hi, 0.0011);
  ASSERT_EQ(d.scenarios.size(), 514u);
  EXPECT_LT(d.tuning.objective, d.tuning.start_objective);
  EXPECT_EQ(d.stability, analysis::Stability::kStable);
  // The start is the nominal dlqr of Bryson's weights.
  const design::LqrResult l = design::redesign_lqr(m.sys, d.Q, d.R, 0.01);
  EXPECT_LE((d.K_start - l.K).cwiseAbs().maxCoeff(), 0.0);
  // Every scenario's loop as the guaranteed margin builds it: the design's digital controller
  // (K sampled and held) on the scaled robot with the scenario's delay.
  const design::DigitalController c = digital_controller(d, m, 0.01, sim::ComputationDelay::kNone);
  const sim::PlantFamily f = robot::spread_family(*m.source.robot);
  double worst_radius = 0;
  for (size_t i = 0; i < d.scenarios.size(); ++i) {
    const sim::PlantFamily::Matrices ab = f.at(d.scenarios[i].q);
    const lti::StateSpace plant(ab.A, ab.B, f.C, Matrix::Zero(1, 1));
    const double rho = sim::delayed_sampled_loop(plant, c, d.scenarios[i].delay).spectral_radius;
    ASSERT_LT(rho, 1.0) << i;
    EXPECT_NEAR(rho, d.tuning.spectral_radii(static_cast<Eigen::Index>(i)), 1e-12) << i;
    worst_radius = std::max(worst_radius, rho);
  }
  EXPECT_NEAR(worst_radius, d.tuning.spectral_radii.maxCoeff(), 1e-12);
  EXPECT_DOUBLE_EQ(d.tuning.costs(d.tuning.worst), d.tuning.objective);
}

TEST(RobustSfKind, AVanishingBoxWithoutDelayGivesTheNominalDlqrGain) {
  // Every scenario is then the nominal ZOH model (the u_prev state idle at delay 0), whose
  // optimum of trace(X0 P) is the dlqr gain whatever X0. The start is that gain, so this checks
  // that the cost the kind builds has its minimum there (a wrong delay plant, weight or sign
  // moves the optimizer away); design's MinimaxGain tests reach dlqr from elsewhere.
  const ModelAnalysis m = kit_model(0.0, 0.0);
  RobustSfSpec s = spec(1e-9);
  s.options.max_evaluations = 3000;
  s.options.tolerance = 1e-13;
  const DesignResult r = run_sf(s, m);
  const RobustSfDesign& d = *r.get_if<RobustSfDesign>();
  ASSERT_EQ(d.scenarios.size(), 257u);
  const design::LqrResult l = design::redesign_lqr(m.sys, d.Q, d.R, 0.01);
  for (Eigen::Index j = 0; j < 3; ++j)
    EXPECT_NEAR(d.tuning.K(0, j), l.K(0, j), 1e-4 * std::abs(l.K(0, j))) << j;
}

TEST(RobustSfKind, BadKeysAreNamed) {
  const auto msg = [](const std::string& keys) {
    try {
      parse_designs("[[design]]\nid = \"r\"\nkind = \"robust_sf\"\n" + keys, "s.toml");
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string ok = "ts = 0.01\nspread = 0.4\nbryson = { x_max = [0.1, 2.0, 300.0], u_max = [12.0] }\n";
  EXPECT_EQ(msg(ok), "no error");
  const std::string b = "bryson = { x_max = [0.1, 2.0, 300.0], u_max = [12.0] }\n";
  for (const auto& [keys, needle] : std::vector<std::pair<std::string, std::string>>{
           {"spread = 0.4\n" + b, "ts"},
           {"ts = 0.01\n" + b, "spread"},
           {"ts = 0.01\nspread = 0.4\n", "bryson"},
           {"ts = 0.01\nspread = 1.0\n" + b, "spread is 1"},
           {"ts = 0.01\nspread = 0\n" + b, "spread is 0"},
           {ok + "max_evaluations = 2.5\n", "max_evaluations must be"},
           {ok + "restarts = -1\n", "restarts must be"},
           {ok + "tolerance = 0.5\n", "tolerance is 0.5"},
           {ok + "time_constant = 0.005\n", "time_constant is 0.005"},
           {ok + "seed = 3\n", "seed"}}) {
    const std::string m = msg(keys);
    EXPECT_NE(m.find("s.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("'r'"), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << keys << " -> " << m;
  }
  // A [model] robot has no physical parameters to scale: the nominal model alone, said so.
  ModelAnalysis m = kit_model(0.0007, 0.0004);
  m.source.robot.reset();
  const DesignResult r = run_sf(spec(0.2), m);
  const RobustSfDesign& d = *r.get_if<RobustSfDesign>();
  EXPECT_EQ(d.scenarios.size(), 2u);
  EXPECT_NE(d.note.find("[model]"), std::string::npos) << d.note;
}

}  // namespace
}  // namespace motobalance::study
