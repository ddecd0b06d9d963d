// sinew simulate FILE: a forward simulation from the file's state (after --set), recorded at
// the output interval to CSV or .nmco, or summarised.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Command.h"

#include "sinew/io/Document.h"
#include "Common.h"
#include "sinew/dynamics/Recording.h"
#include "sinew/dynamics/ResponseSummary.h"
#include "sinew/dynamics/RunSummary.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"

namespace sinew::cli {
namespace {

struct SimulateOptions {
    std::string file, out, integrator;
    double duration = 0, interval = 0, accuracy = 0;
    long maxSteps = 0;
    std::vector<std::string> sets;
    bool json = false;
    bool progress = false, noProgress = false;
};

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::function<int()> setup(CLI::App& app) {
    auto o = std::make_shared<SimulateOptions>();
    auto* cmd = app.add_subcommand(
        "simulate", "Simulate the model forward in time from its current state");
    cmd->add_option("FILE", o->file, "body file (.nmcb or .nmco)")->required();
    auto* duration = cmd->add_option("--duration", o->duration,
                                     "simulated time in s (default: the file's "
                                     "Parameters/SimulationDuration, else 1)")
                         ->check(CLI::NonNegativeNumber);
    auto* interval = cmd->add_option("--interval", o->interval,
                                     "output interval in s (default: Parameters/OutputInterval, "
                                     "else 0.01)")
                         ->check(CLI::PositiveNumber);
    auto* accuracy = cmd->add_option("--accuracy", o->accuracy,
                                     "integrator relative accuracy (default: "
                                     "Parameters/IntegratorAccuracy, else 1e-6)")
                         ->check(CLI::Range(1e-15, 0.5));
    auto* integrator =
        cmd->add_option("--integrator", o->integrator,
                        "Automatic (Radau5 for a model with muscles, DormandPrince54 for one "
                        "without), DormandPrince54 (5th order, samples interpolated between "
                        "steps: smooth models), Radau5 (implicit, 5th order: models the muscles "
                        "make stiff, long chains), RungeKuttaMerson, RungeKutta3, "
                        "RungeKuttaFeldberg, RungeKuttaFehlberg78 (8th order: fewest steps at "
                        "tight accuracies) or CPodes (implicit) (default: Parameters/Integrator, "
                        "else Automatic)")
            // A retired name is refused with the reason, before the list of names.
            ->check(CLI::Validator(
                [](std::string& name) {
                    return model::retiredIntegratorReason(name).empty()
                               ? std::string()
                               : model::integratorNameError(name);
                },
                ""))
            ->check(CLI::IsMember(model::integratorNames(), CLI::ignore_case));
    auto* maxSteps = cmd->add_option("--max-steps", o->maxSteps,
                                     "give up when one output interval needs more integrator "
                                     "steps than this (default 100000)")
                         ->check(CLI::PositiveNumber);
    cmd->add_option("--set", o->sets,
                    "DOF=VALUE: set a DOF position before the run (radians, or 20deg); repeat");
    cmd->add_option("-o,--output", o->out,
                    "write the samples: .csv (one row per sample) or .nmco (the model plus a "
                    "<Dynamic> element)");
    cmd->add_flag("--json", o->json, "print the summary as one JSON object");
    auto* progressFlag = cmd->add_flag("--progress", o->progress,
                                       "show how far the run is on stderr (the default when "
                                       "stderr is a terminal)");
    cmd->add_flag("--no-progress", o->noProgress, "never show it")->excludes(progressFlag);

    return [=]() {
        enum class Format { None, Csv, Nmco } format = Format::None;
        if (!o->out.empty()) {
            const std::string ext = io::toLower(o->out);
            if (endsWith(ext, ".csv")) format = Format::Csv;
            else if (endsWith(ext, ".nmco")) format = Format::Nmco;
            else {
                std::cerr << "error: -o " << o->out
                          << ": the output must end in .csv or .nmco\n";
                return 2;
            }
        }
        auto loaded = loadForCommand(o->file, o->sets, std::cerr);
        if (!loaded) return 1;
        const model::Model& model = *loaded->compiled.model;

        dynamics::SimulationSettings settings = dynamics::settingsFrom(model.parameters);
        if (duration->count()) settings.duration = o->duration;
        if (interval->count()) settings.outputInterval = o->interval;
        if (accuracy->count()) settings.accuracy = o->accuracy;
        if (integrator->count())  // CLI11 checked it is one; spelt the canonical way
            settings.integrator = model::canonicalIntegratorName(o->integrator);
        if (maxSteps->count()) settings.maxStepsPerInterval = o->maxSteps;

        const std::unique_ptr<dynamics::Simulation> sim = simulationForCommand(model, std::cerr);
        if (!sim) return 1;
        // Before anything is allocated or run: a length and interval that fit in memory.
        if (std::string problem = dynamics::Simulator(settings).checkSettings(*sim);
            !problem.empty()) {
            std::cerr << o->file << ": error: " << problem << "\n";
            return 1;
        }
        // Progress on stderr, at most five times a second, for runs a person waits for.
        const bool progress = o->progress || (!o->noProgress && ::isatty(2) != 0);
        const double t0 = sim->time(), total = settings.duration;
        auto lastShown = std::chrono::steady_clock::now();
        // Asked for: from the first sample on; by default only once a run takes a while.
        bool shown = false;
        auto report = [&](const dynamics::Sample& s) {
            const auto now = std::chrono::steady_clock::now();
            if ((shown || !o->progress) && now - lastShown < std::chrono::milliseconds(200)) return;
            lastShown = now;
            shown = true;
            std::fprintf(stderr, "\rsimulating: t = %.3f s of %g s (%3.0f%%)", s.time - t0, total,
                         total > 0 ? 100 * (s.time - t0) / total : 100.0);
        };
        const dynamics::SimulationResult result =
            dynamics::Simulator(settings).run(*sim, nullptr, progress ? report : std::function<void(const dynamics::Sample&)>{});
        if (progress && shown)
            std::fprintf(stderr, "\rsimulating: %s%40s\n", dynamics::toString(result.status), "");

        if (format != Format::None) {
            const dynamics::Recording rec = dynamics::makeRecording(model, result.samples);
            std::string error;
            const bool ok = format == Format::Csv
                                ? dynamics::writeCsv(o->out, rec, &error)
                                : dynamics::saveNmco(*loaded->document, rec, o->out, &error);
            if (!ok) {
                std::cerr << "error: " << error << "\n";
                return 1;
            }
        }
        if (result.status == dynamics::RunStatus::Failed)
            std::cerr << o->file << ": error: " << result.message << "\n";

        const auto unlocked = sim->unlockedDofs();
        // A perturbed run says how the model answered.
        const bool perturbed = !model.perturbations.empty();
        const dynamics::ResponseSummary response =
            perturbed ? dynamics::summarizeResponse(*sim, result.samples)
                      : dynamics::ResponseSummary{};
        if (o->json) {
            nlohmann::json j;
            j["file"] = o->file;
            j["status"] = dynamics::toString(result.status);
            j["message"] = result.message;
            j["duration"] = settings.duration;
            j["interval"] = settings.outputInterval;
            j["accuracy"] = settings.accuracy;
            // The one that ran, and the one asked for (Automatic, or the same).
            j["integrator"] = dynamics::integratorThatRan(result, settings);
            j["integrator_requested"] = settings.integrator;
            j["samples"] = result.samples.size();
            j["steps"] = result.steps;
            j["final_time"] = sim->time();
            j["wall_seconds"] = result.wallSeconds;
            j["real_time_factor"] = dynamics::realTimeFactor(result);
            nlohmann::json fin = nlohmann::json::array();
            for (int d : unlocked)
                fin.push_back({{"name", sim->dofName(d)},
                               {"position", sim->position(d)},
                               {"velocity", sim->velocity(d)}});
            j["final"] = fin;
            if (perturbed) {
                auto orNull = [](const std::optional<double>& v) {
                    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
                };
                nlohmann::json dofs = nlohmann::json::array();
                for (const auto& d : response.dofs)
                    dofs.push_back({{"name", d.name},
                                    {"peak_deviation", d.peakDeviation},
                                    {"peak_time", d.peakTime},
                                    {"recovery_time", orNull(d.recoveryTime)},
                                    {"fall_time", orNull(d.fallTime)}});
                j["response"] = {{"dofs", dofs},
                                 {"recovered", response.recoveryTime().has_value()},
                                 {"recovery_time", orNull(response.recoveryTime())},
                                 {"fell", response.fell()},
                                 {"recovery_tolerance_rad", dynamics::kRecoveryToleranceRotation},
                                 {"recovery_tolerance_m", dynamics::kRecoveryToleranceTranslation},
                                 {"fall_limit_rad", dynamics::kFallLimitRotation},
                                 {"fall_limit_m", dynamics::kFallLimitTranslation}};
            }
            j["output"] = o->out.empty() ? nlohmann::json(nullptr) : nlohmann::json(o->out);
            std::cout << jsonText(j) << "\n";
        } else {
            std::cout << dynamics::formatRunSummary(o->file, result, settings, *sim) << "\n";
            if (perturbed) std::cout << dynamics::formatResponseSummary(response) << "\n";
            if (!o->out.empty()) std::cout << "wrote " << o->out << "\n";
        }
        return result.status == dynamics::RunStatus::Failed ? 1 : 0;
    };
}

SINEW_COMMAND(40, setup);

}  // namespace
}  // namespace sinew::cli
