// sinew stability FILE [--set DOF=VALUE ...] [--json]
// The stability analysis alone, at the state as the file (and --set) give it: the
// linearised modes of the unlocked DOFs (and activation states) with the neurons' feedback
// in the loop; with delayed feedback, the rightmost roots of the delay equation. Warns
// when the state is not an equilibrium: then the modes are no stability verdict.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Command.h"
#include "Common.h"
#include "sinew/analysis/EquilibrationReport.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Simulation.h"

namespace sinew::cli {
namespace {

struct StabilityOptions {
    std::string file;
    std::vector<std::string> sets;
    bool json = false;
};

int run(const StabilityOptions& o) {
    auto loaded = loadForCommand(o.file, o.sets, std::cerr, !o.json);
    if (!loaded) return 1;
    const std::unique_ptr<dynamics::Simulation> sim =
        simulationForCommand(*loaded->compiled.model, std::cerr);
    if (!sim) return 1;
    const analysis::StabilityReport report = analysis::analyzeStability(*sim);
    if (o.json) {
        nlohmann::json j = analysis::toJson(report);
        j["file"] = o.file;
        std::cout << jsonText(j) << "\n";
    } else {
        std::cout << analysis::formatStability(report);
    }
    return 0;
}

std::function<int()> setup(CLI::App& app) {
    auto opts = std::make_shared<StabilityOptions>();
    auto* cmd = app.add_subcommand(
        "stability",
        "Linearise the unlocked DOFs at the state as it is, the neurons' feedback included, and "
        "classify the eigenvalues (RBM, POM, SNM, SOM, UNM, UOM); with delayed feedback the 20 "
        "rightmost roots of the delay equation and every one with Re > -1/(longest delay); "
        "warns away "
        "from equilibrium");
    cmd->add_option("FILE", opts->file, "body file (.nmcb)")->required();
    cmd->add_option("--set", opts->sets,
                    "DOF=VALUE: set a DOF position first (radians, or 20deg); repeatable");
    cmd->add_flag("--json", opts->json, "print one JSON object instead of the table");
    return [opts]() { return run(*opts); };
}

SINEW_COMMAND(45, setup);

}  // namespace
}  // namespace sinew::cli
