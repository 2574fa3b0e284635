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

// The whole study as `reproduce --no-figures` runs it, with the Ts_max searches on 1 or 2 threads
// (the argument); wall time, since the searches run on worker threads.
void BM_ReproduceStudyNoFigures(benchmark::State& state) {
  const auto robot = plant::builtin_robot();
  const auto text = study::builtin_thesis_study();
  study::ReproduceOptions o;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(study::reproduce(robot, text, "built-in", o));
}
BENCHMARK(BM_ReproduceStudyNoFigures)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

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

#include "motobalance/design/redesign.hpp"
#include "motobalance/lti/c2d.hpp"
#include "motobalance/sim/sampled_data.hpp"

namespace {

const lti::StateSpace& kit_plant() {
  static const lti::StateSpace P = plant::plant_model(plant::Motorcycle(plant::kit_rev2()).linearize());
  return P;
}

Matrix kit_lqr_gain() {
  const auto m = plant::Motorcycle(plant::kit_rev2()).linearize();
  return design::lqr(m.A, m.B, Matrix::Identity(3, 3), Matrix::Constant(1, 1, 0.01)).K;
}

void BM_C2dZoh(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(lti::c2d(kit_plant(), 0.01, lti::C2dMethod::kZoh));
}
BENCHMARK(BM_C2dZoh)->Unit(benchmark::kMicrosecond);

void BM_Dlqr(benchmark::State& state) {
  const Matrix Q = Matrix::Identity(3, 3), R = Matrix::Constant(1, 1, 0.01);
  for (auto _ : state) benchmark::DoNotOptimize(design::redesign_lqr(kit_plant(), Q, R, 0.01));
}
BENCHMARK(BM_Dlqr)->Unit(benchmark::kMicrosecond);

void BM_SampledStateFeedback(benchmark::State& state) {
  const Matrix K = kit_lqr_gain();
  for (auto _ : state) benchmark::DoNotOptimize(sim::sampled_state_feedback(kit_plant(), K, 0.01));
}
BENCHMARK(BM_SampledStateFeedback)->Unit(benchmark::kMicrosecond);

void BM_TsMaxStateFeedback(benchmark::State& state) {
  const Matrix K = kit_lqr_gain();
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim::ts_max(
        [&](double Ts) { return sim::sampled_state_feedback(kit_plant(), K, Ts).spectral_radius; }));
  }
}
BENCHMARK(BM_TsMaxStateFeedback)->Unit(benchmark::kMicrosecond);

// The same search from a bare verdict (stable or not): the final bracket bisected, the baseline of
// the regula falsi above.
void BM_TsMaxStateFeedbackBisection(benchmark::State& state) {
  const Matrix K = kit_lqr_gain();
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim::ts_max(std::function<analysis::Stability(double)>(
        [&](double Ts) { return sim::sampled_state_feedback(kit_plant(), K, Ts).stability; })));
  }
}
BENCHMARK(BM_TsMaxStateFeedbackBisection)->Unit(benchmark::kMicrosecond);

// The digital chapter alone: every design's sampled loops, Ts_max (with and without delay) and redesign.
void BM_DigitalAllDesigns(benchmark::State& state) {
  const study::Reproduction r =
      study::reproduce(plant::builtin_robot(), study::builtin_thesis_study(), "built-in");
  for (auto _ : state) {
    std::map<std::string, study::DigitalResult> done;
    for (const auto& d : r.designs)
      done.emplace(d.spec.id, study::digital_implementation(d, r.model, done, r.ts, r.ts_max_options));
    benchmark::DoNotOptimize(done);
  }
}
BENCHMARK(BM_DigitalAllDesigns)->Unit(benchmark::kMillisecond);

}  // namespace
