#include "sinew/model/Vocabulary.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "sinew/Assert.h"
#include "sinew/io/Document.h"

// The table below names only the fields that differ from ElementSpec's defaults; GCC 12
// warns about the others under -Wextra although designated initializers mean exactly that.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace sinew::model {

namespace {

constexpr double kMax = std::numeric_limits<double>::max();

// Ranges by quantity. Lengths up to 10 km and masses up to 10^9 kg leave products such as
// m d^2 (the inertia shifted to a joint) and F L (work) many orders of magnitude below
// overflow, and cover any body from an insect's leg to a crane.
constexpr Range kLength{-1e4, 1e4};
constexpr Range kPositiveLength{1e-6,
                                1e4};  // a fibre of a micrometre at least: L/L_F0 stays finite
constexpr Range kNonNegativeLength{0, 1e4};
constexpr Range kMass{0, 1e9, true, false};
constexpr Range kInertia{-1e9, 1e9};
constexpr Range kAxis{-1e6, 1e6};
constexpr Range kState{-1e6, 1e6};  // rad or m, rad/s or m/s
constexpr Range kAcceleration{-1e4, 1e4};
constexpr Range kForce{0, 1e8};
constexpr Range kPennation{0, std::numbers::pi / 2, false, true};
constexpr Range kDamping{0, 1e6};
constexpr Range kTimescale{1e-6, 1e3};
constexpr Range kCurve{-1e6, 1e6};
constexpr Range kCurvature{-1e9, 1e9};
constexpr Range kNeuronValue{-1e6, 1e6};
constexpr Range kNeuronBound{-1e3, 1e3};
constexpr Range kQuadraticCost{0, 1e6};  // a negative Q makes the QP non-convex
constexpr Range kSpecificTension{0, 1e9, true, false};
constexpr Range kDuration{0, 1e6, true, false};
constexpr Range kInterval{1e-6, 1e3};
constexpr Range kAccuracy{1e-14, 1};
constexpr Range kGain{-1e6, 1e6};
// Sensory delays are tens to hundreds of milliseconds; 10 s bounds the history a run keeps.
constexpr Range kDelay{0, 10};
constexpr Range kActivationTime{1e-4, 10};
// A perturbation's shape rows hold times, frequencies, phases and amplitudes (N, N m, m or
// rad); the compiler checks each column's own sense (a duration >= 0, a deviation > 0).
constexpr Range kShapeNumber{-1e8, 1e8};
constexpr Range kWrench{-1e8, 1e8};

const AttributeSpec kName{.name = "Name",
                          .content = Content::Reference,
                          .required = true,
                          .meaning = "the object's name, unique within its kind (any case)"};

AttributeSpec parentBody(std::string_view meaning, bool required) {
    return {.name = "Parent",
            .content = Content::Reference,
            .refers = Refers::BodyOrGround,
            .required = required,
            .meaning = meaning};
}

ElementSpec section(std::string_view tag, std::string_view meaning,
                    Content content = Content::Elements) {
    return {.parent = "NeuromechanicFile",
            .tag = tag,
            .content = content,
            .occurs = Occurs::Optional,
            .meaning = meaning};
}

ElementSpec numbers(std::string_view parent, std::string_view tag, int count, Range range,
                    std::string_view unit, Occurs occurs, std::string_view defaultValue,
                    std::string_view meaning) {
    return {.parent = parent,
            .tag = tag,
            .content = Content::Numbers,
            .count = count,
            .range = range,
            .unit = unit,
            .occurs = occurs,
            .defaultValue = defaultValue,
            .meaning = meaning};
}

std::vector<ElementSpec> build() {
    using O = Occurs;
    std::vector<ElementSpec> v;
    auto add = [&](ElementSpec s) { v.push_back(std::move(s)); };

    // ---- top level ------------------------------------------------------------------------
    add({.parent = "",
         .tag = "NeuromechanicFile",
         .occurs = O::Required,
         .meaning = "the root element of a body file"});
    add(section("Functions", "splines (Spline)"));
    add(section("Parameters", "equilibration and simulation settings"));
    add(section("Bodies", "rigid bodies (RigidBody)"));
    add(section("Environment", "gravity and perturbations; contacts are kept, not used"));
    add(section("Muscles", "muscles (Muscle)"));
    add(section("Neurons", "neurons (Neuron), one motor neuron per muscle"));
    add(section("View", "the original's view settings", Content::Kept));
    add(section("Resources", "the original's resources (meshes, images)", Content::Kept));
    add(section("FeasibleForces", "the original's feasible-force analysis", Content::Unsupported));
    add(section("Internal", "engine-filled; recomputed, never read", Content::Reserved));
    add(section("Dynamic", "recorded samples of an .nmco output file", Content::Reserved));

    // ---- Functions ------------------------------------------------------------------------
    add({.parent = "Functions",
         .tag = "Spline",
         .occurs = O::Repeated,
         .attributes = {kName,
                        {.name = "Type",
                         .choices = {"NaturalCubic"},
                         .required = true,
                         .meaning = "the kind of curve"}},
         .named = true,
         .meaning = "an interpolating cubic spline through the control points"});
    add(numbers("Spline", "ConstraintA", 1, kCurvature, "", O::Optional, "0",
                "second derivative at the first knot (0: natural)"));
    add(numbers("Spline", "ConstraintB", 1, kCurvature, "", O::Optional, "0",
                "second derivative at the last knot (0: natural)"));
    add({.parent = "Spline",
         .tag = "ControlPoints",
         .content = Content::Numbers,
         .count = 0,
         .columns = 2,
         .range = kCurve,
         .occurs = O::Required,
         .meaning = "x y pairs, at least 2, x strictly increasing"});

    // ---- Parameters -----------------------------------------------------------------------
    add({.parent = "Parameters",
         .tag = "EquilibrationType",
         .content = Content::Choice,
         .choices = {"MinimumActivation", "MinimumForce", "UserDefined"},
         .defaultValue = "MinimumActivation",
         .meaning = "the cost the equilibration minimises"});
    add(numbers("Parameters", "MuscleSpecificTension", 1, kSpecificTension, "N/m^2", O::Optional,
                "225000", "drawing: a muscle's maximum cross-section is MaxForce / this"));
    add(numbers("Parameters", "SimulationDuration", 1, kDuration, "s", O::Optional, "1",
                "how long a simulation runs (ours)"));
    add(numbers("Parameters", "IntegratorAccuracy", 1, kAccuracy, "", O::Optional, "1e-6",
                "relative accuracy of the integrator (ours)"));
    add(numbers("Parameters", "OutputInterval", 1, kInterval, "s", O::Optional, "0.01",
                "time between recorded samples (ours)"));
    add({.parent = "Parameters",
         .tag = "Integrator",
         .content = Content::Choice,
         // The first is the default (integratorNames().front()).
         .choices = {"Automatic", "DormandPrince54", "Radau5", "RungeKuttaMerson", "RungeKutta3",
                     "RungeKuttaFeldberg", "RungeKuttaFehlberg78", "CPodes"},
         .defaultValue = "Automatic",
         .meaning = "the integrator (ours): Automatic is Radau5 for a model with muscles "
                    "and DormandPrince54 for one without; Dormand-Prince 5(4) with samples "
                    "interpolated (Boost.Odeint); Radau IIA 5 (implicit) for models the "
                    "muscles make stiff; Simbody's, or Fehlberg 7(8) (Boost.Odeint) for "
                    "tight accuracies; CPodes (implicit)"});

    // ---- Environment ----------------------------------------------------------------------
    add(numbers("Environment", "Gravity", 3, kAcceleration, "m/s^2", O::Optional, "0 -9.80665 0",
                "gravity in the global frame (default ours)"));
    add({.parent = "Environment",
         .tag = "Contacts",
         .content = Content::Unsupported,
         .meaning = "the original's contacts: kept, not simulated yet"});
    add({.parent = "Environment",
         .tag = "Perturbations",
         .meaning = "pushes, pulls and moving platforms (Perturbation)"});
    add({.parent = "Perturbations",
         .tag = "Perturbation",
         .occurs = O::Repeated,
         .attributes = {kName,
                        {.name = "Type",
                         .choices = {"Force", "Moment", "Motion"},
                         .required = true,
                         .meaning = "a force at a point, a moment, or a locked DOF's prescribed "
                                    "motion"},
                        parentBody("the body acted on, and the frame of ApplicationDirection "
                                   "and EqWrench (ground: the global frame)",
                                   false)},
         .named = true,
         .meaning = "a force, moment or prescribed motion following a shape of time"});
    add(numbers("Perturbation", "ApplicationDirection", 3, kAxis, "", O::Optional, "",
                "Force, Moment: the direction, in the Parent frame; not zero; normalised"));
    add({.parent = "Perturbation",
         .tag = "ApplicationPoint",
         .content = Content::Numbers,
         .count = 3,
         .range = kLength,
         .unit = "m",
         .attributes = {parentBody("the body the point is fixed in, which the force acts on "
                                   "(default: the Perturbation's Parent)",
                                   false)},
         .meaning = "Force: where it acts, in its Parent body's frame"});
    add(numbers("Perturbation", "EqWrench", 3, kWrench, "N or N m", O::Optional, "0 0 0",
                "Force, Moment: a constant load in the Parent frame, present in equilibration "
                "(F6) and in simulation"));
    add({.parent = "Perturbation",
         .tag = "DegreeOfFreedom",
         .content = Content::Reference,
         .refers = Refers::Dof,
         .meaning = "Motion: the locked DOF moved (its position: State plus the shape)"});
    const std::vector<std::string_view> shapes{"SquarePulse", "GaussianPulse", "SineWave",
                                               "RampAndHold"};
    add({.parent = "Perturbation",
         .tag = "ShapeParameters",
         .content = Content::Numbers,
         .count = 0,
         .columns = 3,
         .range = kShapeNumber,
         .occurs = O::Repeated,
         .attributes = {{.name = "Type",
                         .choices = shapes,
                         .refers = Refers::Spline,
                         .meaning = "the shape, or a spline's name (amplitude against time)"},
                        {.name = "Parent",
                         .choices = shapes,
                         .refers = Refers::Spline,
                         .meaning = "the original's other spelling of Type"}},
         .meaning = "rows of 3 numbers whose meaning depends on the shape; rows and elements "
                    "add up"});

    // ---- Bodies ---------------------------------------------------------------------------
    add({.parent = "Bodies",
         .tag = "RigidBody",
         .occurs = O::Repeated,
         .attributes = {kName},
         .named = true,
         .meaning = "a rigid body"});
    add({.parent = "RigidBody",
         .tag = "FrameLocation",
         .content = Content::Numbers,
         .count = 3,
         .range = kLength,
         .unit = "m",
         .defaultValue = "0 0 0 on ground",
         .attributes = {parentBody("the parent body, or ground", false)},
         .meaning = "the body frame's origin in the parent's frame"});
    add(numbers("RigidBody", "Mass", 1, kMass, "kg", O::Required, "", "the body's mass"));
    add(numbers("RigidBody", "CenterOfMass", 3, kLength, "m", O::Optional, "0 0 0",
                "the centre of mass in the body frame"));
    add(numbers("RigidBody", "Inertia", 6, kInertia, "kg m^2", O::Optional, "0 0 0 0 0 0",
                "Ixx Iyy Izz Ixy Iyz Ixz about the centre of mass, body axes"));
    add({.parent = "RigidBody",
         .tag = "DegreeOfFreedom",
         .occurs = O::Repeated,
         .attributes = {kName,
                        {.name = "Type",
                         .choices = {"Translation", "Rotation"},
                         .required = true,
                         .meaning = "along or about the axis"}},
         .named = true,
         .meaning = "0 to 6 per body, applied in the order listed"});
    add(numbers("DegreeOfFreedom", "Axis", 3, kAxis, "", O::Required, "",
                "the axis, not zero; normalised"));
    add(numbers("DegreeOfFreedom", "State", 2, kState, "rad, rad/s or m, m/s", O::Optional, "0 0",
                "position velocity"));
    add({.parent = "DegreeOfFreedom",
         .tag = "Locked",
         .content = Content::Boolean,
         .defaultValue = "false",
         .meaning = "held at its State position"});
    add({.parent = "DegreeOfFreedom",
         .tag = "Posture",
         .content = Content::Numbers,
         .count = 2,
         .range = kState,
         .unit = "rad, rad/s or m, m/s",
         .occurs = O::Repeated,
         .attributes = {kName},
         .named = true,
         .meaning = "a named posture (position velocity) to store and recall"});

    // ---- Muscles --------------------------------------------------------------------------
    add({.parent = "Muscles",
         .tag = "Muscle",
         .occurs = O::Repeated,
         .attributes = {kName},
         .named = true,
         .meaning = "a muscle"});
    add({.parent = "Muscle",
         .tag = "MotorNeuron",
         .content = Content::Reference,
         .refers = Refers::Neuron,
         .occurs = O::Required,
         .meaning = "the name of its Neuron (text, or a Name attribute)"});
    add(numbers("Muscle", "MaxForce", 1, kForce, "N", O::Required, "", "F_max"));
    add({.parent = "Muscle",
         .tag = "Model",
         .occurs = O::Required,
         .attributes = {{.name = "Type",
                         .choices = {"Zajac"},
                         .required = true,
                         .meaning = "the muscle model"}},
         .meaning = "the muscle model's parameters"});
    add(numbers("Model", "TendonSlackLength", 1, kNonNegativeLength, "m", O::Required, "", "L_TS"));
    add(numbers("Model", "OptimalFiberLength", 1, kPositiveLength, "m", O::Required, "", "L_F0"));
    add(numbers("Model", "PennationAngle", 1, kPennation, "rad", O::Optional, "0", "alpha"));
    add(numbers("Model", "PassiveDamping", 1, kDamping, "", O::Optional, "0", "eta"));
    add(numbers("Model", "Timescale", 1, kTimescale, "s", O::Required, "",
                "tau_max: V_max = L_F0 / tau_max"));
    add({.parent = "Model",
         .tag = "FunctionReferences",
         .occurs = O::Required,
         .meaning = "the three force curves"});
    for (const char* curve : {"ActiveForceLength", "PassiveForceLength", "ActiveForceVelocity"})
        add({.parent = "FunctionReferences",
             .tag = curve,
             .content = Content::Reference,
             .refers = Refers::Spline,
             .occurs = O::Required,
             .meaning = "a spline's name"});
    add({.parent = "Model",
         .tag = "MusclePath",
         .occurs = O::Required,
         .meaning = "at least 2 points, in path order"});
    add({.parent = "MusclePath",
         .tag = "Point",
         .content = Content::Numbers,
         .count = 3,
         .range = kLength,
         .unit = "m",
         .occurs = O::Repeated,
         .attributes = {parentBody("the body the point is fixed in, or ground", true)},
         .meaning = "a path point in its Parent body's frame"});

    // ---- Neurons --------------------------------------------------------------------------
    add({.parent = "Neurons",
         .tag = "Neuron",
         .occurs = O::Repeated,
         .attributes = {kName},
         .named = true,
         .meaning = "a neuron; its output is its muscle's activation"});
    add(numbers("Neuron", "EqCCost", 1, kNeuronValue, "neuron output", O::Optional, "0",
                "linear equilibration cost"));
    add(numbers("Neuron", "EqQCost", 1, kQuadraticCost, "", O::Optional, "",
                "quadratic equilibration cost (UserDefined)"));
    add(numbers("Neuron", "EqBounds", 2, kNeuronBound, "neuron output", O::Optional, "0.01 0.95",
                "lower upper: the output equilibration may choose"));
    add(numbers("Neuron", "OutputBounds", 2, kNeuronBound, "neuron output", O::Optional, "0 1",
                "lower upper: the output saturates into these"));
    add(numbers("Neuron", "ActivationTimeConstant", 1, kActivationTime, "s", O::Optional, "",
                "first-order activation dynamics: the muscle's activation follows the output "
                "with this time constant (ours); none: activation = output"));
    const AttributeSpec synapseType{.name = "Type",
                                    .choices = {"constant", "treevalue"},
                                    .required = true,
                                    .meaning = "constant: a fixed input; treevalue: feedback"};
    add({.parent = "Neuron",
         .tag = "Synapse",
         .type = "constant",
         .content = Content::Numbers,
         .count = 0,
         .range = kNeuronValue,
         .occurs = O::Repeated,
         .attributes = {{.name = "Name",
                         .content = Content::Reference,
                         .meaning = "a label, not used"},
                        synapseType},
         .meaning = "a constant input: the first number"});
    add({.parent = "Neuron",
         .tag = "Synapse",
         .type = "treevalue",
         .content = Content::Numbers,
         .count = 2,
         .fields = {{"gain", kGain, "neuron output per unit of the source"},
                    {"delay", kDelay, "s"}},
         .occurs = O::Repeated,
         .attributes = {{.name = "Name",
                         .content = Content::Reference,
                         .refers = Refers::FeedbackSource,
                         .required = true,
                         .meaning = "the PATH of the source it reads"},
                        synapseType},
         .meaning = "feedback: gain x (the source, delay seconds ago)"});
    return v;
}

std::string formatBound(double v) {
    if (v == std::numbers::pi / 2) return "pi/2";
    // 1e4 rather than 10000, 1e-6 rather than 1e-06.
    const double e = std::log10(std::abs(v));
    if (v != 0 && std::abs(e - std::round(e)) < 1e-12 && std::abs(e) >= 4) {
        return std::string(v < 0 ? "-" : "") + "1e" +
               std::to_string(static_cast<int>(std::round(e)));
    }
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

bool sameIgnoringCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(a[i])) !=
            std::tolower(static_cast<unsigned char>(b[i])))
            return false;
    return true;
}

std::optional<std::string_view> match(const std::vector<std::string_view>& choices,
                                      std::string_view text) {
    for (auto c : choices)
        if (sameIgnoringCase(c, text)) return c;
    return std::nullopt;
}

}  // namespace

bool Range::contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (minOpen ? !(v > min) : !(v >= min)) return false;
    if (maxOpen ? !(v < max) : !(v <= max)) return false;
    return true;
}

std::string Range::describe() const {
    const bool lo = min > -kMax, hi = max < kMax;
    if (lo && hi && !minOpen && !maxOpen && min == -max)
        return "between " + formatBound(min) + " and " + formatBound(max);
    std::string s;
    if (lo) s = std::string(minOpen ? "> " : ">= ") + formatBound(min);
    if (hi) s += std::string(lo ? " and " : "") + (maxOpen ? "< " : "<= ") + formatBound(max);
    return s.empty() ? "finite" : s;
}

const AttributeSpec* ElementSpec::attribute(std::string_view name) const {
    for (const auto& a : attributes)
        if (sameIgnoringCase(a.name, name)) return &a;
    return nullptr;
}

const std::vector<ElementSpec>& vocabulary() {
    static const std::vector<ElementSpec> v = build();
    return v;
}

const ElementSpec* findElement(std::string_view parent, std::string_view tag) {
    for (const auto& s : vocabulary())
        if (sameIgnoringCase(s.tag, tag) && sameIgnoringCase(s.parent, parent)) return &s;
    return nullptr;
}

const ElementSpec* findElement(std::string_view parent, std::string_view tag,
                               std::string_view type) {
    const ElementSpec* any = nullptr;
    for (const auto& s : vocabulary()) {
        if (!sameIgnoringCase(s.tag, tag) || !sameIgnoringCase(s.parent, parent)) continue;
        if (s.type.empty() || sameIgnoringCase(s.type, type)) return &s;
        if (!any) any = &s;
    }
    return any;
}

std::vector<const ElementSpec*> childrenOf(std::string_view parent) {
    std::vector<const ElementSpec*> out;
    for (const auto& s : vocabulary())
        if (sameIgnoringCase(s.parent, parent)) out.push_back(&s);
    return out;
}

std::optional<std::string_view> matchChoice(const ElementSpec& spec, std::string_view text) {
    return match(spec.choices, text);
}
std::optional<std::string_view> matchChoice(const AttributeSpec& spec, std::string_view text) {
    return match(spec.choices, text);
}

std::string listChoices(const std::vector<std::string_view>& choices) {
    std::string s;
    for (size_t i = 0; i < choices.size(); ++i)
        s += std::string(i ? (i + 1 == choices.size() ? " or " : ", ") : "") +
             std::string(choices[i]);
    return s;
}

const ElementSpec& element(std::string_view parent, std::string_view tag) {
    const ElementSpec* s = findElement(parent, tag);
    SINEW_ASSERT(
        s, ("the vocabulary has a <" + std::string(tag) + "> in <" + std::string(parent) + ">")
               .c_str());
    return *s;
}

}  // namespace sinew::model
