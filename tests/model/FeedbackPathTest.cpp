// Feedback synapses in the body file: both spellings of PATH resolve to the quantity they
// name, every mistake is a diagnostic with its line and the closest valid name, loops of
// neurons that read each other with no delay are refused, unknown synapse types are kept.
#include <gtest/gtest.h>

#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"
#include "sinew/model/FeedbackPath.h"

using namespace sinew;
using namespace sinew::model;

namespace {

// One link turning about z with one muscle and two neurons; NEURONS is replaced.
const char* kModel = R"(<NeuromechanicFile>
<Functions>
<Spline Name="flat" Type="NaturalCubic"><ControlPoints>0 1 2 1</ControlPoints></Spline>
</Functions>
<Bodies>
<RigidBody Name="link1">
<FrameLocation Parent="ground">0 0 0</FrameLocation>
<DegreeOfFreedom Name="link1rz" Type="Rotation"><Axis>0 0 1</Axis><State>0.1 0.2</State></DegreeOfFreedom>
<Mass>1</Mass><CenterOfMass>0 0.1 0</CenterOfMass><Inertia>0.01 0.001 0.01 0 0 0</Inertia>
</RigidBody>
</Bodies>
<Muscles>
<Muscle Name="flexor">
<MotorNeuron>NeuronA</MotorNeuron><MaxForce>100</MaxForce>
<Model Type="Zajac">
<TendonSlackLength>0.01</TendonSlackLength><OptimalFiberLength>0.1</OptimalFiberLength>
<Timescale>0.1</Timescale>
<FunctionReferences><ActiveForceLength>flat</ActiveForceLength>
<PassiveForceLength>flat</PassiveForceLength><ActiveForceVelocity>flat</ActiveForceVelocity>
</FunctionReferences>
<MusclePath><Point Parent="ground">-0.03 0 0</Point><Point Parent="link1">0 0.1 0</Point></MusclePath>
</Model>
</Muscle>
</Muscles>
<Neurons>
NEURONS
</Neurons>
</NeuromechanicFile>
)";

CompileResult compileWith(const std::string& neurons) {
    std::string xml = kModel;
    xml.replace(xml.find("NEURONS"), 7, neurons);
    io::Document doc;
    io::LoadError err;
    EXPECT_TRUE(doc.loadString(xml, "fb.nmcb", &err)) << err.message;
    return compile(doc);
}

std::string neuronA(const std::string& synapses, const std::string& extra = "") {
    return "<Neuron Name=\"NeuronA\"><Synapse Type=\"constant\">0.2 0</Synapse>" + synapses +
           extra + "</Neuron>";
}

std::string synapse(const std::string& path, const std::string& numbers) {
    return "<Synapse Type=\"treevalue\" Name=\"" + path + "\">" + numbers + "</Synapse>";
}

const FeedbackSynapse& onlyFeedback(const CompileResult& r) {
    static const FeedbackSynapse none;
    if (!r.ok() || r.model->neurons.empty() || r.model->neurons[0].feedback.size() != 1) {
        ADD_FAILURE() << r.diagnostics.format();
        return none;
    }
    return r.model->neurons[0].feedback[0];
}

}  // namespace

TEST(FeedbackPath, ShortFormsNameEveryQuantity) {
    const struct {
        const char* path;
        SignalKind kind;
    } cases[] = {{"dof:link1rz.position", SignalKind::DofPosition},
                 {"DOF:LINK1RZ.Velocity", SignalKind::DofVelocity},
                 {"muscle:flexor.length", SignalKind::MuscleLength},
                 {"muscle:flexor.velocity", SignalKind::MuscleVelocity},
                 {"muscle:flexor.fiber_length", SignalKind::MuscleFiberLength},
                 {"muscle:flexor.force", SignalKind::MuscleForce},
                 {"muscle:Flexor.activation", SignalKind::MuscleActivation},
                 {"neuron:neuronb.output", SignalKind::NeuronOutput}};
    for (const auto& c : cases) {
        const auto r =
            compileWith(neuronA(synapse(c.path, "-2.5 0.05")) + "<Neuron Name=\"NeuronB\"/>");
        const FeedbackSynapse& s = onlyFeedback(r);
        EXPECT_EQ(s.source.kind, c.kind) << c.path;
        EXPECT_DOUBLE_EQ(s.gain, -2.5);
        EXPECT_DOUBLE_EQ(s.delay, 0.05);
        EXPECT_EQ(s.path, c.path);
        EXPECT_GT(s.line, 0);
    }
}

TEST(FeedbackPath, NeuromechanicTreePaths) {
    const std::string dof =
        ".^^.NeuromechanicFile.Bodies.RigidBody['Name=link1'].DegreeOfFreedom['Name=link1rz']";
    EXPECT_EQ(onlyFeedback(compileWith(neuronA(synapse(dof + ".State", "1 0")))).source.kind,
              SignalKind::DofPosition);
    EXPECT_EQ(onlyFeedback(compileWith(neuronA(synapse(dof + ".State[0]", "1 0")))).source.kind,
              SignalKind::DofPosition);
    EXPECT_EQ(onlyFeedback(compileWith(neuronA(synapse(dof + ".State[1]", "1 0")))).source.kind,
              SignalKind::DofVelocity);
    // Without the leading .^^. and in another case, with double quotes.
    EXPECT_EQ(onlyFeedback(
                  compileWith(neuronA(synapse("neuromechanicfile.bodies.rigidbody[&quot;name=LINK1&"
                                              "quot;].degreeoffreedom['Name=link1rz'].state",
                                              "1 0"))))
                  .source.kind,
              SignalKind::DofPosition);
    EXPECT_EQ(onlyFeedback(
                  compileWith(neuronA(synapse(
                      ".^^.NeuromechanicFile.Muscles.Muscle['Name=flexor'].FiberLength", "1 0"))))
                  .source.kind,
              SignalKind::MuscleFiberLength);
    const auto r = compileWith(
        neuronA(synapse(".^^.NeuromechanicFile.Neurons.Neuron['Name=NeuronB'].Output", "1 0.1")) +
        "<Neuron Name=\"NeuronB\"/>");
    EXPECT_EQ(onlyFeedback(r).source.kind, SignalKind::NeuronOutput);
    EXPECT_EQ(onlyFeedback(r).source.index, 1);
}

TEST(FeedbackPath, MistakesAreDiagnosticsWithTheClosestName) {
    auto errors = [](const std::string& neurons) {
        const auto r = compileWith(neurons);
        EXPECT_FALSE(r.ok());
        return r.diagnostics.format();
    };
    std::string e = errors(neuronA(synapse("dof:link1r.position", "1 0")));
    EXPECT_NE(e.find("fb.nmcb:"), std::string::npos) << e;
    EXPECT_NE(e.find("no degree of freedom named 'link1r'; did you mean 'link1rz'?"),
              std::string::npos)
        << e;
    e = errors(neuronA(synapse("dof:link1rz.pos", "1 0")));
    EXPECT_NE(e.find("has no quantity 'pos' (position or velocity)"), std::string::npos) << e;
    e = errors(neuronA(synapse("dof:link1rz.postion", "1 0")));
    EXPECT_NE(e.find("did you mean 'dof:link1rz.position'?"), std::string::npos) << e;
    e = errors(neuronA(synapse(
        ".^^.NeuromechanicFile.Bodies.RigidBody['Name=base'].DegreeOfFreedom['Name=link1rz'].State",
        "1 0")));
    EXPECT_NE(e.find("no body named 'base'"), std::string::npos) << e;
    e =
        errors(neuronA(synapse(".^^.NeuromechanicFile.Bodies.RigidBody['Name=link1']."
                               "DegreeOfFreedom['Name=link1rz'].State[2]",
                               "1 0")));
    EXPECT_NE(e.find("State holds 2 numbers"), std::string::npos) << e;
    e = errors(neuronA(synapse("muscle:flexor.force", "1")));
    EXPECT_NE(e.find("expected 2 numbers, found 1"), std::string::npos) << e;
    e = errors(neuronA(synapse("muscle:flexor.force", "1 20")));
    EXPECT_NE(e.find("(number 2, the delay) must be >= 0 and <= 10 s, got 20"), std::string::npos)
        << e;
    e = errors(neuronA(synapse("muscle:flexor.force", "1 -0.1")));
    EXPECT_NE(e.find("must be >= 0 and <= 10 s, got -0.1"), std::string::npos) << e;
    e = errors(neuronA(synapse("muscle:flexor.force", "1e9 0")));
    EXPECT_NE(e.find("(number 1, the gain) must be between -1e6 and 1e6, got 1e+09"),
              std::string::npos)
        << e;
    e = errors(neuronA("<Synapse Type=\"treevalue\">1 0</Synapse>"));
    EXPECT_NE(e.find("names what it reads in its Name attribute"), std::string::npos) << e;
    e = errors(neuronA("", "<ActivationTimeConstant>0</ActivationTimeConstant>"));
    EXPECT_NE(e.find("ActivationTimeConstant must be >= 1e-4 and <= 10 s, got 0"),
              std::string::npos)
        << e;
}

TEST(FeedbackPath, LoopsWithNoDelayAreRefusedWithADelayAllowed) {
    const std::string loop = neuronA(synapse("neuron:NeuronB.output", "0.5 0")) +
                             "<Neuron Name=\"NeuronB\">" +
                             synapse("muscle:flexor.activation", "0.5 0") + "</Neuron>";
    auto r = compileWith(loop);
    EXPECT_FALSE(r.ok());
    const std::string e = r.diagnostics.format();
    EXPECT_NE(e.find("the neurons NeuronA -> NeuronB -> NeuronA read each other with no delay"),
              std::string::npos)
        << e;
    // A neuron reading its own output at once is a loop too.
    EXPECT_FALSE(compileWith(neuronA(synapse("neuron:NeuronA.output", "0.5 0"))).ok());
    // A delay breaks the loop; so does activation dynamics for an activation or a force.
    EXPECT_TRUE(compileWith(neuronA(synapse("neuron:NeuronB.output", "0.5 0.02")) +
                            "<Neuron Name=\"NeuronB\">" +
                            synapse("muscle:flexor.activation", "0.5 0") + "</Neuron>")
                    .ok());
    r = compileWith(neuronA(synapse("neuron:NeuronB.output", "0.5 0"),
                            "<ActivationTimeConstant>0.03</ActivationTimeConstant>") +
                    "<Neuron Name=\"NeuronB\">" + synapse("muscle:flexor.force", "0.5 0") +
                    "</Neuron>");
    ASSERT_TRUE(r.ok()) << r.diagnostics.format();
    EXPECT_DOUBLE_EQ(*r.model->neurons[0].activationTimeConstant, 0.03);
    const auto order = neuronEvaluationOrder(*r.model);
    ASSERT_EQ(order.size(), 2u);
    EXPECT_EQ(order[0], 1);  // NeuronB first: NeuronA reads its output at once
}

TEST(FeedbackPath, UnknownSynapseTypesAreKeptWithOneWarning) {
    io::Document doc;
    io::LoadError err;
    std::string xml = kModel;
    xml.replace(xml.find("NEURONS"), 7,
                neuronA("<Synapse Type=\"spiking\" Name=\"x\">1 2 3</Synapse>"));
    ASSERT_TRUE(doc.loadString(xml, "fb.nmcb", &err));
    const auto r = compile(doc);
    ASSERT_TRUE(r.ok()) << r.diagnostics.format();
    EXPECT_EQ(r.diagnostics.items().size(), 1u);
    EXPECT_NE(r.diagnostics.format().find("unknown synapse Type 'spiking'"), std::string::npos);
    EXPECT_TRUE(r.model->neurons[0].feedback.empty());
    EXPECT_NE(doc.toString().find("<Synapse Type=\"spiking\" Name=\"x\">1 2 3</Synapse>"),
              std::string::npos);
}

TEST(FeedbackPath, SourcesListEverySignalInItsShortForm) {
    const auto r = compileWith(neuronA("") + "<Neuron Name=\"NeuronB\"/>");
    ASSERT_TRUE(r.ok());
    const auto sources = feedbackSources(*r.model);
    ASSERT_EQ(sources.size(), 2u + 5u + 2u);
    EXPECT_EQ(sources[0], "dof:link1rz.position");
    EXPECT_EQ(sources[1], "dof:link1rz.velocity");
    EXPECT_EQ(sources[2], "muscle:flexor.length");
    EXPECT_EQ(sources[6], "muscle:flexor.activation");
    EXPECT_EQ(sources[8], "neuron:NeuronB.output");
    for (const auto& path : sources) {  // each resolves to itself
        std::string why;
        const auto s = resolveFeedbackPath(*r.model, path, &why);
        ASSERT_TRUE(s) << why;
        EXPECT_EQ(shortPath(*r.model, *s), path);
    }
    EXPECT_EQ(signalUnit(*r.model, {SignalKind::DofVelocity, 0}), "rad/s");
    EXPECT_EQ(signalUnit(*r.model, {SignalKind::MuscleForce, 0}), "N");
}
