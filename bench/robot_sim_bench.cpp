// Benchmarks of the simulated robot: nonlinear plant steps (RK4) per second, and closed-loop
// samples (sensors + a float state-feedback controller + the RK4 steps of one sample) per second
// under the ideal and kit profiles. Items processed = plant steps or samples.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "motobalance/design/lqr.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/robot_sim.hpp"

namespace {

using namespace motobalance;

// u = sat(-K y) in float with an LQR gain of the kit (Q = diag(100, 1, 1e-4), R = 1).
struct Feedback {
  float K[3] = {0, 0, 0};
  void reset(const float*) {}
  float step(const float* y) { return std::clamp(-(K[0] * y[0] + K[1] * y[1] + K[2] * y[2]), -12.0f, 12.0f); }
};

void BM_RobotPlantRk4Step(benchmark::State& state) {
  const robot::RobotPlant plant{plant::Motorcycle(plant::kit_rev2())};
  robot::RobotState x{0.01, 0.0, 0.0, 0.0};
  for (auto _ : state) {
    plant.rk4_step(x, 0.5 - 50.0 * x.theta, 5e-4);  // a stabilizing law keeps the state bounded
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RobotPlantRk4Step);

void closed_loop(benchmark::State& state, const robot::RobotProfile& profile) {
  const plant::Motorcycle m(plant::kit_rev2());
  const plant::LinearMatrices lm = m.linearize();
  Matrix Q = Matrix::Zero(3, 3);
  Q.diagonal() << 100.0, 1.0, 1e-4;
  const Matrix K = design::lqr(lm.A, lm.B, Q, Matrix::Identity(1, 1)).K;
  Feedback c;
  for (int i = 0; i < 3; ++i) c.K[i] = static_cast<float>(K(0, i));
  const double horizon = 10.0;
  long samples = 0;
  for (auto _ : state) {
    const robot::RobotRun run =
        robot::simulate_robot(m, profile, c, Eigen::Vector3d(0.035, 0, 0), horizon, 1);
    if (run.summary.outcome == robot::RobotOutcome::kFell) state.SkipWithError("the robot fell");
    benchmark::DoNotOptimize(run.summary.max_abs_theta);
    samples += std::lround(std::min(run.summary.duration, horizon) / profile.ts);
  }
  state.SetItemsProcessed(samples);
}

void BM_RobotClosedLoopIdeal(benchmark::State& state) {
  closed_loop(state, robot::ideal_profile(12.0, 0.01));
}
BENCHMARK(BM_RobotClosedLoopIdeal)->Unit(benchmark::kMillisecond);

void BM_RobotClosedLoopKit(benchmark::State& state) {
  closed_loop(state, robot::kit_profile(plant::kit_hardware(), 12.0, 0.01));
}
BENCHMARK(BM_RobotClosedLoopKit)->Unit(benchmark::kMillisecond);

}  // namespace
