// Benchmarks of the batched robot and of the Monte Carlo: RK4 plant steps per second, robot by
// robot (RobotPlant) and lanes-at-a-time (RobotBatch); closed-loop samples per second in the batch
// with each kernel; and the Monte Carlo of issue 10 (10^4 robots x 10 s, saturated state feedback
// at 100 Hz, RK4 with Ts/20, parameters ±20 %, leans within ±2°) on 1 and 2 threads: the ideal
// profile by both paths on the same 10^4 robots in one run (batched and robot by robot), and the
// kit profile (robot by robot only) on 10^3. Every Monte Carlo reports ms per 10^4 robots, wall
// and CPU, so that the rows compare directly. Its peer in NumPy is bench/numpy/monte_carlo_peer.py
// (run it as a separate process; this program does not need it).
#include <benchmark/benchmark.h>
#include <time.h>

#include <chrono>
#include <string>

#include "motobalance/design/lqr.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/robot/monte_carlo.hpp"

namespace {

using namespace motobalance;

// The LQR of the nominal kit (Q = diag(100, 1, 1e-4), R = 1) as the robot runs it.
embedded::StateFeedback<float, 3> kit_lqr() {
  const plant::LinearMatrices lm = plant::Motorcycle(plant::kit_rev2()).linearize();
  Matrix Q = Matrix::Zero(3, 3);
  Q.diagonal() << 100.0, 1.0, 1e-4;
  const Matrix K = design::lqr(lm.A, lm.B, Q, Matrix::Identity(1, 1)).K;
  embedded::StateFeedback<float, 3>::Params p{};
  for (int i = 0; i < 3; ++i) p.K[i] = static_cast<float>(K(0, i));
  p.v_max = 12.0f;
  return embedded::StateFeedback<float, 3>(p);
}

void BM_BatchPlantRk4Step(benchmark::State& state) {
  const plant::Motorcycle m(plant::kit_rev2());
  robot::RobotBatch batch(robot::ideal_profile(12.0, 0.01), 1.0);
  batch.add(m, Eigen::Vector3d(0.01, 0, 0));
  robot::RobotBatch::Lanes x{};
  double V[robot::RobotBatch::kWidth];
  for (int j = 0; j < robot::RobotBatch::kWidth; ++j) x.theta[j] = 0.01 + 1e-4 * j;
  for (auto _ : state) {
    for (int j = 0; j < robot::RobotBatch::kWidth; ++j) V[j] = 0.5 - 50.0 * x.theta[j];  // keeps it bounded
    batch.rk4_step(x, V, 5e-4);
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations() * robot::RobotBatch::kWidth);
}
BENCHMARK(BM_BatchPlantRk4Step);

// CPU time of the whole process (every thread), for the per-robot figures of the Monte Carlo: the
// machine is shared, so wall time measures the other load as much as the program.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Closed-loop samples (controller + 20 RK4 steps) of 64 robots from 2° for 10 s, with each kernel
// the processor runs (0 baseline, 1 AVX2, 2 AVX-512; the default is the widest, see the label).
void BM_BatchClosedLoopIdeal(benchmark::State& state) {
  const auto kernel = static_cast<robot::RobotBatch::Kernel>(state.range(0));
  if (!robot::RobotBatch::has_kernel(kernel)) {
    state.SkipWithError("the processor does not run this kernel");
    for (auto _ : state) {
    }
    return;
  }
  const plant::Motorcycle m(plant::kit_rev2());
  robot::RobotBatch batch(robot::ideal_profile(12.0, 0.01), 10.0);
  for (int j = 0; j < robot::RobotBatch::kWidth; ++j) batch.add(m, Eigen::Vector3d(0.035 - 1e-4 * j, 0, 0));
  batch.use_kernel(kernel);
  const embedded::StateFeedback<float, 3> law = kit_lqr();
  const double cpu_start = process_cpu_seconds();
  for (auto _ : state) {
    const std::vector<robot::RobotSummary> s = batch.run(law);
    if (s[0].outcome == robot::RobotOutcome::kFell) state.SkipWithError("the robot fell");
    benchmark::DoNotOptimize(s.data());
  }
  // As the Monte Carlo's rows: CPU ms per 10^4 robots of 10 s.
  state.counters["cpu_ms_per_1e4"] = 1e3 * (process_cpu_seconds() - cpu_start) * 1e4 /
                                     (static_cast<double>(state.iterations()) * robot::RobotBatch::kWidth);
  state.SetItemsProcessed(state.iterations() * 1000 * robot::RobotBatch::kWidth);
  state.SetLabel(kernel == robot::RobotBatch::best_kernel()
                     ? std::string(robot::RobotBatch::kernel_name(kernel)) + " (default)"
                     : robot::RobotBatch::kernel_name(kernel));
}
BENCHMARK(BM_BatchClosedLoopIdeal)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("kernel")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// Both paths report ms per 10^4 robots, wall and CPU (all threads), so that they compare directly
// whatever the number of robots.
void monte_carlo(benchmark::State& state, const robot::RobotProfile& profile, long robots, bool batched) {
  robot::MonteCarloOptions o;
  o.robots = robots;
  o.spread = 0.2;
  o.horizon = 10.0;
  o.threads = static_cast<int>(state.range(0));
  o.batched = batched;
  const embedded::StateFeedback<float, 3> law = kit_lqr();
  double fraction = 0, wall = 0, cpu = 0;
  bool ran_batched = false;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_seconds();
    const robot::MonteCarloResult r = robot::monte_carlo(plant::kit_rev2(), profile, law, o);
    cpu += process_cpu_seconds() - cpu_start;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fraction = r.balanced_fraction;
    ran_batched = r.batched;
    benchmark::DoNotOptimize(r.balanced);
  }
  const double per_1e4 = 1e3 * 1e4 / (static_cast<double>(state.iterations()) * static_cast<double>(robots));
  state.counters["balanced"] = fraction;
  state.counters["wall_ms_per_1e4"] = wall * per_1e4;
  state.counters["cpu_ms_per_1e4"] = cpu * per_1e4;
  state.SetItemsProcessed(state.iterations() * robots);
  state.SetLabel(ran_batched ? std::string("batched, ") +
                                   robot::RobotBatch::kernel_name(robot::RobotBatch::best_kernel())
                             : std::string("robot by robot"));
}

// The Monte Carlo (10^4 robots, ideal profile) by both paths in one run, batched (path 1,
// the default) and robot by robot (path 0, simulate_robot), on 1 and 2 threads.
void BM_MonteCarloIdeal(benchmark::State& state) {
  monte_carlo(state, robot::ideal_profile(12.0, 0.01), 10000, state.range(1) != 0);
}
BENCHMARK(BM_MonteCarloIdeal)
    ->ArgsProduct({{1, 2}, {1, 0}})
    ->ArgNames({"threads", "batched"})
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// The kit profile (sensors, delay, duty steps: robot by robot), 10^3 robots.
void BM_MonteCarloKit(benchmark::State& state) {
  monte_carlo(state, robot::kit_profile(plant::kit_hardware(), 12.0, 0.01), 1000, true);
}
BENCHMARK(BM_MonteCarloKit)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
