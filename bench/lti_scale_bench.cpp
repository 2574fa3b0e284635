// Benchmarks of `motobalance model`'s analysis on dense models of n = 50, 100, 200 states
// (run: build/bench/motobalance_bench --benchmark_filter=Scale).
// Baseline in the same run: BM_ScaleEigenvalues, the eigenvalues (LAPACK dgeev) of the same A.
// Each analysis benchmark also reports `x_eig`, its time per iteration divided by the best of
// five baseline runs measured just before it, so the ratio holds on a loaded machine too.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "motobalance/analysis/controllability.hpp"
#include "motobalance/core/eig.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/zeros.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/study/model_analysis.hpp"

namespace {

using namespace motobalance;
using Clock = std::chrono::steady_clock;

// A dense SISO model with entries N(0, 1) (A scaled by 1/sqrt(n): eigenvalues in the unit disc),
// the shape of a `[model]` robot file of n states.
plant::LinearMatrices dense_model(Eigen::Index n) {
  std::mt19937 gen(12345u + static_cast<unsigned>(n));
  std::normal_distribution<double> normal(0.0, 1.0);
  auto fill = [&](Eigen::Index r, Eigen::Index c, double scale) {
    Matrix M(r, c);
    for (Eigen::Index j = 0; j < c; ++j)
      for (Eigen::Index i = 0; i < r; ++i) M(i, j) = scale * normal(gen);
    return M;
  };
  plant::LinearMatrices m;
  m.A = fill(n, n, 1.0 / std::sqrt(static_cast<double>(n)));
  m.B = fill(n, 1, 1.0);
  m.C = fill(1, n, 1.0);
  m.D = Matrix::Zero(1, 1);
  m.F = Matrix::Zero(n, 1);
  return m;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double baseline_seconds(const Matrix& A) {
  double best = 1e300;
  for (int k = 0; k < 5; ++k) {
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(eigenvalues(A));
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

// Runs `work` in the benchmark loop and reports its mean time over the baseline as `x_eig`.
template <class Work>
void run_against_baseline(benchmark::State& state, const Matrix& A, Work work) {
  const double base = baseline_seconds(A);
  double total = 0.0;
  std::int64_t count = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    work();
    total += seconds_since(t0);
    ++count;
  }
  state.counters["x_eig"] = count > 0 ? total / static_cast<double>(count) / base : 0.0;
}

void BM_ScaleEigenvalues(benchmark::State& state) {
  const Matrix A = dense_model(state.range(0)).A;
  for (auto _ : state) benchmark::DoNotOptimize(eigenvalues(A));
}
BENCHMARK(BM_ScaleEigenvalues)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

// Everything `motobalance model` computes (tf, zpk, poles, zeros, dcgain, ctrb/obsv and ranks).
void BM_ScaleModelAnalysis(benchmark::State& state) {
  plant::RobotSource source;
  source.matrices = dense_model(state.range(0));
  source.name = "dense";
  run_against_baseline(state, source.matrices->A, [&] {
    benchmark::DoNotOptimize(study::analyze_model(source, study::RootLocusPolicy::kSkip));
  });
}
BENCHMARK(BM_ScaleModelAnalysis)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_ScaleZpk(benchmark::State& state) {
  const plant::LinearMatrices m = dense_model(state.range(0));
  const lti::StateSpace sys(m.A, m.B, m.C, m.D);
  run_against_baseline(state, m.A, [&] { benchmark::DoNotOptimize(lti::zpk(sys)); });
}
BENCHMARK(BM_ScaleZpk)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_ScaleInvariantZeros(benchmark::State& state) {
  const plant::LinearMatrices m = dense_model(state.range(0));
  run_against_baseline(state, m.A,
                       [&] { benchmark::DoNotOptimize(lti::invariant_zeros(m.A, m.B, m.C, m.D)); });
}
BENCHMARK(BM_ScaleInvariantZeros)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_ScaleCtrbRank(benchmark::State& state) {
  const plant::LinearMatrices m = dense_model(state.range(0));
  run_against_baseline(state, m.A,
                       [&] { benchmark::DoNotOptimize(analysis::rank(analysis::ctrb(m.A, m.B))); });
}
BENCHMARK(BM_ScaleCtrbRank)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace
