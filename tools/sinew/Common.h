#pragma once
// Pieces every subcommand shares: loading a body file with its diagnostics shown and
// `--set DOF=VALUE` applied (model/DofSetting.h).
#include <atomic>
#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sinew/dynamics/Simulation.h"
#include "sinew/model/Compiler.h"

namespace sinew::cli {

// Loads and compiles path, applying --set values to the Document first. Diagnostics
// (warnings too) go to err as file:line: severity: message. Returns nullopt when the
// file cannot be used (then the command exits 1).
std::optional<model::LoadedModel> loadForCommand(const std::string& path,
                                                 const std::vector<std::string>& sets,
                                                 std::ostream& err, bool showWarnings = true);

// Builds the Simulation of model (dynamics::makeSimulation: the checks `sinew check` runs
// too); its errors go to err as file:line: error: message. Null when the model cannot be
// simulated (then the command exits 1).
std::unique_ptr<dynamics::Simulation> simulationForCommand(const model::Model& model,
                                                           std::ostream& err);

// While one lives, Ctrl+C (SIGINT) sets flag() instead of ending the program, so that a
// long job (atlas, patterns) can stop its workers and write what it finished. Not nested.
class InterruptGuard {
public:
    InterruptGuard();
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;
    const std::atomic<bool>& flag() const;

private:
    void (*previous_)(int) = nullptr;
};

// The progress line of a long job on stderr ("\ratlas: 12 of 441 postures (3%)"), redrawn at
// most five times a second and at the end; the destructor ends the line if one was drawn.
// update() is the job's progress callback (called serialised from its workers).
class ProgressLine {
public:
    ProgressLine(const char* job, const char* unit) : job_(job), unit_(unit) {}
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;
    void update(std::size_t done, std::size_t total);

private:
    const char* job_;
    const char* unit_;
    std::chrono::steady_clock::time_point last_ =
        std::chrono::steady_clock::now() - std::chrono::seconds(1);
    bool shown_ = false;
};

// A CSV field: quoted (with "" for ") when it holds a comma, a quote or a line break.
std::string csvField(const std::string& s);
// A number for a table: 10 significant digits, "" when not finite (an empty cell).
std::string numberField(double v);

// The text of j for stdout, indented. Never throws: bytes that are not UTF-8 (a file name
// given on the command line, say) come out as U+FFFD.
std::string jsonText(const nlohmann::json& j);

}  // namespace sinew::cli
