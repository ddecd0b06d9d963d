// The Simulator: sampling, stopping, blow-ups.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "TestModels.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/RunSummary.h"
#include "sinew/dynamics/Simulator.h"

using namespace sinew;
using namespace sinew::dynamics;
using namespace sinew::testing;

TEST(Simulator, SamplesAtTheOutputInterval) {
    Simulation sim(pendulum(0.5));
    SimulationSettings set;
    set.duration = 0.25;
    set.outputInterval = 0.1;  // 0, 0.1, 0.2 and the end 0.25
    const auto r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed);
    ASSERT_EQ(r.samples.size(), 4u);
    EXPECT_EQ(r.samples[0].time, 0.0);
    EXPECT_NEAR(r.samples[1].time, 0.1, 1e-14);
    EXPECT_NEAR(r.samples[3].time, 0.25, 1e-14);
    EXPECT_EQ(r.samples[0].positions[0], 0.5);
    EXPECT_GT(r.steps, 0);
    EXPECT_GT(r.wallSeconds, 0);
    EXPECT_NEAR(sim.time(), 0.25, 1e-14);
}

TEST(Simulator, DefaultsFromTheBrief) {
    SimulationSettings set;
    EXPECT_EQ(set.duration, 1.0);
    EXPECT_EQ(set.outputInterval, 0.01);
    EXPECT_EQ(set.accuracy, 1e-6);
    model::Parameters p;
    EXPECT_EQ(p.simulationDuration, 1.0);
    EXPECT_EQ(p.outputInterval, 0.01);
    EXPECT_EQ(p.integratorAccuracy, 1e-6);
    const auto fromModel = settingsFrom(p);
    EXPECT_EQ(fromModel.duration, 1.0);
}

TEST(Simulator, StopFlagEndsTheRunEarly) {
    Simulation sim(threeLinkMuscles(0.3, 0.3, 0.3));
    std::atomic<bool> stop{false};
    int seen = 0;
    SimulationSettings set;
    const auto r = Simulator(set).run(sim, &stop, [&](const Sample&) {
        if (++seen == 5) stop = true;
    });
    EXPECT_EQ(r.status, RunStatus::Stopped);
    EXPECT_EQ(r.samples.size(), 5u);
    EXPECT_NEAR(sim.time(), 0.04, 1e-12);
    sim.resetToInitialState();
    EXPECT_EQ(sim.time(), 0.0);
    EXPECT_EQ(sim.position(6), 0.3);
}

TEST(Simulator, NanForceFailsWithAMessageAndKeepsSamples) {
    // A muscle whose force is NaN (MaxForce NaN) on a pendulum.
    model::Model m = pendulum(0.3);
    addStandardCurves(m);
    m.neurons.push_back(neuron("n", 0.5));
    m.muscles.push_back(zajac("bad", 0, std::numeric_limits<double>::quiet_NaN(), 0.2,
                              {model::PathPoint{model::kGround, {0.3, -0.25, 0}, 0},
                               model::PathPoint{0, {0, -0.25, 0}, 0}}));
    Simulation sim(m);
    SimulationSettings set;
    const auto r = Simulator(set).run(sim);
    EXPECT_EQ(r.status, RunStatus::Failed);
    EXPECT_NE(r.message.find("blew up"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("muscle 'bad' has force nan"), std::string::npos) << r.message;
    // The smallest step in a form a person reads (std::to_string had said "0.000000 s").
    EXPECT_NE(r.message.find("a step below 1e-12 s"), std::string::npos) << r.message;
    std::cout << "[measured] NaN force message: " << r.message << "\n";
    // Nothing good to keep but the (finite) initial state itself.
    ASSERT_GE(r.samples.size(), 1u);
    EXPECT_TRUE(std::isfinite(sim.position(0)));
}

TEST(Simulator, RunawayFailsAndKeepsTheLastGoodSample) {
    // Negative passive damping of absurd size pumps energy in: the motion runs away.
    model::Model m = pendulum(0.3);
    addStandardCurves(m);
    m.neurons.push_back(neuron("n", 0.0));
    auto mu = zajac("pump", 0, 1000, 0.3,
                    {model::PathPoint{model::kGround, {0.3, -0.25, 0}, 0},
                     model::PathPoint{0, {0, -0.25, 0}, 0}});
    mu.params.passiveDamping = -1.2;  // growth rate about 600/s
    m.muscles.push_back(mu);
    Simulation sim(m);
    sim.setVelocity(0, 0.1);
    SimulationSettings set;
    set.maxStepsPerInterval = 5000;  // gives up sooner than the default 100000
    const auto r = Simulator(set).run(sim);
    EXPECT_EQ(r.status, RunStatus::Failed);
    std::cout << "[measured] runaway message: " << r.message << " (" << r.samples.size()
              << " samples kept)\n";
    ASSERT_GE(r.samples.size(), 2u);
    const Sample& last = r.samples.back();
    EXPECT_TRUE(std::isfinite(last.positions[0]));
    EXPECT_TRUE(std::isfinite(last.velocities[0]));
    EXPECT_EQ(sim.position(0), last.positions[0]);  // sim holds the last good state
}

TEST(Simulator, BadSettingsFail) {
    Simulation sim(pendulum(0.3));
    SimulationSettings set;
    set.outputInterval = 0;
    auto r = Simulator(set).run(sim);
    EXPECT_EQ(r.status, RunStatus::Failed);
    EXPECT_NE(r.message.find("interval"), std::string::npos);
    set = {};
    set.integrator = "Magic";
    r = Simulator(set).run(sim);
    EXPECT_EQ(r.status, RunStatus::Failed);
    EXPECT_NE(r.message.find("Magic"), std::string::npos);
}

namespace {

// m simulated for duration by each integrator: every run completes with all its samples and
// leaves sim where its last sample is.
void expectEachCompletes(const model::Model& m, const std::vector<std::string>& integrators,
                         double duration) {
    for (const std::string& name : integrators) {
        Simulation sim(m);
        SimulationSettings set;
        set.duration = duration;
        set.integrator = name;
        const auto r = Simulator(set).run(sim);
        EXPECT_EQ(r.status, RunStatus::Completed) << name << ": " << r.message;
        EXPECT_EQ(r.samples.size(), static_cast<size_t>(std::lround(duration / 0.01)) + 1) << name;
        if (!r.samples.empty()) {
            EXPECT_EQ(sim.position(0), r.samples.back().positions[0]) << name;
        }
    }
}

}  // namespace

TEST(Simulator, OtherIntegratorsRun) {
    expectEachCompletes(pendulum(0.3),
                        {"RungeKutta3", "RungeKuttaFeldberg", "RungeKuttaFehlberg78",
                         "DormandPrince54", "Radau5", "CPodes"},
                        0.2);
}

TEST(Simulator, EveryIntegratorRunsAModelWhoseEveryDofIsLocked) {
    // No state to integrate at all (CPodes aborted the process on it): the run still
    // samples the fixed pose.
    model::Model m = pendulum(0.3);
    for (auto& body : m.bodies)
        for (auto& dof : body.dofs) dof.locked = true;
    ASSERT_TRUE(Simulation(m).unlockedDofs().empty());
    expectEachCompletes(m, model::integratorNames(), 0.1);
}

TEST(Simulator, TheModelsIntegratorParameterIsUsed) {
    model::Model m = pendulum(0.5);
    m.parameters.integrator = "CPodes";
    const SimulationSettings set = settingsFrom(m.parameters);
    EXPECT_EQ(set.integrator, "CPodes");
    Simulation sim(m);
    const auto r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    EXPECT_NE(formatRunSummary("p.nmcb", r, set, sim).find("CPodes"), std::string::npos);
}

TEST(Simulator, RunSummaryHintsAtAnImplicitIntegratorForStiffRuns) {
    Simulation sim(pendulum(0.5));
    SimulationSettings set;
    set.duration = 1;
    SimulationResult r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed);
    const std::string calm = formatRunSummary("p.nmcb", r, set, sim);
    EXPECT_EQ(calm.find("hint:"), std::string::npos) << calm;
    EXPECT_NE(calm.find("p.nmcb: completed, 1 s simulated in 101 samples ("), std::string::npos) << calm;
    EXPECT_NE(calm.find("wall time "), std::string::npos);
    r.steps = 50000;  // as a stiff model makes an explicit integrator do
    const std::string stiff = formatRunSummary("p.nmcb", r, set, sim);
    EXPECT_NE(stiff.find("hint: 50000 integrator steps per simulated second"), std::string::npos) << stiff;
    EXPECT_NE(stiff.find("--integrator Radau5"), std::string::npos);
    for (const char* implicit : {"Radau5", "CPodes"}) {  // nothing to suggest
        r.integrator = implicit;
        EXPECT_EQ(formatRunSummary("p.nmcb", r, set, sim).find("hint:"), std::string::npos);
    }
}

TEST(Simulator, ARetiredIntegratorIsRefusedWithTheReason) {
    // Through the API (the file's reader warns and runs the default instead).
    Simulation sim(pendulum(0.3));
    SimulationSettings set;
    set.duration = 0.1;
    set.integrator = "Verlet";
    const SimulationResult r = Simulator(set).run(sim);
    EXPECT_EQ(r.status, RunStatus::Failed);
    EXPECT_NE(r.message.find("'Verlet' is no longer offered: Simbody's Verlet integrator"),
              std::string::npos)
        << r.message;
    EXPECT_NE(r.message.find("Radau5"), std::string::npos) << r.message;  // what to use
}
