// sinew patterns FILE [--samples N] [--seed S] [--set DOF=VALUE ...] [--type T]
//                    [--threads N] [--no-refine] [-o patterns.csv|patterns.json]
//                    [--apply -o OUT.nmcb] [--json]
// The activation-pattern study: muscle-force patterns drawn uniformly from those that hold
// the posture within the EqBounds, the closed-loop stability of each, the distribution, and
// the most stable pattern refined by Ipopt; --apply saves the model with that pattern.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "Command.h"
#include "Common.h"
#include "sinew/analysis/ActivationPatterns.h"
#include "sinew/analysis/MostStablePattern.h"
#include "sinew/analysis/PatternReport.h"
#include "sinew/io/AtomicFile.h"
#include "sinew/io/Document.h"

namespace sinew::cli {
namespace {

struct PatternsCommandOptions {
    std::string file, type;
    std::vector<std::string> sets, outputs;
    int samples = 1000, threads = 0, burnIn = -1, thinning = -1;
    std::uint64_t seed = 1;
    bool apply = false, noRefine = false, json = false, progress = false, noProgress = false;
};

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string toCsv(const analysis::PatternStudy& s) {
    std::ostringstream out;
    out << "pattern,kind,max_real_part,unstable_modes,max_acceleration";
    for (const auto& m : s.muscles) out << "," << m << "_force";
    for (const auto& m : s.muscles) out << "," << m << "_activation";
    out << "\n";
    auto row = [&](const std::string& id, const char* kind, const analysis::PatternResult& p) {
        out << id << "," << kind << "," << numberField(p.maxRealPart) << "," << p.unstableModes
            << "," << numberField(p.maxAcceleration);
        for (Eigen::Index i = 0; i < p.forces.size(); ++i) out << "," << numberField(p.forces[i]);
        for (double a : p.activations) out << "," << numberField(a);
        out << "\n";
    };
    row("f6", "f6", s.f6);
    for (std::size_t i = 0; i < s.patterns.size(); ++i)
        if (s.patterns[i].computed) row(std::to_string(i + 1), "sample", s.patterns[i]);
    if (s.refinement.improved) row("refined", "refined", s.refinement.after);
    return out.str();
}

nlohmann::json patternJson(const analysis::PatternResult& p,
                           const std::vector<std::string>& muscles) {
    nlohmann::json j;
    j["max_real_part"] = std::isfinite(p.maxRealPart) ? nlohmann::json(p.maxRealPart) : nullptr;
    j["unstable_modes"] = p.unstableModes;
    j["stable"] = p.stable();
    j["max_acceleration"] = p.maxAcceleration;
    j["forces"] = nlohmann::json::object();
    j["activations"] = nlohmann::json::object();
    for (std::size_t i = 0; i < muscles.size(); ++i) {
        if (static_cast<Eigen::Index>(i) < p.forces.size())
            j["forces"][muscles[i]] = p.forces[static_cast<Eigen::Index>(i)];
        if (i < p.activations.size()) j["activations"][muscles[i]] = p.activations[i];
    }
    return j;
}

nlohmann::json toJson(const analysis::PatternStudy& s, const std::string& file, std::uint64_t seed,
                      bool withPatterns) {
    nlohmann::json j;
    j["file"] = file;
    j["muscles"] = s.muscles;
    j["dofs"] = s.dofs;
    j["dimension"] = s.dimension;
    j["seed"] = seed;
    j["samples"] = s.patterns.size();
    j["computed"] = s.computed;
    j["stopped"] = s.stopped;
    j["threads"] = s.threads;
    j["seconds"] = s.seconds;
    j["equilibration_type"] = model::toString(s.equilibrium.type);
    j["f6"] = patternJson(s.f6, s.muscles);
    j["stable_count"] = s.stableCount();
    j["stable_fraction"] = s.computed ? static_cast<double>(s.stableCount()) / s.computed : 0.0;
    j["quantiles"] = nlohmann::json::object();
    for (const analysis::ReportedQuantile& rq : analysis::kReportedQuantiles) {
        const double q = s.quantile(rq.q);
        j["quantiles"][rq.name] = std::isfinite(q) ? nlohmann::json(q) : nullptr;
    }
    if (s.mostStable < s.patterns.size()) {
        j["most_stable"] = patternJson(s.patterns[s.mostStable], s.muscles);
        j["most_stable"]["pattern"] = s.mostStable + 1;
    }
    const auto& r = s.refinement;
    j["refinement"] = {
        {"attempted", r.attempted},      {"improved", r.improved},
        {"iterations", r.iterations},    {"status", r.status},
        {"message", r.message},          {"smooth_before", r.smoothBefore},
        {"smooth_after", r.smoothAfter}, {"smoothing_time", analysis::kSmoothingTime}};
    if (r.improved) j["refinement"]["pattern"] = patternJson(r.after, s.muscles);
    if (withPatterns) {
        j["patterns"] = nlohmann::json::array();
        for (const auto& p : s.patterns)
            if (p.computed) j["patterns"].push_back(patternJson(p, s.muscles));
    }
    return j;
}

int run(const PatternsCommandOptions& o) {
    analysis::PatternStudyOptions options;
    if (!o.type.empty()) {
        options.equilibration.type = model::parseEquilibrationType(o.type);
        if (!options.equilibration.type) {
            std::cerr << "error: --type " << o.type << ": expected "
                      << model::equilibrationTypeList() << "\n";
            return 2;
        }
    }
    std::string table, saveAs;
    for (const auto& out : o.outputs) {
        std::string& slot = endsWith(out, ".nmcb") ? saveAs : table;
        if (!endsWith(out, ".nmcb") && !endsWith(out, ".csv") && !endsWith(out, ".json")) {
            std::cerr << "error: -o " << out
                      << ": expected a table (.csv or .json) or, with --apply, a body file "
                         "(.nmcb)\n";
            return 2;
        }
        if (!slot.empty()) {
            std::cerr << "error: -o " << out << ": only one "
                      << (&slot == &saveAs ? ".nmcb" : "table") << " output\n";
            return 2;
        }
        slot = out;
    }
    if (!saveAs.empty() && !o.apply) {
        std::cerr << "error: -o " << saveAs
                  << ": add --apply to save the model with the most "
                     "stable pattern\n";
        return 2;
    }
    if (o.apply && saveAs.empty()) {
        std::cerr << "error: --apply needs -o OUT.nmcb: the file to save the model to\n";
        return 2;
    }
    auto loaded = loadForCommand(o.file, o.sets, std::cerr, !o.json);
    if (!loaded) return 1;

    options.samples = o.samples;
    options.sampler.seed = o.seed;
    options.sampler.burnIn = o.burnIn;
    options.sampler.thinning = o.thinning;
    options.threads = o.threads;
    options.refine = !o.noRefine;
    const bool progress = o.progress || (!o.noProgress && ::isatty(2) != 0);
    std::optional<ProgressLine> line;
    if (progress) {
        line.emplace("patterns", "");
        options.progress = [&](std::size_t done, std::size_t total) { line->update(done, total); };
    }
    analysis::PatternStudy study;
    {
        const InterruptGuard ctrlC;  // Ctrl+C stops the workers; what is done is written
        options.stop = &ctrlC.flag();
        study = analysis::studyActivationPatterns(*loaded->compiled.model, options);
    }
    line.reset();  // ends the progress line
    if (!study.error.empty()) {
        std::cerr << o.file << ": error: " << study.error << "\n";
        return 1;
    }
    std::string error;
    if (!table.empty()) {
        const std::string bytes = endsWith(table, ".csv")
                                      ? toCsv(study)
                                      : jsonText(toJson(study, o.file, o.seed, true)) + "\n";
        if (!io::writeFileAtomically(table, bytes, &error)) {
            std::cerr << "error: " << error << "\n";
            return 1;
        }
    }
    std::string saved;
    if (o.apply) {
        if (!study.best.solved()) {
            std::cerr << "error: " << saveAs << ": not saved: no pattern was analysed\n";
            return 1;
        }
        if (!analysis::writeEquilibrium(study.best, *loaded->document)) {
            std::cerr << "error: " << saveAs
                      << ": not saved: the pattern's synapses could not be written into the file\n";
            return 1;
        }
        if (!loaded->document->saveFile(saveAs, &error)) {
            std::cerr << "error: " << saveAs << ": " << error << "\n";
            return 1;
        }
        saved = saveAs;
    }
    if (o.json) {
        nlohmann::json j = toJson(study, o.file, o.seed, false);
        j["output"] = saved.empty() ? nlohmann::json(nullptr) : nlohmann::json(saved);
        std::cout << jsonText(j) << "\n";
    } else {
        std::cout << analysis::formatPatternStudy(study, o.file);
        if (!saved.empty()) std::cout << "saved " << saved << "\n";
    }
    return study.stopped ? 130 : 0;
}

std::function<int()> setup(CLI::App& app) {
    auto o = std::make_shared<PatternsCommandOptions>();
    auto* cmd = app.add_subcommand(
        "patterns",
        "Sample muscle-force patterns that hold the posture (uniformly, within the EqBounds), "
        "analyse the stability of each, and refine the most stable one; --apply saves it");
    cmd->add_option("FILE", o->file, "body file (.nmcb)")->required();
    cmd->add_option("--samples", o->samples, "patterns to sample (default 1000)")
        ->check(CLI::Range(1, analysis::kMaxPatternSamples));
    cmd->add_option("--seed", o->seed, "the sampler's seed: the same seed, the same patterns");
    cmd->add_option("--set", o->sets, "DOF=VALUE: set a DOF first (radians, or 20deg); repeatable");
    cmd->add_option("--type", o->type,
                    "the equilibration type of the F6 that starts the sampler (" +
                        model::equilibrationTypeList() + ")");
    cmd->add_option("--threads", o->threads, "worker threads (default: one per core)")
        ->check(CLI::Range(1, 256));
    cmd->add_option("--burn-in", o->burnIn,
                    "hit-and-run steps before the first sample (default 200 x dimension)")
        ->check(CLI::Range(0, 100000000));
    cmd->add_option("--thinning", o->thinning,
                    "hit-and-run steps between samples (default: the dimension)")
        ->check(CLI::Range(1, 1000000));
    cmd->add_flag("--no-refine", o->noRefine, "do not refine the most stable pattern with Ipopt");
    cmd->add_option("-o,--output", o->outputs,
                    "write the table of every pattern (.csv or .json); with --apply, a .nmcb "
                    "to save the model with the most stable pattern (repeatable)");
    cmd->add_flag("--apply", o->apply,
                  "set the neurons to the most stable pattern and save the model (-o OUT.nmcb)");
    cmd->add_flag("--json", o->json, "print the study (without every pattern) as JSON");
    auto* progressFlag = cmd->add_flag("--progress", o->progress, "show progress on stderr");
    cmd->add_flag("--no-progress", o->noProgress, "never show it")->excludes(progressFlag);
    return [o]() { return run(*o); };
}

SINEW_COMMAND(48, setup);

}  // namespace
}  // namespace sinew::cli
