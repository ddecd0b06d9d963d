#pragma once
// Writes values back into the Document by name, creating the element when the file
// lacks it, so a save keeps them. Returns false when the named object does not exist.
// Each function is one edit as the GUI makes it (one undo step), named after what it does,
// so that the GUI's edits are one call each and are tested on plain Documents. Elements
// chosen in a view are named by an io::ElementPath, resolved inside the edit.
#include <array>
#include <string>
#include <vector>

#include "sinew/io/Document.h"
#include "sinew/io/ElementPath.h"

namespace sinew::model {

// <DegreeOfFreedom Name=dof><State>position velocity</State>
[[nodiscard]] bool setDofState(io::Document& doc, const std::string& dof, double position,
                               double velocity);
// <DegreeOfFreedom Name=dof><Locked>true|false</Locked>
[[nodiscard]] bool setDofLocked(io::Document& doc, const std::string& dof, bool locked);
// <Neuron Name=neuron><Synapse Type="constant">value ...</Synapse> (first number replaced)
[[nodiscard]] bool setNeuronSynapse(io::Document& doc, const std::string& neuron, double value);
// <Neuron Name=neuron><EqCCost>value</EqCCost>
[[nodiscard]] bool setNeuronEqCCost(io::Document& doc, const std::string& neuron, double value);
// <Neuron Name=neuron><EqBounds>lower upper</EqBounds>
[[nodiscard]] bool setNeuronEqBounds(io::Document& doc, const std::string& neuron, double lower,
                                     double upper);
// <Neuron Name=neuron><EqQCost>value</EqQCost>
[[nodiscard]] bool setNeuronEqQCost(io::Document& doc, const std::string& neuron, double value);
// <Parameters><EquilibrationType>type</EquilibrationType>; false without a root.
[[nodiscard]] bool setEquilibrationType(io::Document& doc, const std::string& type);
// <Parameters><tag>text</tag> (Parameters created when missing); false without a root.
[[nodiscard]] bool setParameter(io::Document& doc, const char* tag, const std::string& text);
// <Parameters><SimulationDuration>seconds</SimulationDuration>, as formatNumber writes it.
[[nodiscard]] bool setSimulationDuration(io::Document& doc, double seconds);
// <Parameters><Integrator>name</Integrator> (whether it is one is the compiler's to say).
[[nodiscard]] bool setIntegrator(io::Document& doc, const std::string& name);

// One of a motor neuron's equilibration settings: EqCCost, either end of EqBounds, EqQCost.
enum class NeuronEqSetting { CCost, LowerBound, UpperBound, QCost };
struct NeuronEqTarget {
    std::string neuron;
    // Its EqBounds as they are (the compiled Model's, defaults included): setting one end
    // writes both.
    double lower = 0.01, upper = 0.95;
};
// Sets `setting` to value in every listed neuron (several selected rows of the
// equilibration editor: one edit). False, the Document untouched, when any does not exist.
[[nodiscard]] bool setNeuronsEquilibration(io::Document& doc,
                                           const std::vector<NeuronEqTarget>& neurons,
                                           NeuronEqSetting setting, double value);

struct DofValue {
    std::string dof;
    double position = 0, velocity = 0;
};
// Sets each listed DOF's <State> (setDofState): zeroing the joints, recalling a posture,
// writing the state an equilibration was found at. False, the Document untouched, when any
// of them does not exist; an empty list changes nothing and is true.
[[nodiscard]] bool setDofStates(io::Document& doc, const std::vector<DofValue>& values);
// Adds (or replaces) <Posture Name=name>position velocity</Posture> in each listed DOF;
// false when none of them exists. Recalling a posture is setDofState with its values.
[[nodiscard]] bool storePosture(io::Document& doc, const std::string& name,
                                const std::vector<DofValue>& values);

// Renames a named element (its Name attribute) and every reference to it: a RigidBody in
// every Parent attribute (FrameLocation, path points), a Neuron in every muscle's
// MotorNeuron, a Spline in every muscle's FunctionReferences, a DOF or muscle in the
// column names of recorded samples (<Dynamic><Columns>); references match ignoring case,
// as the compiler does. False with a message, the Document untouched, when the new
// name is empty, holds whitespace, is "ground" for a body, or is taken by a sibling of the
// same tag.
[[nodiscard]] bool renameElement(io::Document& doc, tinyxml2::XMLElement* e,
                                 const std::string& newName, std::string* error);

// Replaces an element's attributes other than Name with those in text, written as the
// tree shows them: `Parent="ground" Type="Rotation"` (an attribute left out is removed;
// values in '...' or "...", with &quot; &apos; &amp; &lt; &gt; decoded).
// False with a message, the element untouched, when the text is not name="value" pairs.
[[nodiscard]] bool setAttributesFromText(tinyxml2::XMLElement* e, const std::string& text,
                                         std::string* error);

// --- Edits of an element chosen in a view, named by its path ---
// Each resolves the path in doc first: false with a message ("...: no such element"), the
// Document untouched, when the element is no longer there.
// renameElement and setAttributesFromText above, of the element at `path`.
[[nodiscard]] bool renameElement(io::Document& doc, const io::ElementPath& path,
                                 const std::string& newName, std::string* error);
[[nodiscard]] bool setAttributesFromText(io::Document& doc, const io::ElementPath& path,
                                         const std::string& text, std::string* error);
// The element's own text (io::setText: its child elements kept). Whether the value is valid
// is the compiler's to say.
[[nodiscard]] bool setElementText(io::Document& doc, const io::ElementPath& path,
                                  const std::string& text, std::string* error);
// A feedback synapse's source: the PATH in its Name (not a rename: nothing refers to it).
// False with a message when the element is not a treevalue Synapse.
[[nodiscard]] bool setFeedbackSource(io::Document& doc, const io::ElementPath& synapse,
                                     const std::string& source, std::string* error);

// --- Feedback synapses: <Synapse Type="treevalue" Name="PATH">GAIN DELAY</Synapse> ---
// A neuron's feedback synapses are counted in file order among its treevalue synapses (as
// model::Neuron::feedback holds them). Whether PATH names a source, and the gain's and
// delay's ranges, are the compiler's to say.
struct FeedbackSynapseSpec {
    std::string path;  // "dof:link1rz.position" or Neuromechanic's tree path
    double gain = 0;   // neuron output per unit of the source
    double delay = 0;  // s
};
// The index-th treevalue synapse of the neuron, null when there is none.
tinyxml2::XMLElement* feedbackSynapse(io::Document& doc, const std::string& neuron, int index);
// Adds one after the neuron's last synapse; null with a message when there is no such neuron.
[[nodiscard]] tinyxml2::XMLElement* addFeedbackSynapse(io::Document& doc, const std::string& neuron,
                                                       const FeedbackSynapseSpec& spec,
                                                       std::string* error);
// Replaces the index-th one's PATH, gain and delay (its other attributes kept); removes it.
// False with a message when there is no such neuron or synapse.
[[nodiscard]] bool setFeedbackSynapse(io::Document& doc, const std::string& neuron, int index,
                                      const FeedbackSynapseSpec& spec, std::string* error);
[[nodiscard]] bool removeFeedbackSynapse(io::Document& doc, const std::string& neuron, int index,
                                         std::string* error);
// A neuron's index-th feedback synapse, counted as the Document holds them before an edit.
struct FeedbackSynapseRef {
    std::string neuron;
    int index = 0;
};
// Several feedback synapses changed as one edit (the feedback table's selected rows): each
// gets `spec`, in place when `to` is its own neuron (ignoring case), else moved to the
// neuron `to`: removed, then added after that neuron's last synapse (the moves in order of
// their neuron's name and, within a neuron, last index first).
struct FeedbackSynapseChange {
    FeedbackSynapseRef synapse;
    std::string to;
    FeedbackSynapseSpec spec;
};
// False with a message, the Document untouched, when a synapse or a neuron `to` does not
// exist.
[[nodiscard]] bool changeFeedbackSynapses(io::Document& doc,
                                          const std::vector<FeedbackSynapseChange>& changes,
                                          std::string* error);
// Removes them all (a synapse listed twice is removed once). False with a message, the
// Document untouched, when any does not exist.
[[nodiscard]] bool removeFeedbackSynapses(io::Document& doc,
                                          const std::vector<FeedbackSynapseRef>& synapses,
                                          std::string* error);

// --- Perturbations: <Environment><Perturbations><Perturbation Name Type Parent> ---
// Each holds ApplicationDirection, ApplicationPoint and EqWrench (Force, Moment) or a
// DegreeOfFreedom (Motion), then its <ShapeParameters Type="..."> in file order. Whether
// the bodies, the DOF, a shape's type and its rows are valid is the compiler's to say
// (a SquarePulse cannot move a DOF; a GaussianPulse's deviation must be >= 1e-6 s, ...).
using ShapeRow = std::array<double, 3>;
struct PerturbationSpec {
    std::string name;
    std::string type = "Force";     // Force, Moment or Motion
    std::string parent = "ground";  // Force, Moment: the frame of direction and EqWrench
    std::array<double, 3> direction{1, 0, 0};
    std::string pointBody;  // Force: the body the point is in ("": none written)
    std::array<double, 3> point{0, 0, 0};
    std::array<double, 3> eqWrench{0, 0, 0};  // written for Force and Moment (editable later)
    std::string dof;                          // Motion: the locked DOF moved
    std::string shape = "SquarePulse";        // a shape's name or a spline's
    std::vector<ShapeRow> rows{{0.5, 0.1, 1}};
};
// The perturbation of that name (ignoring case), null when there is none.
tinyxml2::XMLElement* findPerturbation(io::Document& doc, const std::string& name);
// Adds it at the end of <Environment><Perturbations> (both created when missing); null with a
// message when the name is empty, holds spaces or is another perturbation's.
[[nodiscard]] tinyxml2::XMLElement* addPerturbation(io::Document& doc, const PerturbationSpec& spec,
                                                    std::string* error);
[[nodiscard]] bool removePerturbation(io::Document& doc, const std::string& name,
                                      std::string* error);
// The index-th <ShapeParameters> of the perturbation, null when there is none.
tinyxml2::XMLElement* perturbationShape(io::Document& doc, const std::string& name, int index);
// Its type (a shape or a spline's name), written in Type (the original's Parent spelling
// removed); its rows, one a line (none: a spline's own curve).
[[nodiscard]] bool setPerturbationShape(io::Document& doc, const std::string& name, int index,
                                        const std::string& type, std::string* error);
[[nodiscard]] bool setPerturbationRows(io::Document& doc, const std::string& name, int index,
                                       const std::vector<ShapeRow>& rows, std::string* error);
// One more <ShapeParameters> after the last (the shapes add up); removing one is refused
// when it is the perturbation's only shape (delete the perturbation instead).
[[nodiscard]] tinyxml2::XMLElement* addPerturbationShape(io::Document& doc, const std::string& name,
                                                         const std::string& type,
                                                         const std::vector<ShapeRow>& rows,
                                                         std::string* error);
[[nodiscard]] bool removePerturbationShape(io::Document& doc, const std::string& name, int index,
                                           std::string* error);
// The rows of a <ShapeParameters> as written (three numbers each; a trailing incomplete row
// ignored, as the compiler does), empty when its text is not numbers.
std::vector<ShapeRow> shapeRows(const tinyxml2::XMLElement* shape);
// The words for a row's three numbers under a shape type: {"start (s)", "duration (s)",
// "amplitude"}; a spline's name gives {"delay (s)", "time scale", "gain"}.
std::array<std::string, 3> shapeRowMeaning(const std::string& type);
// ApplicationDirection, ApplicationPoint or EqWrench (`tag`), created when missing.
[[nodiscard]] bool setPerturbationVector(io::Document& doc, const std::string& name,
                                         const char* tag, const std::array<double, 3>& v,
                                         std::string* error);

// Shortest round-trip text for a number ("0.11", "1e-07").
std::string formatNumber(double v);

// --- Building a model: elements added and removed by name ---
// Each returns the new element (null with a message, the Document untouched, when it
// cannot be made: a name taken by another of its kind, ignoring case; "ground" for a
// body; whitespace in a name; an unknown body, muscle or neuron). Sections (<Bodies>,
// <Muscles>, <Neurons>, <Functions>) are created when missing, in the usual order. Whether
// the result compiles (masses, axes, paths of two points or more) is the compiler's to say.

// A free name for a new element of this kind: `base` when unused, else base2, base3, ...
std::string freeName(const io::Document& doc, const char* tag, const std::string& base);

using Vector3 = std::array<double, 3>;

struct BodySpec {
    std::string name;
    std::string parent = "ground";
    Vector3 frameLocation{0, 0, 0};  // in the parent's frame
    // The tutorial's link: 0.1676 kg, centre of mass half way along its 0.24 m (+Y).
    double mass = 0.1676;
    Vector3 centerOfMass{0, 0.12, 0};
    std::array<double, 6> inertia{0.00034851, 0.0000268, 0.00034851,
                                  0,          0,         0};  // Ixx Iyy Izz Ixy Iyz Ixz
};
[[nodiscard]] tinyxml2::XMLElement* addBody(io::Document& doc, const BodySpec& spec,
                                            std::string* error);

struct DofSpec {
    std::string name;
    bool rotation = true;
    Vector3 axis{0, 0, 1};
    bool locked = false;
    double position = 0;  // radians or metres
};
[[nodiscard]] tinyxml2::XMLElement* addDof(io::Document& doc, const std::string& body,
                                           const DofSpec& spec, std::string* error);

// The tutorial's motor neuron: EqCCost 0, EqBounds 0.01 0.95, OutputBounds 0 1, a constant
// synapse of 0.11.
struct NeuronSpec {
    std::string name;
    double eqCCost = 0, eqLower = 0.01, eqUpper = 0.95;
    double outputLower = 0, outputUpper = 1;
    double synapse = 0.11;
};
[[nodiscard]] tinyxml2::XMLElement* addNeuron(io::Document& doc, const NeuronSpec& spec,
                                              std::string* error);

struct PathPointSpec {
    std::string body;           // "ground" or a RigidBody's name
    Vector3 location{0, 0, 0};  // in that body's frame
};

// The tutorial's Zajac muscle.
struct MuscleSpec {
    std::string name;
    std::string neuron;  // "": motorNeuronName(name); made with NeuronSpec's defaults when missing
    double maxForce = 80, tendonSlackLength = 0.01, optimalFiberLength = 0.11;
    double pennationAngle = 0, passiveDamping = 1e-4, timescale = 0.1;
    // "": the file's curves (by their names' active/passive/velocity, else in order), or,
    // when it has none, the tutorial's three splines, added to <Functions>.
    std::string activeForceLength, passiveForceLength, forceVelocity;
    std::vector<PathPointSpec> path;
};
// The muscle, its motor neuron (when the file has none of that name) and the curves it needs.
[[nodiscard]] tinyxml2::XMLElement* addMuscle(io::Document& doc, const MuscleSpec& spec,
                                              std::string* error);
// "MuscleLink1A" -> "NeuronLink1A"; any other name gets "Neuron" in front.
std::string motorNeuronName(const std::string& muscle);

// A muscle's path points (<MusclePath><Point Parent=...>x y z</Point>), in order: inserted
// before `index` (-1 or past the end: appended), or replaced.
[[nodiscard]] bool insertPathPoint(io::Document& doc, const std::string& muscle, int index,
                                   const PathPointSpec& point, std::string* error);
[[nodiscard]] bool setPathPoint(io::Document& doc, const std::string& muscle, int index,
                                const PathPointSpec& point, std::string* error);

// What refers to an element by its name, one entry per reference, in words:
// "RigidBody link3 (its FrameLocation Parent)", "Muscle MuscleLink2A (path point 2)",
// "Muscle MuscleLink1A (its MotorNeuron)", "Muscle MuscleLink1A (its ActiveForceLength)".
std::vector<std::string> referencesTo(const io::Document& doc, const tinyxml2::XMLElement* e);
// Removes an element; refused (false, the message lists what refers to it) while anything
// does. A muscle's motor neuron goes with it (withNeuron) when no other muscle uses it.
[[nodiscard]] bool removeElement(io::Document& doc, tinyxml2::XMLElement* e, std::string* error,
                                 bool withNeuron = true);
// The same, of the element at `path` (a message when it is no longer there).
[[nodiscard]] bool removeElement(io::Document& doc, const io::ElementPath& path, std::string* error,
                                 bool withNeuron = true);

}  // namespace sinew::model
