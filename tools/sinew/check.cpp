// sinew check FILE [--json]: does the body file compile, and can it be simulated? A summary
// and the diagnostics.
#include <iostream>
#include <nlohmann/json.hpp>

#include "Command.h"
#include "Common.h"
#include "sinew/dynamics/MakeSimulation.h"

namespace sinew::cli {
namespace {

nlohmann::json toJson(const model::LoadedModel& loaded, const model::Diagnostics& diagnostics,
                      bool ok) {
    using nlohmann::json;
    json j;
    j["ok"] = ok;
    json bodies = json::array(), dofs = json::array(), muscles = json::array(),
         neurons = json::array(), splines = json::array(), diags = json::array(),
         perturbations = json::array();
    if (const auto& m = loaded.compiled.model) {
        for (const auto& b : m->bodies) {
            bodies.push_back({{"name", b.name},
                              {"parent", b.parent == model::kGround ? "ground" : m->bodies[b.parent].name},
                              {"mass", b.mass}});
            for (const auto& d : b.dofs)
                dofs.push_back({{"name", d.name},
                                {"body", b.name},
                                {"type", d.type == model::DofType::Rotation ? "Rotation" : "Translation"},
                                {"locked", d.locked},
                                {"position", d.position},
                                {"velocity", d.velocity}});
        }
        for (const auto& mu : m->muscles)
            muscles.push_back({{"name", mu.name},
                               {"neuron", m->neurons[mu.neuron].name},
                               {"max_force", mu.params.maxForce},
                               {"path_points", mu.path.size()}});
        for (const auto& n : m->neurons)
            neurons.push_back({{"name", n.name}, {"synapse", n.synapse}});
        for (const auto& s : m->splines)
            splines.push_back({{"name", s.name}, {"points", s.curve.knots().size()}});
        for (const auto& p : m->perturbations)
            perturbations.push_back({{"name", p.name}, {"type", model::toString(p.type)}});
    }
    for (const auto& d : diagnostics.items())
        diags.push_back({{"severity", d.severity == model::Severity::Error ? "error" : "warning"},
                         {"file", d.file},
                         {"line", d.line},
                         {"message", d.message}});
    j["bodies"] = bodies;
    j["dofs"] = dofs;
    j["muscles"] = muscles;
    j["neurons"] = neurons;
    j["splines"] = splines;
    j["perturbations"] = perturbations;
    j["diagnostics"] = diags;
    return j;
}

void printSummary(const model::Model& m, std::ostream& out) {
    int locked = 0, dofCount = 0;
    for (const auto& b : m.bodies)
        for (const auto& d : b.dofs) {
            ++dofCount;
            locked += d.locked;
        }
    out << m.file << ": OK\n";
    out << "  bodies:   " << m.bodies.size() << "\n";
    out << "  dofs:     " << dofCount << " (" << dofCount - locked << " unlocked, " << locked
        << " locked)\n";
    for (const auto& b : m.bodies)
        for (const auto& d : b.dofs)
            out << "    " << (d.locked ? "locked   " : "unlocked ") << d.name << " ("
                << (d.type == model::DofType::Rotation ? "rotation" : "translation") << " of "
                << b.name << ") = " << d.position << "\n";
    out << "  muscles:  " << m.muscles.size() << "\n";
    out << "  neurons:  " << m.neurons.size() << "\n";
    out << "  splines:  " << m.splines.size() << "\n";
    if (!m.perturbations.empty()) {
        out << "  perturbations: " << m.perturbations.size() << "\n";
        for (const auto& p : m.perturbations) {
            out << "    " << model::toString(p.type) << " " << p.name;
            if (p.type == model::PerturbationType::Motion)
                out << " moves " << m.dof(m.dofOrder()[p.dof]).name;
            else out << " on " << m.bodies[p.body].name;
            out << "\n";
        }
    }
}

struct CheckOptions {
    std::string file;
    bool json = false;
};

std::function<int()> setup(CLI::App& app) {
    auto opts = std::make_shared<CheckOptions>();
    auto* cmd = app.add_subcommand("check", "Compile a body file and report its diagnostics "
                                            "(exit 0: compiles, 1: errors, 2: usage)");
    cmd->add_option("FILE", opts->file, "body file (.nmcb or .nmco)")->required();
    cmd->add_flag("--json", opts->json, "print one JSON object instead of text");
    return [opts]() {
        model::LoadedModel loaded = model::loadModel(opts->file);
        // A model that compiles must also build and have a usable mass matrix: the same
        // rules as every command that simulates it.
        model::Diagnostics diagnostics = loaded.compiled.diagnostics;
        const bool ok = loaded.compiled.ok() &&
                        dynamics::makeSimulation(*loaded.compiled.model, diagnostics) != nullptr;
        if (opts->json) {
            std::cout << jsonText(toJson(loaded, diagnostics, ok)) << "\n";
        } else {
            std::cerr << diagnostics.format();
            if (ok) printSummary(*loaded.compiled.model, std::cout);
            else
                std::cout << opts->file << ": " << diagnostics.errorCount() << " error(s), "
                          << diagnostics.warningCount() << " warning(s)\n";
        }
        return ok ? 0 : 1;
    };
}

SINEW_COMMAND(10, setup);

}  // namespace
}  // namespace sinew::cli
