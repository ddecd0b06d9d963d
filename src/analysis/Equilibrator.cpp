#include "sinew/analysis/Equilibrator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <iomanip>
#include <sstream>

#include "sinew/Assert.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/io/Document.h"
#include "sinew/model/DocumentEdits.h"
#include "sinew/physiology/ZajacMuscle.h"

namespace sinew::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string joinNames(const std::vector<std::string>& names) {
    std::string out;
    for (size_t i = 0; i < names.size(); ++i) {
        if (i) out += i + 1 == names.size() ? " and " : ", ";
        out += names[i];
    }
    return out;
}

// The muscle's force law with the model's own curves.
physiology::ZajacMuscle lawOf(const model::Model& m, int muscle) {
    const model::Muscle& mu = m.muscles[muscle];
    return physiology::ZajacMuscle(mu.params, m.splines[mu.activeForceLength].curve,
                                   m.splines[mu.passiveForceLength].curve,
                                   m.splines[mu.forceVelocity].curve);
}

double maxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

double maxUnlockedAcceleration(const dynamics::Simulation& sim) {
    const Eigen::VectorXd a = sim.accelerations();
    double m = 0;
    for (int d : sim.unlockedDofs()) m = std::max(m, std::abs(a[d]));
    return m;
}

}  // namespace

const char* toString(EquilibrationStatus s) {
    switch (s) {
        case EquilibrationStatus::Solved: return "solved";
        case EquilibrationStatus::Infeasible: return "infeasible";
        case EquilibrationStatus::NoUnlockedDofs: return "no unlocked DOFs";
        case EquilibrationStatus::NoMuscles: return "no muscles";
        case EquilibrationStatus::InvalidProblem: return "invalid problem";
        case EquilibrationStatus::Failed: return "failed";
    }
    return "failed";
}

std::vector<StateRow> stateRows(const dynamics::Simulation& sim) {
    const int n = sim.dofCount();
    const Eigen::VectorXd a = sim.accelerations();
    std::vector<StateRow> rows;
    rows.reserve(2 * n);
    for (int i = 0; i < n; ++i)
        rows.push_back({i + 1, sim.dofName(i), false, sim.velocity(i), sim.isLocked(i)});
    for (int i = 0; i < n; ++i)
        rows.push_back({n + i + 1, sim.dofName(i), true, a[i], sim.isLocked(i)});
    return rows;
}

namespace {

// The QP as the log prints it (rows: accelerations) and, when wanted, the same QP with
// its rows multiplied by the mass matrix (rows: generalised forces, R x = tau), which is
// what is solved: the moment-arm matrix R is sparse and well conditioned where
// M^-1 R is dense and, for a long chain, conditioned like M.
QuadraticProgram buildProblems(const dynamics::Simulation& sim,
                               const EquilibrationOptions& options,
                               EquilibrationResult& result, QuadraticProgram* torqueRows) {
    const model::Model& m = sim.model();
    result.type = options.type.value_or(m.parameters.equilibrationType);
    result.statesBefore = stateRows(sim);
    result.statesAfter = result.statesBefore;
    const std::vector<int> unlocked = sim.unlockedDofs();
    result.dofs.clear();
    for (int d : unlocked) result.dofs.push_back(sim.dofName(d));
    const int nd = static_cast<int>(unlocked.size());
    const int nm = sim.muscleCount();
    QuadraticProgram qp;

    for (const auto& row : result.statesBefore)
        if (!std::isfinite(row.value)) {
            result.status = EquilibrationStatus::InvalidProblem;
            result.message = "The " + std::string(row.acceleration ? "acceleration" : "velocity") +
                             " of " + row.name + " is not a number: nothing to equilibrate.";
            return qp;
        }

    // Per muscle: the one affine map neuron output v -> force at the current state,
    // F_max cos(alpha) (afl fv v + pfl + eta dL/V_max), applied to EqBounds and EqCCost.
    result.muscles.clear();
    Eigen::VectorXd current(nm);
    Eigen::MatrixXd R(nd, nm);  // moment arms: generalised force per unit tension
    const std::vector<dynamics::MuscleState> states = sim.muscleStates();
    for (int i = 0; i < nm; ++i) {
        const model::Muscle& mu = m.muscles[i];
        const dynamics::MuscleState& ms = states[static_cast<std::size_t>(i)];
        const physiology::ZajacState z = lawOf(m, i).evaluate(ms.length, ms.velocity);
        if (ms.momentArms.size() == nd) R.col(i) = ms.momentArms;
        MuscleEquilibrium e;
        e.name = mu.name;
        e.muscleIndex = i;
        e.neuronIndex = mu.neuron;
        current[i] = ms.force;
        e.x = ms.force;
        e.activation = e.synapse = kNaN;
        if (mu.neuron >= 0) {
            const model::Neuron& n = m.neurons[mu.neuron];
            e.neuron = n.name;
            if (n.eqLower > n.eqUpper) {
                result.status = EquilibrationStatus::InvalidProblem;
                std::ostringstream msg;
                msg << "Neuron " << n.name << ": EqBounds " << n.eqLower << " " << n.eqUpper
                    << " has its lower bound above its upper bound.";
                result.message = msg.str();
                return QuadraticProgram{};
            }
            e.lb = z.force(n.eqLower);
            e.ub = z.force(n.eqUpper);
            e.c = z.force(n.eqCCost);
        } else {
            // No neuron to set: the muscle keeps the force it has.
            e.lb = e.ub = e.c = ms.force;
            result.warnings.push_back("Muscle " + mu.name +
                                      " has no motor neuron: its force is held at its current value.");
        }
        switch (result.type) {
            case model::EquilibrationType::MinimumActivation:
                e.q = e.ub > 0 ? 1.0 / (e.ub * e.ub) : 1.0;
                break;
            case model::EquilibrationType::MinimumForce: e.q = 1.0; break;
            case model::EquilibrationType::UserDefined:
                e.q = mu.neuron >= 0 ? m.neurons[mu.neuron].eqQCost.value_or(0.0) : 0.0;
                break;
        }
        result.muscles.push_back(std::move(e));
    }

    if (nd == 0) {
        result.status = EquilibrationStatus::NoUnlockedDofs;
        result.message = "Every degree of freedom is locked: there is nothing to equilibrate.";
        return QuadraticProgram{};
    }
    if (nm == 0) {
        result.status = EquilibrationStatus::NoMuscles;
        result.message = "The model has no muscles to balance its " + std::to_string(nd) +
                         " unlocked degree" + (nd == 1 ? "" : "s") + " of freedom (" +
                         joinNames(result.dofs) + ").";
        return QuadraticProgram{};
    }

    double maxVelocity = 0;
    for (int d : unlocked) maxVelocity = std::max(maxVelocity, std::abs(sim.velocity(d)));
    if (maxVelocity > 0) {
        std::ostringstream w;
        w << "The velocities are not zero (max " << maxVelocity
          << "): the accelerations are equilibrated at these velocities, but the model will "
             "not stay put. Zero the velocities for a true equilibrium.";
        result.warnings.push_back(w.str());
    }

    // Rows: accelerations of the unlocked DOFs; Aeq x + (udot - Aeq F_current) = 0.
    result.Aeq = sim.accelerationPerUnitForce();
    const Eigen::VectorXd a = sim.accelerations();
    Eigen::VectorXd udot(nd);
    for (int k = 0; k < nd; ++k) udot[k] = a[unlocked[k]];
    result.beq = -(udot - result.Aeq * current);

    qp.Q = Eigen::MatrixXd::Zero(nm, nm);
    qp.c.resize(nm);
    qp.lb.resize(nm);
    qp.ub.resize(nm);
    for (int i = 0; i < nm; ++i) {
        const auto& e = result.muscles[i];
        qp.Q(i, i) = e.q;
        qp.c[i] = e.c;
        qp.lb[i] = e.lb;
        qp.ub[i] = e.ub;
    }
    qp.Aeq = result.Aeq;
    qp.beq = result.beq;
    result.Q = qp.Q;
    if (!qp.Aeq.allFinite() || !qp.beq.allFinite() || !qp.c.allFinite() || !qp.lb.allFinite() ||
        !qp.ub.allFinite() || !qp.Q.allFinite()) {
        result.status = EquilibrationStatus::InvalidProblem;
        result.message = "The equilibration problem holds a NaN or an infinity (a degenerate "
                         "muscle path or mass matrix?).";
        return QuadraticProgram{};
    }
    if (torqueRows) {
        // tau = M udot - R F_current is everything but the muscles; R x = -tau balances it.
        const Eigen::MatrixXd M = sim.massMatrix();
        *torqueRows = qp;
        torqueRows->Aeq = R;
        torqueRows->beq = -(M * udot - R * current);
        if (!R.allFinite() || !torqueRows->beq.allFinite()) {
            result.status = EquilibrationStatus::InvalidProblem;
            result.message = "The moment arms or the mass matrix hold a NaN or an infinity.";
            return QuadraticProgram{};
        }
    }
    result.status = EquilibrationStatus::Failed;  // not solved yet
    return qp;
}

}  // namespace

QuadraticProgram buildEquilibrationProblem(const dynamics::Simulation& sim,
                                           const EquilibrationOptions& options,
                                           EquilibrationResult& result) {
    return buildProblems(sim, options, result, nullptr);
}

namespace {

// Every motor neuron's synapse so that its muscle makes exactly result.muscles[i].x, then
// (polish) Newton steps on Simbody's accelerations; fills what follows from the forces.
// Without apply, only what the synapses would be.
void setNeuronsForForces(dynamics::Simulation& sim, const QuadraticProgram& qp,
                         EquilibrationResult& result, bool apply, bool polish) {
    const int nm = qp.variables();
    SINEW_ASSERT(static_cast<int>(result.muscles.size()) == nm,
                 "the equilibration QP has one variable per muscle of the result");
    const model::Model& m = sim.model();
    std::vector<double> neuronValue(m.neurons.size(), kNaN);
    auto computeActivations = [&](bool warn) {
        std::fill(neuronValue.begin(), neuronValue.end(), kNaN);
        const std::vector<dynamics::MuscleState> states = sim.muscleStates();
        for (int i = 0; i < nm; ++i) {
            MuscleEquilibrium& e = result.muscles[i];
            if (e.neuronIndex < 0) continue;
            const dynamics::MuscleState& ms = states[static_cast<std::size_t>(i)];
            double act = lawOf(m, i).activationForForce(ms.length, ms.velocity, e.x);
            if (!std::isfinite(act)) act = sim.neuronSynapse(e.neuronIndex);  // no active force here
            e.activation = act;
            double& v = neuronValue[e.neuronIndex];
            if (warn) {
                const model::Neuron& n = m.neurons[e.neuronIndex];
                const double tol = 1e-12 * (1 + std::abs(act));
                if (act < n.outputLower - tol || act > n.outputUpper + tol) {
                    e.outsideOutputBounds = true;
                    std::ostringstream w;
                    w << "Neuron " << n.name << ": the activation " << act << " that makes " << e.x
                      << " N in " << e.name << " is outside its OutputBounds [" << n.outputLower
                      << ", " << n.outputUpper
                      << "]; the neuron saturates and the muscle will not make that force.";
                    result.warnings.push_back(w.str());
                }
                if (std::isfinite(v) && std::abs(v - act) > 1e-9 * (1 + std::abs(act)))
                    result.warnings.push_back("Neuron " + n.name +
                                              " drives more than one muscle and they need "
                                              "different activations; the last one is used.");
            }
            v = act;
        }
    };
    // Each motor neuron's constant synapse so its output is neuronValue: the value less its
    // feedback at this state. Feedback between neurons makes that a fixed point.
    const bool feedback = sim.network().hasFeedback();
    result.feedback = feedback;
    std::vector<double> constant(m.neurons.size(), kNaN);
    auto setSynapses = [&]() {
        for (int pass = 0; pass < 50; ++pass) {
            const Eigen::VectorXd fb = sim.neuronFeedback();
            for (size_t n = 0; n < neuronValue.size(); ++n) {
                if (!std::isfinite(neuronValue[n])) continue;
                constant[n] = neuronValue[n] - fb[static_cast<Eigen::Index>(n)];
                sim.setNeuronSynapse(static_cast<int>(n), constant[n]);
            }
            if (!feedback) return;
            const Eigen::VectorXd out = sim.neuronOutputs();
            double worst = 0;
            for (size_t n = 0; n < neuronValue.size(); ++n)
                if (std::isfinite(neuronValue[n]))
                    worst = std::max(worst,
                                     std::abs(out[static_cast<Eigen::Index>(n)] - neuronValue[n]) /
                                         (1 + std::abs(neuronValue[n])));
            if (worst < 1e-15) return;
        }
    };
    computeActivations(true);
    if (!apply) {  // what the synapses would be, the feedback evaluated as it is now
        const Eigen::VectorXd fb = sim.neuronFeedback();
        for (auto& e : result.muscles)
            if (e.neuronIndex >= 0) {
                e.feedback = fb[e.neuronIndex];
                e.synapse = e.activation - e.feedback;
            }
    }
    if (apply) {
        setSynapses();
        // Newton refinement on Simbody's own accelerations (exact to rounding, where Aeq
        // comes from a dense factorisation of M): correct the free forces by the
        // minimum-norm step that cancels what is left, while it helps.
        const std::vector<int> unlocked = sim.unlockedDofs();
        double amax = maxUnlockedAcceleration(sim);
        for (int pass = 0; polish && pass < 3 && amax > 0; ++pass) {
            std::vector<int> freeVars;
            for (int i = 0; i < nm; ++i) {
                const auto& e = result.muscles[i];
                const double t = 1e-9 * (1 + std::abs(e.ub));
                if (e.neuronIndex >= 0 && e.x - e.lb > t && e.ub - e.x > t) freeVars.push_back(i);
            }
            if (freeVars.empty()) break;
            const Eigen::VectorXd acc = sim.accelerations();
            Eigen::VectorXd a(static_cast<Eigen::Index>(unlocked.size()));
            for (size_t k = 0; k < unlocked.size(); ++k) a[k] = acc[unlocked[k]];
            Eigen::MatrixXd AF(qp.Aeq.rows(), static_cast<Eigen::Index>(freeVars.size()));
            for (size_t k = 0; k < freeVars.size(); ++k) AF.col(k) = qp.Aeq.col(freeVars[k]);
            const Eigen::VectorXd dx = AF.completeOrthogonalDecomposition().solve(-a);
            std::vector<double> old(nm);
            for (int i = 0; i < nm; ++i) old[i] = result.muscles[i].x;
            bool inside = dx.allFinite();
            for (size_t k = 0; k < freeVars.size() && inside; ++k) {
                auto& e = result.muscles[freeVars[k]];
                e.x += dx[k];
                inside = e.x >= e.lb && e.x <= e.ub;
            }
            double anew = amax;
            if (inside) {
                computeActivations(false);
                setSynapses();
                anew = maxUnlockedAcceleration(sim);
            }
            if (!(anew < amax)) {  // no better: keep the QP's forces
                for (int i = 0; i < nm; ++i) result.muscles[i].x = old[i];
                computeActivations(false);
                setSynapses();
                break;
            }
            amax = anew;
        }
        const Eigen::VectorXd fb = sim.neuronFeedback();
        for (auto& e : result.muscles) {
            if (e.neuronIndex < 0) continue;
            e.synapse = sim.neuronSynapse(e.neuronIndex);
            e.feedback = fb[e.neuronIndex];
        }
        Eigen::VectorXd x(nm);
        for (int i = 0; i < nm; ++i) x[i] = result.muscles[i].x;
        result.f = qp.objective(x);
        result.residual = qp.Aeq * x - qp.beq;
        result.maxResidual = maxAbs(result.residual);
        result.statesAfter = stateRows(sim);
        result.maxAccelerationAfter = maxUnlockedAcceleration(sim);
        if (result.maxAccelerationAfter > 1e-6) {
            std::ostringstream w;
            w << "After setting the neurons the largest acceleration is "
              << result.maxAccelerationAfter << ", not ~0.";
            result.warnings.push_back(w.str());
        }
    }
}

EquilibrationResult solveAndApply(dynamics::Simulation& sim, const EquilibrationOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    EquilibrationResult result;
    auto done = [&]() -> EquilibrationResult {
        result.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return result;
    };
    QuadraticProgram torque;
    const QuadraticProgram qp = buildProblems(sim, options, result, &torque);
    if (result.status != EquilibrationStatus::Failed) return done();  // could not be posed
    const int nm = qp.variables();

    const QpSolution sol = solveQuadraticProgram(torque, options.qp);
    result.iterations = sol.iterations;
    result.polished = sol.polished;
    result.ipoptStatus = sol.ipoptStatus;
    if (sol.x.size() == nm)
        for (int i = 0; i < nm; ++i) result.muscles[i].x = sol.x[i];
    result.f = sol.x.size() == nm ? qp.objective(sol.x) : 0.0;
    // The residual in the log's units (accelerations).
    result.residual =
        sol.x.size() == nm ? Eigen::VectorXd(qp.Aeq * sol.x - qp.beq) : Eigen::VectorXd(-qp.beq);
    result.maxResidual = maxAbs(result.residual);

    if (sol.status != QpStatus::Solved) {
        std::set<int> rows(sol.unbalancedRows.begin(), sol.unbalancedRows.end());
        rows.insert(sol.unreachableRows.begin(), sol.unreachableRows.end());
        for (int r : rows) result.unbalancedDofs.push_back(result.dofs[r]);
        if (sol.status == QpStatus::Infeasible) {
            result.status = EquilibrationStatus::Infeasible;
            // The same story as the log's table: the torque (generalised force) the muscles
            // lack where they lack it, and the accelerations that leaves at every DOF (the
            // AEQ*X-BEQ row, coupled through the mass matrix), each with its unit.
            const std::vector<int> free = sim.unlockedDofs();
            auto rounded = [](double v) {
                return std::abs(v) < 5e-6 ? 0.0 : v;
            };  // as printed: no -0.00000
            auto rotation = [&](int row) {
                return row < static_cast<int>(free.size()) && sim.isRotation(free[row]);
            };
            std::ostringstream msg;
            msg << std::fixed << std::setprecision(5);
            msg << "Infeasible: the muscles cannot hold this posture within their EqBounds.";
            if (!result.unbalancedDofs.empty()) {
                msg << (result.unbalancedDofs.size() == 1 ? " This DOF cannot"
                                                          : " These DOFs cannot")
                    << " be balanced:";
                for (size_t k = 0; k < rows.size(); ++k) {
                    const int row = *std::next(rows.begin(), static_cast<long>(k));
                    msg << (k ? ", " : " ") << result.dofs[row];
                    if (sol.closestResidual.size() > row)
                        msg << " (short by " << std::abs(sol.closestResidual[row])
                            << (rotation(row) ? " N m of torque" : " N of force") << ")";
                }
                msg << ".";
            }
            if (result.residual.size() == static_cast<Eigen::Index>(result.dofs.size())) {
                msg << " At the closest the muscles come, the accelerations left (the log's "
                       "AEQ*X-BEQ row) are";
                for (size_t row = 0; row < result.dofs.size(); ++row)
                    msg << (row ? ", " : " ") << result.dofs[row] << " "
                        << rounded(result.residual[static_cast<Eigen::Index>(row)])
                        << (rotation(static_cast<int>(row)) ? " rad/s^2" : " m/s^2");
                msg << ".";
            }
            msg << " Nothing was changed.";
            result.message = msg.str();
        } else {
            result.status = sol.status == QpStatus::Invalid ? EquilibrationStatus::InvalidProblem
                                                            : EquilibrationStatus::Failed;
            result.message = "Equilibration failed: " + sol.message + ". Nothing was changed.";
        }
        return done();
    }

    result.status = EquilibrationStatus::Solved;
    result.message = "Solved: the muscles balance every unlocked degree of freedom.";
    setNeuronsForForces(sim, qp, result, options.apply, true);
    return done();
}

}  // namespace

EquilibrationResult equilibrate(dynamics::Simulation& sim, const EquilibrationOptions& options) {
    std::vector<double> synapses;
    for (int n = 0; n < static_cast<int>(sim.model().neurons.size()); ++n)
        synapses.push_back(sim.neuronSynapse(n));
    // The muscles balance gravity and every perturbation's EqWrench, not a pulse that
    // happens to act at this instant: the shapes are off while the problem is built and
    // solved, and back as they were after.
    struct EquilibriumLoads {
        dynamics::Simulation& sim;
        bool was = sim.perturbationShapesActive();
        explicit EquilibriumLoads(dynamics::Simulation& s) : sim(s) {
            sim.setPerturbationShapesActive(false);
        }
        ~EquilibriumLoads() { sim.setPerturbationShapesActive(was); }
    } loads(sim);
    try {
        return solveAndApply(sim, options);
    } catch (const std::exception& e) {
        // A library's exception (Simbody, Ipopt, std::bad_alloc) is a failed equilibration,
        // and the Simulation gets its synapses back.
        for (size_t n = 0; n < synapses.size(); ++n)
            sim.setNeuronSynapse(static_cast<int>(n), synapses[n]);
        EquilibrationResult result;
        result.status = EquilibrationStatus::Failed;
        result.message =
            std::string("Equilibration failed: ") + e.what() + ". Nothing was changed.";
        return result;
    }
}

EquilibrationResult applyMuscleForces(dynamics::Simulation& sim, const QuadraticProgram& problem,
                                      const EquilibrationResult& posed, const Eigen::VectorXd& x,
                                      bool polish) {
    EquilibrationResult result = posed;
    if (x.size() != problem.variables() ||
        result.muscles.size() != static_cast<std::size_t>(problem.variables())) {
        result.status = EquilibrationStatus::InvalidProblem;
        result.message = "The pattern has " + std::to_string(x.size()) + " forces for " +
                         std::to_string(problem.variables()) + " muscles. Nothing was changed.";
        return result;
    }
    for (int i = 0; i < problem.variables(); ++i)
        result.muscles[static_cast<std::size_t>(i)].x = x[i];
    result.status = EquilibrationStatus::Solved;
    result.message = "Applied: the muscles make the given pattern.";
    const bool was = sim.perturbationShapesActive();
    sim.setPerturbationShapesActive(false);  // the loads F6 balances
    setNeuronsForForces(sim, problem, result, true, polish);
    sim.setPerturbationShapesActive(was);
    return result;
}

bool writeEquilibrium(const EquilibrationResult& result, io::Document& doc) {
    if (!result.solved()) return false;
    bool ok = true;
    // In muscle order, like the Simulation: a neuron shared by muscles keeps the last value.
    for (const auto& e : result.muscles) {
        const double value = std::isfinite(e.synapse) ? e.synapse : e.activation;
        if (e.neuron.empty() || !std::isfinite(value)) continue;
        ok = model::setNeuronSynapse(doc, e.neuron, value) && ok;
    }
    return ok;
}

}  // namespace sinew::analysis
