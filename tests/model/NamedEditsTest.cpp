// The GUI's edits as named functions of a plain Document (no Qt): several DOFs or neurons
// set as one edit, the parameters of the toolbar, feedback synapses changed and removed by
// their index, and edits of an element chosen in a view named by its io::ElementPath, which
// also holds in a copy of the Document and refuses cleanly once the element is gone.
#include <gtest/gtest.h>

#include <string>

#include "sinew/io/Document.h"
#include "sinew/io/ElementPath.h"
#include "sinew/model/Compiler.h"
#include "sinew/model/DocumentEdits.h"
#include "ShippedDocuments.h"

using namespace sinew;
using namespace sinew::model;
using namespace sinew::testing;  // loadShipped, compiled
using tinyxml2::XMLElement;

namespace {

const DegreeOfFreedom& dof(const Model& m, const std::string& name) {
    return m.dof(*m.findDof(name));
}

const Neuron& neuron(const Model& m, const std::string& name) {
    for (const auto& n : m.neurons)
        if (n.name == name) return n;
    ADD_FAILURE() << "no neuron " << name;
    return m.neurons.front();
}

XMLElement* named(io::Document& d, const char* section, const char* tag, const char* name) {
    for (auto* e : io::children(io::firstChild(d.root(), section), tag))
        if (io::nameOf(e) == name) return e;
    return nullptr;
}

}  // namespace

TEST(NamedEdits, SeveralDofStatesAreOneEditOrNone) {
    auto doc = loadShipped("three_link_pendulum_muscles.nmcb");
    ASSERT_TRUE(setDofStates(*doc, {{"link1rz", 0.3, 0.1}, {"LINK2RZ", -0.2, 0}}));
    Model m = compiled(*doc);
    EXPECT_EQ(dof(m, "link1rz").position, 0.3);
    EXPECT_EQ(dof(m, "link1rz").velocity, 0.1);
    EXPECT_EQ(dof(m, "link2rz").position, -0.2);
    EXPECT_EQ(dof(m, "link3rz").position, 0);
    // One unknown DOF: nothing is written, not even the ones that exist.
    const std::string before = doc->toString();
    EXPECT_FALSE(setDofStates(*doc, {{"link3rz", 1, 0}, {"elbow", 1, 0}}));
    EXPECT_EQ(doc->toString(), before);
    // Nothing to set (every DOF locked, say) is no failure.
    EXPECT_TRUE(setDofStates(*doc, {}));
    EXPECT_EQ(doc->toString(), before);
}

TEST(NamedEdits, ParametersOfTheToolbar) {
    auto doc = loadShipped("three_link_pendulum_muscles.nmcb");
    ASSERT_TRUE(setSimulationDuration(*doc, 2.5));
    ASSERT_TRUE(setIntegrator(*doc, "CPodes"));
    const Model m = compiled(*doc);
    EXPECT_EQ(m.parameters.simulationDuration, 2.5);
    EXPECT_EQ(m.parameters.integrator, "CPodes");
    io::Document empty;
    EXPECT_FALSE(setSimulationDuration(empty, 1));
}

TEST(NamedEdits, OneEquilibrationSettingOfSeveralNeurons) {
    auto doc = loadShipped("three_link_pendulum_muscles.nmcb");
    const Model before = compiled(*doc);
    auto targets = [&](std::initializer_list<const char*> names) {
        std::vector<NeuronEqTarget> out;
        for (const char* n : names)
            out.push_back({n, neuron(before, n).eqLower, neuron(before, n).eqUpper});
        return out;
    };
    ASSERT_TRUE(setNeuronsEquilibration(*doc, targets({"NeuronLink1A", "NeuronLink2B"}),
                                        NeuronEqSetting::CCost, 0.25));
    ASSERT_TRUE(setNeuronsEquilibration(*doc, targets({"NeuronLink1A", "NeuronLink3A"}),
                                        NeuronEqSetting::UpperBound, 0.8));
    ASSERT_TRUE(setNeuronsEquilibration(*doc, targets({"NeuronLink3A"}),
                                        NeuronEqSetting::LowerBound, 0.05));
    ASSERT_TRUE(
        setNeuronsEquilibration(*doc, targets({"NeuronLink2B"}), NeuronEqSetting::QCost, 3));
    const Model m = compiled(*doc);
    EXPECT_EQ(neuron(m, "NeuronLink1A").eqCCost, 0.25);
    EXPECT_EQ(neuron(m, "NeuronLink2B").eqCCost, 0.25);
    EXPECT_EQ(neuron(m, "NeuronLink3A").eqCCost, 0);
    EXPECT_EQ(neuron(m, "NeuronLink1A").eqLower, 0.01);  // the other end kept
    EXPECT_EQ(neuron(m, "NeuronLink1A").eqUpper, 0.8);
    // The lower bound written with the upper bound it had when the edit was asked for.
    EXPECT_EQ(neuron(m, "NeuronLink3A").eqLower, 0.05);
    EXPECT_EQ(neuron(m, "NeuronLink3A").eqUpper, 0.95);
    EXPECT_EQ(neuron(m, "NeuronLink2B").eqQCost, 3);
    // An unknown neuron among them: nothing written.
    const std::string text = doc->toString();
    EXPECT_FALSE(
        setNeuronsEquilibration(*doc, {{"NeuronLink1B"}, {"NeuronX"}}, NeuronEqSetting::CCost, 1));
    EXPECT_EQ(doc->toString(), text);
}

TEST(NamedEdits, FeedbackSynapsesChangedMovedAndRemovedByTheirIndex) {
    auto doc = loadShipped("three_link_pendulum_feedback.nmcb");
    const Model before = compiled(*doc);
    ASSERT_EQ(neuron(before, "NeuronLink1A").feedback.size(), 2u);
    const std::size_t feedback3A = neuron(before, "NeuronLink3A").feedback.size();
    // Both of 1A's synapses at once: the first gets a gain in place, the second moves to 3A.
    std::string why;
    ASSERT_TRUE(changeFeedbackSynapses(
        *doc,
        {{{"NeuronLink1A", 0}, "NeuronLink1A", {"dof:link1rz.position", -0.5, 0.05}},
         {{"NeuronLink1A", 1}, "NeuronLink3A", {"dof:link1rz.velocity", -0.01, 0.02}}},
        &why))
        << why;
    Model m = compiled(*doc);
    ASSERT_EQ(neuron(m, "NeuronLink1A").feedback.size(), 1u);
    EXPECT_EQ(neuron(m, "NeuronLink1A").feedback[0].gain, -0.5);
    ASSERT_EQ(neuron(m, "NeuronLink3A").feedback.size(), feedback3A + 1);
    EXPECT_EQ(neuron(m, "NeuronLink3A").feedback.back().path, "dof:link1rz.velocity");
    EXPECT_EQ(neuron(m, "NeuronLink3A").feedback.back().delay, 0.02);

    // A synapse or a neuron that does not exist: refused with a message, nothing written.
    const std::string text = doc->toString();
    EXPECT_FALSE(changeFeedbackSynapses(
        *doc,
        {{{"NeuronLink1A", 0}, "NeuronLink1A", {"dof:link1rz.position", 1, 0}},
         {{"NeuronLink1A", 4}, "NeuronLink1A", {"dof:link1rz.position", 1, 0}}},
        &why));
    EXPECT_NE(why.find("has no feedback synapse 5"), std::string::npos) << why;
    EXPECT_FALSE(changeFeedbackSynapses(
        *doc, {{{"NeuronLink1A", 0}, "Nobody", {"dof:link1rz.position", 1, 0}}}, &why));
    EXPECT_NE(why.find("no neuron named 'Nobody'"), std::string::npos) << why;
    EXPECT_EQ(doc->toString(), text);

    // Removed: listed twice and out of order, each once; indices as they were before.
    ASSERT_TRUE(removeFeedbackSynapses(
        *doc, {{"NeuronLink2A", 0}, {"NeuronLink2A", 1}, {"NeuronLink2A", 0}}, &why))
        << why;
    m = compiled(*doc);
    EXPECT_TRUE(neuron(m, "NeuronLink2A").feedback.empty());
    const std::string after = doc->toString();
    EXPECT_FALSE(removeFeedbackSynapses(*doc, {{"NeuronLink2B", 0}, {"NeuronLink2A", 0}}, &why));
    EXPECT_EQ(doc->toString(), after);
}

TEST(NamedEdits, AnElementsPathHoldsInACopyAndIsRefusedOnceItIsGone) {
    auto doc = loadShipped("three_link_pendulum_muscles.nmcb");
    XMLElement* link1 = named(*doc, "Bodies", "RigidBody", "link1");
    const io::ElementPath mass = io::ElementPath::of(io::firstChild(link1, "Mass"));
    const io::ElementPath body = io::ElementPath::of(link1);
    const io::ElementPath dofPath = io::ElementPath::of(io::firstChild(link1, "DegreeOfFreedom"));

    // The undo stack keeps copies: a path taken in the live Document edits the copy's element.
    io::Document copy;
    copy.copyFrom(*doc);
    std::string why;
    ASSERT_TRUE(setElementText(copy, mass, "0.2", &why)) << why;
    EXPECT_EQ(compiled(copy).bodies[1].mass, 0.2);
    EXPECT_EQ(io::textOf(io::firstChild(link1, "Mass")), "0.1676");  // the live one untouched
    ASSERT_TRUE(setAttributesFromText(copy, dofPath, R"(Type="Rotation" Note="elbow")", &why))
        << why;
    EXPECT_EQ(std::string(io::attribute(dofPath.resolve(copy), "Note")), "elbow");
    ASSERT_TRUE(renameElement(copy, body, "upperArm", &why)) << why;
    const Model renamed = compiled(copy);
    EXPECT_EQ(renamed.bodies[1].name, "upperArm");  // and its references followed
    EXPECT_EQ(renamed.bodies[renamed.bodies[2].parent].name, "upperArm");
    // Renamed, the old path names nothing: a second edit through it is refused.
    const std::string text = copy.toString();
    EXPECT_FALSE(setElementText(copy, mass, "0.3", &why));
    EXPECT_EQ(why,
              "NeuromechanicFile/Bodies/RigidBody[link1]/Mass: no such element (it was "
              "removed or renamed)");
    EXPECT_FALSE(renameElement(copy, body, "x", &why));
    EXPECT_FALSE(setAttributesFromText(copy, dofPath, "", &why));
    EXPECT_EQ(copy.toString(), text);

    // A removed element: refused cleanly, the Document untouched.
    XMLElement* muscle = named(*doc, "Muscles", "Muscle", "MuscleLink1A");
    const io::ElementPath musclePath = io::ElementPath::of(muscle);
    const io::ElementPath maxForce = io::ElementPath::of(io::firstChild(muscle, "MaxForce"));
    ASSERT_FALSE(maxForce.empty());
    ASSERT_TRUE(removeElement(*doc, musclePath, &why)) << why;
    const std::string removed = doc->toString();
    EXPECT_FALSE(setElementText(*doc, maxForce, "90", &why));
    EXPECT_NE(why.find("no such element"), std::string::npos) << why;
    EXPECT_FALSE(removeElement(*doc, musclePath, &why));
    EXPECT_EQ(doc->toString(), removed);
    compiled(*doc);
}

TEST(NamedEdits, AFeedbackSynapsesSourceByItsPath) {
    auto doc = loadShipped("three_link_pendulum_feedback.nmcb");
    XMLElement* n = named(*doc, "Neurons", "Neuron", "NeuronLink2B");
    const auto synapses = io::children(n, "Synapse");
    ASSERT_GE(synapses.size(), 3u);
    const io::ElementPath constant = io::ElementPath::of(synapses[0]);
    const io::ElementPath feedback = io::ElementPath::of(synapses[2]);  // velocity
    std::string why;
    ASSERT_TRUE(setFeedbackSource(*doc, feedback, "dof:link3rz.velocity", &why)) << why;
    const Model m = compiled(*doc);
    EXPECT_EQ(neuron(m, "NeuronLink2B").feedback[1].path, "dof:link3rz.velocity");
    // Its Name is the source now: the old path is gone, and a constant synapse has no source.
    EXPECT_FALSE(setFeedbackSource(*doc, feedback, "dof:link1rz.velocity", &why));
    EXPECT_FALSE(setFeedbackSource(*doc, constant, "dof:link1rz.velocity", &why));
    EXPECT_NE(why.find("is not a feedback synapse"), std::string::npos) << why;
}
