// sinew inspect FILE: the dynamics at the file's state (after --set): every DOF, the
// unlocked DOFs' mass matrix and generalised gravity forces, every muscle's state and
// moment arms.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Command.h"
#include "Common.h"
#include "sinew/dynamics/Simulation.h"

namespace sinew::cli {
namespace {

struct InspectOptions {
    std::string file;
    std::vector<std::string> sets;
    bool json = false;
};

nlohmann::json toJson(const dynamics::Simulation& sim) {
    using nlohmann::json;
    json j;
    json dofs = json::array();
    for (int d = 0; d < sim.dofCount(); ++d)
        dofs.push_back({{"name", sim.dofName(d)},
                        {"type", sim.isRotation(d) ? "Rotation" : "Translation"},
                        {"position", sim.position(d)},
                        {"velocity", sim.velocity(d)},
                        {"locked", sim.isLocked(d)}});
    j["dofs"] = dofs;
    const auto unlocked = sim.unlockedDofs();
    json names = json::array();
    for (int d : unlocked) names.push_back(sim.dofName(d));
    j["unlocked_dofs"] = names;
    const Eigen::MatrixXd M = sim.massMatrix();
    json mm = json::array();
    for (Eigen::Index r = 0; r < M.rows(); ++r) {
        json row = json::array();
        for (Eigen::Index c = 0; c < M.cols(); ++c) row.push_back(M(r, c));
        mm.push_back(row);
    }
    j["mass_matrix"] = mm;
    const Eigen::VectorXd G = sim.gravityForces();
    j["gravity_forces"] = std::vector<double>(G.data(), G.data() + G.size());
    const Eigen::VectorXd a = sim.accelerations();
    json acc = json::array();
    for (int d : unlocked) acc.push_back(a[d]);
    j["accelerations"] = acc;
    json muscles = json::array();
    const std::vector<dynamics::MuscleState> states = sim.muscleStates();
    for (int m = 0; m < sim.muscleCount(); ++m) {
        const dynamics::MuscleState& s = states[static_cast<std::size_t>(m)];
        json arms = json::object();
        for (size_t k = 0; k < unlocked.size(); ++k) arms[sim.dofName(unlocked[k])] = s.momentArms[k];
        muscles.push_back({{"name", sim.model().muscles[m].name},
                           {"length", s.length},
                           {"velocity", s.velocity},
                           {"normalized_fiber_length", s.normalizedFiberLength},
                           {"afl", s.afl},
                           {"pfl", s.pfl},
                           {"fv", s.fv},
                           {"activation", s.activation},
                           {"force", s.force},
                           {"moment_arms", arms}});
    }
    j["muscles"] = muscles;
    j["kinetic_energy"] = sim.kineticEnergy();
    j["potential_energy"] = sim.potentialEnergy();
    return j;
}

void printText(const dynamics::Simulation& sim, std::ostream& out) {
    const auto unlocked = sim.unlockedDofs();
    size_t w = 4;
    for (int d = 0; d < sim.dofCount(); ++d) w = std::max(w, sim.dofName(d).size());
    const int W = static_cast<int>(w);
    out << std::setprecision(6);
    out << "Degrees of freedom (" << sim.dofCount() << ", " << unlocked.size() << " unlocked)\n";
    out << "  " << std::left << std::setw(W) << "name" << std::right << std::setw(14)
        << "position" << std::setw(14) << "velocity" << "  locked\n";
    for (int d = 0; d < sim.dofCount(); ++d)
        out << "  " << std::left << std::setw(W) << sim.dofName(d) << std::right << std::setw(14)
            << sim.position(d) << std::setw(14) << sim.velocity(d) << "  "
            << (sim.isLocked(d) ? "*" : "") << "\n";

    if (!unlocked.empty()) {
        out << "\nMass matrix of the unlocked DOFs\n  " << std::setw(W) << "";
        for (int d : unlocked) out << std::setw(14) << sim.dofName(d);
        out << "\n";
        const Eigen::MatrixXd M = sim.massMatrix();
        for (Eigen::Index r = 0; r < M.rows(); ++r) {
            out << "  " << std::left << std::setw(W) << sim.dofName(unlocked[r]) << std::right;
            for (Eigen::Index c = 0; c < M.cols(); ++c) out << std::setw(14) << M(r, c);
            out << "\n";
        }
        const Eigen::VectorXd G = sim.gravityForces();
        const Eigen::VectorXd a = sim.accelerations();
        out << "\nGeneralised gravity forces and accelerations\n";
        for (size_t k = 0; k < unlocked.size(); ++k)
            out << "  " << std::left << std::setw(W) << sim.dofName(unlocked[k]) << std::right
                << "  gravity " << std::setw(13) << G[static_cast<Eigen::Index>(k)]
                << "  acceleration " << std::setw(13) << a[unlocked[k]] << "\n";
    }

    if (sim.muscleCount() > 0) {
        size_t mw = 6;
        for (const auto& m : sim.model().muscles) mw = std::max(mw, m.name.size());
        const int MW = static_cast<int>(mw);
        out << "\nMuscles\n  " << std::left << std::setw(MW) << "name" << std::right;
        for (const char* h : {"length", "velocity", "L_F/L_F0", "afl", "pfl", "fv", "activation",
                              "force"})
            out << std::setw(12) << h;
        out << "\n";
        const std::vector<dynamics::MuscleState> states = sim.muscleStates();
        for (int m = 0; m < sim.muscleCount(); ++m) {
            const auto& s = states[static_cast<std::size_t>(m)];
            out << "  " << std::left << std::setw(MW) << sim.model().muscles[m].name << std::right;
            for (double v : {s.length, s.velocity, s.normalizedFiberLength, s.afl, s.pfl, s.fv,
                             s.activation, s.force})
                out << std::setw(12) << v;
            out << "\n";
        }
        if (!unlocked.empty()) {
            out << "\nMoment arms (-dL/dq)\n  " << std::left << std::setw(MW) << "muscle"
                << std::right;
            for (int d : unlocked) out << std::setw(14) << sim.dofName(d);
            out << "\n";
            for (int m = 0; m < sim.muscleCount(); ++m) {
                const auto& s = states[static_cast<std::size_t>(m)];
                out << "  " << std::left << std::setw(MW) << sim.model().muscles[m].name
                    << std::right;
                for (Eigen::Index k = 0; k < s.momentArms.size(); ++k)
                    out << std::setw(14) << s.momentArms[k];
                out << "\n";
            }
        }
    }
}

std::function<int()> setup(CLI::App& app) {
    auto o = std::make_shared<InspectOptions>();
    auto* cmd = app.add_subcommand(
        "inspect", "Show the dynamics at the model's state: DOFs, mass matrix, gravity "
                   "forces, muscle states and moment arms");
    cmd->add_option("FILE", o->file, "body file (.nmcb or .nmco)")->required();
    cmd->add_option("--set", o->sets, "DOF=VALUE: set a DOF position first (radians, or 20deg)");
    cmd->add_flag("--json", o->json, "print one JSON object instead of text");
    return [o]() {
        auto loaded = loadForCommand(o->file, o->sets, std::cerr);
        if (!loaded) return 1;
        const std::unique_ptr<dynamics::Simulation> sim =
            simulationForCommand(*loaded->compiled.model, std::cerr);
        if (!sim) return 1;
        if (o->json) std::cout << jsonText(toJson(*sim)) << "\n";
        else printText(*sim, std::cout);
        return 0;
    };
}

SINEW_COMMAND(30, setup);

}  // namespace
}  // namespace sinew::cli
