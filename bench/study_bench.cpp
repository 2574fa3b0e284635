// Benchmarks of the thesis study and its building blocks (run: build/bench/motobalance_bench).
// Baseline in the same run: BM_Eigenvalues3x3, the cost of one 3x3 eigen-decomposition.
#include <benchmark/benchmark.h>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/plant/motorcycle.hpp"
#include "motobalance/study/reproduction.hpp"

namespace {

using namespace motobalance;

void BM_Eigenvalues3x3(benchmark::State& state) {
  const Matrix A = plant::Motorcycle(plant::kit_rev2()).linearize().A;
  for (auto _ : state) {
    Eigen::EigenSolver<Matrix> es(A, false);
    benchmark::DoNotOptimize(es.eigenvalues());
  }
}
BENCHMARK(BM_Eigenvalues3x3);

void BM_Ss2Tf(benchmark::State& state) {
  const auto sys = plant::plant_model(plant::Motorcycle(plant::kit_rev2()).linearize());
  for (auto _ : state) benchmark::DoNotOptimize(lti::tf(sys));
}
BENCHMARK(BM_Ss2Tf);

void BM_AnalyzeModel(benchmark::State& state) {
  const auto robot = plant::builtin_robot();
  for (auto _ : state) benchmark::DoNotOptimize(study::analyze_model(robot));
}
BENCHMARK(BM_AnalyzeModel)->Unit(benchmark::kMicrosecond);

void BM_ReproduceStudyNoFigures(benchmark::State& state) {
  const auto robot = plant::builtin_robot();
  const auto text = study::builtin_thesis_study();
  for (auto _ : state) benchmark::DoNotOptimize(study::reproduce(robot, text, "built-in"));
}
BENCHMARK(BM_ReproduceStudyNoFigures)->Unit(benchmark::kMillisecond);

}  // namespace

#include "motobalance/design/lqr.hpp"
#include "motobalance/design/place.hpp"
#include "motobalance/sim/response.hpp"

namespace {

void BM_Lqr(benchmark::State& state) {
  const auto m = plant::Motorcycle(plant::kit_rev2()).linearize();
  const Matrix Q = Matrix::Identity(3, 3), R = Matrix::Constant(1, 1, 0.01);
  for (auto _ : state) benchmark::DoNotOptimize(design::lqr(m.A, m.B, Q, R));
}
BENCHMARK(BM_Lqr)->Unit(benchmark::kMicrosecond);

void BM_Place(benchmark::State& state) {
  const auto m = plant::Motorcycle(plant::kit_rev2()).linearize();
  CVector p(3);
  p << -60.0, -30.0, -20.0;
  for (auto _ : state) benchmark::DoNotOptimize(design::place(m.A, m.B, p));
}
BENCHMARK(BM_Place)->Unit(benchmark::kMicrosecond);

void BM_Impulse5s(benchmark::State& state) {
  const auto m = plant::Motorcycle(plant::kit_rev2()).linearize();
  CVector p(3);
  p << -60.0, -30.0, -20.0;
  const Matrix K = design::place(m.A, m.B, p).K;
  const lti::StateSpace cl(m.A - m.B * K, m.B, Matrix::Identity(3, 3), Matrix::Zero(3, 1));
  for (auto _ : state) benchmark::DoNotOptimize(sim::impulse(cl, 5.0, 0.01));
}
BENCHMARK(BM_Impulse5s)->Unit(benchmark::kMicrosecond);

}  // namespace
