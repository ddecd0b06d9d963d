#pragma once
// The studies' worker pool (stability atlas, activation patterns): one Simulation per
// thread, since a Simulation's State is not shared, and each index done once by whichever
// worker is free. The results do not depend on the number of threads as long as a job's
// answer depends only on its index and its Simulation's model.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "sinew/dynamics/Simulation.h"
#include "sinew/model/Model.h"

namespace sinew::analysis {

class SimulationPool {
public:
    // `first` is the caller's Simulation of `model`; up to `threads` - 1 more are built
    // (0: one per core; never more than `jobs`, nor 256). `configure` is applied to each new
    // one so that it matches `first` (e.g. perturbations switched off).
    SimulationPool(const model::Model& model, std::unique_ptr<dynamics::Simulation> first,
                   int threads, std::size_t jobs,
                   const std::function<void(dynamics::Simulation&)>& configure = {});

    // The Simulations actually built: fewer than asked when building one failed.
    [[nodiscard]] int threads() const { return static_cast<int>(sims_.size()); }
    dynamics::Simulation& first() { return *sims_.front(); }

    // Runs job(sim, i) for every i below `jobs`, the first worker on the calling thread.
    // Stops taking new indices once *stop is set. done(i) runs after each job, one at a time
    // (under a lock), in the order the jobs finish.
    void run(std::size_t jobs, const std::atomic<bool>* stop,
             const std::function<void(dynamics::Simulation&, std::size_t)>& job,
             const std::function<void(std::size_t)>& done = {});

private:
    std::vector<std::unique_ptr<dynamics::Simulation>> sims_;
};

}  // namespace sinew::analysis
