// The chain generator (tools/make_chain_model): N = 3 is the shipped ten-muscle model,
// every N compiles, long chains equilibrate near upright.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <string>

#include "ChainModel.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/model/Compiler.h"

namespace {

namespace fs = std::filesystem;
using sinew::chain::ChainSpec;
using sinew::model::LoadedModel;
using sinew::model::Model;

constexpr double kDeg = M_PI / 180.0;

// A generated chain, loaded from a temporary file like any body file.
LoadedModel loadChain(int links, double angle = 0) {
    const fs::path path = fs::temp_directory_path() /
                          ("sinew_chain_test_" + std::to_string(links) + "_" +
                           std::to_string(::getpid()) + ".nmcb");
    ChainSpec spec;
    spec.links = links;
    spec.jointAngle = angle;
    std::string error;
    EXPECT_TRUE(sinew::chain::writeChainModel(spec, path.string(), &error)) << error;
    LoadedModel loaded = sinew::model::loadModel(path.string());
    fs::remove(path);
    return loaded;
}

void expectSameSpline(const sinew::model::Spline& a, const sinew::model::Spline& b) {
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.curve.knots(), b.curve.knots()) << a.name;
    EXPECT_EQ(a.curve.values(), b.curve.values()) << a.name;
}

// Everything the compiler resolves, except where it came from (file and line numbers).
void expectSameModel(const Model& a, const Model& b) {
    EXPECT_EQ(a.gravity, b.gravity);
    EXPECT_EQ(a.parameters.equilibrationType, b.parameters.equilibrationType);
    EXPECT_EQ(a.parameters.muscleSpecificTension, b.parameters.muscleSpecificTension);
    EXPECT_EQ(a.parameters.simulationDuration, b.parameters.simulationDuration);
    EXPECT_EQ(a.parameters.integratorAccuracy, b.parameters.integratorAccuracy);
    EXPECT_EQ(a.parameters.outputInterval, b.parameters.outputInterval);

    ASSERT_EQ(a.splines.size(), b.splines.size());
    for (size_t i = 0; i < a.splines.size(); ++i) expectSameSpline(a.splines[i], b.splines[i]);

    ASSERT_EQ(a.bodies.size(), b.bodies.size());
    for (size_t i = 0; i < a.bodies.size(); ++i) {
        const auto &x = a.bodies[i], &y = b.bodies[i];
        SCOPED_TRACE(x.name);
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.parent, y.parent);
        EXPECT_EQ(x.frameLocation, y.frameLocation);
        EXPECT_EQ(x.mass, y.mass);
        EXPECT_EQ(x.centerOfMass, y.centerOfMass);
        EXPECT_EQ(x.inertia, y.inertia);
        ASSERT_EQ(x.dofs.size(), y.dofs.size());
        for (size_t j = 0; j < x.dofs.size(); ++j) {
            const auto &p = x.dofs[j], &q = y.dofs[j];
            EXPECT_EQ(p.name, q.name);
            EXPECT_EQ(p.type, q.type);
            EXPECT_EQ(p.axis, q.axis);
            EXPECT_EQ(p.position, q.position);
            EXPECT_EQ(p.velocity, q.velocity);
            EXPECT_EQ(p.locked, q.locked);
            EXPECT_EQ(p.postures.size(), q.postures.size());
        }
    }

    ASSERT_EQ(a.muscles.size(), b.muscles.size());
    for (size_t i = 0; i < a.muscles.size(); ++i) {
        const auto &x = a.muscles[i], &y = b.muscles[i];
        SCOPED_TRACE(x.name);
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.neuron, y.neuron);
        EXPECT_EQ(x.params.maxForce, y.params.maxForce);
        EXPECT_EQ(x.params.tendonSlackLength, y.params.tendonSlackLength);
        EXPECT_EQ(x.params.optimalFiberLength, y.params.optimalFiberLength);
        EXPECT_EQ(x.params.pennationAngle, y.params.pennationAngle);
        EXPECT_EQ(x.params.passiveDamping, y.params.passiveDamping);
        EXPECT_EQ(x.params.timescale, y.params.timescale);
        EXPECT_EQ(x.activeForceLength, y.activeForceLength);
        EXPECT_EQ(x.passiveForceLength, y.passiveForceLength);
        EXPECT_EQ(x.forceVelocity, y.forceVelocity);
        ASSERT_EQ(x.path.size(), y.path.size());
        for (size_t j = 0; j < x.path.size(); ++j) {
            EXPECT_EQ(x.path[j].body, y.path[j].body);
            EXPECT_EQ(x.path[j].location, y.path[j].location);
        }
    }

    ASSERT_EQ(a.neurons.size(), b.neurons.size());
    for (size_t i = 0; i < a.neurons.size(); ++i) {
        const auto &x = a.neurons[i], &y = b.neurons[i];
        SCOPED_TRACE(x.name);
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.eqCCost, y.eqCCost);
        EXPECT_EQ(x.eqQCost, y.eqQCost);
        EXPECT_EQ(x.eqLower, y.eqLower);
        EXPECT_EQ(x.eqUpper, y.eqUpper);
        EXPECT_EQ(x.outputLower, y.outputLower);
        EXPECT_EQ(x.outputUpper, y.outputUpper);
        EXPECT_EQ(x.synapse, y.synapse);
        EXPECT_EQ(x.hasConstantSynapse, y.hasConstantSynapse);
    }
}

TEST(ChainModel, ThreeLinksCompileToTheShippedTenMuscleModel) {
    const LoadedModel shipped =
        sinew::model::loadModel(std::string(SINEW_MODELS) + "/three_link_pendulum_muscles.nmcb");
    ASSERT_TRUE(shipped.compiled.ok()) << shipped.compiled.diagnostics.format();
    const LoadedModel generated = loadChain(3);
    ASSERT_TRUE(generated.compiled.ok()) << generated.compiled.diagnostics.format();
    EXPECT_TRUE(generated.compiled.diagnostics.empty()) << generated.compiled.diagnostics.format();
    ASSERT_EQ(generated.compiled.model->muscles.size(), 10u);
    expectSameModel(*generated.compiled.model, *shipped.compiled.model);
}

TEST(ChainModel, EveryLengthCompilesWithNoDiagnostics) {
    for (int n : {1, 2, 3, 10, 30, 100}) {
        SCOPED_TRACE("N = " + std::to_string(n));
        const LoadedModel loaded = loadChain(n);
        ASSERT_TRUE(loaded.compiled.ok()) << loaded.compiled.diagnostics.format();
        EXPECT_TRUE(loaded.compiled.diagnostics.empty()) << loaded.compiled.diagnostics.format();
        const Model& m = *loaded.compiled.model;
        EXPECT_EQ(m.bodies.size(), static_cast<size_t>(n + 1));
        EXPECT_EQ(m.dofOrder().size(), static_cast<size_t>(n + 6));
        EXPECT_EQ(m.muscles.size(), static_cast<size_t>(4 * n - 2));
        EXPECT_EQ(m.neurons.size(), m.muscles.size());
        EXPECT_EQ(m.splines.size(), 3u);
        EXPECT_TRUE(m.findDof("link" + std::to_string(n) + "rz").has_value());
        // Every muscle has its own neuron, with the muscle's name.
        for (const auto& muscle : m.muscles) {
            ASSERT_GE(muscle.neuron, 0) << muscle.name;
            EXPECT_EQ("Neuron" + muscle.name.substr(6), m.neurons[muscle.neuron].name);
        }
    }
}

TEST(ChainModel, NamesAndScalingFollowTheLoad) {
    EXPECT_EQ(sinew::chain::biArticularName(3, 1, 'A'), "MuscleLink12A");
    EXPECT_EQ(sinew::chain::biArticularName(30, 1, 'A'), "MuscleLink1_2A");
    EXPECT_EQ(sinew::chain::linkMassScale(1), 1.0);
    EXPECT_EQ(sinew::chain::linkMassScale(3), 1.0);
    EXPECT_DOUBLE_EQ(sinew::chain::linkMassScale(30), 0.01);
    const LoadedModel loaded = loadChain(30);
    ASSERT_TRUE(loaded.compiled.ok());
    const Model& m = *loaded.compiled.model;
    // Lighter links, same shape: the worst-case gravity torque at the base joint (the
    // straight chain held horizontal, m g L N^2 / 2) stays the three-link model's.
    const auto& link = m.bodies[m.findBody("link30")];
    EXPECT_NEAR(link.mass, 0.001676, 1e-9);
    EXPECT_NEAR(link.inertia[0], 0.0000034851, 1e-12);
    EXPECT_NEAR(link.inertia[1], 0.000000268, 1e-12);
    EXPECT_NEAR(link.mass * 9.80665 * 0.24 * 30 * 30 / 2, 1.775, 1e-3);
    EXPECT_EQ(m.muscles[m.findMuscle("MuscleLink12A")].path[0].body, m.findBody("link11"));
    EXPECT_EQ(m.muscles[m.findMuscle("MuscleLink1_2A")].path[0].body, m.findBody("base"));
    for (const auto& muscle : m.muscles) EXPECT_EQ(muscle.params.maxForce, 80.0) << muscle.name;
}

TEST(ChainModel, InitialAngleIsEveryJointsState) {
    const LoadedModel loaded = loadChain(4, 5 * kDeg);
    ASSERT_TRUE(loaded.compiled.ok());
    for (const auto& ref : loaded.compiled.model->dofOrder()) {
        const auto& dof = loaded.compiled.model->dof(ref);
        EXPECT_DOUBLE_EQ(dof.position, dof.locked ? 0.0 : 5 * kDeg) << dof.name;
    }
}

// Long chains must equilibrate near upright: the lighter links keep the QP feasible
// although the gravity torques at the lower joints grow like N^2.
TEST(ChainModel, LongChainsEquilibrateAtFiveDegreesPerJoint) {
    for (int n : {10, 30}) {
        SCOPED_TRACE("N = " + std::to_string(n));
        const LoadedModel loaded = loadChain(n, 5 * kDeg);
        ASSERT_TRUE(loaded.compiled.ok());
        sinew::dynamics::Simulation sim(*loaded.compiled.model);
        const auto result = sinew::analysis::equilibrate(sim);
        ASSERT_TRUE(result.solved()) << sinew::analysis::toString(result.status) << ": "
                                     << result.message;
        EXPECT_LT(result.maxAccelerationAfter, 1e-6);
        EXPECT_LT(sim.accelerations().cwiseAbs().maxCoeff(), 1e-6);
    }
}

// The 10-link chain is stiff (eigenvalues near -2000 s^-1): both implicit integrators
// follow a tight explicit reference there, Radau IIA 5 in far fewer steps than CPodes.
TEST(ChainModel, TheImplicitIntegratorsFollowTheStiffTenLinkChain) {
    const LoadedModel loaded = loadChain(10, 5 * kDeg);
    ASSERT_TRUE(loaded.compiled.ok());
    auto run = [&](const char* integrator, double accuracy) {
        sinew::dynamics::Simulation sim(*loaded.compiled.model);
        sinew::dynamics::SimulationSettings set;
        set.duration = 1.0;
        set.integrator = integrator;
        set.accuracy = accuracy;
        auto r = sinew::dynamics::Simulator(set).run(sim);
        EXPECT_EQ(r.status, sinew::dynamics::RunStatus::Completed)
            << integrator << ": " << r.message;
        return r;
    };
    const auto reference = run("RungeKuttaFehlberg78", 1e-11);
    ASSERT_FALSE(reference.samples.empty());
    long steps[2] = {0, 0};
    int k = 0;
    for (const char* integrator : {"Radau5", "CPodes"}) {
        const auto r = run(integrator, 1e-6);
        ASSERT_EQ(r.samples.size(), reference.samples.size()) << integrator;
        double worst = 0;
        for (size_t i = 0; i < r.samples.size(); ++i)
            worst = std::max(
                worst,
                (r.samples[i].positions - reference.samples[i].positions).cwiseAbs().maxCoeff());
        std::printf("[measured] 10-link chain, %s at 1e-6: %ld steps, worst sample %.2e rad off\n",
                    integrator, r.steps, worst);
        EXPECT_LT(worst, 1e-5) << integrator;
        steps[k++] = r.steps;
    }
    EXPECT_LT(4 * steps[0], steps[1]);
}

}  // namespace
