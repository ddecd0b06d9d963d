#include "sinew/dynamics/RunSummary.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "sinew/io/Document.h"

namespace sinew::dynamics {

const char* toString(RunStatus s) {
    switch (s) {
        case RunStatus::Completed: return "completed";
        case RunStatus::Stopped: return "stopped";
        case RunStatus::Failed: return "failed";
    }
    return "failed";
}

double simulatedSeconds(const SimulationResult& r) {
    return r.samples.empty() ? 0.0 : r.samples.back().time - r.samples.front().time;
}

double realTimeFactor(const SimulationResult& r) {
    return r.wallSeconds > 0 ? simulatedSeconds(r) / r.wallSeconds : 0.0;
}

std::string integratorThatRan(const SimulationResult& result, const SimulationSettings& settings) {
    return result.integrator.empty() ? settings.integrator : result.integrator;
}

std::string integratorLabel(const SimulationResult& result, const SimulationSettings& settings) {
    const std::string ran = integratorThatRan(result, settings);
    return model::canonicalIntegratorName(settings.integrator) == "Automatic" && ran != "Automatic"
               ? ran + " (automatic)"
               : ran;
}

std::string formatRunSummary(const std::string& file, const SimulationResult& result,
                             const SimulationSettings& settings, const Simulation& sim) {
    std::ostringstream s;
    s << file << ": " << toString(result.status) << ", " << simulatedSeconds(result)
      << " s simulated in " << result.samples.size() << " samples (" << result.steps
      << " integrator steps, " << integratorLabel(result, settings) << ", accuracy "
      << settings.accuracy << ")\n";
    s << "final state at t = " << sim.time() << " s:\n";
    const std::vector<int> unlocked = sim.unlockedDofs();
    size_t width = 4;
    for (int d : unlocked) width = std::max(width, sim.dofName(d).size());
    for (int d : unlocked) {
        const bool rot = sim.isRotation(d);
        s << "  " << std::left << std::setw(static_cast<int>(width)) << sim.dofName(d)
          << std::right << "  position " << std::setw(13) << sim.position(d)
          << (rot ? " rad  " : " m    ") << " velocity " << std::setw(13) << sim.velocity(d)
          << (rot ? " rad/s" : " m/s") << "\n";
    }
    if (unlocked.empty()) s << "  (every degree of freedom is locked)\n";
    s << "wall time " << result.wallSeconds << " s, real-time factor " << realTimeFactor(result);
    // An explicit integrator crawling along: stiffness (long chains, strong damping), which
    // the implicit one handles with a few hundred steps per second.
    const double simulated = simulatedSeconds(result);
    const double rate = simulated > 0 ? static_cast<double>(result.steps) / simulated : 0.0;
    const bool implicit = result.integrator == "Radau5" || result.integrator == "CPodes";
    if (rate > kStiffStepsPerSecond && !implicit)
        s << "\nhint: " << static_cast<long>(rate)
          << " integrator steps per simulated second: the model is probably stiff; the implicit "
             "Radau5 integrator usually needs far fewer (--integrator Radau5, or "
             "Parameters/Integrator)";
    return s.str();
}

}  // namespace sinew::dynamics
