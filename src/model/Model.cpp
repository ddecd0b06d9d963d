#include "sinew/model/Model.h"

#include "sinew/io/Document.h"
#include "sinew/model/Vocabulary.h"

namespace sinew::model {

Eigen::Matrix3d RigidBody::inertiaMatrix() const {
    // File order: Ixx Iyy Izz Ixy Iyz Ixz (tensor entries).
    Eigen::Matrix3d I;
    I << inertia[0], inertia[3], inertia[5],
         inertia[3], inertia[1], inertia[4],
         inertia[5], inertia[4], inertia[2];
    return I;
}

namespace {
template <class T>
int findByName(const std::vector<T>& items, const std::string& name) {
    for (size_t i = 0; i < items.size(); ++i)
        if (io::equalsIgnoreCase(items[i].name, name)) return static_cast<int>(i);
    return -1;
}
}  // namespace

int Model::findBody(const std::string& name) const { return findByName(bodies, name); }
int Model::findMuscle(const std::string& name) const { return findByName(muscles, name); }
int Model::findNeuron(const std::string& name) const { return findByName(neurons, name); }
int Model::findSpline(const std::string& name) const { return findByName(splines, name); }
int Model::findPerturbation(const std::string& name) const {
    return findByName(perturbations, name);
}

std::vector<Model::DofRef> Model::dofOrder() const {
    std::vector<DofRef> out;
    for (size_t b = 0; b < bodies.size(); ++b)
        for (size_t d = 0; d < bodies[b].dofs.size(); ++d)
            out.push_back({static_cast<int>(b), static_cast<int>(d)});
    return out;
}

std::optional<Model::DofRef> Model::findDof(const std::string& name) const {
    for (const auto& r : dofOrder())
        if (io::equalsIgnoreCase(dof(r).name, name)) return r;
    return std::nullopt;
}

std::vector<int> Model::topologicalOrder() const {
    // The compiler has rejected cycles, so every walk up the parents reaches ground. Each
    // body's unplaced ancestors are placed from the top down (no recursion: chains may be
    // thousands of bodies deep).
    std::vector<int> order, up;
    std::vector<bool> placed(bodies.size(), false);
    for (size_t i = 0; i < bodies.size(); ++i) {
        up.clear();
        for (int b = static_cast<int>(i); b != kGround && !placed[b]; b = bodies[b].parent)
            up.push_back(b);
        for (auto it = up.rbegin(); it != up.rend(); ++it) {
            placed[*it] = true;
            order.push_back(*it);
        }
    }
    return order;
}

const std::vector<std::string>& integratorNames() {
    static const std::vector<std::string> names = [] {
        const auto& choices = element("Parameters", "Integrator").choices;
        return std::vector<std::string>(choices.begin(), choices.end());
    }();
    return names;
}

const char* toString(EquilibrationType t) {
    return element("Parameters", "EquilibrationType").choices.at(static_cast<size_t>(t)).data();
}

std::optional<EquilibrationType> parseEquilibrationType(const std::string& text) {
    const auto& choices = element("Parameters", "EquilibrationType").choices;
    for (size_t i = 0; i < choices.size(); ++i)
        if (io::equalsIgnoreCase(std::string(choices[i]), text))
            return static_cast<EquilibrationType>(i);
    return std::nullopt;
}

std::string equilibrationTypeList() {
    return listChoices(element("Parameters", "EquilibrationType").choices);
}

std::string integratorList() { return listChoices(element("Parameters", "Integrator").choices); }

std::string canonicalIntegratorName(const std::string& name) {
    for (const auto& n : integratorNames())
        if (io::equalsIgnoreCase(n, name)) return n;
    return {};
}

// Every integrator offered passes the accuracy tests (IntegratorAccuracyTest); these two
// failed them by far, measured when they were retired (22 December 2026), and no accuracy
// setting brought them there at a usable cost.
std::string retiredIntegratorReason(const std::string& name) {
    struct Retired {
        const char* name;
        const char* why;
    };
    static const Retired retired[] = {
        {"Verlet",
         "Simbody's Verlet integrator (2nd order) misses the accuracy asked: on the tutorial's "
         "model its final state after 1 s was 7e-6 rad off at accuracy 1e-6, and on the "
         "pendulum without muscles 2e-5 rad off even at 1e-11 (67 000 steps)"},
        {"SemiExplicitEuler2",
         "Simbody's semi-explicit Euler integrator (1st order) misses the accuracy asked: on "
         "the tutorial's model its final state after 1 s was 7e-4 rad off at accuracy 1e-6, "
         "and on the pendulum without muscles 2e-3 rad off at 1e-9 (555 000 steps)"},
    };
    for (const Retired& r : retired)
        if (io::equalsIgnoreCase(r.name, name))
            return std::string("'") + r.name + "' is no longer offered: " + r.why;
    return {};
}

std::string integratorNameError(const std::string& name) {
    const std::string retired = retiredIntegratorReason(name);
    return (retired.empty() ? "unknown integrator '" + name + "'" : retired) + "; choose one of " +
           integratorList();
}

}  // namespace sinew::model
