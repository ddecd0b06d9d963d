// Mode shapes: each mode's eigenvector checked against what is known by hand (a rod's
// modes are (1, lambda)), against its own equation (A v = lambda v, and Delta(lambda) v = 0
// with delayed feedback), and dq/dt = u (a shape's velocity part is lambda times its
// position part); then the motion built from it (ModeShape.h).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "AnalysisModels.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/ModeShape.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/model/Compiler.h"

using namespace sinew;
using namespace sinew::analysis;
using namespace sinew::testing;
using Complex = std::complex<double>;

namespace {

StabilityReport withShapes(dynamics::Simulation& sim) {
    StabilityOptions o;
    o.modeShapes = true;
    return analyzeStability(sim, o);
}

// The state equations' first half, dq/dt = u: every mode's velocity part is lambda times
// its position part.
void expectVelocityIsLambdaTimesPosition(const StabilityReport& r, double tolerance) {
    const auto n = static_cast<Eigen::Index>(r.dofs.size());
    for (size_t k = 0; k < r.modes.size(); ++k) {
        const Mode& m = r.modes[k];
        ASSERT_EQ(m.shape.size(), r.A.rows()) << "mode " << k;
        const Complex lambda(m.re, m.im);
        const Eigen::VectorXcd q = m.shape.head(n), u = m.shape.segment(n, n);
        EXPECT_LT((u - lambda * q).norm(), tolerance * (1 + std::abs(lambda))) << "mode " << k;
        EXPECT_NEAR(q.cwiseAbs().maxCoeff(), 1.0, 1e-12) << "mode " << k;
    }
}

}  // namespace

TEST(ModeShapes, OffUnlessAskedFor) {
    dynamics::Simulation sim(rod(true));
    const StabilityReport r = analyzeStability(sim);
    ASSERT_EQ(r.modes.size(), 2u);
    EXPECT_EQ(r.modes[0].shape.size(), 0);
}

TEST(ModeShapes, InvertedRodModesAreOneAndLambda) {
    const RodSpec s;
    dynamics::Simulation sim(rod(true, s));
    const StabilityReport r = withShapes(sim);
    ASSERT_EQ(r.modes.size(), 2u);
    // lambda = +omega (UNM) then -omega (SNM); shapes (1, +-omega).
    for (int k = 0; k < 2; ++k) {
        const double lambda = k == 0 ? s.omega() : -s.omega();
        EXPECT_NEAR(r.modes[k].re, lambda, 1e-5 * s.omega());
        EXPECT_NEAR(std::abs(r.modes[k].shape[0] - 1.0), 0, 1e-12);
        EXPECT_NEAR(std::abs(r.modes[k].shape[1] - lambda), 0, 1e-5 * s.omega());
    }
}

TEST(ModeShapes, HangingRodPairIsOneAndIOmega) {
    const RodSpec s;
    dynamics::Simulation sim(rod(false, s));
    const StabilityReport r = withShapes(sim);
    ASSERT_EQ(r.modes.size(), 2u);
    ASSERT_EQ(r.modes[0].type, ModeType::POM);
    // +i omega first: shape (1, i omega).
    EXPECT_NEAR(std::abs(r.modes[0].shape[0] - 1.0), 0, 1e-12);
    EXPECT_NEAR(std::abs(r.modes[0].shape[1] - Complex(0, s.omega())), 0, 1e-5 * s.omega());
}

TEST(ModeShapes, TutorialShapesSolveTheirEigenproblem) {
    dynamics::Simulation sim(shippedAt(20));
    ASSERT_TRUE(equilibrate(sim).solved());
    const StabilityReport r = withShapes(sim);
    ASSERT_EQ(r.modes.size(), 6u);
    for (const Mode& m : r.modes) {
        const Complex lambda(m.re, m.im);
        const Eigen::VectorXcd residual = r.A.cast<Complex>() * m.shape - lambda * m.shape;
        EXPECT_LT(residual.norm(), 1e-8 * (1 + std::abs(lambda)) * m.shape.norm());
    }
    expectVelocityIsLambdaTimesPosition(r, 1e-8);
}

TEST(ModeShapes, WithDelayedFeedbackTheShapesAreNullVectorsOfTheCharacteristicMatrix) {
    auto loaded =
        model::loadModel(std::string(SINEW_MODELS) + "/three_link_pendulum_feedback.nmcb");
    ASSERT_TRUE(loaded.compiled.ok());
    model::Model m = *loaded.compiled.model;
    for (auto& b : m.bodies)
        for (auto& d : b.dofs)
            if (!d.locked) d.position = 20 * M_PI / 180.0;
    dynamics::Simulation sim(m);
    ASSERT_TRUE(equilibrate(sim).solved());
    const StabilityReport r = withShapes(sim);
    ASSERT_FALSE(r.delayed.empty());
    ASSERT_FALSE(r.modes.empty());
    LinearDelaySystem sys{r.A, r.delayed};
    for (const Mode& mode : r.modes) {
        const Complex lambda(mode.re, mode.im);
        const Eigen::VectorXcd residual = characteristicMatrix(sys, lambda) * mode.shape;
        EXPECT_LT(residual.norm(), 1e-6 * (1 + std::abs(lambda)) * mode.shape.norm())
            << "lambda " << lambda;
    }
    expectVelocityIsLambdaTimesPosition(r, 1e-6);
}

TEST(ModeMotions, ScaledToTheAmplitudeAndMovingAsTheModeDoes) {
    dynamics::Simulation sim(shippedAt(20));
    ASSERT_TRUE(equilibrate(sim).solved());
    const StabilityReport r = withShapes(sim);
    // Mode 1 is the tutorial's fastest UNM (4.11 1/s): a real motion, both ways.
    ModeMotion real;
    std::string error;
    ASSERT_TRUE(modeMotion(r, 0, 0.2, real, &error)) << error;
    EXPECT_FALSE(real.oscillatory);
    const std::vector<Eigen::VectorXd> poses = real.poses(4);
    ASSERT_EQ(poses.size(), 4u);
    EXPECT_NEAR(poses[3].cwiseAbs().maxCoeff(), 0.2, 1e-12);
    EXPECT_LT((poses[0] + poses[3]).norm(), 1e-12);      // -1 and +1
    EXPECT_LT((poses[1] * 2 - poses[0]).norm(), 1e-12);  // -1/2 is half of -1
    // The SOM pair: a period of phases, each pose's largest excursion at most the amplitude.
    int pair = -1;
    for (size_t k = 0; k < r.modes.size(); ++k)
        if (r.modes[k].type == ModeType::SOM && r.modes[k].im > 0) pair = static_cast<int>(k);
    ASSERT_GE(pair, 0);
    ModeMotion oscillation;
    ASSERT_TRUE(modeMotion(r, pair, 0.2, oscillation, &error)) << error;
    EXPECT_TRUE(oscillation.oscillatory);
    const std::vector<Eigen::VectorXd> phases = oscillation.poses(6);
    ASSERT_EQ(phases.size(), 6u);
    for (const auto& p : phases) EXPECT_LE(p.cwiseAbs().maxCoeff(), 0.2 + 1e-12);
    EXPECT_LT((phases[0] + phases[3]).norm(), 1e-12);  // half a period apart: opposite
    EXPECT_NE(describeMode(r, pair).find("SOM"), std::string::npos);
    EXPECT_EQ(describeMode(r, 0).substr(0, 18), "Mode 1 of 6: UNM, ");
}

TEST(ModeMotions, ANumberOutsideTheTableIsAClearError) {
    dynamics::Simulation sim(rod(true));
    const StabilityReport r = withShapes(sim);
    ModeMotion motion;
    std::string error;
    EXPECT_FALSE(modeMotion(r, 2, 0.1, motion, &error));
    EXPECT_EQ(error, "there is no mode 3: the table has modes 1 to 2");
    const StabilityReport none = analyzeStability(sim);  // shapes off
    EXPECT_FALSE(modeMotion(none, 0, 0.1, motion, &error));
    EXPECT_EQ(error, "mode 1 has no shape");
}
