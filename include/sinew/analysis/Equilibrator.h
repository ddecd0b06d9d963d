#pragma once
// Equilibration (the seed, "Simulation and Equilibration"): the muscle forces x that make
// the accelerations of every unlocked DOF vanish at the current posture,
//   minimise  f = 1/2 (x - x0)' Q (x - x0) + c' (x - x0),  x0 = 0
//   subject to Aeq x = beq,  LB <= x <= UB,
// with Aeq = accelerations per unit muscle tension, beq = minus the accelerations of
// everything but the muscles, and Q, c, LB, UB from the EquilibrationType and each motor
// neuron's EqQCost, EqCCost and EqBounds (converted from neuron output to force by the
// muscle's own force law at the current state). On success every motor neuron's constant
// synapse is set so its muscle makes exactly x_i: its output there (the constant synapse
// plus its feedback synapses evaluated at the equilibrium, the past held constant) is the
// activation that makes x_i, so the posture stays an equilibrium with the loop closed.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "sinew/analysis/QuadraticProgram.h"
#include "sinew/model/Model.h"

namespace sinew::io {
class Document;
}
namespace sinew::dynamics {
class Simulation;
}

namespace sinew::analysis {

enum class EquilibrationStatus {
    Solved,          // synapses set, accelerations ~0
    Infeasible,      // the muscles cannot hold this posture; nothing changed
    NoUnlockedDofs,  // nothing to balance; nothing changed
    NoMuscles,       // unlocked DOFs but no muscle to balance them; nothing changed
    InvalidProblem,  // e.g. EqBounds reversed, a NaN in the state; nothing changed
    Failed,          // Ipopt stopped for another reason; nothing changed
};
const char* toString(EquilibrationStatus s);  // "solved", "infeasible", ...

// One row of the log's states table: velocities (index 1..N) then accelerations
// (N+1..2N) of every DOF in state order.
struct StateRow {
    int index = 0;  // 1-based
    std::string name;
    bool acceleration = false;  // false: a velocity row
    double value = 0;
    bool locked = false;
};
std::vector<StateRow> stateRows(const dynamics::Simulation& sim);

struct MuscleEquilibrium {
    std::string name;
    std::string neuron;      // "" when the muscle has no motor neuron
    int muscleIndex = -1, neuronIndex = -1;
    double q = 0;            // Q's diagonal entry
    double c = 0, lb = 0, ub = 0;  // force units (N)
    double x = 0;            // the force found (N); the current force when not solved
    double activation = 0;   // the neuron output that makes x; NaN when unset
    // The constant synapse that gives that output with the feedback evaluated at the
    // equilibrium (= activation without feedback); NaN when unset.
    double synapse = 0;
    double feedback = 0;               // what the feedback synapses add there (neuron output)
    bool outsideOutputBounds = false;  // the neuron saturates: the muscle will not make x
};

struct EquilibrationOptions {
    std::optional<model::EquilibrationType> type;  // overrides Parameters/EquilibrationType
    QpOptions qp;
    bool apply = true;  // on success, set the synapses in the Simulation
};

struct [[nodiscard]] EquilibrationResult {
    EquilibrationStatus status = EquilibrationStatus::Failed;
    std::string message;  // one sentence for the user
    model::EquilibrationType type = model::EquilibrationType::MinimumActivation;
    std::vector<StateRow> statesBefore, statesAfter;  // after = before unless solved
    std::vector<std::string> dofs;  // unlocked DOFs: the rows of Aeq / beq
    std::vector<MuscleEquilibrium> muscles;
    Eigen::MatrixXd Q, Aeq;   // Aeq: unlocked DOFs x muscles
    Eigen::VectorXd beq;
    Eigen::VectorXd residual;  // Aeq x - beq
    double maxResidual = 0;
    double f = 0;              // 1/2 x'Qx + c'x
    double maxAccelerationAfter = 0;  // max |udot| of the unlocked DOFs after setting
    std::vector<std::string> unbalancedDofs;  // on Infeasible: DOFs that cannot be balanced
    std::vector<std::string> warnings;
    int iterations = 0;     // Ipopt iterations
    bool polished = false;  // the active-set polish certified the optimum
    bool feedback = false;  // the model has feedback synapses (the log shows them)
    std::string ipoptStatus;
    double seconds = 0;     // wall time of equilibrate()
    bool solved() const { return status == EquilibrationStatus::Solved; }
};

// Builds the QP of the current state (no solve): rows, columns and every coefficient.
// Fills result.{type, dofs, muscles (q, c, lb, ub), Q, Aeq, beq, statesBefore}; returns
// the QP. On a problem that cannot be posed, result.status / message say why and the QP
// is empty. It balances the loads as sim has them (equilibrate turns the perturbations'
// shapes off first).
QuadraticProgram buildEquilibrationProblem(const dynamics::Simulation& sim,
                                           const EquilibrationOptions& options,
                                           EquilibrationResult& result);

// Builds, solves and (on success, when options.apply) sets every motor neuron's synapse in
// sim. The muscles balance gravity plus every perturbation's EqWrench: the perturbations'
// shapes are off meanwhile (Simulation::setPerturbationShapesActive) and restored after.
// On any other status sim is left exactly as it was.
EquilibrationResult equilibrate(dynamics::Simulation& sim, const EquilibrationOptions& options = {});

// Sets every motor neuron's synapse so that its muscle makes the force x_i, as equilibrate()
// does with its own solution, then (polish) Newton steps on Simbody's accelerations cancel
// what rounding left, moving only forces inside their bounds. problem and posed come from
// buildEquilibrationProblem at sim's current state; x is a point of that problem's
// polytope (Aeq x = beq, LB <= x <= UB). The perturbations' shapes are off meanwhile, as in
// equilibrate(). Returns posed completed as a solved equilibration's result: forces,
// activations, synapses, f, residual, states after.
EquilibrationResult applyMuscleForces(dynamics::Simulation& sim, const QuadraticProgram& problem,
                                      const EquilibrationResult& posed, const Eigen::VectorXd& x,
                                      bool polish = true);

// Writes a solved result's synapses into the Document (model::setNeuronSynapse), so a
// save keeps them. Returns false (and writes nothing) unless result.solved().
[[nodiscard]] bool writeEquilibrium(const EquilibrationResult& result, io::Document& doc);

}  // namespace sinew::analysis
