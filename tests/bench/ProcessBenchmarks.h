#pragma once
// Registers the whole-process benchmarks (ProcessBenchmarks.cpp): what a user waits for
// from the shell, start-up included.
namespace sinew::bench {
void registerProcessBenchmarks();
}  // namespace sinew::bench
