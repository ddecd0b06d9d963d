#pragma once
// Pieces every subcommand shares: loading a body file with its diagnostics shown and
// `--set DOF=VALUE` applied (model/DofSetting.h).
#include <atomic>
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

// A CSV field: quoted (with "" for ") when it holds a comma, a quote or a line break.
std::string csvField(const std::string& s);
// A number for a table: 10 significant digits, "" when not finite (an empty cell).
std::string numberField(double v);

// The text of j for stdout, indented. Never throws: bytes that are not UTF-8 (a file name
// given on the command line, say) come out as U+FFFD.
std::string jsonText(const nlohmann::json& j);

}  // namespace sinew::cli
