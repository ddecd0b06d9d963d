#pragma once
// Registers the live-equilibration benchmarks (LiveBenchmarks.cpp), which drive sinew_gui's
// LiveEquilibrator and MainWindow.
namespace sinew::bench {
void registerLiveBenchmarks();
// Destroys the QApplication they made, if any (call before main returns).
void finishLiveBenchmarks();
}  // namespace sinew::bench
