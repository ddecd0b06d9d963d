// makeSimulation: a model that compiles but cannot be simulated is refused with the body or
// DOF to blame; nothing in a model makes it throw. And the Simulator refuses runs that do
// not fit in memory before it starts.
#include <gtest/gtest.h>

#include <cmath>

#include "TestModels.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/model/Compiler.h"

using namespace sinew;
using namespace sinew::dynamics;
using namespace sinew::testing;

namespace {

std::string errorsOf(const model::Model& m, bool* built = nullptr) {
    model::Diagnostics d;
    const auto sim = makeSimulation(m, d);
    if (built) *built = sim != nullptr;
    EXPECT_EQ(sim == nullptr, d.hasErrors()) << d.format();
    return d.format();
}

}  // namespace

TEST(MakeSimulation, ShippedAndTestModelsBuild) {
    for (const char* name :
         {"pendulum.nmcb", "three_link_pendulum.nmcb", "three_link_pendulum_muscles.nmcb"}) {
        const auto loaded = model::loadModel(std::string(SINEW_MODELS) + "/" + name);
        ASSERT_TRUE(loaded.compiled.ok()) << name;
        bool built = false;
        EXPECT_EQ(errorsOf(*loaded.compiled.model, &built), "") << name;
        EXPECT_TRUE(built) << name;
    }
    bool built = false;
    EXPECT_EQ(errorsOf(threeLinkMuscles(0.3, -0.2, 0.1), &built), "");
    EXPECT_TRUE(built);
}

TEST(MakeSimulation, MassWithoutInertiaTurningAboutItsCentreIsSingular) {
    // The DOF turns the body about its centre of mass and the body has no inertia: M = 0.
    model::Model m = pendulum(0.2);
    m.bodies[0].centerOfMass.setZero();
    m.bodies[0].inertia.setZero();
    m.bodies[0].line = 12;
    m.bodies[0].dofs[0].line = 14;
    m.file = "f.nmcb";
    bool built = true;
    const std::string e = errorsOf(m, &built);
    EXPECT_FALSE(built);
    EXPECT_NE(e.find("f.nmcb:14: error: degree of freedom 'link1rz' (rotation of body 'link1') "
                     "moves no inertia"),
              std::string::npos)
        << e;
    EXPECT_NE(e.find("give it an <Inertia>"), std::string::npos) << e;
    // Off its centre of mass the same body swings as a point mass: fine.
    m.bodies[0].centerOfMass = {0, -0.25, 0};
    EXPECT_EQ(errorsOf(m, &built), "");
    EXPECT_TRUE(built);
}

TEST(MakeSimulation, AChainLinkWithoutInertiaCarryingNothingIsFound) {
    // A link without inertia turning about its own centre, carrying nothing: its DOF alone.
    model::Model m = threeLink(0.1, 0.1, 0.1);
    m.bodies[3].inertia.setZero();
    m.bodies[3].centerOfMass.setZero();
    const std::string e = errorsOf(m);
    EXPECT_NE(e.find("'link3rz' (rotation of body 'link3') moves no inertia"), std::string::npos)
        << e;
}

TEST(MakeSimulation, TwoRotationsAboutOneAxisAreSingularTogether) {
    // Each DOF alone moves the body's inertia; together (one forward, one back) they do not.
    model::Model m = pendulum(0.0);
    m.bodies[0].centerOfMass.setZero();
    m.bodies[0].dofs.push_back(rot("link1rz2", {0, 0, 1}));
    const std::string e = errorsOf(m);
    EXPECT_NE(e.find("the mass matrix is singular"), std::string::npos) << e;
    EXPECT_NE(e.find("'link1rz' (rotation of body 'link1'), 'link1rz2' (rotation of body 'link1')"),
              std::string::npos)
        << e;
    // Locking one of them removes the problem.
    m.bodies[0].dofs[1].locked = true;
    EXPECT_EQ(errorsOf(m), "");
}

TEST(MakeSimulation, TheInertiaEachDofFeelsIsTheMassMatrixDiagonalAndItsPivots) {
    // Held: M_kk. Free: the articulated-body pivots, each at most M_kk, whose product is
    // det M. A translation among the rotations checks the units of both.
    model::Model slider = threeLink(0.3, -0.2, 0.1);
    slider.bodies[2].dofs.push_back(trans("link2tx", {1, 0.2, 0}, 0.01));
    for (const model::Model& m :
         {threeLink(0.3, -0.2, 0.1), slider, threeLinkMuscles(0.3, -0.2, 0.1)}) {
        model::Diagnostics d;
        const auto sim = makeSimulation(m, d);
        ASSERT_TRUE(sim) << d.format();
        const Eigen::MatrixXd M = sim->massMatrix();
        const auto felt = sim->inertiaFelt();
        ASSERT_EQ(static_cast<Eigen::Index>(felt.size()), M.rows());
        double det = 1;
        for (Eigen::Index k = 0; k < M.rows(); ++k) {
            EXPECT_NEAR(felt[k].held, M(k, k), 1e-12 * M(k, k)) << k;
            EXPECT_GT(felt[k].free, 0) << k;
            EXPECT_LE(felt[k].free, felt[k].held * (1 + 1e-12)) << k;
            EXPECT_LE(felt[k].held, felt[k].most * (1 + 1e-12)) << k;
            det *= felt[k].free;
        }
        EXPECT_NEAR(det, M.determinant(), 1e-9 * std::abs(M.determinant()));
    }
}

TEST(MakeSimulation, ASingularityInALongChainIsFoundWithoutItsMassMatrix) {
    // 700 links (beyond the size whose mass matrix is decomposed to name the DOFs): the
    // last link's second rotation about its first one's axis is found from the pivots.
    model::Model m;
    for (int i = 0; i < 700; ++i) {
        auto b = body("l" + std::to_string(i), i - 1, {0, i ? -0.5 : 0.0, 0}, 1, {0, -0.25, 0},
                      inertia6(0.02, 1e-4, 0.02));
        b.dofs.push_back(rot("l" + std::to_string(i) + "rz", {0, 0, 1}, 0.01));
        b.dofs.back().line = 10 + i;
        m.bodies.push_back(b);
    }
    m.file = "long.nmcb";
    EXPECT_EQ(errorsOf(m), "");
    // A light tip moves 1e-15 of what the base does: still no singularity of its own.
    m.bodies.back().mass = 1e-6;
    m.bodies.back().inertia = inertia6(1e-8, 1e-10, 1e-8);
    EXPECT_EQ(errorsOf(m), "");
    m.bodies.back().dofs.push_back(rot("l699rz2", {0, 0, 1}));
    m.bodies.back().dofs.back().line = 9999;
    const std::string e = errorsOf(m);
    EXPECT_NE(e.find("long.nmcb:709: error: the mass matrix is singular"), std::string::npos) << e;
    EXPECT_NE(e.find("'l699rz' (rotation of body 'l699') and the degrees of freedom of the "
                     "bodies it carries"),
              std::string::npos)
        << e;
}

TEST(MakeSimulation, MassPropertiesThatOverflowAreRefused) {
    model::Model m = pendulum(0.2);
    m.bodies[0].centerOfMass = {0, 1e200, 0};
    m.bodies[0].line = 7;
    const std::string e = errorsOf(m);
    EXPECT_NE(
        e.find(":7: error: body 'link1': its inertia about the body frame's origin overflows"),
        std::string::npos)
        << e;
    // Each body alone is finite, but the first DOF carries all three links and Simbody's
    // articulated inertias overflow: an error for the file, not an exception. The compiler's
    // ranges keep a file from getting here (Inertia within 1e9 kg m^2, CenterOfMass within
    // 1e4 m); makeSimulation still refuses a Model built in code.
    model::Model chain = threeLink(0.1, 0.1, 0.1);
    for (int k = 1; k <= 3; ++k) chain.bodies[k].inertia = inertia6(7e307, 7e307, 7e307);
    chain.file = "c.nmcb";
    bool built = true;
    const std::string sum = errorsOf(chain, &built);
    EXPECT_FALSE(built);
    EXPECT_NE(sum.find("c.nmcb: error: the multibody system cannot be built"), std::string::npos)
        << sum;
}

TEST(MakeSimulation, ADegenerateAxisIsAnErrorNotAnException) {
    model::Model m = pendulum(0.2);
    m.bodies[0].dofs[0].axis = {0, 0, 0};
    m.bodies[0].dofs[0].line = 5;
    EXPECT_NE(errorsOf(m).find(":5: error: degree of freedom 'link1rz': the axis"),
              std::string::npos);
    m.bodies[0].dofs[0].axis = {0, std::nan(""), 1};
    EXPECT_NE(errorsOf(m).find("the axis"), std::string::npos);
}

TEST(SimulatorSettings, RunsThatDoNotFitInMemoryAreRefusedBeforeTheyStart) {
    model::Diagnostics d;
    const auto sim = makeSimulation(pendulum(0.2), d);
    ASSERT_TRUE(sim);
    SimulationSettings s;
    s.duration = 0.1;
    s.outputInterval = 1e-9;  // 1e8 samples
    const std::string e = Simulator(s).checkSettings(*sim);
    EXPECT_NE(e.find("1e+08 samples"), std::string::npos) << e;
    EXPECT_NE(e.find("GiB of memory"), std::string::npos) << e;
    const SimulationResult r = Simulator(s).run(*sim);
    EXPECT_EQ(r.status, RunStatus::Failed);
    EXPECT_TRUE(r.samples.empty());
    EXPECT_EQ(r.message, e);
    // 1e300 s: refused (was a float-to-long overflow and "completed, 0 s simulated").
    s.duration = 1e300;
    s.outputInterval = 0.01;
    EXPECT_NE(Simulator(s).checkSettings(*sim).find("1e+302 samples"), std::string::npos);
    EXPECT_EQ(Simulator(s).run(*sim).status, RunStatus::Failed);
    // An interval the clock cannot resolve at this time.
    sim->setTime(1e20);
    s.duration = 1;
    s.outputInterval = 1e-3;
    EXPECT_NE(Simulator(s).checkSettings(*sim).find("below the resolution of the clock"),
              std::string::npos);
    sim->setTime(0);
    // Ordinary runs pass; the budget is a setting.
    s.duration = 1;
    s.outputInterval = 0.01;
    EXPECT_EQ(Simulator(s).checkSettings(*sim), "");
    s.maxSampleMemory = 1000;
    EXPECT_NE(Simulator(s).checkSettings(*sim).find("a duration of at most"), std::string::npos);
}
