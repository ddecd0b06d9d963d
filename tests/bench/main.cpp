// sinew_bench: the Sinew benchmarks (Google Benchmark). Every Google Benchmark flag works
// (--benchmark_filter=..., --benchmark_format=json); besides those:
//   --table        print one plain-text table at the end (tools/bench.sh uses this)
//   --full-chains  simulate the 100-link chain a whole model second with the explicit
//                  integrator too (about 5 minutes) instead of 0.01 s
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "BenchModels.h"
#include "Benchmarks.h"
#include "TableReporter.h"

int main(int argc, char** argv) {
    bool table = false, fullChains = false;
    std::vector<char*> args;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--table") == 0) table = true;
        else if (std::strcmp(argv[i], "--full-chains") == 0) fullChains = true;
        else args.push_back(argv[i]);
    }
    int count = static_cast<int>(args.size());
    benchmark::Initialize(&count, args.data());
    if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 2;

    std::string error;
    if (!sinew::bench::prepareModels(&error)) {
        std::cerr << "sinew_bench: " << error << "\n";
        sinew::bench::removeModels();
        return 1;
    }
    sinew::bench::registerBenchmarks(fullChains);
    if (table) {
        sinew::bench::TableReporter reporter;
        benchmark::RunSpecifiedBenchmarks(&reporter);
    } else {
        benchmark::RunSpecifiedBenchmarks();
    }
    benchmark::Shutdown();
    sinew::bench::removeModels();
    return 0;
}
