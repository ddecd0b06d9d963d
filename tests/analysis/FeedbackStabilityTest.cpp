// The tutorial's sequel, models/three_link_pendulum_feedback.nmcb: delayed joint-angle and
// joint-velocity feedback onto the mono-articular flexors and extensors. F6 with the loop
// closed, the delay equation's roots checked against the second-order characteristic
// equation built from the moment arms and the force law, and the loss of stability when
// the delay grows.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>

#include "AnalysisModels.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/model/Compiler.h"

using namespace sinew;
using namespace sinew::analysis;
using namespace sinew::testing;
using Complex = std::complex<double>;

namespace {

std::string sequel() { return std::string(SINEW_MODELS) + "/three_link_pendulum_feedback.nmcb"; }

// The sequel at 20 degrees per joint, every feedback delay set to `delay` (s) when > 0.
model::Model sequelAt(double degrees, double delay = 0) {
    auto loaded = model::loadModel(sequel());
    EXPECT_TRUE(loaded.compiled.ok());
    model::Model m = *loaded.compiled.model;
    for (auto& b : m.bodies)
        for (auto& d : b.dofs)
            if (!d.locked) d.position = degrees * M_PI / 180.0;
    if (delay > 0)
        for (auto& n : m.neurons)
            for (auto& s : n.feedback) s.delay = delay;
    return m;
}

double rightmost(const StabilityReport& r) {
    double re = -1e300;
    for (const auto& m : r.modes) re = std::max(re, m.re);
    return re;
}

}  // namespace

TEST(FeedbackSequel, F6ClosesTheLoopAtAnEquilibrium) {
    ASSERT_TRUE(std::filesystem::exists(sequel()));
    dynamics::Simulation fb(sequelAt(20)), plain(shippedAt(20));
    ASSERT_TRUE(fb.network().hasFeedback());
    const EquilibrationResult r = equilibrate(fb), p = equilibrate(plain);
    ASSERT_TRUE(r.solved()) << r.message;
    ASSERT_TRUE(p.solved()) << p.message;
    EXPECT_TRUE(r.feedback);
    // The same QP, the same forces; the constant synapses make up for the feedback.
    const Eigen::VectorXd out = fb.neuronOutputs();
    for (size_t i = 0; i < r.muscles.size(); ++i) {
        EXPECT_NEAR(r.muscles[i].x, p.muscles[i].x, 1e-9 * (1 + p.muscles[i].x));
        const int n = r.muscles[i].neuronIndex;
        EXPECT_NEAR(out[n], r.muscles[i].activation, 1e-14);
        EXPECT_NEAR(r.muscles[i].synapse + r.muscles[i].feedback, r.muscles[i].activation, 1e-14);
    }
    const Eigen::VectorXd a = fb.accelerations();
    std::printf(
        "[measured] sequel after F6: max |acceleration| %.2e rad/s^2 with the loop closed\n",
        a.cwiseAbs().maxCoeff());
    EXPECT_LT(a.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(FeedbackSequel, StableWithFiftyMillisecondsEveryRootOnTheCharacteristicEquation) {
    dynamics::Simulation sim(sequelAt(20));
    ASSERT_TRUE(equilibrate(sim).solved());
    const StabilityReport r = analyzeStability(sim);
    ASSERT_TRUE(r.converged) << r.method;
    ASSERT_TRUE(r.atEquilibrium);
    ASSERT_EQ(r.delayed.size(), 1u);
    EXPECT_DOUBLE_EQ(r.delayed[0].delay, 0.05);
    EXPECT_GE(r.modes.size(), 20u);
    EXPECT_LT(rightmost(r), 0) << r.method;
    EXPECT_FALSE(r.method.empty());

    // det(lambda^2 M + lambda (D + Kd e^(-lambda tau)) + K + Kp e^(-lambda tau)) = 0, with
    // M the mass matrix, K and D the stiffness and damping of gravity and the muscles with
    // the feedback held (the linearisation's A, times M), and the delayed stiffness and
    // damping built here from each muscle's moment arms, force per unit activation and the
    // neuron's gains: Kp_ij = -sum_m r_m,i (dF_m/da) g_m,j (position), Kd likewise (velocity).
    const Eigen::MatrixXd M = sim.massMatrix();
    const int n = static_cast<int>(M.rows());
    const Eigen::MatrixXd K = -M * r.A.block(n, 0, n, n), D = -M * r.A.block(n, n, n, n);
    Eigen::MatrixXd Kp = Eigen::MatrixXd::Zero(n, n), Kd = Eigen::MatrixXd::Zero(n, n);
    const std::vector<int> dofs = sim.unlockedDofs();
    const auto& model = sim.model();
    for (int m = 0; m < sim.muscleCount(); ++m) {
        const dynamics::MuscleState ms = sim.muscleState(m);
        const auto& p = model.muscles[m].params;
        const double dFda = p.maxForce * std::cos(p.pennationAngle) * ms.afl * ms.fv;
        for (const auto& s : model.neurons[model.muscles[m].neuron].feedback) {
            const int j = static_cast<int>(std::find(dofs.begin(), dofs.end(), s.source.index) -
                                           dofs.begin());
            ASSERT_LT(j, n);
            Eigen::MatrixXd& target = s.source.kind == model::SignalKind::DofPosition ? Kp : Kd;
            for (int i = 0; i < n; ++i) target(i, j) -= ms.momentArms[i] * dFda * s.gain;
        }
    }
    const double tau = r.delayed[0].delay;
    double worst = 0;
    for (const auto& mode : r.modes) {
        const Complex l(mode.re, mode.im), e = std::exp(-l * tau);
        const Eigen::MatrixXcd P = l * l * M.cast<Complex>() +
                                   l * (D.cast<Complex>() + e * Kd.cast<Complex>()) +
                                   K.cast<Complex>() + e * Kp.cast<Complex>();
        const double scale =
            std::norm(l) * M.norm() + std::abs(l) * (D.norm() + Kd.norm()) + K.norm() + Kp.norm();
        Eigen::JacobiSVD<Eigen::MatrixXcd> svd(P);
        worst = std::max(worst, svd.singularValues().minCoeff() / scale);
    }
    std::printf(
        "[measured] sequel, tau = 50 ms: %zu roots (N = %d), rightmost Re %.4f 1/s, max "
        "relative residual of the second-order characteristic equation %.2e\n",
        r.modes.size(), r.nodes, rightmost(r), worst);
    // The delayed terms are finite differences (step 1e-6): 1e-7 relative is their accuracy.
    EXPECT_LT(worst, 1e-7);
}

TEST(FeedbackSequel, TooLongADelayLosesStability) {
    dynamics::Simulation sim(sequelAt(20, 0.15));
    ASSERT_TRUE(equilibrate(sim).solved());
    const StabilityReport r = analyzeStability(sim);
    ASSERT_TRUE(r.converged) << r.method;
    std::printf("[measured] sequel, tau = 150 ms: rightmost Re %.4f 1/s, %d UOM\n", rightmost(r),
                r.count(ModeType::UOM));
    EXPECT_GT(rightmost(r), 0);
}

TEST(FeedbackSequel, EquilibratedAndStableItHoldsStillInSimulation) {
    dynamics::Simulation sim(sequelAt(20));
    ASSERT_TRUE(equilibrate(sim).solved());
    const std::vector<int> dofs = sim.unlockedDofs();
    std::vector<double> q0;
    for (int d : dofs) q0.push_back(sim.position(d));
    dynamics::SimulationSettings set;
    set.duration = 1.0;
    set.outputInterval = 0.05;
    const auto result = dynamics::Simulator(set).run(sim);
    ASSERT_EQ(result.status, dynamics::RunStatus::Completed) << result.message;
    double worst = 0;
    for (const auto& s : result.samples)
        for (size_t k = 0; k < dofs.size(); ++k)
            worst = std::max(worst, std::abs(s.positions[dofs[k]] - q0[k]));
    std::printf("[measured] sequel equilibrated, 1 s closed loop: drift %.2e rad\n", worst);
    EXPECT_LT(worst, 1e-6);
}
