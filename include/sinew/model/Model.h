#pragma once
// The compiled model: typed, validated, every cross-reference resolved to an index.
// Built from a Document by compile() (Compiler.h); never edited directly: edits go to
// the Document and the Model is compiled again.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "sinew/model/NaturalCubicSpline.h"
#include "sinew/model/Perturbation.h"

namespace sinew::model {

inline constexpr int kGround = -1;  // parent index of a body attached to ground

enum class DofType { Translation, Rotation };

struct Posture {
    std::string name;
    double position = 0;
    double velocity = 0;
};

struct DegreeOfFreedom {
    std::string name;
    DofType type = DofType::Rotation;
    Eigen::Vector3d axis{0, 0, 1};  // unit length, in the frame made by the DOFs before it
    double position = 0;            // State: first number
    double velocity = 0;            // State: second number
    bool locked = false;
    std::vector<Posture> postures;
    int line = 0;
};

struct RigidBody {
    std::string name;
    int parent = kGround;                          // index into Model::bodies, or kGround
    Eigen::Vector3d frameLocation{0, 0, 0};        // in the parent's frame
    double mass = 1;
    Eigen::Vector3d centerOfMass{0, 0, 0};         // body frame
    // Ixx Iyy Izz Ixy Iyz Ixz about the centre of mass, body axes (tensor entries).
    Eigen::Matrix<double, 6, 1> inertia = Eigen::Matrix<double, 6, 1>::Zero();
    std::vector<DegreeOfFreedom> dofs;             // in file order
    int line = 0;

    Eigen::Matrix3d inertiaMatrix() const;
};

struct PathPoint {
    int body = kGround;               // index into Model::bodies, or kGround
    Eigen::Vector3d location{0, 0, 0};  // in that body's frame
    int line = 0;
};

struct ZajacParameters {
    double maxForce = 0;            // F_max (N)
    double tendonSlackLength = 0;   // L_TS (m)
    double optimalFiberLength = 0;  // L_F0 (m)
    double pennationAngle = 0;      // alpha (rad)
    double passiveDamping = 0;      // eta
    double timescale = 0.1;         // tau_max (s)
};

struct Muscle {
    std::string name;
    int neuron = -1;                // index into Model::neurons (its motor neuron)
    ZajacParameters params;
    int activeForceLength = -1;     // indices into Model::splines
    int passiveForceLength = -1;
    int forceVelocity = -1;
    std::vector<PathPoint> path;
    int line = 0;
};

// A quantity of the model a feedback synapse reads (FeedbackPath.h parses its PATH).
enum class SignalKind {
    DofPosition,        // rad or m
    DofVelocity,        // rad/s or m/s
    MuscleLength,       // L_M (m)
    MuscleVelocity,     // dL_M/dt (m/s), positive when lengthening
    MuscleFiberLength,  // L_F / L_F0 (normalised)
    MuscleForce,        // tension (N)
    MuscleActivation,   // a
    NeuronOutput,       // the neuron's output
};
struct Signal {
    SignalKind kind = SignalKind::DofPosition;
    int index = -1;  // a DOF in state order (Model::dofOrder), a muscle or a neuron
    bool operator==(const Signal& o) const { return kind == o.kind && index == o.index; }
};

// <Synapse Type="treevalue" Name="PATH">GAIN DELAY</Synapse>: adds GAIN x (the source,
// DELAY seconds ago) to the neuron's input.
struct FeedbackSynapse {
    std::string path;  // as written
    Signal source;
    double gain = 0;   // neuron output per unit of the source
    double delay = 0;  // s, >= 0
    int line = 0;
};

struct Neuron {
    std::string name;
    double eqCCost = 0;
    std::optional<double> eqQCost;  // only UserDefined equilibration reads it
    double eqLower = 0.01, eqUpper = 0.95;    // EqBounds
    double outputLower = 0, outputUpper = 1;  // OutputBounds
    double synapse = 0;             // constant synapse value (first number)
    bool hasConstantSynapse = false;
    std::vector<FeedbackSynapse> feedback;  // treevalue synapses, in file order
    // ActivationTimeConstant (s): the muscle's activation follows the output through
    // da/dt = (output - a) / T. None: the activation is the output.
    std::optional<double> activationTimeConstant;
    int line = 0;
};

// In the order of Parameters/EquilibrationType's choices in the vocabulary (Vocabulary.h).
enum class EquilibrationType { MinimumActivation, MinimumForce, UserDefined };
const char* toString(EquilibrationType t);  // "MinimumActivation", ...
// Any case: "minimumforce" is MinimumForce; nullopt when it names none.
std::optional<EquilibrationType> parseEquilibrationType(const std::string& text);
// "MinimumActivation, MinimumForce or UserDefined", for messages.
std::string equilibrationTypeList();

// The integrators a simulation can use (Simbody's), as Parameters/Integrator names them
// (the vocabulary's choices); the first is the default.
const std::vector<std::string>& integratorNames();
// The integratorNames() entry that name spells, ignoring case; "" when it is none of them.
std::string canonicalIntegratorName(const std::string& name);
// "Automatic, DormandPrince54, ... or CPodes", for messages.
std::string integratorList();
// For an integrator Sinew offered once and no longer does (Verlet, SemiExplicitEuler2, any
// case): "'Verlet' is no longer offered: " and why (it cannot reach the accuracy asked).
// "" for every other name.
std::string retiredIntegratorReason(const std::string& name);
// Why name names no integrator, for a refusal: the retired one's reason, else "unknown
// integrator 'NAME'", then "; choose one of " and integratorList().
std::string integratorNameError(const std::string& name);

struct Parameters {
    EquilibrationType equilibrationType = EquilibrationType::MinimumActivation;
    double muscleSpecificTension = 225000;  // N/m^2
    // Simulation settings (ours): Parameters/SimulationDuration, IntegratorAccuracy,
    // OutputInterval, Integrator.
    double simulationDuration = 1.0;   // s
    double integratorAccuracy = 1e-6;  // relative
    double outputInterval = 0.01;      // s
    std::string integrator = integratorNames().front();  // spelt as in integratorNames()
};

struct Spline {
    std::string name;
    NaturalCubicSpline curve;
    int line = 0;
};

struct Model {
    std::string file;
    std::vector<RigidBody> bodies;   // file order; a parent may come after its child
    std::vector<Spline> splines;
    std::vector<Muscle> muscles;
    std::vector<Neuron> neurons;
    std::vector<Perturbation> perturbations;  // file order
    Eigen::Vector3d gravity{0, -9.80665, 0};
    Parameters parameters;

    // Lookups by name, case-insensitive; -1 when absent.
    int findBody(const std::string& name) const;
    int findMuscle(const std::string& name) const;
    int findNeuron(const std::string& name) const;
    int findSpline(const std::string& name) const;
    int findPerturbation(const std::string& name) const;

    // Every DOF in state order (bodies in file order, DOFs in listed order).
    struct DofRef { int body; int dof; };
    std::vector<DofRef> dofOrder() const;
    // Finds a DOF by name (case-insensitive).
    std::optional<DofRef> findDof(const std::string& name) const;
    const DegreeOfFreedom& dof(DofRef r) const { return bodies[r.body].dofs[r.dof]; }
    DegreeOfFreedom& dof(DofRef r) { return bodies[r.body].dofs[r.dof]; }
    // Bodies ordered so that every parent comes before its children.
    std::vector<int> topologicalOrder() const;
};

}  // namespace sinew::model
