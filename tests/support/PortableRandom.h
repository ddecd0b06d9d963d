#pragma once
// Portable uniform numbers for tests that draw random problems (std::uniform_real_distribution
// differs between standard libraries, so the same seed would give other problems elsewhere).
#include <cstdint>
#include <random>

namespace sinew::testing {

struct Random {
    std::mt19937 engine;
    explicit Random(std::uint32_t seed) : engine(seed) {}
    double uniform(double lo = 0, double hi = 1) {
        return lo + (hi - lo) * (static_cast<double>(engine()) / 4294967296.0);
    }
    int below(int n) { return static_cast<int>(engine() % static_cast<std::uint32_t>(n)); }
};

}  // namespace sinew::testing
