#pragma once
// The Simbody system built from a compiled Model: one primitive mobilizer per unlocked DOF
// (Pin for a rotation, Slider for a translation, chained through massless bodies), locked
// DOFs folded into the fixed frames between them (a body with every DOF locked is welded),
// gravity, and one force element for the Zajac muscles, each activated by its motor
// neuron's output (NeuronNetwork.h: constant and feedback synapses, activation dynamics),
// and one for the perturbations' forces and moments; a locked DOF a Motion perturbation
// moves is a mobilizer with Simbody prescribed motion instead of a fixed frame.
// Owns the MultibodySystem, the current State and, during runs, the past that delayed
// feedback reads (outside a run the past is the present held constant).
//
// Locked DOFs are built in, not constrained: they cost nothing per step. Locking,
// unlocking or moving a locked DOF rebuilds the Simbody system (well under a millisecond
// for the seed's model) and keeps every position, velocity, synapse and the time.
#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sinew/dynamics/Snapshot.h"
#include "sinew/model/Model.h"
#include "sinew/physiology/NeuronNetwork.h"

namespace SimTK {
class MultibodySystem;
class SimbodyMatterSubsystem;
class State;
}  // namespace SimTK

namespace sinew::dynamics {

// What a muscle is doing at the current state.
struct MuscleState {
    double length = 0;                 // L_M (m), sum of segment lengths
    double velocity = 0;               // dL_M/dt (m/s), negative = shortening
    double normalizedFiberLength = 0;  // L_F / L_F0
    double afl = 0, pfl = 0, fv = 0;   // curve values at this state
    double activation = 0;
    double force = 0;                  // tension (N)
    Eigen::VectorXd momentArms;        // -dL_M/dq, one per unlocked DOF (state order)
};

// What the constructor throws for a model it cannot build (a body Simbody refuses, a muscle
// without a curve): the message names the body, DOF or muscle; line is where it is in the
// file. Build through makeSimulation (MakeSimulation.h), which turns it into a diagnostic.
struct ModelError : std::invalid_argument {
    ModelError(int where, const std::string& message)
        : std::invalid_argument(message), line(where) {}
    int line = 0;
};

class Simulation {
public:
    // Throws ModelError, or Simbody's exception; use makeSimulation.
    explicit Simulation(model::Model model);
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    const model::Model& model() const { return model_; }

    // --- DOFs, indexed in state order (Model::dofOrder()) ---
    int dofCount() const;
    const std::string& dofName(int dof) const;
    int findDof(const std::string& name) const;  // case-insensitive, -1 when absent
    bool isRotation(int dof) const;
    double position(int dof) const;
    double velocity(int dof) const;
    // A locked DOF a Motion perturbation moves ignores it: its position is a function of
    // time (setTime); its held position is its State in the Document.
    void setPosition(int dof, double q);
    void setVelocity(int dof, double u);
    bool isLocked(int dof) const;
    // A locked DOF has zero velocity. Rebuilds the Simbody system (see above).
    void setLocked(int dof, bool locked);
    std::vector<int> unlockedDofs() const;  // in state order

    // --- Muscles and neurons (indices as in the Model) ---
    int muscleCount() const;
    double activation(int muscle) const;
    // Sets the neuron's constant synapse (and settles the activation states, below).
    void setNeuronSynapse(int neuron, double value);
    double neuronSynapse(int neuron) const;
    int neuronCount() const;
    // Every neuron's output at the current state, in Model order.
    Eigen::VectorXd neuronOutputs() const;
    double neuronOutput(int neuron) const;
    // What the feedback synapses add to each neuron's input now: the input less its
    // constant synapse (before saturation), in Model order.
    Eigen::VectorXd neuronFeedback() const;
    const physiology::NeuronNetwork& network() const;

    // --- Activation states: one per neuron with an ActivationTimeConstant, Model order ---
    int activationStateCount() const;
    double activationState(int state) const;
    void setActivationState(int state, double value);  // as given: not settled
    Eigen::VectorXd activationRates() const;           // da/dt of every activation state
    // Sets every activation state to its neuron's output at the current state, so that a
    // state edited outside a run starts with its activations at rest. Construction, a
    // rebuild, setNeuronSynapse and resetToInitialState do it; setPosition and
    // setVelocity do not (a linearisation moves positions alone).
    void settleActivations();

    // --- Delayed feedback ---
    // The Simulator calls beginRun() before integrating: the past becomes the current
    // state held constant, unless the run continues the last one (nothing was set since).
    // Then recordStep() after every step the integrator accepts (s realised or not).
    void beginRun();
    void recordStep(const SimTK::State& s);
    // For a linearisation: the values of the delayed inputs (NeuronNetwork::delayedInputs)
    // at the current state, fixed values in their place (null: back to the past), and the
    // present values of their sources (what those inputs will read a delay later).
    Eigen::VectorXd delayedInputValues() const;
    void setDelayedInputs(const Eigen::VectorXd* values);
    Eigen::VectorXd delayedSourceValues() const;
    MuscleState muscleState(int muscle) const;
    // Every muscle's state, in Model order: the network (and so the activations) evaluated
    // once, where a loop over muscleState(i) evaluates it once per muscle.
    std::vector<MuscleState> muscleStates() const;
    // Every muscle's tension (N) and activation at the current state, in Model order.
    void muscleForces(Eigen::VectorXd& forces, Eigen::VectorXd& activations) const;

    // --- Dynamics at the current state ---
    // All DOFs; locked ones 0, but a locked DOF a Motion perturbation moves has its
    // prescribed acceleration.
    Eigen::VectorXd accelerations() const;
    Eigen::MatrixXd massMatrix() const;             // unlocked DOFs only
    // Per unlocked DOF, in O(DOFs): its diagonal entry of the mass matrix (the inertia it
    // moves when every DOF it carries is held), its articulated-body pivot (the inertia it
    // moves when they turn freely; det M is their product, so a zero pivot is a singular
    // matrix), and the most any axis could move of what it carries (for a rotation, half
    // the trace of that inertia about the joint; for a translation, its mass).
    struct InertiaFelt {
        double held = 0, free = 0, most = 0;  // kg m^2 for rotations, kg for translations
    };
    std::vector<InertiaFelt> inertiaFelt() const;
    Eigen::VectorXd gravityForces() const;          // unlocked DOFs only, generalised
    // Accelerations of the unlocked DOFs per unit tension of each muscle
    // (unlocked x muscles): M_uu^-1 * moment arms.
    Eigen::MatrixXd accelerationPerUnitForce() const;
    // The muscle's tension (N) by its law at the given path length (m), lengthening
    // velocity (m/s) and activation: what it pulls with in any state that has them.
    double muscleTension(int muscle, double length, double velocity, double activation) const;
    // The muscles whose path spans the DOF (whose length it changes), in Model order.
    std::vector<int> musclesSpanning(int dof) const;
    // Per unlocked DOF, the inverse dynamics' imbalance at the current state for the given
    // accelerations (all DOFs, as accelerations() gives them): M udot + Coriolis and
    // gyroscopic terms - gravity - the perturbations' and the push's loads - the tensions
    // of the listed muscles only, each at the given activation (per muscle, Model order).
    // Realises Stage::Velocity, not the forward dynamics. With every muscle listed and
    // udot = accelerations() it is zero; a linearisation differentiates it with only the
    // muscles that span the moved DOF, as the others' forces do not change.
    Eigen::VectorXd forceImbalance(const Eigen::VectorXd& udot, const std::vector<int>& muscles,
                                   const Eigen::VectorXd& activations) const;
    double kineticEnergy() const;
    double potentialEnergy() const;  // gravity only
    double time() const;
    // E.g. to show a recorded sample; a DOF a Motion perturbation moves goes where it is then.
    void setTime(double t);

    // --- Perturbations (Model::perturbations, in order) ---
    // A locked DOF a Motion moves stays locked here (isLocked, not in unlockedDofs): its
    // position and velocity are the lock's position plus the Motion's shape and its rate.
    int perturbationCount() const;
    // Each perturbation's shape value at the current time (N, N m, m or rad; its EqWrench
    // not included): the <perturbation>_value columns of a recording.
    Eigen::VectorXd perturbationValues() const;
    // Off: every Force and Moment is its EqWrench alone (what equilibration balances); on
    // (the default), EqWrench plus the shape's value along ApplicationDirection. Motions
    // are not affected.
    void setPerturbationShapesActive(bool on);
    bool perturbationShapesActive() const;
    // The times at which a Force's or Moment's value jumps (model::jumpTimes), sorted.
    const std::vector<double>& perturbationJumps() const;
    // For the Simulator: the time of the jump an integrator step is about to end on (NaN:
    // none), so that the step reads the values from before it there (Simbody evaluates at
    // the step's end too), while a step that starts on a jump reads those after it. The
    // caller starts its integrator again after a change: cached accelerations are stale.
    void setPerturbationsLeftLimitAt(double t);

    // --- The mouse push (the GUI's Ctrl+drag on a body during a run) ---
    // A spring and damper from a point of a body to a target point in space, as MuJoCo's
    // viewer pulls a body: F = k (target - p) - c v at the point p (velocity v), with
    // k = m (2 pi f)^2 and c = 2 m (2 pi f) for the body's mass m and f = kPushFrequency,
    // so a body of any mass follows the cursor alike (critically damped on its own).
    struct Push {
        int body = -1;                     // index into Model::bodies
        Eigen::Vector3d station{0, 0, 0};  // the point, in the body's frame (m)
        Eigen::Vector3d target{0, 0, 0};   // global (m)
    };
    static constexpr double kPushFrequency = 1.0;  // Hz
    // Thread-safe: the GUI thread asks while a worker runs the Simulator, which takes the
    // newest request at the start of every output interval (latchPush). nullopt ends it.
    // A body that does not exist is ignored.
    void requestPush(const std::optional<Push>& push);
    // For the Simulator: the newest request becomes the push that acts (off: none acts,
    // the request stays for the next run). True when that changed what acts; the caller
    // starts its integrator again.
    bool latchPush(bool on = true);
    // The push acting at the current state: its force (global, N) and point (global, m);
    // false (and zeros) when none acts.
    bool pushLoad(Eigen::Vector3d& force, Eigen::Vector3d& point) const;
    // For showing a recorded sample: the push it recorded, drawn by snapshot() while no push
    // acts, until the state is set again (positions, velocities, time, reset, a run).
    void showRecordedPush(const Eigen::Vector3d& force, const Eigen::Vector3d& point);

    Snapshot snapshot() const;

    // The initial state (positions, velocities, locks, synapses, time) for reset.
    void saveInitialState();
    void resetToInitialState();

    // For the dynamics layer: the underlying Simbody objects. The State is realised
    // lazily; realise it before reading what you need. A rebuild (setLocked, moving a
    // locked DOF, a reset to other locks) replaces them all.
    SimTK::MultibodySystem& system();
    const SimTK::MultibodySystem& system() const;
    const SimTK::SimbodyMatterSubsystem& matter() const;
    SimTK::State& state();
    const SimTK::State& state() const;
    void setState(const SimTK::State& s);

private:
    struct Impl;
    struct Setup;  // what a rebuild carries over: DOF values, locks, synapses, time
    void forgetPast();
    Setup setup() const;
    void rebuild(const Setup& s);
    model::Model model_;
    std::unique_ptr<Impl> impl_;
    mutable std::mutex pushMutex_;  // guards pushRequest_
    std::optional<Push> pushRequest_;
    std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> shownPush_;  // force, point
    std::unique_ptr<Setup> initial_;
};

}  // namespace sinew::dynamics
