// Simulated experiment logs (robot::simulate_experiment) and the clamped-frame plant: the wheel's
// analytic step response, the log's words against a direct integration of the plant and against
// the firmware's schedule, the release's lean against the free fall, seeds and bad input.
#include "motobalance/robot/experiment_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/design/lqr.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/plant/telemetry.hpp"
#include "motobalance/robot/robot_plant.hpp"
#include "motobalance/robot/robot_sim.hpp"
#include "motobalance/sim/sampled_data.hpp"

namespace motobalance::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using embedded::ExperimentKind;

struct Line {
  long long t_us, tilt, rate, count, duty, battery, state, reason, drops;
};

// The sample lines of a log, parsed here independently of plant::read_telemetry.
std::vector<Line> lines_of(const std::string& text) {
  std::istringstream in(text);
  std::string s;
  std::vector<Line> out;
  std::getline(in, s);  // scales
  std::getline(in, s);  // columns
  while (std::getline(in, s)) {
    Line l{};
    char c = 0;
    std::istringstream f(s);
    f >> l.t_us >> c >> l.tilt >> c >> l.rate >> c >> l.count >> c >> l.duty >> c >> l.battery >> c >>
        l.state >> c >> l.reason >> c >> l.drops;
    EXPECT_TRUE(f && f.eof()) << s;
    out.push_back(l);
  }
  return out;
}

RobotProfile kit() { return kit_profile(plant::kit_hardware(), 12.0, 0.01); }

TEST(ClampedFrame, WheelStepIsTheFirstOrderResponse) {
  // I_w ω̇ = (K_t / R_m)(V − K_e ω): ω(t) = (V / K_e)(1 − e^(−λ t)), λ = a K_e, a = K_t / (R_m I_w),
  // and φ(t) = (V / K_e)(t − (1 − e^(−λ t)) / λ).
  const plant::RobotParameters p = plant::kit_rev2();
  PlantOptions o;
  o.clamped_frame = true;
  const RobotPlant clamped(plant::Motorcycle(p), o);
  const RobotPlant free{plant::Motorcycle(p)};
  const double V = 6.0, a = p.K_t / (p.R_m * p.I_w_C), lambda = a * p.K_e, h = 1e-3;
  RobotState x, y;
  for (int i = 1; i <= 3000; ++i) {
    clamped.rk4_step(x, V, h);
    free.rk4_step(y, V, h);
    const double t = i * h, w = V / p.K_e * (1.0 - std::exp(-lambda * t));
    ASSERT_NEAR(x.omega, w, 1e-9 * V / p.K_e) << t;
    ASSERT_NEAR(x.phi, V / p.K_e * (t - (1.0 - std::exp(-lambda * t)) / lambda), 1e-9) << t;
    ASSERT_EQ(x.theta, 0.0);
    ASSERT_EQ(x.theta_dot, 0.0);
  }
  // The free frame reacts to the wheel's torque: its wheel speed leaves the clamped response by far
  // more than the tolerance above (the check can fail).
  EXPECT_GT(std::abs(y.omega - x.omega), 1e-5 * V / p.K_e);
  EXPECT_GT(std::abs(y.theta), 0.1);
}

TEST(ExperimentLog, HeaderCarriesTheExperimentKeys) {
  const RobotProfile p = kit();
  const embedded::ExperimentPlan plan;
  EXPECT_EQ(
      experiment_scales_line(p, ExperimentKind::kWheel, plan),
      "# motobalance-telemetry raw 1 ts_us=10000 lsb_per_deg=16 tilt_euler=1 tilt_sign=1 rate_gyro=1 "
      "rate_sign=1 cpr_milli=48000 encoder_sign=1 motor_sign=1 rail_mv=12000 battery_lsb_per_v=236 "
      "experiment=wheel step_mv=6000 step_ms=1000 prbs_mv=4000 prbs_bit_ms=50 prbs_ms=3000 coast_ms=1500");
  const auto tail = [&](ExperimentKind k) {
    const std::string line = experiment_scales_line(p, k, plan);
    return line.substr(line.find(" experiment="));
  };
  EXPECT_EQ(tail(ExperimentKind::kRelease), " experiment=release catch_mdeg=10000 max_ms=2000");
  EXPECT_EQ(tail(ExperimentKind::kBalance),
            " experiment=balance excitation_mv=2000 bit_ms=10 length_ms=20000");
}

TEST(ExperimentLog, WheelLogIsTheScheduleOnTheClampedPlant) {
  const plant::Motorcycle m(plant::kit_rev2());
  RobotProfile p = kit();
  p.computation_jitter = 0;  // a fixed delay, for the direct integration below
  p.coulomb_friction = 2e-4;
  ExperimentLogOptions o;
  o.kind = ExperimentKind::kWheel;
  o.seed = 7;
  const ExperimentLog log = simulate_experiment(m, p, o);
  const std::vector<Line> lines = lines_of(log.text);
  embedded::ExperimentSchedule schedule(ExperimentKind::kWheel, embedded::ExperimentPlan{}, 0.01f);
  const long n = static_cast<long>(schedule.ticks());
  ASSERT_EQ(n, 850);  // 4 steps of 1 s, 3 s of PRBS, 1.5 s of brake-down at 100 Hz
  ASSERT_EQ(log.ticks, n + 1);
  ASSERT_EQ(static_cast<long>(lines.size()), n + 1);
  EXPECT_EQ(log.end, "finished");

  // The direct integration: the same duty sequence, applied from t_k + delay, on the clamped plant
  // with the profile's friction and power chain, one RK4 step of 0.1 ms.
  PlantOptions po = plant_options(p);
  po.clamped_frame = true;
  const RobotPlant plant(m, po);
  RobotState x;
  const double cpr = p.sensors.encoder_cpr, h = 1e-4, d = p.computation_delay;
  double prev = 0.0;
  long off_by_one = 0;
  for (long k = 0; k <= n; ++k) {
    const Line& l = lines[static_cast<std::size_t>(k)];
    EXPECT_EQ(l.t_us, 1000000 + 10000 * k);
    // The firmware's command: whole percent of the 12 V rail (half away from zero), 0 at the end.
    const long expected =
        k < n ? std::lround(100.0 * schedule.command(static_cast<std::uint32_t>(k)) / 12.0) : 0;
    ASSERT_EQ(l.duty, expected) << k;
    EXPECT_EQ(l.state, k < n ? 2 : 4);
    EXPECT_EQ(l.reason, 0);
    EXPECT_EQ(l.battery, 850);  // round(236 · 3.6 V)
    const long long count = static_cast<long long>(std::floor(x.phi * cpr / (2 * std::numbers::pi)));
    EXPECT_LE(std::llabs(count - l.count), 1) << k;
    off_by_one += count != l.count;
    // The frame is held: the IMU reads its offset and noise only (σ 0.03° + a 0.1° offset).
    EXPECT_LE(std::llabs(l.tilt), 16) << k;
    const double V = static_cast<double>(l.duty) * 12.0 / 100.0;
    const int pre = static_cast<int>(std::lround(d / h)),
              post = static_cast<int>(std::lround((0.01 - d) / h));
    for (int i = 0; i < pre; ++i) plant.rk4_step(x, prev, h);
    for (int i = 0; i < post; ++i) plant.rk4_step(x, V, h);
    prev = V;
  }
  EXPECT_LE(off_by_one, 5);
  // The wheel turned: over 2 revolutions in the first step (the driver's 1 A limit slows it).
  EXPECT_GT(std::abs(lines[100].count), 100);
}

TEST(ExperimentLog, ReadsBackAsTelemetry) {
  const plant::Motorcycle m(plant::kit_rev2());
  ExperimentLogOptions o;
  o.kind = ExperimentKind::kWheel;
  const ExperimentLog log = simulate_experiment(m, kit(), o);
  // The reader knows the experiment's keys and its finished state (4): every line is a sample.
  const plant::TelemetryCapture c = plant::read_telemetry(log.text, "wheel.log");
  EXPECT_EQ(static_cast<long>(c.samples.size()), log.ticks);
  EXPECT_TRUE(c.garbled.empty());
  EXPECT_EQ(c.scales.experiment, "wheel");
  EXPECT_EQ(c.scales.plan.step_mv, 6000);
  EXPECT_EQ(c.scales.plan.prbs_bit_ms, 50);
  EXPECT_EQ(c.samples.back().state, 4);
  EXPECT_TRUE(c.gaps.empty());
  EXPECT_EQ(c.scales.ts_us, 10000);
  EXPECT_EQ(c.scales.encoder_cpr, 48.0);
  const std::vector<Line> lines = lines_of(log.text);
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    EXPECT_EQ(c.samples[i].duty, lines[i].duty);
    EXPECT_EQ(c.samples[i].count, lines[i].count);
    EXPECT_DOUBLE_EQ(c.samples[i].u, static_cast<double>(lines[i].duty) * 12.0 / 100.0);
  }
}

TEST(ExperimentLog, SeedsDecideTheNoise) {
  const plant::Motorcycle m(plant::kit_rev2());
  ExperimentLogOptions o;
  o.kind = ExperimentKind::kRelease;
  o.theta0 = 2 * kDeg;
  o.seed = 3;
  const std::string a = simulate_experiment(m, kit(), o).text;
  EXPECT_EQ(simulate_experiment(m, kit(), o).text, a);
  o.seed = 4;
  const std::string b = simulate_experiment(m, kit(), o).text;
  EXPECT_NE(b, a);
  const std::vector<Line> la = lines_of(a), lb = lines_of(b);
  long differ = 0;
  for (std::size_t i = 0; i < std::min(la.size(), lb.size()); ++i) differ += la[i].tilt != lb[i].tilt;
  EXPECT_GT(differ, static_cast<long>(la.size()) / 2);
}

TEST(ExperimentLog, ReleaseIsTheFreeFallUntilTheCatch) {
  const plant::Motorcycle m(plant::kit_rev2());
  RobotProfile p = kit();
  // No noise or offsets: the words are the quantized state.
  p.sensors.tilt_noise_deg = p.sensors.tilt_bias_deg = 0;
  p.sensors.rate_noise_density_dps = p.sensors.rate_bias_dps = 0;
  ExperimentLogOptions o;
  o.kind = ExperimentKind::kRelease;
  o.theta0 = 2 * kDeg;
  const ExperimentLog log = simulate_experiment(m, p, o);
  const std::vector<Line> lines = lines_of(log.text);
  EXPECT_EQ(log.end, "finished");
  // The motor short-circuited (0 V): the plant from θ0 at rest, the IMU's output 5 ms old.
  const RobotPlant plant(m, plant_options(p));
  RobotState x{2 * kDeg, 0, 0, 0};
  const double h = 1e-4, age = p.sensors.imu_output_age;
  for (int i = 0; i < static_cast<int>(std::lround((0.01 - age) / h)); ++i) plant.rk4_step(x, 0.0, h);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const Line& l = lines[k];
    EXPECT_EQ(l.duty, 0);
    const RobotState at = k == 0 ? RobotState{2 * kDeg, 0, 0, 0} : x;
    EXPECT_LE(std::abs(static_cast<double>(l.tilt) - at.theta / kDeg * 16), 0.5 + 1e-6) << k;
    EXPECT_LE(std::abs(static_cast<double>(l.rate) - at.theta_dot / kDeg * 16), 0.5 + 1e-6) << k;
    const bool last = k + 1 == lines.size();
    EXPECT_EQ(l.state, last ? 4 : 2);
    if (last) {
      EXPECT_GE(std::llabs(l.tilt), 160);  // the catch: 10° = 160 LSB
    } else {
      EXPECT_LT(std::llabs(l.tilt), 160);
    }
    if (k > 0) plant.advance(x, 0.0, 0.01, 100);
  }
  // The kit falls from 2° to 10° in a few tenths of a second (the unstable pole near 8 1/s).
  EXPECT_GT(lines.size(), 15u);
  EXPECT_LT(lines.size(), 60u);
}

TEST(ExperimentLog, BalanceAddsTheExcitationToTheController) {
  const plant::Motorcycle m(plant::kit_rev2());
  const RobotProfile p = kit();
  const lti::StateSpace full = plant::full_state_model(m.linearize());
  const Matrix Q = Eigen::Vector3d(100.0, 0.25, 1e-5).asDiagonal();
  const Matrix K = design::dlqr(sim::zoh_model(full, 0.01), Q, Matrix::Constant(1, 1, 0.0069)).K;
  const RobotController c(design::realize_state_feedback(K, 0.01, "dlqr"), 12.0);
  ExperimentLogOptions o;
  o.kind = ExperimentKind::kBalance;
  o.theta0 = 1 * kDeg;
  const ExperimentLog log = simulate_experiment(m, p, o, &c);
  EXPECT_EQ(log.end, "finished");
  EXPECT_EQ(log.ticks, 2001);
  const std::vector<Line> lines = lines_of(log.text);
  EXPECT_EQ(lines[0].duty, 0);  // the soft start's limit is 0 V at tick 0
  for (std::size_t k = 0; k < 10; ++k)
    EXPECT_LE(std::llabs(lines[k].duty), static_cast<long long>(10 * k)) << k;
  for (const Line& l : lines) EXPECT_LT(std::llabs(l.tilt), 5 * 16);  // it balances
  o.plan.balance_excitation_v = 0;
  const std::vector<Line> quiet = lines_of(simulate_experiment(m, p, o, &c).text);
  // The same noise without the excitation: the duty differs at most ticks.
  long differ = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) differ += lines[k].duty != quiet[k].duty;
  EXPECT_GT(differ, 500);
  EXPECT_THROW(simulate_experiment(m, p, o), InvalidArgument);  // no controller
}

TEST(ExperimentLog, RejectsWhatTheFirmwareCannotLog) {
  const plant::Motorcycle m(plant::kit_rev2());
  ExperimentLogOptions o;
  o.kind = ExperimentKind::kRelease;
  EXPECT_THROW(simulate_experiment(m, ideal_profile(12.0, 0.01), o), InvalidArgument);
  RobotProfile p = kit();
  p.sensors.tilt_resolution_deg = 0.1;
  EXPECT_THROW(simulate_experiment(m, p, o), InvalidArgument);
  p = kit();
  p.duty_steps = 255;
  EXPECT_THROW(simulate_experiment(m, p, o), InvalidArgument);
  o.theta0 = 6 * kDeg;  // beyond the 5° the firmware arms at
  EXPECT_THROW(simulate_experiment(m, kit(), o), InvalidArgument);
  o.theta0 = 0;
  o.kind = ExperimentKind::kNone;
  EXPECT_THROW(simulate_experiment(m, kit(), o), InvalidArgument);
}

}  // namespace
}  // namespace motobalance::robot
