// QP solve times on IK-shaped problems (the generator of `duet bench qp`): cold, warm (g, l, u, lb,
// ub drift; also with the caller saying so, Changes::vectors_only) and drift (H and C drift too).
// The reference in the same run: an Eigen LLT of H.

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include "qp_file.hpp"

namespace {

using duet::app::IkShapedQp;

void BM_QpReferenceLlt(benchmark::State& state) {
  IkShapedQp gen(1);
  Eigen::LLT<duet::MatrixXd> llt(IkShapedQp::kN);
  duet::VectorXd x(IkShapedQp::kN);
  for (auto _ : state) {
    llt.compute(gen.problem().H);
    x = llt.solve(gen.problem().g);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_QpReferenceLlt);

void BM_QpCold(benchmark::State& state) {
  std::vector<IkShapedQp> problems;
  for (int k = 0; k < 64; ++k) problems.emplace_back(static_cast<std::uint64_t>(k + 1));
  duet::qp::Solver solver(IkShapedQp::kN, IkShapedQp::kRows);
  std::size_t k = 0;
  for (auto _ : state) {
    solver.reset();
    benchmark::DoNotOptimize(solver.solve(problems[k++ % problems.size()].problem()).objective);
  }
}
BENCHMARK(BM_QpCold);

void sequence(benchmark::State& state, bool drift, duet::qp::Solver::Changes changes) {
  IkShapedQp gen(1);
  duet::qp::Solver solver(IkShapedQp::kN, IkShapedQp::kRows);
  solver.solve(gen.problem());  // the first solve is cold
  for (auto _ : state) {
    state.PauseTiming();
    gen.step(drift);
    state.ResumeTiming();
    benchmark::DoNotOptimize(solver.solve(gen.problem(), changes).objective);
  }
}
using Changes = duet::qp::Solver::Changes;
void BM_QpWarm(benchmark::State& state) { sequence(state, false, Changes::detect); }
// the caller says only g, l, u, lb, ub moved: no comparison of H and C
void BM_QpWarmVectorsOnly(benchmark::State& state) { sequence(state, false, Changes::vectors_only); }
void BM_QpDrift(benchmark::State& state) { sequence(state, true, Changes::detect); }
BENCHMARK(BM_QpWarm)->Iterations(1000);
BENCHMARK(BM_QpWarmVectorsOnly)->Iterations(1000);
BENCHMARK(BM_QpDrift)->Iterations(1000);

}  // namespace
