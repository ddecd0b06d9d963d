// <Environment><Perturbations>: what compiles, and a clear error with file:line and the
// closest name for every mistake.
#include <gtest/gtest.h>

#include <string>

#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"

using namespace sinew;

namespace {

// A base with a locked slide, a link that turns on it, and a spline.
std::string withPerturbations(const std::string& perturbations) {
    return R"(<NeuromechanicFile>
<Functions>
<Spline Name="pushCurve" Type="NaturalCubic"><ControlPoints>0 0 1 1 2 0</ControlPoints></Spline>
</Functions>
<Environment>
<Perturbations>
)" + perturbations +
           R"(
</Perturbations>
</Environment>
<Bodies>
<RigidBody Name="base"><Mass>1</Mass><Inertia>0.1 0.1 0.1 0 0 0</Inertia>
<DegreeOfFreedom Name="basetx" Type="Translation"><Axis>1 0 0</Axis><Locked>true</Locked></DegreeOfFreedom>
</RigidBody>
<RigidBody Name="link1"><FrameLocation Parent="base">0 0 0</FrameLocation><Mass>2</Mass>
<Inertia>0.1 0.01 0.1 0 0 0</Inertia>
<DegreeOfFreedom Name="link1rz" Type="Rotation"><Axis>0 0 1</Axis></DegreeOfFreedom>
</RigidBody>
</Bodies>
</NeuromechanicFile>
)";
}

model::CompileResult compileText(const std::string& text) {
    io::Document doc;
    io::LoadError err;
    model::CompileResult r;
    if (!doc.loadString(text, "test.nmcb", &err)) {
        r.diagnostics.error("test.nmcb", err.line, err.message);
        return r;
    }
    return model::compile(doc);
}

const char* kPush = R"(<Perturbation Name="push" Type="Force" Parent="ground">
<ApplicationDirection>2 0 0</ApplicationDirection>
<ApplicationPoint Parent="link1">0 0.5 0</ApplicationPoint>
<EqWrench>0 -1 0</EqWrench>
<ShapeParameters Type="SquarePulse">0.5 0.1 20</ShapeParameters>
</Perturbation>)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in the text";
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

// The one error expected, on the line of `at` in the text.
void expectError(const std::string& perturbations, const std::string& what, const std::string& at) {
    const std::string text = withPerturbations(perturbations);
    const auto r = compileText(text);
    EXPECT_FALSE(r.ok()) << "expected an error containing: " << what;
    int line = 1;
    const auto pos = text.find(at);
    ASSERT_NE(pos, std::string::npos) << at;
    for (size_t i = 0; i < pos; ++i) line += text[i] == '\n';
    bool found = false;
    for (const auto& d : r.diagnostics.items())
        if (d.severity == model::Severity::Error && d.message.find(what) != std::string::npos) {
            found = true;
            EXPECT_EQ(d.line, line) << d.format();
            EXPECT_EQ(d.format().rfind("test.nmcb:", 0), 0u) << d.format();
        }
    EXPECT_TRUE(found) << "no error containing '" << what << "' in:\n" << r.diagnostics.format();
}

}  // namespace

TEST(PerturbationDiagnostics, AForceCompilesWithItsFramesAndUnitDirection) {
    const auto r = compileText(withPerturbations(kPush));
    ASSERT_TRUE(r.ok()) << r.diagnostics.format();
    EXPECT_TRUE(r.diagnostics.empty()) << r.diagnostics.format();
    ASSERT_EQ(r.model->perturbations.size(), 1u);
    const auto& p = r.model->perturbations[0];
    EXPECT_EQ(p.name, "push");
    EXPECT_EQ(p.type, model::PerturbationType::Force);
    EXPECT_EQ(p.body, 1);
    EXPECT_EQ(p.frame, model::kGround);
    EXPECT_EQ(p.direction, Eigen::Vector3d(1, 0, 0));
    EXPECT_EQ(p.point, Eigen::Vector3d(0, 0.5, 0));
    EXPECT_EQ(p.eqWrench, Eigen::Vector3d(0, -1, 0));
    ASSERT_EQ(p.shapes.size(), 1u);
    EXPECT_EQ(model::evaluate(p, 0.55).value, 20);
    EXPECT_EQ(model::evaluate(p, 0.65).value, 0);
}

TEST(PerturbationDiagnostics, MomentsMotionsAndSplineShapesCompile) {
    const auto r = compileText(withPerturbations(R"(
<Perturbation Name="twist" Type="moment" Parent="link1"><ApplicationDirection>0 0 1</ApplicationDirection>
<ShapeParameters Parent="PUSHCURVE">0.5 2 3</ShapeParameters></Perturbation>
<Perturbation Name="floor" Type="Motion"><DegreeOfFreedom>BaseTx</DegreeOfFreedom>
<ShapeParameters Type="RampAndHold">1 0.5 -0.05</ShapeParameters></Perturbation>)"));
    ASSERT_TRUE(r.ok()) << r.diagnostics.format();
    EXPECT_TRUE(r.diagnostics.empty()) << r.diagnostics.format();
    const auto& twist = r.model->perturbations[0];
    EXPECT_EQ(twist.body, 1);
    EXPECT_EQ(twist.frame, 1);
    EXPECT_EQ(twist.shapes[0].type, model::ShapeType::Spline);
    // 3 S((t - 0.5) / 2): at t = 2.5 the spline's middle knot, 1.
    EXPECT_DOUBLE_EQ(model::evaluate(twist, 2.5).value, 3);
    const auto& floor = r.model->perturbations[1];
    EXPECT_EQ(floor.type, model::PerturbationType::Motion);
    EXPECT_EQ(floor.dof, 0);
    EXPECT_DOUBLE_EQ(model::evaluate(floor, 1.25).value, -0.025);  // half way
    EXPECT_DOUBLE_EQ(model::evaluate(floor, 9).value, -0.05);
}

TEST(PerturbationDiagnostics, UnknownBodiesDofsAndShapesNameTheClosest) {
    expectError(replaced(kPush, R"(Parent="link1")", R"(Parent="lnk1")"),
                "unknown Parent body 'lnk1'; did you mean 'link1'?", "<ApplicationPoint");
    expectError(replaced(kPush, "SquarePulse", "SquarPulse"), "did you mean 'SquarePulse'?",
                "<ShapeParameters");
    expectError(replaced(kPush, "SquarePulse", "pushCurv"), "did you mean 'pushCurve'?",
                "<ShapeParameters");
    expectError(
        R"(<Perturbation Name="floor" Type="Motion"><DegreeOfFreedom>basetz</DegreeOfFreedom>
<ShapeParameters Type="RampAndHold">1 0.5 1</ShapeParameters></Perturbation>)",
        "unknown degree of freedom 'basetz'; did you mean 'basetx'?", "<DegreeOfFreedom>");
    expectError(replaced(kPush, R"(Type="Force")", R"(Type="Froce")"),
                "unknown perturbation Type 'Froce' (expected Force, Moment or Motion)",
                "<Perturbation ");
}

TEST(PerturbationDiagnostics, BadNumbersAreRefusedWithTheirMeaning) {
    expectError(replaced(kPush, "2 0 0", "0 0 0"), "the direction must not be zero",
                "<ApplicationDirection>");
    expectError(replaced(kPush, "0.5 0.1 20", "0.5 -0.1 20"),
                "row 1 (start s, duration s, amplitude): the duration must be >= 0 s, got -0.1",
                "<ShapeParameters");
    expectError(replaced(replaced(kPush, "SquarePulse", "GaussianPulse"), "0.5 0.1 20",
                         "0.5 0.1 20\n1 0 3"),
                "row 2 (centre s, standard deviation s, amplitude): the standard deviation "
                "must be >= 1e-6 s, got 0",
                "<ShapeParameters");
    expectError(replaced(kPush, "0.5 0.1 20", "0.5 nan 20"), "'nan' is not a finite number",
                "<ShapeParameters");
    expectError(replaced(kPush, "0.5 0.1 20", "0.5 0.1 20 1"), "expected rows of 3 numbers",
                "<ShapeParameters");
    expectError(replaced(kPush, "0.5 0.1 20", ""), "no rows", "<ShapeParameters");
    expectError(replaced(kPush, "<EqWrench>0 -1 0</EqWrench>", "<EqWrench>0 1e300 0</EqWrench>"),
                "EqWrench (number 2) must be between -1e8 and 1e8", "<EqWrench>");
    expectError(replaced(kPush, R"(<ShapeParameters Type="SquarePulse">)", "<ShapeParameters>"),
                "missing Type attribute", "<ShapeParameters");
}

TEST(PerturbationDiagnostics, WhatAPerturbationNeedsIsAskedFor) {
    expectError(replaced(kPush, "<ApplicationDirection>2 0 0</ApplicationDirection>", ""),
                "a Force needs an <ApplicationDirection>", "<Perturbation ");
    expectError(
        replaced(kPush, R"(<ApplicationPoint Parent="link1">0 0.5 0</ApplicationPoint>)", ""),
        "a Force needs an <ApplicationPoint", "<Perturbation ");
    expectError(replaced(kPush, R"(<ApplicationPoint Parent="link1">)",
                         R"(<ApplicationPoint Parent="ground">)"),
                "must act on a body, not ground", "<ApplicationPoint");
    expectError(
        replaced(kPush, R"(<ShapeParameters Type="SquarePulse">0.5 0.1 20</ShapeParameters>)", ""),
        "a perturbation needs a <ShapeParameters", "<Perturbation ");
    expectError(
        R"(<Perturbation Name="floor" Type="Motion"><DegreeOfFreedom>link1rz</DegreeOfFreedom>
<ShapeParameters Type="SineWave">1 0 0.1</ShapeParameters></Perturbation>)",
        "'link1rz' is not Locked", "<DegreeOfFreedom>");
    expectError(
        R"(<Perturbation Name="floor" Type="Motion"><DegreeOfFreedom>basetx</DegreeOfFreedom>
<ShapeParameters Type="SquarePulse">1 0.5 0.1</ShapeParameters></Perturbation>)",
        "a SquarePulse jumps", "<ShapeParameters");
    expectError(R"(<Perturbation Name="a" Type="Motion"><DegreeOfFreedom>basetx</DegreeOfFreedom>
<ShapeParameters Type="SineWave">1 0 0.1</ShapeParameters></Perturbation>
<Perturbation Name="b" Type="Motion"><DegreeOfFreedom>basetx</DegreeOfFreedom>
<ShapeParameters Type="SineWave">2 0 0.1</ShapeParameters></Perturbation>)",
                "already moved by the Motion 'a'",
                "<DegreeOfFreedom>basetx</DegreeOfFreedom>\n<ShapeParameters Type=\"SineWave\">2");
    expectError(
        std::string(kPush) + "\n" + replaced(kPush, R"(Parent="ground")", R"(Parent="Ground")"),
        "duplicate perturbation name 'push'", R"(Parent="Ground")");
}
