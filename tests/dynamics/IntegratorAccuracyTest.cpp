// Every integrator offered (model::integratorNames(): the GUI's drop-down, --integrator,
// Python's sinew.INTEGRATORS) against reference trajectories: at the default accuracy (1e-6)
// the final state after 1 s is within 1e-6 rad of a run at accuracy 1e-10 on the
// three-link pendulum with its ten muscles (the tutorial's model, falling from 20 degrees
// per joint with the file's activations), and at 1e-9 without them. A name added to the
// vocabulary is held to these at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "TestModels.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"

using namespace sinew;
using namespace sinew::dynamics;
using namespace sinew::testing;

namespace {

constexpr double kDeg = M_PI / 180;
// The integrators whose samples are interpolated inside their steps (the others end a step
// on each).
const char* const kDenseOutput[] = {"DormandPrince54"};

SimulationResult simulate(const model::Model& m, const std::string& integrator, double accuracy,
                          double outputInterval = 0.01) {
    Simulation sim(m);
    SimulationSettings set;
    set.duration = 1.0;
    set.outputInterval = outputInterval;
    set.accuracy = accuracy;
    set.integrator = integrator;
    SimulationResult r = Simulator(set).run(sim);
    EXPECT_EQ(r.status, RunStatus::Completed) << integrator << ": " << r.message;
    EXPECT_EQ(r.samples.size(), static_cast<size_t>(std::lround(1 / outputInterval)) + 1)
        << integrator;
    return r;
}

Sample finalSample(const model::Model& m, const std::string& integrator, double accuracy,
                   long* steps = nullptr) {
    const SimulationResult r = simulate(m, integrator, accuracy);
    if (steps) *steps = r.steps;
    return r.samples.empty() ? Sample{} : r.samples.back();
}

// The largest difference of positions and of velocities over all samples of a and b.
std::pair<double, double> worstDifference(const SimulationResult& a, const SimulationResult& b) {
    double dq = 0, du = 0;
    for (size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i) {
        EXPECT_DOUBLE_EQ(a.samples[i].time, b.samples[i].time);
        dq = std::max(dq, (a.samples[i].positions - b.samples[i].positions).cwiseAbs().maxCoeff());
        du =
            std::max(du, (a.samples[i].velocities - b.samples[i].velocities).cwiseAbs().maxCoeff());
    }
    return {dq, du};
}

void expectWithinOfReference(const model::Model& m, double accuracy, double tightAgreement,
                             const std::string& what) {
    const Sample reference = finalSample(m, "RungeKuttaMerson", 1e-10);
    ASSERT_GT(reference.positions.size(), 0);
    ASSERT_GE(model::integratorNames().size(), 8u);  // the list itself, not an empty loop
    for (const std::string& name : model::integratorNames()) {
        long steps = 0;
        const Sample s = finalSample(m, name, accuracy, &steps);
        ASSERT_EQ(s.positions.size(), reference.positions.size()) << name;
        const double dq = (s.positions - reference.positions).cwiseAbs().maxCoeff();
        std::printf("[measured] %s, %s at %g: %ld steps, final state %.2e rad off\n", what.c_str(),
                    name.c_str(), accuracy, steps, dq);
        EXPECT_LT(dq, 1e-6) << what << ", " << name << " (" << steps << " steps)";
        // The tight runs of two integrators agree with each other far below that.
        const Sample tight = finalSample(m, name, 1e-10);
        EXPECT_LT((tight.positions - reference.positions).cwiseAbs().maxCoeff(), tightAgreement)
            << what << ", " << name;
    }
}

}  // namespace

TEST(IntegratorAccuracy, TutorialModelFallingWithItsMuscles) {
    expectWithinOfReference(threeLinkMuscles(20 * kDeg, 20 * kDeg, 20 * kDeg), 1e-6, 1e-8,
                            "ten muscles");
}

TEST(IntegratorAccuracy, ThreeLinkPendulumWithoutMuscles) {
    // Without muscles the links tumble within the second and amplify every local error
    // about a thousandfold (at 1e-6 each integrator ends 2e-5 to 2e-4 rad off): the bar is
    // the same 1e-6 rad, reached at accuracy 1e-9.
    expectWithinOfReference(threeLink(20 * kDeg, 20 * kDeg, 20 * kDeg), 1e-9, 1e-7, "no muscles");
}

TEST(IntegratorAccuracy, InterpolatedSamplesBetweenStepsAreOnTheTrajectory) {
    // Dormand-Prince 5(4) interpolates the samples inside its steps (here about 2 ms
    // long): every sample, not only the last, is held to the same 1e-6
    // rad of a tight reference that ends a step on each sample. Interpolating linearly
    // between the step ends would miss by about |q''| h^2 / 8, 1e-5 rad or more.
    const model::Model m = threeLinkMuscles(20 * kDeg, 20 * kDeg, 20 * kDeg);
    for (const double interval : {0.01, 0.001}) {
        const SimulationResult reference = simulate(m, "RungeKuttaMerson", 1e-10, interval);
        for (const char* name : kDenseOutput) {
            const SimulationResult dense = simulate(m, name, 1e-6, interval);
            const auto [dq, du] = worstDifference(dense, reference);
            std::printf(
                "[measured] %s at 1e-6, a sample every %g s: %ld steps for "
                "%zu samples, worst sample %.2e rad, %.2e rad/s off the reference\n",
                name, interval, dense.steps, dense.samples.size() - 1, dq, du);
            // With a sample every millisecond most samples fall inside a step
            // (interpolated), not on a step's end.
            if (interval == 0.001) {
                EXPECT_LT(static_cast<double>(dense.steps), 0.6 * (dense.samples.size() - 1))
                    << name;
            }
            EXPECT_LT(dq, 1e-6) << name << ", " << interval;
            EXPECT_LT(du, 1e-5) << name << ", " << interval;
            // The samples are the same whether 100 or 1000 of them are asked for: the
            // steps do not depend on the output times.
            if (interval == 0.001) {
                const SimulationResult coarse = simulate(m, name, 1e-6, 0.01);
                EXPECT_EQ(coarse.steps, dense.steps) << name;
                for (size_t i = 0; i < coarse.samples.size(); ++i)
                    EXPECT_NEAR((coarse.samples[i].positions - dense.samples[10 * i].positions)
                                    .cwiseAbs()
                                    .maxCoeff(),
                                0, 1e-12)
                        << name << ", " << coarse.samples[i].time;
            }
        }
    }
}

TEST(IntegratorAccuracy, TheImplicitStepIsNotBoundByTheMusclesFastestMode) {
    // Falling from 20 degrees per joint the tutorial's model has a mode near -500 s^-1 (the
    // muscles' force-velocity damping): an explicit method's step is bound there by
    // stability (Dormand-Prince's region reaches about -3.3 / h), whatever the accuracy.
    // Radau IIA 5 is L-stable: its steps follow the motion only, several times longer.
    // (A sample every 0.1 s, so that the samples do not cut the steps.)
    const model::Model m = threeLinkMuscles(20 * kDeg, 20 * kDeg, 20 * kDeg);
    for (const double accuracy : {1e-3, 1e-6}) {
        const long explicitSteps = simulate(m, "DormandPrince54", accuracy, 0.1).steps;
        const long implicitSteps = simulate(m, "Radau5", accuracy, 0.1).steps;
        std::printf("[measured] at %g: Dormand-Prince %ld steps, Radau IIA 5 %ld\n", accuracy,
                    explicitSteps, implicitSteps);
        EXPECT_GE(explicitSteps, 4 * implicitSteps) << accuracy;
        // Even at 1e-3 the explicit steps stay near that bound, 3.3 / 500 s^-1 = 6.6 ms.
        if (accuracy == 1e-3) {
            EXPECT_GT(explicitSteps, 120);
        }
    }
}
