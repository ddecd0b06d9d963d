// Building a model by named edits of the Document (the GUI's Add and Delete): the seed
// tutorial's ten muscles added to the three-link pendulum give the shipped muscle model;
// bad requests are refused with the Document untouched; deleting what others refer to is
// refused with the list of what does.
#include <gtest/gtest.h>

#include <string>

#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"
#include "sinew/model/DocumentEdits.h"
#include "SeedModelParts.h"
#include "ShippedDocuments.h"

using namespace sinew;
using namespace sinew::model;
using tinyxml2::XMLElement;

namespace {

using sinew::testing::compiled;
using sinew::testing::loadShipped;

}  // namespace

TEST(DocumentEdits, TheTutorialsMusclesGiveTheShippedModel) {
    auto doc = loadShipped("three_link_pendulum.nmcb");
    for (const MuscleSpec& m : sinew::testing::tutorialMuscles()) {
        std::string error;
        ASSERT_TRUE(addMuscle(*doc, m, &error)) << error;
    }
    const Model built = compiled(*doc);
    const Model shipped = compiled(*loadShipped("three_link_pendulum_muscles.nmcb"));
    ASSERT_EQ(built.muscles.size(), 10u);
    ASSERT_EQ(built.neurons.size(), shipped.neurons.size());
    ASSERT_EQ(built.splines.size(), 3u);
    for (std::size_t i = 0; i < built.splines.size(); ++i) {
        EXPECT_EQ(built.splines[i].name, shipped.splines[i].name);
        for (double x : {-0.5, 0.7, 1.0, 1.3, 2.0})
            EXPECT_EQ(built.splines[i].curve.value(x), shipped.splines[i].curve.value(x))
                << built.splines[i].name;
    }
    for (std::size_t i = 0; i < built.muscles.size(); ++i) {
        const Muscle &b = built.muscles[i], &s = shipped.muscles[i];
        EXPECT_EQ(b.name, s.name);
        EXPECT_EQ(built.neurons[b.neuron].name,
                  shipped.neurons[s.neuron].name);  // NeuronLink1A, ...
        EXPECT_EQ(b.params.maxForce, s.params.maxForce);
        EXPECT_EQ(b.params.tendonSlackLength, s.params.tendonSlackLength);
        EXPECT_EQ(b.params.optimalFiberLength, s.params.optimalFiberLength);
        EXPECT_EQ(b.params.pennationAngle, s.params.pennationAngle);
        EXPECT_EQ(b.params.passiveDamping, s.params.passiveDamping);
        EXPECT_EQ(b.params.timescale, s.params.timescale);
        EXPECT_EQ(b.activeForceLength, s.activeForceLength);
        EXPECT_EQ(b.passiveForceLength, s.passiveForceLength);
        EXPECT_EQ(b.forceVelocity, s.forceVelocity);
        ASSERT_EQ(b.path.size(), s.path.size());
        for (std::size_t k = 0; k < b.path.size(); ++k) {
            EXPECT_EQ(b.path[k].body, s.path[k].body);
            EXPECT_EQ(b.path[k].location, s.path[k].location);
        }
    }
    for (std::size_t i = 0; i < built.neurons.size(); ++i) {
        const Neuron &b = built.neurons[i], &s = shipped.neurons[i];
        EXPECT_EQ(b.name, s.name);
        EXPECT_EQ(b.eqCCost, s.eqCCost);
        EXPECT_EQ(b.eqLower, s.eqLower);
        EXPECT_EQ(b.eqUpper, s.eqUpper);
        EXPECT_EQ(b.outputLower, s.outputLower);
        EXPECT_EQ(b.outputUpper, s.outputUpper);
        EXPECT_EQ(b.synapse, s.synapse);
    }
    // A second muscle reuses the file's curves rather than adding copies.
    MuscleSpec again;
    again.name = "Extra";
    again.path = {{"base", {0, 0, 0}}, {"link1", {0, 0.1, 0}}};
    ASSERT_TRUE(addMuscle(*doc, again, nullptr));
    const Model more = compiled(*doc);
    EXPECT_EQ(more.splines.size(), 3u);
    EXPECT_EQ(more.neurons[more.muscles.back().neuron].name, "NeuronExtra");
}

TEST(DocumentEdits, BodiesAndDofs) {
    auto doc = loadShipped("three_link_pendulum.nmcb");
    BodySpec b;
    b.name = "link4";
    b.parent = "link3";
    b.frameLocation = {0, 0.24, 0};
    std::string error;
    ASSERT_TRUE(addBody(*doc, b, &error)) << error;
    DofSpec d;
    d.name = "link4rz";
    ASSERT_TRUE(addDof(*doc, "link4", d, &error)) << error;
    DofSpec t;
    t.name = "link4ty";
    t.rotation = false;
    t.axis = {0, 1, 0};
    t.locked = true;
    ASSERT_TRUE(addDof(*doc, "link4", t, &error)) << error;
    const Model m = compiled(*doc);
    const int body = m.findBody("link4");
    ASSERT_GE(body, 0);
    EXPECT_EQ(m.bodies[body].parent, m.findBody("link3"));
    EXPECT_EQ(m.bodies[body].frameLocation, Eigen::Vector3d(0, 0.24, 0));
    EXPECT_EQ(m.bodies[body].mass, 0.1676);
    ASSERT_EQ(m.bodies[body].dofs.size(), 2u);
    EXPECT_EQ(m.bodies[body].dofs[0].name, "link4rz");  // in the order added
    EXPECT_EQ(m.bodies[body].dofs[0].type, DofType::Rotation);
    EXPECT_EQ(m.bodies[body].dofs[1].type, DofType::Translation);
    EXPECT_TRUE(m.bodies[body].dofs[1].locked);

    // Refused, the Document untouched.
    const std::string before = doc->toString();
    for (const char* name : {"LINK2", "ground", "two words", ""}) {
        BodySpec bad;
        bad.name = name;
        EXPECT_FALSE(addBody(*doc, bad, &error)) << name;
        EXPECT_FALSE(error.empty());
    }
    BodySpec orphan;
    orphan.name = "orphan";
    orphan.parent = "nowhere";
    EXPECT_FALSE(addBody(*doc, orphan, &error));
    EXPECT_NE(error.find("nowhere"), std::string::npos);
    DofSpec taken;
    taken.name = "Link1RZ";
    EXPECT_FALSE(addDof(*doc, "link4", taken, &error));
    EXPECT_NE(error.find("already a degree of freedom"), std::string::npos) << error;
    EXPECT_FALSE(addDof(*doc, "nobody", d, &error));
    EXPECT_EQ(doc->toString(), before);
    EXPECT_EQ(freeName(*doc, "RigidBody", "link4"), "link42");
    EXPECT_EQ(freeName(*doc, "RigidBody", "arm"), "arm");
    EXPECT_EQ(motorNeuronName("MuscleLink12B"), "NeuronLink12B");
    EXPECT_EQ(motorNeuronName("biceps"), "Neuronbiceps");
}

TEST(DocumentEdits, PathPointsInOrder) {
    auto doc = loadShipped("three_link_pendulum_muscles.nmcb");
    std::string error;
    ASSERT_TRUE(insertPathPoint(*doc, "MuscleLink12A", 1, {"link1", {-0.04, 0.24, 0}}, &error))
        << error;
    ASSERT_TRUE(insertPathPoint(*doc, "MuscleLink12A", -1, {"link2", {-0.03, 0.05, 0}}, &error))
        << error;
    Model m = compiled(*doc);
    const Muscle& mu = m.muscles[m.findMuscle("MuscleLink12A")];
    ASSERT_EQ(mu.path.size(), 4u);
    EXPECT_EQ(mu.path[0].body, m.findBody("base"));
    EXPECT_EQ(mu.path[1].body, m.findBody("link1"));
    EXPECT_EQ(mu.path[1].location, Eigen::Vector3d(-0.04, 0.24, 0));
    EXPECT_EQ(mu.path[3].location, Eigen::Vector3d(-0.03, 0.05, 0));
    ASSERT_TRUE(setPathPoint(*doc, "MuscleLink12A", 1, {"base", {0.5, 0.25, 0.125}}, &error))
        << error;
    m = compiled(*doc);
    EXPECT_EQ(m.muscles[m.findMuscle("MuscleLink12A")].path[1].body, m.findBody("base"));
    EXPECT_EQ(m.muscles[m.findMuscle("MuscleLink12A")].path[1].location,
              Eigen::Vector3d(0.5, 0.25, 0.125));
    const std::string before = doc->toString();
    EXPECT_FALSE(setPathPoint(*doc, "MuscleLink12A", 9, {"base", {}}, &error));
    EXPECT_FALSE(insertPathPoint(*doc, "MuscleLink12A", 0, {"elbow", {}}, &error));
    EXPECT_NE(error.find("elbow"), std::string::npos);
    EXPECT_FALSE(insertPathPoint(*doc, "NoSuchMuscle", 0, {"base", {}}, &error));
    EXPECT_EQ(doc->toString(), before);
}

TEST(DocumentEdits, DeletingWhatOthersReferToIsRefusedWithTheList) {
    auto doc = loadShipped("three_link_pendulum_muscles.nmcb");
    auto named = [&](const char* section, const char* tag, const char* name) {
        for (auto* s : io::children(doc->root(), section))
            for (auto* e : io::children(s, tag))
                if (io::nameOf(e) == name) return e;
        return static_cast<tinyxml2::XMLElement*>(nullptr);
    };
    const std::string before = doc->toString();
    std::string error;
    // link2 carries link3 and eight path points.
    tinyxml2::XMLElement* link2 = named("Bodies", "RigidBody", "link2");
    const auto refs = referencesTo(*doc, link2);
    EXPECT_EQ(refs.size(), 1u + 6u);
    EXPECT_EQ(refs.front(), "RigidBody link3 (its FrameLocation Parent)");
    EXPECT_NE(std::find(refs.begin(), refs.end(), "Muscle MuscleLink12A (path point 2)"),
              refs.end());
    EXPECT_FALSE(removeElement(*doc, link2, &error));
    EXPECT_NE(error.find("RigidBody link2 cannot be deleted: 7 elements refer to it"),
              std::string::npos)
        << error;
    EXPECT_NE(error.find("Muscle MuscleLink3A (path point 1)"), std::string::npos) << error;
    EXPECT_FALSE(removeElement(*doc, named("Neurons", "Neuron", "NeuronLink1A"), &error));
    EXPECT_NE(error.find("Muscle MuscleLink1A (its MotorNeuron)"), std::string::npos) << error;
    EXPECT_FALSE(removeElement(*doc, named("Functions", "Spline", "velocityforcecurve"), &error));
    EXPECT_NE(error.find("10 elements refer"), std::string::npos) << error;
    EXPECT_EQ(doc->toString(), before);

    // A muscle goes with its motor neuron; then the neuron's name is free.
    ASSERT_TRUE(removeElement(*doc, named("Muscles", "Muscle", "MuscleLink1A"), &error)) << error;
    Model m = compiled(*doc);
    EXPECT_EQ(m.muscles.size(), 9u);
    EXPECT_EQ(m.findNeuron("NeuronLink1A"), -1);
    // Once nothing refers to link3 any more, it can go.
    for (const char* muscle : {"MuscleLink3A", "MuscleLink3B", "MuscleLink23A", "MuscleLink23B"})
        ASSERT_TRUE(removeElement(*doc, named("Muscles", "Muscle", muscle), &error)) << error;
    EXPECT_TRUE(referencesTo(*doc, named("Bodies", "RigidBody", "link3")).empty());
    ASSERT_TRUE(removeElement(*doc, named("Bodies", "RigidBody", "link3"), &error)) << error;
    m = compiled(*doc);
    EXPECT_EQ(m.bodies.size(), 3u);
    EXPECT_EQ(m.neurons.size(), 5u);
}

TEST(DocumentEdits, TheSequelsFeedbackSynapsesGiveTheShippedFeedbackModel) {
    // The twelve synapses of user-guide part 2, added to the tutorial's muscle model.
    auto doc = loadShipped("three_link_pendulum_muscles.nmcb");
    const Model shipped = compiled(*loadShipped("three_link_pendulum_feedback.nmcb"));
    for (const Neuron& n : shipped.neurons)
        for (const FeedbackSynapse& f : n.feedback) {
            std::string error;
            ASSERT_TRUE(addFeedbackSynapse(*doc, n.name, {f.path, f.gain, f.delay}, &error))
                << error;
        }
    const Model built = compiled(*doc);
    ASSERT_EQ(built.neurons.size(), shipped.neurons.size());
    int count = 0;
    for (std::size_t i = 0; i < built.neurons.size(); ++i) {
        const auto &b = built.neurons[i].feedback, &s = shipped.neurons[i].feedback;
        ASSERT_EQ(b.size(), s.size()) << built.neurons[i].name;
        for (std::size_t k = 0; k < b.size(); ++k, ++count) {
            EXPECT_TRUE(b[k].source == s[k].source);
            EXPECT_EQ(b[k].gain, s[k].gain);
            EXPECT_EQ(b[k].delay, s[k].delay);
        }
        EXPECT_EQ(built.neurons[i].synapse, shipped.neurons[i].synapse);  // constant kept
    }
    EXPECT_EQ(count, 12);

    // By index among the neuron's treevalue synapses (a constant one does not count).
    std::string error;
    ASSERT_TRUE(setFeedbackSynapse(*doc, "neuronlink1a", 1,
                                   {"muscle:MuscleLink1A.force", 0.002, 0.1}, &error))
        << error;
    Model m = compiled(*doc);
    const Neuron& n1 = m.neurons[m.findNeuron("NeuronLink1A")];
    ASSERT_EQ(n1.feedback.size(), 2u);
    EXPECT_EQ(n1.feedback[0].source.kind, SignalKind::DofPosition);  // untouched
    EXPECT_TRUE(
        (n1.feedback[1].source == Signal{SignalKind::MuscleForce, m.findMuscle("MuscleLink1A")}));
    EXPECT_EQ(n1.feedback[1].delay, 0.1);
    ASSERT_TRUE(removeFeedbackSynapse(*doc, "NeuronLink1A", 0, &error)) << error;
    m = compiled(*doc);
    ASSERT_EQ(m.neurons[m.findNeuron("NeuronLink1A")].feedback.size(), 1u);
    EXPECT_EQ(m.neurons[m.findNeuron("NeuronLink1A")].feedback[0].source.kind,
              SignalKind::MuscleForce);

    // What does not exist is refused, saying what there is, the Document untouched.
    const std::string before = doc->toString();
    EXPECT_FALSE(addFeedbackSynapse(*doc, "NoSuchNeuron", {"dof:link1rz.position", 1, 0}, &error));
    EXPECT_NE(error.find("no neuron named 'NoSuchNeuron'"), std::string::npos) << error;
    EXPECT_FALSE(
        setFeedbackSynapse(*doc, "NeuronLink1A", 1, {"dof:link1rz.position", 1, 0}, &error));
    EXPECT_NE(error.find("has no feedback synapse 2 (it has 1)"), std::string::npos) << error;
    EXPECT_FALSE(removeFeedbackSynapse(*doc, "NeuronLink12A", 0, &error));
    EXPECT_FALSE(removeFeedbackSynapse(*doc, "NeuronLink1A", -1, &error));
    EXPECT_EQ(doc->toString(), before);
}

// The push model's two perturbations, added by name to the feedback model it was made from,
// compile to the shipped ones; then each edit of a shape, its rows and its vectors.
TEST(DocumentEdits, PerturbationsAddedByNameGiveThePushModels) {
    auto doc = loadShipped("three_link_pendulum_feedback.nmcb");
    PerturbationSpec push;
    push.name = "push";
    push.pointBody = "link3";
    push.point = {0, 0.24, 0};
    push.rows = {{0.5, 0.1, 0.1}};
    std::string error;
    ASSERT_TRUE(addPerturbation(*doc, push, &error)) << error;
    PerturbationSpec platform;
    platform.name = "platform";
    platform.type = "Motion";
    platform.dof = "base1tx";
    platform.shape = "RampAndHold";
    platform.rows = {{3, 0.3, -0.05}};
    ASSERT_TRUE(addPerturbation(*doc, platform, &error)) << error;
    EXPECT_FALSE(addPerturbation(*doc, push, &error));
    EXPECT_EQ(error, "there is already a perturbation named 'push'");
    platform.name = "two words";
    EXPECT_FALSE(addPerturbation(*doc, platform, &error));

    const Model built = compiled(*doc);
    const Model shipped = compiled(*loadShipped("three_link_pendulum_push.nmcb"));
    ASSERT_EQ(built.perturbations.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        const Perturbation &b = built.perturbations[i], &s = shipped.perturbations[i];
        EXPECT_EQ(b.name, s.name);
        EXPECT_EQ(b.type, s.type);
        EXPECT_EQ(b.body, s.body);
        EXPECT_EQ(b.frame, s.frame);
        EXPECT_EQ(b.dof, s.dof);
        EXPECT_EQ(b.direction, s.direction);
        EXPECT_EQ(b.point, s.point);
        EXPECT_EQ(b.eqWrench, s.eqWrench);
        ASSERT_EQ(b.shapes.size(), 1u);
        EXPECT_EQ(b.shapes[0].type, s.shapes[0].type);
        EXPECT_EQ(b.shapes[0].rows, s.shapes[0].rows);
    }

    // A shape's type, its rows, one more shape: each compiles to what it says.
    ASSERT_TRUE(setPerturbationShape(*doc, "push", 0, "GaussianPulse", &error)) << error;
    ASSERT_TRUE(setPerturbationRows(*doc, "push", 0, {{0.5, 0.02, 2}, {1.5, 0.05, -1}}, &error));
    ASSERT_TRUE(addPerturbationShape(*doc, "PUSH", "velocityforcecurve", {}, &error)) << error;
    ASSERT_TRUE(setPerturbationVector(*doc, "push", "EqWrench", {0.01, 0, 0}, &error));
    EXPECT_FALSE(setPerturbationVector(*doc, "push", "Mass", {0, 0, 0}, &error));
    EXPECT_EQ(shapeRows(perturbationShape(*doc, "push", 0)),
              (std::vector<ShapeRow>{{0.5, 0.02, 2}, {1.5, 0.05, -1}}));
    Model m = compiled(*doc);
    ASSERT_EQ(m.perturbations[0].shapes.size(), 2u);
    EXPECT_EQ(m.perturbations[0].shapes[0].type, ShapeType::GaussianPulse);
    EXPECT_EQ(m.perturbations[0].shapes[0].rows.size(), 2u);
    EXPECT_EQ(m.perturbations[0].shapes[1].type, ShapeType::Spline);
    EXPECT_EQ(m.perturbations[0].shapes[1].rows, (std::vector<ShapeRow>{{0, 1, 1}}));
    EXPECT_EQ(m.perturbations[0].eqWrench, Eigen::Vector3d(0.01, 0, 0));
    // The Gaussians' peaks add up with the spline's value at 0.5 (velocity curve: 0.5 -> 1.7505).
    EXPECT_NEAR(evaluate(m.perturbations[0], 0.5).value, 2 + m.splines[2].curve.value(0.5), 1e-12);

    // The original's Parent spelling becomes Type.
    XMLElement* sp = perturbationShape(*doc, "platform", 0);
    sp->DeleteAttribute("Type");
    sp->SetAttribute("Parent", "RampAndHold");
    ASSERT_TRUE(setPerturbationShape(*doc, "platform", 0, "SineWave", &error));
    EXPECT_EQ(io::attribute(sp, "Parent"), nullptr);
    EXPECT_STREQ(io::attribute(sp, "Type"), "SineWave");
    EXPECT_EQ(shapeRowMeaning("SineWave")[0], "frequency (Hz)");
    EXPECT_EQ(shapeRowMeaning("velocityforcecurve")[1], "time scale");

    // A SquarePulse cannot move a DOF: the compiler says so.
    ASSERT_TRUE(setPerturbationShape(*doc, "platform", 0, "SquarePulse", &error));
    CompileResult r = compile(*doc);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.diagnostics.items().front().format().find("infinite acceleration"),
              std::string::npos);
    ASSERT_TRUE(setPerturbationShape(*doc, "platform", 0, "RampAndHold", &error));

    // Missing shapes and perturbations are said; the last shape stays.
    EXPECT_FALSE(setPerturbationRows(*doc, "push", 5, {}, &error));
    EXPECT_EQ(error, "perturbation push has no shape 6 (it has 2)");
    EXPECT_FALSE(setPerturbationShape(*doc, "nudge", 0, "SineWave", &error));
    EXPECT_EQ(error, "there is no perturbation named 'nudge'");
    ASSERT_TRUE(removePerturbationShape(*doc, "push", 1, &error)) << error;
    EXPECT_FALSE(removePerturbationShape(*doc, "push", 0, &error));
    EXPECT_NE(error.find("delete the perturbation instead"), std::string::npos) << error;

    // What perturbations refer to: a DOF and a spline cannot go while they are in use, and
    // renaming them (or a perturbation, in the recorded columns) carries the reference.
    XMLElement* base1tx = nullptr;
    for (auto* b : io::children(io::firstChild(doc->root(), "Bodies"), "RigidBody"))
        for (auto* d : io::children(b, "DegreeOfFreedom"))
            if (io::nameOf(d) == "base1tx") base1tx = d;
    ASSERT_TRUE(base1tx);
    EXPECT_FALSE(removeElement(*doc, base1tx, &error));
    EXPECT_NE(error.find("Perturbation platform (the DOF it moves)"), std::string::npos) << error;
    ASSERT_TRUE(renameElement(*doc, base1tx, "platformx", &error)) << error;
    {
        const Model renamed = compiled(*doc);
        const int moved = renamed.perturbations[1].dof;
        ASSERT_GE(moved, 0);
        EXPECT_EQ(renamed.dof(renamed.dofOrder()[moved]).name, "platformx");
    }
    ASSERT_TRUE(addPerturbationShape(*doc, "push", "velocityforcecurve", {{0, 2, 1}}, &error));
    XMLElement* curve = io::children(io::firstChild(doc->root(), "Functions"), "Spline")[2];
    EXPECT_EQ(referencesTo(*doc, curve).back(), "Perturbation push (its shape)");
    ASSERT_TRUE(renameElement(*doc, curve, "fv", &error)) << error;
    EXPECT_STREQ(io::attribute(perturbationShape(*doc, "push", 1), "Type"), "fv");
    ASSERT_TRUE(compile(*doc).ok());
    XMLElement* dynamic = doc->root()->InsertNewChildElement("Dynamic");
    io::setText(dynamic->InsertNewChildElement("Columns"), "time push_value platform_value");
    ASSERT_TRUE(renameElement(*doc, findPerturbation(*doc, "push"), "nudge", &error)) << error;
    EXPECT_EQ(io::textOf(io::firstChild(dynamic, "Columns")), "time nudge_value platform_value");
    doc->root()->DeleteChild(dynamic);

    ASSERT_TRUE(removePerturbation(*doc, "nudge", &error)) << error;
    ASSERT_TRUE(removePerturbation(*doc, "platform", &error)) << error;
    EXPECT_FALSE(removePerturbation(*doc, "platform", &error));
    EXPECT_TRUE(compiled(*doc).perturbations.empty());
}
