// Timing of the analysis layer (Google Benchmark; not run by ctest):
//   ./build/tests/analysis_bench
// The ten-muscle model of the seed at 20 deg per joint, and a 100-link chain with 200
// muscles: equilibrate, stability, both; and the bare Ipopt solve of the ten-muscle QP.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "AnalysisModels.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Simulation.h"

using namespace sinew;
using namespace sinew::analysis;
using namespace sinew::testing;

namespace {

model::Model tenMuscles() {
    static const model::Model m = shippedAt(20);
    return m;
}

model::Model chain100() {
    static const model::Model m = muscleChain(100, 1.0);
    return m;
}

void equilibrateAndStability(benchmark::State& state, const model::Model& m, bool eq, bool stab) {
    for (auto _ : state) {
        state.PauseTiming();
        dynamics::Simulation sim(m);
        state.ResumeTiming();
        if (eq) {
            auto r = equilibrate(sim);
            if (!r.solved()) state.SkipWithError(r.message.c_str());
            benchmark::DoNotOptimize(r);
        }
        if (stab) {
            auto s = analyzeStability(sim);
            benchmark::DoNotOptimize(s);
        }
    }
}

void BM_TenMuscles_Equilibrate(benchmark::State& s) { equilibrateAndStability(s, tenMuscles(), true, false); }
void BM_TenMuscles_Stability(benchmark::State& s) { equilibrateAndStability(s, tenMuscles(), false, true); }
void BM_TenMuscles_EquilibrateAndStability(benchmark::State& s) { equilibrateAndStability(s, tenMuscles(), true, true); }
void BM_Chain100_Equilibrate(benchmark::State& s) { equilibrateAndStability(s, chain100(), true, false); }
void BM_Chain100_Stability(benchmark::State& s) { equilibrateAndStability(s, chain100(), false, true); }
void BM_Chain100_EquilibrateAndStability(benchmark::State& s) { equilibrateAndStability(s, chain100(), true, true); }

// The QP alone (built once): Ipopt's share of the ten-muscle equilibration.
void BM_TenMuscles_IpoptSolveOnly(benchmark::State& state) {
    dynamics::Simulation sim(tenMuscles());
    EquilibrationResult r;
    const QuadraticProgram qp = buildEquilibrationProblem(sim, {}, r);
    for (auto _ : state) benchmark::DoNotOptimize(solveQuadraticProgram(qp));
}

// Ipopt's floor: a QP with one variable and one equality row (x = 1, 0 <= x <= 2).
void BM_Ipopt_OneVariableQp(benchmark::State& state) {
    QuadraticProgram qp;
    qp.Q = Eigen::MatrixXd::Identity(1, 1);
    qp.c = Eigen::VectorXd::Zero(1);
    qp.Aeq = Eigen::MatrixXd::Ones(1, 1);
    qp.beq = Eigen::VectorXd::Ones(1);
    qp.lb = Eigen::VectorXd::Zero(1);
    qp.ub = Eigen::VectorXd::Constant(1, 2.0);
    for (auto _ : state) benchmark::DoNotOptimize(solveQuadraticProgram(qp));
}

void BM_TenMuscles_BuildProblemOnly(benchmark::State& state) {
    dynamics::Simulation sim(tenMuscles());
    for (auto _ : state) {
        EquilibrationResult r;
        benchmark::DoNotOptimize(buildEquilibrationProblem(sim, {}, r));
    }
}

}  // namespace

BENCHMARK(BM_TenMuscles_Equilibrate)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TenMuscles_Stability)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TenMuscles_EquilibrateAndStability)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TenMuscles_IpoptSolveOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TenMuscles_BuildProblemOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Ipopt_OneVariableQp)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Chain100_Equilibrate)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Chain100_Stability)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Chain100_EquilibrateAndStability)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
