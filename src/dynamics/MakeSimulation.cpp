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
    // O(DOFs): no n x n matrix unless there is a problem to name (a 10 000-link chain has
    // a 800 MB mass matrix and its eigenvalues take hours).
    const std::vector<Simulation::InertiaFelt> felt = sim.inertiaFelt();
    auto describe = [&](Eigen::Index k) {
        const bool rotation = info[k].dof->type == model::DofType::Rotation;
        return "'" + info[k].dof->name + "' (" + (rotation ? "rotation" : "translation") +
               " of body '" + info[k].body->name + "')";
    };
    for (Eigen::Index k = 0; k < n; ++k)
        if (!std::isfinite(felt[k].held)) {
            diagnostics.error(m.file, info[k].dof->line,
                              "the mass matrix is not finite at this posture (a mass, inertia "
                              "or centre of mass so large that products overflow)");
            return false;
        }
    // Each DOF alone: a zero diagonal entry is a DOF that moves no inertia at all. It is
    // compared with what the DOF carries, not with the largest entry: the tip of a
    // 10 000-link chain moves 1e-12 of what its base does, and rightly so.
    bool ok = true;
    for (Eigen::Index k = 0; k < n; ++k) {
        const bool rotation = info[k].dof->type == model::DofType::Rotation;
        const double held = felt[k].held;
        if (held > kSingular * felt[k].most && held > 0) continue;
        const std::string& body = info[k].body->name;
        std::string msg = "degree of freedom " + describe(k) + " moves " +
                          (held > 0 ? "almost " : "") +
                          "no inertia: the mass matrix is singular, so its acceleration is "
                          "undefined. ";
        msg += rotation ? "Body '" + body +
                              "' (with the bodies it carries) has no moment of "
                              "inertia about this axis and its centre of mass lies on it: give "
                              "it an <Inertia>, or lock this DOF"
                        : "Body '" + body +
                              "' (with the bodies it carries) has next to no "
                              "mass: give it a realistic <Mass>, or lock this DOF";
        diagnostics.error(m.file, info[k].dof->line, msg);
        ok = false;
    }
    if (!ok) return false;
    // Together: det M is the product of the articulated pivots, each at most its diagonal
    // entry, computed from the tips inwards. A pivot (nearly) zero is a combination of its
    // DOF and those it carries that moves no inertia; the pivots inboard of it are then
    // roundoff, so the outermost such DOF is named.
    auto depth = [&](Eigen::Index k) {
        int levels = 0;
        for (int b = order[unlocked[k]].body; b != model::kGround; b = m.bodies[b].parent) ++levels;
        return std::pair(levels, order[unlocked[k]].dof);
    };
    Eigen::Index worst = -1;
    std::pair<int, int> worstDepth;
    for (Eigen::Index k = 0; k < n; ++k) {
        if (felt[k].free > kSingular * felt[k].held) continue;
        const auto dk = depth(k);
        if (worst < 0 || dk > worstDepth) worst = k, worstDepth = dk;
    }
    if (worst < 0) return true;
    // Name the DOFs: the eigenvector of the smallest eigenvalue of the matrix scaled to a
    // unit diagonal (unitless), when the matrix is small enough to decompose.
    constexpr Eigen::Index kNameLimit = 600;
    std::string names = describe(worst) + " and the degrees of freedom of the bodies it carries";
    Eigen::Index first = worst;
    const double kept = felt[worst].free / felt[worst].held;
    std::string measure = "the DOF keeps " +
                          formatNumber(std::isfinite(kept) ? std::max(kept, 0.0) : 0.0) +
                          " of its inertia when those it carries turn freely";
    if (n <= kNameLimit) {
        const Eigen::MatrixXd M = sim.massMatrix();
        const Eigen::VectorXd d = M.diagonal().cwiseSqrt().cwiseInverse();
        const Eigen::MatrixXd S = d.asDiagonal() * M * d.asDiagonal();
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
        if (es.info() == Eigen::Success) {
            const Eigen::VectorXd v = es.eigenvectors().col(0);
            const double vmax = v.cwiseAbs().maxCoeff();
            names.clear();
            first = -1;
            int count = 0;
            for (Eigen::Index a = 0; a < n; ++a)
                if (std::abs(v[a]) >= 0.2 * vmax) {
                    if (first < 0) first = a;
                    names += (count++ ? ", " : "") + describe(a);
                }
            measure =
                "smallest scaled eigenvalue " + formatNumber(std::max(es.eigenvalues()[0], 0.0));
        }
    }
    diagnostics.error(m.file, info[first].dof->line,
                      "the mass matrix is singular (" + measure +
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
