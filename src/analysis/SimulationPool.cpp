#include "SimulationPool.h"

#include <algorithm>
#include <mutex>
#include <thread>

#include "sinew/dynamics/MakeSimulation.h"

namespace sinew::analysis {

SimulationPool::SimulationPool(const model::Model& model,
                               std::unique_ptr<dynamics::Simulation> first, int threads,
                               std::size_t jobs,
                               const std::function<void(dynamics::Simulation&)>& configure) {
    if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
    threads = std::clamp(threads, 1, static_cast<int>(std::clamp<std::size_t>(jobs, 1, 256)));
    sims_.push_back(std::move(first));
    for (int t = 1; t < threads; ++t) {
        model::Diagnostics ignored;  // the same model, built once already
        auto sim = dynamics::makeSimulation(model, ignored);
        if (!sim) break;
        if (configure) configure(*sim);
        sims_.push_back(std::move(sim));
    }
}

void SimulationPool::run(std::size_t jobs, const std::atomic<bool>* stop,
                         const std::function<void(dynamics::Simulation&, std::size_t)>& job,
                         const std::function<void(std::size_t)>& done) {
    std::atomic<std::size_t> next{0};
    std::mutex doneMutex;
    auto work = [&](dynamics::Simulation& sim) {
        for (;;) {
            if (stop && stop->load()) return;
            const std::size_t i = next.fetch_add(1);
            if (i >= jobs) return;
            job(sim, i);
            if (!done) continue;
            const std::lock_guard<std::mutex> lock(doneMutex);
            done(i);
        }
    };
    std::vector<std::jthread> pool;
    for (std::size_t t = 1; t < sims_.size(); ++t) pool.emplace_back(work, std::ref(*sims_[t]));
    work(*sims_.front());
}

}  // namespace sinew::analysis
