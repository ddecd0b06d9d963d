#pragma once
// Prints every benchmark as one row of a plain-text table (name, wall time per run, the
// real-time factor of simulations, the frame rate of renders, the figure of the previous
// run where it changed, the target and whether it is met), then the growth exponents with
// N fitted over the chains, and the machine it ran on. Progress goes to stderr while the
// benchmarks run.
#include <benchmark/benchmark.h>

#include <string>
#include <utility>
#include <vector>

namespace sinew::bench {

class TableReporter : public benchmark::BenchmarkReporter {
public:
    // history: a file of the figures of earlier runs on this machine (tab-separated name,
    // ms, RTF), read for the previous column and updated with this run's; "" for none.
    explicit TableReporter(std::string history = {}) : history_(std::move(history)) {}
    bool ReportContext(const Context& context) override;
    void ReportRuns(const std::vector<Run>& runs) override;
    void Finalize() override;

private:
    struct Row {
        std::string name;
        double ms = 0;       // wall time per iteration
        long iterations = 0;
        double rtf = -1;     // simulations
        double modelSeconds = 0;
        double fps = -1;     // renders
        std::string error;
    };
    std::vector<Row> rows_;
    std::string loadBefore_;
    std::string history_;
};

// "Intel(R) Xeon(R) ... ", from /proc/cpuinfo.
std::string cpuModel();
// "15.6 GiB", from /proc/meminfo.
std::string memoryTotal();
// The three load averages, from /proc/loadavg.
std::string loadAverage();

}  // namespace sinew::bench
