// F6 with perturbations: the muscles balance gravity plus every EqWrench (and nothing of a
// shape that happens to act at that instant), and the equilibrium holds in simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "AnalysisModels.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"

using namespace sinew;
using namespace sinew::analysis;

namespace {

// The tutorial's model at 20 degrees per joint with these perturbations in <Environment>.
model::Model tutorialWith(const std::string& perturbations) {
    std::ifstream in(sinew::testing::shippedMuscleModel());
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const std::string end = "</Environment>";
    const auto at = s.find(end);
    EXPECT_NE(at, std::string::npos);
    s.insert(at, "<Perturbations>" + perturbations + "</Perturbations>");
    io::Document doc;
    io::LoadError err;
    EXPECT_TRUE(doc.loadString(s, "tutorial.nmcb", &err)) << err.message;
    auto r = model::compile(doc);
    EXPECT_TRUE(r.ok()) << r.diagnostics.format();
    if (!r.ok()) return {};
    model::Model m = *r.model;
    for (auto& b : m.bodies)
        for (auto& d : b.dofs)
            if (!d.locked) d.position = 20 * M_PI / 180;
    return m;
}

// A load the muscles can carry: 0.2 N backward (-x, global) at the top of link3 and
// 5 mN m on link2; each also pulses during a run.
const char* kLoads = R"(
<Perturbation Name="load" Type="Force" Parent="ground">
  <ApplicationDirection>1 0 0</ApplicationDirection>
  <ApplicationPoint Parent="link3">0 0.24 0</ApplicationPoint>
  <EqWrench>-0.2 0 0</EqWrench>
  <ShapeParameters Type="SquarePulse">5 0.1 1</ShapeParameters>
</Perturbation>
<Perturbation Name="twist" Type="Moment" Parent="link2">
  <ApplicationDirection>0 0 1</ApplicationDirection>
  <EqWrench>0 0 0.005</EqWrench>
  <ShapeParameters Type="GaussianPulse">5 0.05 0.01</ShapeParameters>
</Perturbation>)";

double largestMotion(dynamics::Simulation& sim, double duration) {
    const std::vector<int> free = sim.unlockedDofs();
    std::vector<double> q0;
    for (int d : free) q0.push_back(sim.position(d));
    dynamics::SimulationSettings set;
    set.duration = duration;
    set.accuracy = 1e-10;
    const auto r = dynamics::Simulator(set).run(sim);
    EXPECT_EQ(r.status, dynamics::RunStatus::Completed) << r.message;
    double worst = 0;
    for (const auto& s : r.samples)
        for (size_t k = 0; k < free.size(); ++k)
            worst = std::max(worst, std::abs(s.positions[free[k]] - q0[k]));
    return worst;
}

}  // namespace

TEST(PerturbationEquilibrium, WithoutEqWrenchTheTutorialsNumbersAreUnchanged) {
    // A sine wave acting at full amplitude at t = 0 (phase pi/2) is not balanced by F6.
    dynamics::Simulation plain(tutorialWith(""));
    dynamics::Simulation sine(tutorialWith(R"(
<Perturbation Name="shake" Type="Moment" Parent="link1">
  <ApplicationDirection>0 0 1</ApplicationDirection>
  <ShapeParameters Type="SineWave">1 1.5707963267948966 0.05</ShapeParameters>
</Perturbation>)"));
    const auto a = equilibrate(plain), b = equilibrate(sine);
    ASSERT_TRUE(a.solved()) << a.message;
    ASSERT_TRUE(b.solved()) << b.message;
    EXPECT_NEAR(a.f, 128.9605, 5e-5);
    EXPECT_EQ(a.f, b.f);
    for (size_t i = 0; i < a.muscles.size(); ++i) EXPECT_EQ(a.muscles[i].x, b.muscles[i].x);
    EXPECT_TRUE(sine.perturbationShapesActive());  // back on after F6
}

TEST(PerturbationEquilibrium, EqWrenchIsBalancedAndTheModelStaysStill) {
    const model::Model loaded = tutorialWith(kLoads);
    dynamics::Simulation sim(loaded);
    const EquilibrationResult r = equilibrate(sim);
    ASSERT_TRUE(r.solved()) << r.message;
    EXPECT_GT(std::abs(r.f - 128.9605), 1.0) << "the EqWrench should change the forces";
    EXPECT_LT(r.maxAccelerationAfter, 1e-9);
    // Still for 2 s (the pulses come at 5 s): the muscles carry the loads.
    EXPECT_LT(largestMotion(sim, 2.0), 1e-7);

    // The control: the tutorial's synapses, equilibrated without the loads, let the loaded
    // model move.
    dynamics::Simulation plain(tutorialWith(""));
    ASSERT_TRUE(equilibrate(plain).solved());
    dynamics::Simulation unbalanced(loaded);
    for (int n = 0; n < plain.neuronCount(); ++n)
        unbalanced.setNeuronSynapse(n, plain.neuronSynapse(n));
    EXPECT_GT(largestMotion(unbalanced, 0.5), 1e-3);
}
