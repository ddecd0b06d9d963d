// sinew equilibrate FILE [--set DOF=VALUE ...] [--type T] [--ccost NEURON=V ...]
//                        [-o OUT.nmcb] [--json]
// The seed's Tools->Equilibrate: the muscle activations that balance the posture, the log
// in the seed's layout (states, QP, states after, stability), optionally saved.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Command.h"

#include "sinew/Assert.h"
#include "sinew/io/Document.h"
#include "Common.h"
#include "sinew/analysis/EquilibrationReport.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/model/ClosestName.h"
#include "sinew/model/DocumentEdits.h"

namespace sinew::cli {
namespace {

struct EquilibrateOptions {
    std::string file, type, out;
    std::vector<std::string> sets, ccosts;
    bool json = false;
};

// "--ccost NAME=V": the neuron's index, or -1 with a message naming the closest neuron.
int resolveNeuron(const model::Model& m, const std::string& name, std::string& error) {
    const int n = m.findNeuron(name);
    if (n >= 0) return n;
    const int mu = m.findMuscle(name);
    if (mu >= 0 && m.muscles[mu].neuron >= 0) {
        error = "'" + name + "' is a muscle; --ccost takes its motor neuron's name, '" +
                m.neurons[m.muscles[mu].neuron].name + "'";
        return -1;
    }
    error = "no neuron named '" + name + "'";
    std::vector<std::string> names;
    for (const auto& neuron : m.neurons) names.push_back(neuron.name);
    if (const std::string hint = model::closestName(name, names); !hint.empty())
        error += " (closest: '" + hint + "')";
    return -1;
}

bool parseNumber(const std::string& text, double& v) {
    const char* first = text.c_str();
    if (*first == '+') ++first;
    auto [ptr, ec] = std::from_chars(first, text.c_str() + text.size(), v);
    return ec == std::errc() && ptr == text.c_str() + text.size() && std::isfinite(v);
}

int run(const EquilibrateOptions& o) {
    std::optional<model::EquilibrationType> type;
    if (!o.type.empty()) {
        type = model::parseEquilibrationType(o.type);
        if (!type) {
            std::cerr << "error: --type " << o.type << ": expected "
                      << model::equilibrationTypeList() << "\n";
            return 2;
        }
    }
    auto loaded = loadForCommand(o.file, o.sets, std::cerr, !o.json);
    if (!loaded) return 1;
    model::Model m = *loaded->compiled.model;
    for (const auto& text : o.ccosts) {
        const auto eq = text.find('=');
        double v = 0;
        if (eq == std::string::npos || eq == 0 || !parseNumber(text.substr(eq + 1), v)) {
            std::cerr << "error: --ccost expects NEURON=VALUE (e.g. NeuronLink12A=1), got '"
                      << text << "'\n";
            return 2;
        }
        std::string error;
        const int n = resolveNeuron(m, text.substr(0, eq), error);
        if (n < 0) {
            std::cerr << "error: --ccost " << text << ": " << error << "\n";
            return 2;
        }
        m.neurons[n].eqCCost = v;
        SINEW_ASSERT(model::setNeuronEqCCost(*loaded->document, m.neurons[n].name, v),
                     "a compiled neuron is in its document");
    }

    const std::unique_ptr<dynamics::Simulation> sim = simulationForCommand(m, std::cerr);
    if (!sim) return 1;
    analysis::EquilibrationOptions eo;
    eo.type = type;
    const analysis::EquilibrationResult result = analysis::equilibrate(*sim, eo);
    std::optional<analysis::StabilityReport> stability;
    if (result.solved()) stability = analysis::analyzeStability(*sim);

    std::string saved, saveError;
    if (!o.out.empty()) {
        if (!result.solved()) {
            saveError = "not saved: the equilibration did not succeed";
        } else if (!analysis::writeEquilibrium(result, *loaded->document)) {
            saveError = "not saved: the equilibrium's synapses could not be written into the file";
        } else {
            if (type)
                SINEW_ASSERT(model::setEquilibrationType(*loaded->document, model::toString(*type)),
                             "the loaded file has a root element");
            if (loaded->document->saveFile(o.out, &saveError)) saved = o.out, saveError.clear();
        }
    }

    if (o.json) {
        nlohmann::json j = analysis::toJson(result, stability ? &*stability : nullptr);
        j["file"] = o.file;
        j["output"] = saved.empty() ? nlohmann::json(nullptr) : nlohmann::json(saved);
        std::cout << jsonText(j) << "\n";
    } else {
        std::cout << analysis::formatEquilibrationLog(result, stability ? &*stability : nullptr);
        if (!saved.empty()) std::cout << "saved " << saved << "\n";
    }
    if (!saveError.empty()) {
        std::cerr << "error: " << o.out << ": " << saveError << "\n";
        if (result.solved()) return 1;
    }
    return result.solved() ? 0 : 1;
}

std::function<int()> setup(CLI::App& app) {
    auto opts = std::make_shared<EquilibrateOptions>();
    auto* cmd = app.add_subcommand(
        "equilibrate",
        "Choose the muscle activations that hold the posture (a QP: active-set method, "
        "Ipopt for large ones), print the seed's equilibration log and the stability of the "
        "equilibrium (exit 0: solved, 1: infeasible or failed, 2: usage)");
    cmd->add_option("FILE", opts->file, "body file (.nmcb)")->required();
    cmd->add_option("--set", opts->sets,
                    "DOF=VALUE: set a DOF position first (radians, or 20deg); repeatable");
    cmd->add_option("--type", opts->type,
                    "MinimumActivation, MinimumForce or UserDefined (overrides the file's "
                    "EquilibrationType; any case)");
    cmd->add_option("--ccost", opts->ccosts,
                    "NEURON=VALUE: set a motor neuron's EqCCost first (neuron output units); "
                    "repeatable");
    cmd->add_option("-o,--output", opts->out,
                    "save the equilibrated model (new synapses, --set postures, --ccost, "
                    "--type) to this file (atomic)");
    cmd->add_flag("--json", opts->json, "print one JSON object instead of the log");
    return [opts]() { return run(*opts); };
}

SINEW_COMMAND(40, setup);

}  // namespace
}  // namespace sinew::cli
