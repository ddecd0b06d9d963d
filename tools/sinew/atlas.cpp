// sinew atlas FILE --sweep DOF=FROM:TO:N [--sweep ...] [--set DOF=VALUE ...] [--type T]
//                  [--threads N] [-o atlas.csv|atlas.json] [--png atlas.png] [--json]
// The stability atlas: F6 and the stability analysis at every posture of a grid over one or
// more DOFs; a table of every posture and, for one or two swept DOFs, a heat map of the
// rightmost eigenvalue's real part. Ctrl+C stops it and writes what it finished.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "Command.h"
#include "Common.h"
#include "sinew/analysis/StabilityAtlas.h"
#include "sinew/io/AtomicFile.h"
#include "sinew/render/AtlasHeatMap.h"
#include "sinew/render/Png.h"

namespace sinew::cli {
namespace {

struct AtlasCommandOptions {
    std::string file, type, out, png;
    std::vector<std::string> sets, sweeps;
    int threads = 0;
    bool json = false, progress = false, noProgress = false;
};

// Rotations in degrees, translations in the model's unit (m): as the heat map shows them.
using render::AxisUnit;

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ";") + n;
    return s;
}

std::string toCsv(const analysis::StabilityAtlas& a, const std::vector<AxisUnit>& units) {
    std::ostringstream out;
    for (std::size_t i = 0; i < a.axes.size(); ++i)
        out << a.axes[i].dof << "_" << units[i].name << ",";
    out << "status,f,max_real_part,unstable_modes,max_residual,unbalanced_dofs,message";
    for (const auto& m : a.muscles) out << "," << m << "_activation";
    out << "\n";
    for (const auto& p : a.points) {
        if (!p.computed) continue;  // stopped early: the table holds what was finished
        for (std::size_t i = 0; i < p.posture.size(); ++i)
            out << numberField(p.posture[i] * units[i].scale) << ",";
        out << analysis::toString(p.status) << "," << (p.solved() ? numberField(p.f) : "") << ","
            << numberField(p.maxRealPart) << ","
            << (p.solved() ? std::to_string(p.unstableModes) : "") << ","
            << (p.solved() ? numberField(p.maxResidual) : "") << ","
            << csvField(joined(p.unbalancedDofs)) << "," << csvField(p.message);
        for (std::size_t m = 0; m < a.muscles.size(); ++m)
            out << "," << (m < p.activations.size() ? numberField(p.activations[m]) : "");
        out << "\n";
    }
    return out.str();
}

nlohmann::json toJson(const analysis::StabilityAtlas& a, const std::vector<AxisUnit>& units,
                      const std::string& file) {
    nlohmann::json j;
    j["file"] = file;
    j["axes"] = nlohmann::json::array();
    std::size_t total = 1;
    for (std::size_t i = 0; i < a.axes.size(); ++i) {
        const auto& ax = a.axes[i];
        j["axes"].push_back({{"dof", ax.dof},
                             {"from", ax.from * units[i].scale},
                             {"to", ax.to * units[i].scale},
                             {"count", ax.count},
                             {"unit", units[i].name}});
        total *= ax.count;
    }
    j["muscles"] = a.muscles;
    j["total"] = total;
    j["computed"] = a.computed;
    j["stopped"] = a.stopped;
    j["threads"] = a.threads;
    j["seconds"] = a.seconds;
    j["points"] = nlohmann::json::array();
    for (const auto& p : a.points) {
        if (!p.computed) continue;
        nlohmann::json q;
        q["posture"] = nlohmann::json::object();
        for (std::size_t i = 0; i < p.posture.size(); ++i)
            q["posture"][a.axes[i].dof] = p.posture[i] * units[i].scale;
        q["status"] = analysis::toString(p.status);
        if (p.solved()) {
            q["f"] = p.f;
            q["max_real_part"] = p.maxRealPart;
            q["unstable_modes"] = p.unstableModes;
            q["max_residual"] = p.maxResidual;
            q["activations"] = p.activations;
        } else {
            q["message"] = p.message;
            q["unbalanced_dofs"] = p.unbalancedDofs;
        }
        j["points"].push_back(std::move(q));
    }
    return j;
}

std::string summary(const analysis::StabilityAtlas& a, const std::vector<AxisUnit>& units) {
    std::size_t solved = 0, stable = 0;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const analysis::AtlasPoint* best = nullptr;
    for (const auto& p : a.points) {
        if (!p.solved()) continue;
        ++solved;
        if (p.unstableModes == 0) ++stable;
        lo = std::min(lo, p.maxRealPart);
        hi = std::max(hi, p.maxRealPart);
        if (!best || p.maxRealPart < best->maxRealPart) best = &p;
    }
    std::ostringstream s;
    s << "Stability atlas: " << a.computed << " of " << a.points.size() << " postures in "
      << numberField(a.seconds) << " s on " << a.threads << " threads";
    if (a.seconds > 0)
        s << " (" << static_cast<long long>(a.computed / a.seconds) << " per second)";
    s << "\n  equilibrated: " << solved << ", infeasible or failed: " << a.computed - solved
      << "\n  stable (no UNM or UOM): " << stable << "\n";
    if (best) {
        s << "  max Re(lambda) from " << numberField(lo) << " to " << numberField(hi)
          << " 1/s; most stable at";
        for (std::size_t i = 0; i < a.axes.size(); ++i)
            s << " " << a.axes[i].dof << " = " << numberField(best->posture[i] * units[i].scale)
              << " " << units[i].name;
        s << "\n";
    }
    if (a.stopped) s << "  stopped before the end: the table holds the postures finished\n";
    return s.str();
}

int run(const AtlasCommandOptions& o) {
    analysis::AtlasOptions options;
    if (!o.type.empty()) {
        options.equilibration.type = model::parseEquilibrationType(o.type);
        if (!options.equilibration.type) {
            std::cerr << "error: --type " << o.type << ": expected "
                      << model::equilibrationTypeList() << "\n";
            return 2;
        }
    }
    std::vector<analysis::AtlasAxis> axes;
    for (const auto& text : o.sweeps) {
        analysis::AtlasAxis axis;
        std::string error;
        if (!analysis::parseAtlasAxis(text, axis, &error)) {
            std::cerr << "error: --sweep " << error << "\n";
            return 2;
        }
        axes.push_back(axis);
    }
    const bool csvOut = o.out.size() >= 4 && o.out.substr(o.out.size() - 4) == ".csv";
    const bool jsonOut = o.out.size() >= 5 && o.out.substr(o.out.size() - 5) == ".json";
    if (!o.out.empty() && !csvOut && !jsonOut) {
        std::cerr << "error: -o " << o.out << ": the table is written as .csv or .json\n";
        return 2;
    }
    if (!o.png.empty() && axes.size() > 2) {
        std::cerr << "error: --png draws one or two swept DOFs; " << axes.size()
                  << " are swept (the table holds them all: use -o)\n";
        return 2;
    }
    auto loaded = loadForCommand(o.file, o.sets, std::cerr, !o.json);
    if (!loaded) return 1;
    const model::Model& model = *loaded->compiled.model;

    const bool progress = o.progress || (!o.noProgress && ::isatty(2) != 0);
    std::optional<ProgressLine> line;
    options.threads = o.threads;
    if (progress) {
        line.emplace("atlas", "postures");
        options.progress = [&](std::size_t done, std::size_t total) { line->update(done, total); };
    }
    analysis::StabilityAtlas atlas;
    {
        const InterruptGuard ctrlC;  // Ctrl+C stops the workers; what is done is written
        options.stop = &ctrlC.flag();
        atlas = analysis::computeStabilityAtlas(model, axes, options);
    }
    line.reset();  // ends the progress line
    if (!atlas.error.empty()) {
        std::cerr << o.file << ": error: " << atlas.error << "\n";
        return 1;
    }

    std::vector<AxisUnit> units;
    for (const auto& a : atlas.axes) units.push_back(render::axisUnit(model, a.dof));
    std::string error;
    if (!o.out.empty()) {
        const std::string bytes =
            csvOut ? toCsv(atlas, units) : jsonText(toJson(atlas, units, o.file)) + "\n";
        if (!io::writeFileAtomically(o.out, bytes, &error)) {
            std::cerr << "error: " << error << "\n";
            return 1;
        }
    }
    if (!o.png.empty()) {
        const render::Image image =
            render::drawHeatMap(render::atlasHeatMap(atlas, model).map, 900, 640);
        if (!render::writePng(image, o.png, &error)) {
            std::cerr << "error: " << error << "\n";
            return 1;
        }
    }
    if (o.json) std::cout << jsonText(toJson(atlas, units, o.file)) << "\n";
    else std::cout << summary(atlas, units);
    if (atlas.stopped) return 130;  // as a shell reports a program ended by Ctrl+C
    return 0;
}

std::function<int()> setup(CLI::App& app) {
    auto o = std::make_shared<AtlasCommandOptions>();
    auto* cmd = app.add_subcommand(
        "atlas",
        "Equilibrate (F6) and analyse the stability at every posture of a grid over one or "
        "more DOFs: a table (-o) and, for one or two DOFs, a heat map of the rightmost "
        "eigenvalue (--png); Ctrl+C stops and writes what is finished");
    cmd->add_option("FILE", o->file, "body file (.nmcb)")->required();
    cmd->add_option("--sweep", o->sweeps,
                    "DOF=FROM:TO:N: N postures from FROM to TO (radians, or -30deg:30deg); "
                    "repeat for a grid over several DOFs")
        ->required();
    cmd->add_option("--set", o->sets,
                    "DOF=VALUE: set a DOF that is not swept first (radians, or 20deg); repeatable");
    cmd->add_option("--type", o->type,
                    "equilibration type (" + model::equilibrationTypeList() + ")");
    cmd->add_option("--threads", o->threads, "worker threads (default: one per core)")
        ->check(CLI::Range(1, 256));
    cmd->add_option("-o,--output", o->out, "write the table of every posture (.csv or .json)");
    cmd->add_option("--png", o->png, "write the heat map (one or two swept DOFs)");
    cmd->add_flag("--json", o->json, "print the whole atlas as one JSON object");
    auto* progressFlag = cmd->add_flag("--progress", o->progress, "show progress on stderr");
    cmd->add_flag("--no-progress", o->noProgress, "never show it")->excludes(progressFlag);
    return [o]() { return run(*o); };
}

SINEW_COMMAND(47, setup);

}  // namespace
}  // namespace sinew::cli
