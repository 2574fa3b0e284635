// study::analyze_model of a dense seeded random SISO [model], n = 10..200, with and without its
// root locus. Without it is what `motobalance model`, `design` and `simulate` compute (a 200-state
// `design lqr` spent 90 s here in the root locus, which only the report's figures draw); with it,
// what `reproduce` computes for its figures: one eigenvalue problem per gain.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "motobalance/core/blas_threads.hpp"
#include "motobalance/study/model_analysis.hpp"

namespace {

using namespace motobalance;

const bool kSingleThreadedBlas = set_blas_threads(1);

// A = N(0, 1/n) - 2 I (eigenvalues of order 1, stable), B, C entries N(0, 1), D = 0.
plant::RobotSource random_model(Eigen::Index n) {
  std::mt19937 gen(static_cast<unsigned>(n));
  std::normal_distribution<double> dist(0.0, 1.0);
  const auto random = [&](Eigen::Index r, Eigen::Index c, double s) {
    Matrix M(r, c);
    for (Eigen::Index j = 0; j < c; ++j)
      for (Eigen::Index i = 0; i < r; ++i) M(i, j) = s * dist(gen);
    return M;
  };
  plant::RobotSource s;
  s.name = s.origin = "random";
  const Matrix A = random(n, n, 1.0 / std::sqrt(static_cast<double>(n))) - 2.0 * Matrix::Identity(n, n);
  s.matrices =
      plant::LinearMatrices{A, random(n, 1, 1.0), random(1, n, 1.0), Matrix::Zero(1, 1), Matrix::Zero(n, 0)};
  return s;
}

void analyze(benchmark::State& state, study::RootLocusPolicy policy) {
  (void)kSingleThreadedBlas;
  const plant::RobotSource s = random_model(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(study::analyze_model(s, policy));
}

void BM_AnalyzeModel(benchmark::State& state) { analyze(state, study::RootLocusPolicy::kSkip); }
BENCHMARK(BM_AnalyzeModel)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_AnalyzeModelWithRootLocus(benchmark::State& state) {
  analyze(state, study::RootLocusPolicy::kCompute);
}
BENCHMARK(BM_AnalyzeModelWithRootLocus)->Arg(10)->Arg(25)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
