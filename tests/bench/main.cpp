// sinew_bench: the Sinew benchmarks (Google Benchmark). Every Google Benchmark flag works
// (--benchmark_filter=..., --benchmark_format=json); besides those:
//   --table        print one plain-text table at the end (tools/bench.sh uses this)
//   --history=FILE with --table: show each figure of the last run kept in FILE where it
//                  changed, and keep this run's there (tools/bench.sh: build/bench-history.tsv)
//   --full-chains  simulate the 100-link chain a whole model second with the explicit
//                  integrator too (about 5 minutes) instead of 0.01 s
//   --mujoco       only the MuJoCo-beside-Sinew comparison (MujocoComparison.h); --table
//                  without --benchmark_filter prints it after the table too
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "BenchModels.h"
#include "MujocoComparison.h"
#include "Benchmarks.h"
#include "LiveBenchmarks.h"
#include "ProcessBenchmarks.h"
#include "TableReporter.h"

int main(int argc, char** argv) {
    bool table = false, fullChains = false, mujoco = false, filtered = false;
    std::string history;
    std::vector<char*> args;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--table") == 0) table = true;
        else if (std::strncmp(argv[i], "--history=", 10) == 0) history = argv[i] + 10;
        else if (std::strcmp(argv[i], "--full-chains") == 0) fullChains = true;
        else if (std::strcmp(argv[i], "--mujoco") == 0) mujoco = true;
        else {
            filtered = filtered || std::strncmp(argv[i], "--benchmark_filter", 18) == 0;
            args.push_back(argv[i]);
        }
    }
    int count = static_cast<int>(args.size());
    benchmark::Initialize(&count, args.data());
    if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 2;

    // Radau5 too, although the rule runs Dormand-Prince on this model without muscles: what
    // the implicit method costs where nothing is stiff.
    const std::vector<std::string> integrators = {"RungeKuttaMerson", "RungeKuttaFehlberg78",
                                                  "DormandPrince54", "Radau5"};
    if (mujoco) {
        sinew::bench::compareWithMujoco(std::cout, integrators);
        return 0;
    }
    std::string error;
    if (!sinew::bench::prepareModels(&error)) {
        std::cerr << "sinew_bench: " << error << "\n";
        sinew::bench::removeModels();
        return 1;
    }
    sinew::bench::registerBenchmarks(fullChains);
    sinew::bench::registerProcessBenchmarks();
    if (table) {
        sinew::bench::TableReporter reporter(history);
        benchmark::RunSpecifiedBenchmarks(&reporter);
        if (!filtered) sinew::bench::compareWithMujoco(std::cout, integrators);
    } else {
        benchmark::RunSpecifiedBenchmarks();
    }
    sinew::bench::finishLiveBenchmarks();
    benchmark::Shutdown();
    sinew::bench::removeModels();
    return 0;
}
