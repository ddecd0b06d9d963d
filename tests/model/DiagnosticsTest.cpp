// Every diagnostic the compiler promises, each from a small bad file: the message names
// the element and the offending value, and points at the right line.
#include <gtest/gtest.h>

#include <string>

#include "sinew/model/ClosestName.h"
#include "sinew/model/Compiler.h"

namespace {

// A small valid model; tests break one thing at a time with replace().
const char* kBase = R"(<NeuromechanicFile>
<Functions>
<Spline Name="curve" Type="NaturalCubic">
<ConstraintA>0</ConstraintA><ConstraintB>0</ConstraintB>
<ControlPoints>0 0 1 1 2 0</ControlPoints>
</Spline>
</Functions>
<Bodies>
<RigidBody Name="base">
<FrameLocation Parent="ground">0 0 0</FrameLocation>
<Mass>1</Mass>
<Inertia>0.1 0.1 0.1 0 0 0</Inertia>
<CenterOfMass>0 0 0</CenterOfMass>
</RigidBody>
<RigidBody Name="link1">
<FrameLocation Parent="base">0 0 0</FrameLocation>
<DegreeOfFreedom Name="link1rz" Type="Rotation"><Axis>0 0 1</Axis><State>0 0</State><Locked>false</Locked></DegreeOfFreedom>
<Mass>2</Mass>
<Inertia>0.1 0.01 0.1 0 0 0</Inertia>
<CenterOfMass>0 0.5 0</CenterOfMass>
</RigidBody>
</Bodies>
<Muscles>
<Muscle Name="m1">
<MotorNeuron>n1</MotorNeuron>
<MaxForce>80</MaxForce>
<Model Type="Zajac">
<TendonSlackLength>.01</TendonSlackLength><OptimalFiberLength>.11</OptimalFiberLength>
<PennationAngle>0</PennationAngle><PassiveDamping>1e-4</PassiveDamping><Timescale>.1</Timescale>
<FunctionReferences><ActiveForceLength>curve</ActiveForceLength><PassiveForceLength>curve</PassiveForceLength><ActiveForceVelocity>curve</ActiveForceVelocity></FunctionReferences>
<MusclePath><Point Parent="base">-.03 0 0</Point><Point Parent="link1">-.03 .1 0</Point></MusclePath>
</Model>
</Muscle>
</Muscles>
<Neurons>
<Neuron Name="n1"><EqCCost>0</EqCCost><EqBounds>0.01 0.95</EqBounds><OutputBounds>0 1</OutputBounds><Synapse Name="s" Type="constant">0.11 0</Synapse></Neuron>
</Neurons>
</NeuromechanicFile>
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in the base model";
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

int lineOf(const std::string& text, const std::string& needle) {
    const auto at = text.find(needle);
    int line = 1;
    for (size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n';
    return line;
}

sinew::model::CompileResult compileText(const std::string& text) {
    sinew::io::Document doc;
    sinew::io::LoadError err;
    sinew::model::CompileResult r;
    if (!doc.loadString(text, "test.nmcb", &err)) {
        r.diagnostics.error("test.nmcb", err.line, err.message);
        return r;
    }
    return sinew::model::compile(doc);
}

// Expects exactly the errors to include one containing `what`, on `line` (0 = any).
void expectError(const std::string& text, const std::string& what, int line = 0) {
    const auto r = compileText(text);
    EXPECT_FALSE(r.ok()) << "expected an error containing: " << what;
    bool found = false;
    for (const auto& d : r.diagnostics.items())
        if (d.severity == sinew::model::Severity::Error &&
            d.message.find(what) != std::string::npos) {
            found = true;
            if (line) {
                EXPECT_EQ(d.line, line) << d.format();
            }
            EXPECT_EQ(d.format().rfind("test.nmcb:", 0), 0u) << d.format();
        }
    EXPECT_TRUE(found) << "no error containing '" << what << "' in:\n" << r.diagnostics.format();
}

}  // namespace

TEST(Diagnostics, BaseModelCompilesCleanly) {
    const auto r = compileText(kBase);
    ASSERT_TRUE(r.ok()) << r.diagnostics.format();
    EXPECT_TRUE(r.diagnostics.empty()) << r.diagnostics.format();
    const auto& m = *r.model;
    ASSERT_EQ(m.bodies.size(), 2u);
    EXPECT_EQ(m.bodies[1].parent, 0);
    EXPECT_EQ(m.muscles[0].neuron, 0);
    EXPECT_DOUBLE_EQ(m.muscles[0].params.optimalFiberLength, 0.11);
    EXPECT_DOUBLE_EQ(m.neurons[0].synapse, 0.11);
}

TEST(Diagnostics, MalformedXmlGivesItsLine) {
    const std::string bad = replaced(kBase, "<Mass>2</Mass>", "<Mass>2</Mas>");
    expectError(bad, "malformed XML", lineOf(bad, "<Mass>2</Mas>"));
}

TEST(Diagnostics, WrongRootElement) {
    expectError("<Body/>", "expected <NeuromechanicFile>", 1);
}

TEST(Diagnostics, MissingMaxForce) {
    const std::string bad = replaced(kBase, "<MaxForce>80</MaxForce>", "");
    expectError(bad, "missing required element <MaxForce>", lineOf(bad, "<Muscle Name"));
}

TEST(Diagnostics, MissingMotorNeuron) {
    expectError(replaced(kBase, "<MotorNeuron>n1</MotorNeuron>", ""),
                "missing required element <MotorNeuron>");
}

TEST(Diagnostics, MissingZajacParameter) {
    expectError(replaced(kBase, "<OptimalFiberLength>.11</OptimalFiberLength>", ""),
                "missing required element <OptimalFiberLength>");
}

TEST(Diagnostics, UnknownParentBodyNamesTheClosest) {
    const std::string bad = replaced(kBase, R"(Parent="base">0 0 0</FrameLocation>
<DegreeOfFreedom)", R"(Parent="bsae">0 0 0</FrameLocation>
<DegreeOfFreedom)");
    expectError(bad, "unknown Parent body 'bsae'; did you mean 'base'?", lineOf(bad, "bsae"));
}

TEST(Diagnostics, UnknownMotorNeuronNamesTheClosest) {
    expectError(replaced(kBase, "<MotorNeuron>n1</MotorNeuron>", "<MotorNeuron>N2</MotorNeuron>"),
                "unknown MotorNeuron 'N2'; did you mean 'n1'?");
}

TEST(Diagnostics, UnknownSplineReference) {
    const std::string bad = replaced(kBase, "<ActiveForceLength>curve<", "<ActiveForceLength>curv<");
    expectError(bad, "unknown spline 'curv'; did you mean 'curve'?", lineOf(bad, "curv<"));
}

TEST(Diagnostics, UnknownPathPointParent) {
    expectError(replaced(kBase, R"(<Point Parent="link1">)", R"(<Point Parent="link9">)"),
                "unknown Parent body 'link9'");
}

TEST(Diagnostics, DuplicateNamesAreCaseInsensitive) {
    const std::string bad = replaced(kBase, R"(<RigidBody Name="link1">)", R"(<RigidBody Name="BASE">)");
    expectError(bad, "duplicate body name 'BASE'", lineOf(bad, "Name=\"BASE\""));
    expectError(replaced(kBase, R"(<Neuron Name="n1">)",
                         R"(<Neuron Name="n1"/><Neuron Name="N1">)"),
                "duplicate neuron name 'N1'");
}

TEST(Diagnostics, CycleInTheBodyTree) {
    std::string bad = replaced(kBase, R"(<FrameLocation Parent="ground">)",
                               R"(<FrameLocation Parent="link1">)");
    expectError(bad, "the body tree has a cycle");
}

TEST(Diagnostics, SelfParent) {
    expectError(replaced(kBase, R"(Parent="base">0 0 0</FrameLocation>
<DegreeOfFreedom)", R"(Parent="link1">0 0 0</FrameLocation>
<DegreeOfFreedom)"), "names itself as its parent");
}

TEST(Diagnostics, WrongNumberCounts) {
    const std::string inertia = replaced(kBase, "<Inertia>0.1 0.01 0.1 0 0 0</Inertia>",
                                         "<Inertia>0.1 0.01 0.1</Inertia>");
    expectError(inertia, "expected 6 numbers, found 3", lineOf(inertia, "<Inertia>0.1 0.01 0.1<"));
    expectError(replaced(kBase, "<State>0 0</State>", "<State>0</State>"),
                "expected 2 numbers, found 1");
}

TEST(Diagnostics, NonNumericAndNonFiniteNumbers) {
    expectError(replaced(kBase, "<Mass>2</Mass>", "<Mass>two</Mass>"), "'two' is not a finite number");
    expectError(replaced(kBase, "<Mass>2</Mass>", "<Mass>nan</Mass>"), "'nan' is not a finite number");
    expectError(replaced(kBase, "<State>0 0</State>", "<State>inf 0</State>"), "'inf' is not a finite number");
    expectError(replaced(kBase, "<MaxForce>80</MaxForce>", "<MaxForce>1e999</MaxForce>"),
                "'1e999' is not a finite number");
}

TEST(Diagnostics, MassMustBePositive) {
    expectError(replaced(kBase, "<Mass>2</Mass>", "<Mass>0</Mass>"),
                "Mass must be > 0 and <= 1e9 kg, got 0");
    expectError(replaced(kBase, "<Mass>2</Mass>", "<Mass>-1</Mass>"),
                "Mass must be > 0 and <= 1e9 kg, got -1");
}

TEST(Diagnostics, SplineKnotsMustIncrease) {
    const std::string bad = replaced(kBase, "<ControlPoints>0 0 1 1 2 0</ControlPoints>",
                                     "<ControlPoints>0 0 1 1 1 0</ControlPoints>");
    expectError(bad, "x must be strictly increasing", lineOf(bad, "<ControlPoints>"));
    expectError(replaced(kBase, "<ControlPoints>0 0 1 1 2 0</ControlPoints>",
                         "<ControlPoints>0 0</ControlPoints>"),
                "at least 2 control points");
    expectError(replaced(kBase, "<ControlPoints>0 0 1 1 2 0</ControlPoints>",
                         "<ControlPoints>0 0 1</ControlPoints>"),
                "expected rows of 2 numbers, found 3 numbers");
}

TEST(Diagnostics, UnknownModelAndDofTypes) {
    expectError(replaced(kBase, R"(<Model Type="Zajac">)", R"(<Model Type="Hill3">)"),
                "unknown muscle Model Type 'Hill3'");
    expectError(replaced(kBase, R"(Type="Rotation")", R"(Type="Screw")"),
                "unknown DegreeOfFreedom Type 'Screw'");
    expectError(replaced(kBase, R"(Type="NaturalCubic")", R"(Type="Linear")"),
                "unknown spline Type 'Linear'");
}

TEST(Diagnostics, BadEnumerationsAndBooleans) {
    expectError(replaced(kBase, "<Functions>",
                         "<Parameters><EquilibrationType>Fastest</EquilibrationType></Parameters><Functions>"),
                "unknown EquilibrationType 'Fastest'");
    expectError(replaced(kBase, "<Locked>false</Locked>", "<Locked>maybe</Locked>"),
                "'maybe' is not a boolean");
    expectError(replaced(kBase, "<Functions>",
                         "<Parameters><Integrator>CPode</Integrator></Parameters><Functions>"),
                "unknown Integrator 'CPode' (expected Automatic, DormandPrince54, Radau5, "
                "RungeKuttaMerson, RungeKutta3, RungeKuttaFeldberg, RungeKuttaFehlberg78 or "
                "CPodes); "
                "did you mean 'CPodes'?");
}

TEST(Diagnostics, IntegratorParameterIsReadIgnoringCase) {
    EXPECT_EQ(compileText(kBase).model->parameters.integrator, "Automatic");
    const auto r = compileText(replaced(kBase, "<Functions>",
                                        "<Parameters><Integrator> cpodes </Integrator></Parameters><Functions>"));
    ASSERT_TRUE(r.ok()) << r.diagnostics.format();
    EXPECT_EQ(r.model->parameters.integrator, "CPodes");  // the canonical spelling
}

TEST(Diagnostics, ARetiredIntegratorLoadsWithAWarningAndRunsTheDefault) {
    // Verlet and SemiExplicitEuler2 were offered once; files that name them still load.
    for (const char* name : {"Verlet", "semiexpliciteuler2"}) {
        const auto r = compileText(replaced(kBase, "<Functions>",
                                            std::string("<Parameters>\n<Integrator>") + name +
                                                "</Integrator></Parameters><Functions>"));
        ASSERT_TRUE(r.ok()) << r.diagnostics.format();
        EXPECT_EQ(r.model->parameters.integrator, "Automatic") << name;
        ASSERT_EQ(r.diagnostics.warningCount(), 1) << r.diagnostics.format();
        const std::string text = r.diagnostics.format();
        EXPECT_NE(text.find("is no longer offered"), std::string::npos) << text;
        EXPECT_NE(text.find("misses the accuracy asked"), std::string::npos) << text;
        EXPECT_NE(text.find("this model runs Automatic (choose one of Automatic"),
                  std::string::npos)
            << text;
        const int line = r.diagnostics.items().front().line;
        EXPECT_EQ(
            line,
            lineOf(replaced(kBase, "<Functions>",
                            "<Parameters>\n<Integrator>x</Integrator></Parameters><Functions>"),
                   "<Integrator>"))
            << text;
    }
    EXPECT_EQ(sinew::model::retiredIntegratorReason("RungeKuttaMerson"), "");
    EXPECT_EQ(sinew::model::canonicalIntegratorName("Verlet"), "");
}

TEST(Diagnostics, UnknownElementsWarnOnceEachAndNeverFail) {
    const std::string text = replaced(
        replaced(kBase, "<Mass>2</Mass>", "<Mass>2</Mass><Colour>red<Shade>dark</Shade></Colour>"),
        "</NeuromechanicFile>", "<FeasibleForces><P/><P/></FeasibleForces></NeuromechanicFile>");
    const auto r = compileText(text);
    ASSERT_TRUE(r.ok()) << r.diagnostics.format();
    EXPECT_EQ(r.diagnostics.errorCount(), 0);
    EXPECT_EQ(r.diagnostics.warningCount(), 2) << r.diagnostics.format();  // Colour, FeasibleForces
    EXPECT_NE(r.diagnostics.format().find("unknown element <Colour>"), std::string::npos);
}

TEST(Diagnostics, TagsAttributesAndValuesAreCaseInsensitive) {
    std::string text = kBase;
    text = replaced(text, "<Mass>2</Mass>", "<MASS>2</MASS>");
    text = replaced(text, R"(<RigidBody Name="link1">)", R"(<rigidbody name="link1">)");
    text = replaced(text, "</RigidBody>\n</Bodies>", "</rigidbody>\n</Bodies>");
    text = replaced(text, R"(Type="Rotation")", R"(type="ROTATION")");
    text = replaced(text, "<Locked>false</Locked>", "<locked>TRUE</locked>");
    text = replaced(text, "<MotorNeuron>n1</MotorNeuron>", "<motorneuron>N1</motorneuron>");
    const auto r = compileText(text);
    ASSERT_TRUE(r.ok()) << r.diagnostics.format();
    EXPECT_DOUBLE_EQ(r.model->bodies[1].mass, 2);
    EXPECT_TRUE(r.model->bodies[1].dofs[0].locked);
    EXPECT_EQ(r.model->bodies[1].name, "link1");
}

TEST(Diagnostics, BodiesMayBeListedBeforeTheirParents) {
    std::string text = kBase;
    const auto start = text.find("<RigidBody Name=\"link1\">");
    const auto end = text.find("</RigidBody>", start) + std::string("</RigidBody>\n").size();
    const std::string link = text.substr(start, end - start);
    text.erase(start, end - start);
    text = replaced(text, "<Bodies>\n", "<Bodies>\n" + link);
    const auto r = compileText(text);
    ASSERT_TRUE(r.ok()) << r.diagnostics.format();
    EXPECT_EQ(r.model->bodies[0].name, "link1");
    EXPECT_EQ(r.model->topologicalOrder(), (std::vector<int>{1, 0}));
}

TEST(Diagnostics, InertiaMustBePhysical) {
    expectError(replaced(kBase, "<Inertia>0.1 0.01 0.1 0 0 0</Inertia>",
                         "<Inertia>1 0.1 0.1 0 0 0</Inertia>"),
                "triangle inequality");
}

#include "sinew/model/DofSetting.h"

TEST(DofSetting, RadiansDegreesAndErrors) {
    sinew::model::DofSetting s;
    std::string error;
    ASSERT_TRUE(sinew::model::parseDofSetting("link1rz=20deg", s, &error)) << error;
    EXPECT_EQ(s.dof, "link1rz");
    EXPECT_NEAR(s.value, 0.3490658503988659, 1e-15);
    ASSERT_TRUE(sinew::model::parseDofSetting(" base1tx = -0.25 ", s, &error)) << error;
    EXPECT_EQ(s.dof, "base1tx");
    EXPECT_DOUBLE_EQ(s.value, -0.25);
    ASSERT_TRUE(sinew::model::parseDofSetting("q=1.5rad", s, &error));
    EXPECT_DOUBLE_EQ(s.value, 1.5);
    for (const char* bad : {"link1rz", "=1", "link1rz=", "link1rz=abc", "link1rz=nan", "link1rz=1e999", "a=1.0.0"})
        EXPECT_FALSE(sinew::model::parseDofSetting(bad, s, &error)) << bad;
}

TEST(ClosestName, NearMisspellingsOnly) {
    const std::vector<std::string> names{"NeuronLink1A", "NeuronLink2B", "link1rz"};
    EXPECT_EQ(sinew::model::closestName("NeuronLnk2B", names), "NeuronLink2B");
    EXPECT_EQ(sinew::model::closestName("neuronlink1a", names), "NeuronLink1A");  // case is free
    EXPECT_EQ(sinew::model::closestName("Link1RZ", names), "link1rz");
    EXPECT_EQ(sinew::model::closestName("elbow", names), "");  // too far to be a typo
    EXPECT_EQ(sinew::model::closestName("x", {}), "");
    EXPECT_EQ(sinew::model::editDistance("kitten", "SITTING"), 3);
}
