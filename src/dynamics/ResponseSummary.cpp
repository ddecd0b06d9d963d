#include "sinew/dynamics/ResponseSummary.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace sinew::dynamics {

bool ResponseSummary::fell() const {
    return std::any_of(dofs.begin(), dofs.end(), [](const DofResponse& d) { return d.fallTime; });
}

std::optional<double> ResponseSummary::recoveryTime() const {
    double latest = 0;
    for (const auto& d : dofs) {
        if (!d.recoveryTime) return std::nullopt;
        latest = std::max(latest, *d.recoveryTime);
    }
    return latest;
}

ResponseSummary summarizeResponse(const Simulation& sim, const std::vector<Sample>& samples) {
    ResponseSummary out;
    if (samples.empty()) return out;
    for (int d : sim.unlockedDofs()) {
        DofResponse r;
        r.name = sim.dofName(d);
        r.rotation = sim.isRotation(d);
        r.start = samples.front().positions[d];
        const double tolerance =
            r.rotation ? kRecoveryToleranceRotation : kRecoveryToleranceTranslation;
        const double limit = r.rotation ? kFallLimitRotation : kFallLimitTranslation;
        r.peakTime = samples.front().time;
        size_t lastOutside = 0;  // one past the last sample outside the tolerance
        for (size_t k = 0; k < samples.size(); ++k) {
            const double deviation = std::abs(samples[k].positions[d] - r.start);
            if (deviation > r.peakDeviation) {
                r.peakDeviation = deviation;
                r.peakTime = samples[k].time;
            }
            if (deviation > tolerance) lastOutside = k + 1;
            if (deviation > limit && !r.fallTime) r.fallTime = samples[k].time;
        }
        if (lastOutside < samples.size()) r.recoveryTime = samples[lastOutside].time;
        out.dofs.push_back(std::move(r));
    }
    return out;
}

std::string formatResponseSummary(const ResponseSummary& r) {
    std::ostringstream s;
    s << "response to perturbations (recovered: back within 1 deg or 1 cm of the start for "
         "good; fall: beyond 90 deg or 0.5 m):";
    size_t width = 4;
    for (const auto& d : r.dofs) width = std::max(width, d.name.size());
    for (const auto& d : r.dofs) {
        const double toShown = d.rotation ? 180 / 3.14159265358979323846 : 1.0;
        s << "\n  " << std::left << std::setw(static_cast<int>(width)) << d.name << std::right
          << "  peak " << std::setw(10) << d.peakDeviation * toShown
          << (d.rotation ? " deg" : " m  ") << " at " << std::setw(7) << d.peakTime << " s, ";
        if (d.recoveryTime) s << "recovered at " << *d.recoveryTime << " s";
        else s << "did not recover";
        if (d.fallTime) s << ", FELL at " << *d.fallTime << " s";
    }
    if (r.dofs.empty()) s << "\n  (every degree of freedom is locked)";
    return s.str();
}

}  // namespace sinew::dynamics
