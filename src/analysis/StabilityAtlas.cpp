#include "sinew/analysis/StabilityAtlas.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "SimulationPool.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/model/ClosestName.h"
#include "sinew/model/DofSetting.h"

namespace sinew::analysis {

namespace {
constexpr int kMaxAxisCount = 10000;
constexpr std::size_t kMaxPoints = 1000000;  // a million postures: hours, and ~1 GB of table
}  // namespace

double AtlasAxis::value(int k) const {
    if (count <= 1) return from;
    return from + (to - from) * static_cast<double>(k) / (count - 1);
}

bool parseAtlasAxis(const std::string& text, AtlasAxis& out, std::string* error) {
    const auto eq = text.find('=');
    const std::string usage = "expected DOF=FROM:TO:N, e.g. link1rz=-30deg:30deg:13";
    if (eq == std::string::npos || eq == 0) {
        if (error) *error = "'" + text + "': " + usage;
        return false;
    }
    const std::string name = text.substr(0, eq), range = text.substr(eq + 1);
    const auto c1 = range.find(':');
    const auto c2 = c1 == std::string::npos ? c1 : range.find(':', c1 + 1);
    if (c2 == std::string::npos || range.find(':', c2 + 1) != std::string::npos) {
        if (error) *error = "'" + text + "': " + usage;
        return false;
    }
    // Each bound reads as a --set value does (radians, or a deg suffix).
    model::DofSetting lo, hi;
    if (!model::parseDofSetting(name + "=" + range.substr(0, c1), lo, error) ||
        !model::parseDofSetting(name + "=" + range.substr(c1 + 1, c2 - c1 - 1), hi, error))
        return false;
    const std::string n = range.substr(c2 + 1);
    char* end = nullptr;
    const long count = std::strtol(n.c_str(), &end, 10);
    if (n.empty() || *end != 0 || count < 1 || count > kMaxAxisCount) {
        if (error)
            *error = "'" + text + "': the number of postures N must be a whole number from 1 to " +
                     std::to_string(kMaxAxisCount) + ", got '" + n + "'";
        return false;
    }
    out = {lo.dof, lo.value, hi.value, static_cast<int>(count)};
    return true;
}

std::size_t StabilityAtlas::index(const std::vector<int>& k) const {
    std::size_t i = 0;
    for (std::size_t a = 0; a < axes.size(); ++a) i = i * axes[a].count + k[a];
    return i;
}

namespace {

// The posture of point i (row-major over the axes).
std::vector<double> postureOf(const std::vector<AtlasAxis>& axes, std::size_t i) {
    std::vector<double> p(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {
        p[a] = axes[a].value(static_cast<int>(i % axes[a].count));
        i /= axes[a].count;
    }
    return p;
}

AtlasPoint computePoint(dynamics::Simulation& sim, const std::vector<int>& dofs,
                        const std::vector<double>& posture, const AtlasOptions& options) {
    AtlasPoint p;
    p.posture = posture;
    sim.resetToInitialState();
    for (std::size_t a = 0; a < dofs.size(); ++a) sim.setPosition(dofs[a], posture[a]);
    EquilibrationOptions eq = options.equilibration;
    eq.apply = true;
    const EquilibrationResult r = equilibrate(sim, eq);
    p.computed = true;
    p.status = r.status;
    p.maxRealPart = std::numeric_limits<double>::quiet_NaN();
    if (!r.solved()) {
        p.message = r.message;
        p.unbalancedDofs = r.unbalancedDofs;
        return p;
    }
    p.f = r.f;
    p.maxResidual = r.maxResidual;
    Eigen::VectorXd forces, activations;
    sim.muscleForces(forces, activations);
    p.activations.assign(activations.data(), activations.data() + activations.size());
    const StabilityReport s = analyzeStability(sim, options.stability);
    p.maxRealPart = s.rightmostRealPart();
    p.unstableModes = s.unstableModeCount();
    return p;
}

}  // namespace

StabilityAtlas computeStabilityAtlas(const model::Model& model, const std::vector<AtlasAxis>& axes,
                                     const AtlasOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    StabilityAtlas atlas;
    atlas.axes = axes;
    for (const auto& m : model.muscles) atlas.muscles.push_back(m.name);
    if (axes.empty()) {
        atlas.error = "no DOF to sweep: give at least one --sweep DOF=FROM:TO:N";
        return atlas;
    }
    std::size_t total = 1;
    for (const AtlasAxis& a : axes) {
        if (a.count < 1 || a.count > kMaxAxisCount || !std::isfinite(a.from) ||
            !std::isfinite(a.to)) {
            atlas.error = "the sweep of '" + a.dof + "' needs finite bounds and 1 to " +
                          std::to_string(kMaxAxisCount) + " postures";
            return atlas;
        }
        total *= static_cast<std::size_t>(a.count);
        if (total > kMaxPoints) {
            atlas.error = "the grid has more than " + std::to_string(kMaxPoints) +
                          " postures: sweep fewer DOFs or fewer postures per DOF";
            return atlas;
        }
    }

    // The first worker's Simulation also checks the model and the DOF names.
    model::Diagnostics diagnostics;
    std::unique_ptr<dynamics::Simulation> first = dynamics::makeSimulation(model, diagnostics);
    if (!first) {
        atlas.error = "the model cannot be simulated:\n" + diagnostics.format();
        return atlas;
    }
    std::vector<int> dofs;
    for (std::size_t a = 0; a < axes.size(); ++a) {
        const int d = first->findDof(axes[a].dof);
        if (d < 0) {
            atlas.error = "the model has no DOF named '" + axes[a].dof + "'";
            std::vector<std::string> names;
            for (int i = 0; i < first->dofCount(); ++i) names.push_back(first->dofName(i));
            if (const std::string hint = model::closestName(axes[a].dof, names); !hint.empty())
                atlas.error += " (closest: '" + hint + "')";
            return atlas;
        }
        if (std::find(dofs.begin(), dofs.end(), d) != dofs.end()) {
            atlas.error = "the DOF '" + axes[a].dof + "' is swept twice";
            return atlas;
        }
        dofs.push_back(d);
    }

    atlas.points.resize(total);
    SimulationPool pool(model, std::move(first), options.threads, total);
    atlas.threads = pool.threads();
    std::size_t done = 0;
    pool.run(
        total, options.stop,
        [&](dynamics::Simulation& sim, std::size_t i) {
            atlas.points[i] = computePoint(sim, dofs, postureOf(axes, i), options);
        },
        [&](std::size_t i) {
            if (options.pointDone) options.pointDone(i, atlas.points[i]);
            if (options.progress) options.progress(++done, total);
        });
    for (std::size_t i = 0; i < total; ++i) {
        if (atlas.points[i].computed) ++atlas.computed;
        else atlas.points[i].posture = postureOf(axes, i);
    }
    atlas.stopped = atlas.computed < total;
    atlas.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return atlas;
}

}  // namespace sinew::analysis
