// Every error-controlled explicit integrator offered against reference trajectories: at the
// default accuracy (1e-6) the final state after 1 s is within 1e-6 rad of a run at accuracy
// 1e-10 on the three-link pendulum with its ten muscles (the tutorial's model, falling from
// 20 degrees per joint with the file's activations), and at 1e-9 without them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "TestModels.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"

using namespace sinew;
using namespace sinew::dynamics;
using namespace sinew::testing;

namespace {

constexpr double kDeg = M_PI / 180;
const char* const kIntegrators[] = {"RungeKuttaMerson", "RungeKuttaFeldberg",
                                    "RungeKuttaFehlberg78"};

Sample finalSample(const model::Model& m, const std::string& integrator, double accuracy,
                   long* steps = nullptr) {
    Simulation sim(m);
    SimulationSettings set;
    set.duration = 1.0;
    set.accuracy = accuracy;
    set.integrator = integrator;
    const SimulationResult r = Simulator(set).run(sim);
    EXPECT_EQ(r.status, RunStatus::Completed) << integrator << ": " << r.message;
    EXPECT_EQ(r.samples.size(), 101u) << integrator;
    if (steps) *steps = r.steps;
    return r.samples.empty() ? Sample{} : r.samples.back();
}

void expectWithinOfReference(const model::Model& m, double accuracy, double tightAgreement,
                             const std::string& what) {
    const Sample reference = finalSample(m, "RungeKuttaMerson", 1e-10);
    ASSERT_GT(reference.positions.size(), 0);
    for (const char* name : kIntegrators) {
        long steps = 0;
        const Sample s = finalSample(m, name, accuracy, &steps);
        ASSERT_EQ(s.positions.size(), reference.positions.size()) << name;
        const double dq = (s.positions - reference.positions).cwiseAbs().maxCoeff();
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
