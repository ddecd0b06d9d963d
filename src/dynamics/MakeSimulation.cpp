#include "sinew/dynamics/MakeSimulation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include "ExceptionText.h"

namespace sinew::dynamics {

namespace {

// Below this the mass matrix is singular to double precision: accelerations would carry
// no correct digit. Applied to the diagonal (per DOF type, the units differ) and to the
// eigenvalues of the matrix scaled to a unit diagonal.
constexpr double kSingular = 1e-12;

std::string formatNumber(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

struct DofInfo {
    const model::RigidBody* body;
    const model::DegreeOfFreedom* dof;
};

}  // namespace

bool checkMassMatrix(const Simulation& sim, model::Diagnostics& diagnostics) {
    const model::Model& m = sim.model();
    const std::vector<int> unlocked = sim.unlockedDofs();
    const auto order = m.dofOrder();
    std::vector<DofInfo> info;
    for (int d : unlocked)
        info.push_back({&m.bodies[order[d].body], &m.bodies[order[d].body].dofs[order[d].dof]});
    const Eigen::Index n = static_cast<Eigen::Index>(unlocked.size());
    if (n == 0) return true;
    const Eigen::MatrixXd M = sim.massMatrix();
    auto describe = [&](Eigen::Index k) {
        const bool rotation = info[k].dof->type == model::DofType::Rotation;
        return "'" + info[k].dof->name + "' (" + (rotation ? "rotation" : "translation") +
               " of body '" + info[k].body->name + "')";
    };
    if (!M.allFinite()) {
        diagnostics.error(m.file, info[0].dof->line,
                          "the mass matrix is not finite at this posture (a mass, inertia or "
                          "centre of mass so large that products overflow)");
        return false;
    }
    // Each DOF alone: a zero diagonal entry is a DOF that moves no inertia at all.
    double largest[2] = {0, 0};  // per type: rotations (kg m^2), translations (kg)
    for (Eigen::Index k = 0; k < n; ++k) {
        const int type = info[k].dof->type == model::DofType::Rotation ? 0 : 1;
        largest[type] = std::max(largest[type], M(k, k));
    }
    bool ok = true;
    std::vector<Eigen::Index> regular;
    for (Eigen::Index k = 0; k < n; ++k) {
        const bool rotation = info[k].dof->type == model::DofType::Rotation;
        if (M(k, k) > kSingular * largest[rotation ? 0 : 1] && M(k, k) > 0) {
            regular.push_back(k);
            continue;
        }
        const std::string& body = info[k].body->name;
        std::string msg = "degree of freedom " + describe(k) + " moves " +
                          (M(k, k) > 0 ? "almost " : "") +
                          "no inertia: the mass matrix is singular, so its acceleration is "
                          "undefined. ";
        msg += rotation ? "Body '" + body + "' (with the bodies it carries) has no moment of "
                              "inertia about this axis and its centre of mass lies on it: give "
                              "it an <Inertia>, or lock this DOF"
                        : "Body '" + body + "' (with the bodies it carries) has next to no "
                              "mass: give it a realistic <Mass>, or lock this DOF";
        diagnostics.error(m.file, info[k].dof->line, msg);
        ok = false;
    }
    if (!ok || regular.size() < 2) return ok;
    // Together: the matrix scaled to a unit diagonal (unitless), its smallest eigenvalue
    // and the DOFs of that eigenvector.
    const Eigen::Index r = static_cast<Eigen::Index>(regular.size());
    Eigen::MatrixXd S(r, r);
    for (Eigen::Index a = 0; a < r; ++a)
        for (Eigen::Index b = 0; b < r; ++b)
            S(a, b) = M(regular[a], regular[b]) /
                      std::sqrt(M(regular[a], regular[a]) * M(regular[b], regular[b]));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
    if (es.info() != Eigen::Success || es.eigenvalues()[0] > kSingular) return true;
    const Eigen::VectorXd v = es.eigenvectors().col(0);
    const double vmax = v.cwiseAbs().maxCoeff();
    std::string names;
    int first = -1, count = 0;
    for (Eigen::Index a = 0; a < r; ++a)
        if (std::abs(v[a]) >= 0.2 * vmax) {
            if (first < 0) first = static_cast<int>(regular[a]);
            names += (count++ ? ", " : "") + describe(regular[a]);
        }
    diagnostics.error(m.file, info[first].dof->line,
                      "the mass matrix is singular (smallest scaled eigenvalue " +
                          formatNumber(std::max(es.eigenvalues()[0], 0.0)) +
                          "): together the degrees of freedom " + names +
                          " move no inertia, so their accelerations are undefined (e.g. two "
                          "rotations about one axis through a centre of mass). Give the bodies "
                          "inertia, or lock or remove one of these DOFs");
    return false;
}

std::unique_ptr<Simulation> makeSimulation(const model::Model& model,
                                           model::Diagnostics& diagnostics) {
    std::unique_ptr<Simulation> sim;
    try {
        sim = std::make_unique<Simulation>(model);
        // Every cache at the initial state, so that nothing later is the first to throw.
        sim->accelerations();
    } catch (const ModelError& e) {
        diagnostics.error(model.file, e.line, e.what());
        return nullptr;
    } catch (const std::exception& e) {
        diagnostics.error(model.file, 0,
                          "the multibody system cannot be built: " + oneLine(e.what()));
        return nullptr;
    } catch (...) {
        diagnostics.error(model.file, 0, "the multibody system cannot be built");
        return nullptr;
    }
    try {
        if (!checkMassMatrix(*sim, diagnostics)) return nullptr;
    } catch (const std::exception& e) {
        diagnostics.error(model.file, 0,
                          "the mass matrix cannot be computed: " + oneLine(e.what()));
        return nullptr;
    }
    return sim;
}

}  // namespace sinew::dynamics
