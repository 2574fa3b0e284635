// The fit on noise-free logs: with every sensor's noise, bias and the delay's jitter off, the fit's
// model must be the simulator's exactly, so the groups come back to rounding. Two levels:
// - exact samples (no quantization either: the simulator's IMU outputs and the wheel's true angle
//   put into a log's samples): the groups to 1e-6 relative with the truth as the prior (the model
//   is the simulator's); with the kit as the prior the wheel's groups to 1e-6, alpha only to 2e-3:
//   a release barely determines gamma (I_w / J), which sets how much of the wheel's friction turns
//   the frame, so alpha moves with the gamma the fit settles on;
// - the log writer's words (quantized lean, rate and encoder counts, no noise): to the precision the
//   quantization leaves (printed; checked loosely).
#include <gtest/gtest.h>

#include <cstdio>

#include "motobalance/identify/identify.hpp"
#include "motobalance/robot/robot_sim.hpp"
#include "simulated_logs.hpp"

namespace motobalance::identify {
namespace {

using embedded::ExperimentKind;

// The truth's profile with every random element off (noise, per-run offsets, the delay's jitter).
robot::RobotProfile quiet_profile(const plant::RobotSource& truth, bool quantized) {
  robot::RobotProfile p = robot::kit_profile(truth.hardware, truth.robot->V_max, truth.hardware.timing.ts);
  p.sensors.tilt_noise_deg = 0;
  p.sensors.tilt_bias_deg = 0;
  p.sensors.rate_noise_density_dps = 0;
  p.sensors.rate_bias_dps = 0;
  // The delay the model takes (the jitter's mean), without the jitter.
  p.computation_delay += 0.5 * p.computation_jitter;
  p.computation_jitter = 0;
  if (!quantized) {
    p.sensors.tilt_resolution_deg = 0;
    p.sensors.rate_resolution_dps = 0;
  }
  return p;
}

// The quantized noise-free log of `kind` from the log writer.
ExperimentLog quiet_log(const plant::RobotSource& truth, ExperimentKind kind, double theta0) {
  robot::ExperimentLogOptions o;
  o.kind = kind;
  o.seed = 1;
  o.theta0 = kind == ExperimentKind::kRelease ? theta0 : 0.0;
  const std::string text =
      robot::simulate_experiment(plant::Motorcycle(*truth.robot), quiet_profile(truth, true), o).text;
  return {plant::read_telemetry(text, kind == ExperimentKind::kWheel ? "wheel.txt" : "release.txt"), kind};
}

// The same log with each sample's lean, rate and wheel angle replaced by the unquantized ones: the
// simulator run again with the logged duties and no quantization (the IMU's outputs as they are,
// the wheel's true angle).
ExperimentLog exact_log(const plant::RobotSource& truth, ExperimentKind kind, double theta0) {
  ExperimentLog log = quiet_log(truth, kind, theta0);
  robot::RobotProfile p = quiet_profile(truth, false);
  p.clamped_frame = kind == ExperimentKind::kWheel;
  std::vector<plant::TelemetrySample>& s = log.capture.samples;
  robot::RobotRunOptions ro;
  ro.fall_angle = 1.5;
  robot::RobotSimulator sim(plant::Motorcycle(*truth.robot), p,
                            Eigen::Vector3d(kind == ExperimentKind::kRelease ? theta0 : 0.0, 0.0, 0.0),
                            static_cast<double>(s.size() + 1) * p.ts, 1, ro);
  for (plant::TelemetrySample& x : s) {
    double y[3];
    sim.measure(y);
    x.theta = y[0];
    x.theta_dot = y[1];
    x.phi = sim.state().phi;
    sim.advance(x.u);
  }
  return log;
}

// Each wheel group within `tol` of the truth (c: of max(c, 1 mN m / I_w of the kit), as the accuracy
// test), alpha within `alpha_tol`.
void expect_groups(const Identification& id, const GroupValues& want, double tol, double alpha_tol,
                   const char* what) {
  const double c_floor = 1e-3 / plant::builtin_robot().robot->I_w_C;
  for (const Group k : {Group::kA, Group::kKe, Group::kC, Group::kU, Group::kAlpha}) {
    const std::size_t i = static_cast<std::size_t>(k);
    const GroupEstimate& g = id.groups[i];
    const double scale = k == Group::kC ? std::max(want[i], c_floor) : want[i];
    std::printf("%s %-5s truth %.9g fit %.9g rel %.2e\n", what, g.key.c_str(), want[i], g.value,
                (g.value - want[i]) / scale);
    EXPECT_TRUE(g.identified) << g.key << ": " << g.reason;
    EXPECT_NEAR(g.value, want[i], (k == Group::kAlpha ? alpha_tol : tol) * scale) << what << " " << g.key;
  }
}

TEST(IdentifyNoiseFree, ExactSamplesGiveTheTrueGroups) {
  const plant::RobotSource prior = plant::builtin_robot();
  // 101: little friction (c 0.68 rad/s², a start of c = 0 once stalled), 104: much (36 rad/s²).
  for (const std::uint64_t r : {101u, 104u}) {
    const plant::RobotSource truth = testing::random_robot(r);
    const std::vector<ExperimentLog> logs{exact_log(truth, ExperimentKind::kWheel, 0.0),
                                          exact_log(truth, ExperimentKind::kRelease, 1.0 * testing::kDeg)};
    IdentifyOptions o;
    o.substeps = 20;  // the simulator's (kit_profile)
    expect_groups(identify(logs, prior, o), groups_of(truth), 1e-6, 2e-3, "exact, kit prior");
    if (r == 101) expect_groups(identify(logs, truth, o), groups_of(truth), 1e-6, 1e-6, "exact, true prior");
  }
}

TEST(IdentifyNoiseFree, QuantizedWordsGiveTheGroupsToTheQuantum) {
  const plant::RobotSource prior = plant::builtin_robot();
  const plant::RobotSource truth = testing::random_robot(101);
  const std::vector<ExperimentLog> logs{quiet_log(truth, ExperimentKind::kWheel, 0.0),
                                        quiet_log(truth, ExperimentKind::kRelease, 1.0 * testing::kDeg)};
  IdentifyOptions o;
  o.substeps = 20;  // the simulator's (kit_profile)
  const Identification a = identify(logs, prior, o);
  // The encoder's residual is its quantum's (a local minimum left it 30 times larger).
  for (const SignalFit& f : a.fits) EXPECT_LT(f.sigma, 1.5 * f.expected_sigma) << f.log << " " << f.signal;
  expect_groups(a, groups_of(truth), 2e-3, 2e-3, "quantized");
}

}  // namespace
}  // namespace motobalance::identify

namespace motobalance::identify {
namespace {

// The fit's model with the true groups predicts the exact samples to rounding.
TEST(IdentifyNoiseFree, TheModelPredictsTheExactSamples) {
  const plant::RobotSource prior = plant::builtin_robot();
  const plant::RobotSource truth = testing::random_robot(101);
  for (const ExperimentKind kind : {ExperimentKind::kWheel, ExperimentKind::kRelease}) {
    const double theta0 = kind == ExperimentKind::kRelease ? 1.0 * testing::kDeg : 0.0;
    const ExperimentLog log = exact_log(truth, kind, theta0);
    IdentifyOptions o;
    o.substeps = 20;
    for (const plant::RobotSource* p : {&truth, &prior}) {
      const PredictedLog pr = predict_log(log, *p, groups_of(truth), theta0, 0.0, o);
      double e_th = 0, e_thd = 0, e_phi = 0, m_phi = 0;
      std::size_t worst = 0;
      for (std::size_t k = 0; k < pr.phi.size(); ++k) {
        const plant::TelemetrySample& s = log.capture.samples[k];
        e_th = std::max(e_th, std::abs(pr.theta[k] - s.theta));
        e_thd = std::max(e_thd, std::abs(pr.theta_dot[k] - s.theta_dot));
        if (std::abs(pr.phi[k] - s.phi) > e_phi) worst = k;
        e_phi = std::max(e_phi, std::abs(pr.phi[k] - s.phi));
        m_phi = std::max(m_phi, std::abs(s.phi));
      }
      std::printf("%s prior=%s: max |dtheta| %.3g |dthetadot| %.3g |dphi| %.3g (of %.3g) worst k %zu\n",
                  kind == ExperimentKind::kWheel ? "wheel" : "release", p == &truth ? "truth" : "kit", e_th,
                  e_thd, e_phi, m_phi, worst);
      EXPECT_LT(e_phi, 1e-9 * std::max(1.0, m_phi));
      EXPECT_LT(e_th, 1e-9);
      EXPECT_LT(e_thd, 1e-9);
    }
  }
}

}  // namespace
}  // namespace motobalance::identify
