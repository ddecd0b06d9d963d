// Stability analysis: the classification on known eigenvalues and matrices, and the
// linearisation on systems whose eigenvalues are known by hand.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <complex>

#include "AnalysisModels.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Simulation.h"

using namespace sinew;
using namespace sinew::analysis;
using namespace sinew::testing;

namespace {

std::string sci(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3e", v);
    return b;
}

Eigen::VectorXcd eig(std::initializer_list<std::complex<double>> l) {
    Eigen::VectorXcd v(static_cast<Eigen::Index>(l.size()));
    Eigen::Index i = 0;
    for (auto z : l) v[i++] = z;
    return v;
}

}  // namespace

TEST(StabilityClassification, SeedEigenvaluesInTheSeedsOrder) {
    // The seed's six eigenvalues, shuffled: the report must come back in the seed's order.
    const StabilityReport r = classifyEigenvalues(
        eig({{-6.41, -13.1}, {-194, 0}, {0.762, 0}, {-4.82, 0}, {-6.41, 13.1}, {4.10, 0}}));
    ASSERT_EQ(r.modes.size(), 6u);
    const ModeType want[] = {ModeType::UNM, ModeType::UNM, ModeType::SNM,
                             ModeType::SOM, ModeType::SOM, ModeType::SNM};
    const double re[] = {4.10, 0.762, -4.82, -6.41, -6.41, -194};
    const double im[] = {0, 0, 0, 13.1, -13.1, 0};
    for (int i = 0; i < 6; ++i) {
        EXPECT_EQ(r.modes[i].type, want[i]) << i;
        EXPECT_DOUBLE_EQ(r.modes[i].re, re[i]) << i;
        EXPECT_DOUBLE_EQ(r.modes[i].im, im[i]) << i;
    }
    EXPECT_EQ(r.count(ModeType::RBM), 0);
    EXPECT_EQ(r.count(ModeType::POM), 0);
    EXPECT_EQ(r.count(ModeType::SNM), 2);
    EXPECT_EQ(r.count(ModeType::SOM), 1);  // pairs
    EXPECT_EQ(r.count(ModeType::UNM), 2);
    EXPECT_EQ(r.count(ModeType::UOM), 0);
    // The seed's derived columns for the SOM pair: doubling -1.08E-1, period 4.80E-1,
    // damping ratio 4.40E-1, natural frequency 1.46E+1.
    const Mode& som = r.modes[3];
    EXPECT_NEAR(som.doublingTime, std::log(2.0) / -6.41, 1e-15);
    EXPECT_NEAR(som.period, 2 * M_PI / 13.1, 1e-15);
    EXPECT_NEAR(som.dampingRatio, 6.41 / std::hypot(6.41, 13.1), 1e-15);
    EXPECT_NEAR(som.naturalFrequency, std::hypot(6.41, 13.1), 1e-12);
    EXPECT_NEAR(som.doublingTime, -0.108, 5e-4);
    EXPECT_NEAR(som.period, 0.480, 5e-4);
    EXPECT_NEAR(som.dampingRatio, 0.440, 5e-4);
    EXPECT_NEAR(som.naturalFrequency, 14.6, 0.05);
    // Real modes: infinite period, damping ratio -1 (unstable) or +1 (stable).
    EXPECT_TRUE(std::isinf(r.modes[0].period));
    EXPECT_DOUBLE_EQ(r.modes[0].dampingRatio, -1.0);
    EXPECT_DOUBLE_EQ(r.modes[2].dampingRatio, 1.0);
    EXPECT_NEAR(r.modes[0].doublingTime, 0.169, 5e-4);
    EXPECT_NEAR(r.modes[5].doublingTime, -3.57e-3, 5e-6);
    EXPECT_DOUBLE_EQ(r.maxGrowthRate(), 4.10);
}

TEST(StabilityClassification, ZeroAndImaginaryWithinTheRelativeTolerance) {
    // Largest |lambda| 100: tolerance 1e-4. 1e-7 + 3i is a POM pair, 5e-6 a rigid-body mode,
    // -2 +- 1e-6 i two SNMs, 1 +- 2i a UOM pair.
    const StabilityReport r = classifyEigenvalues(eig({{1e-7, 3},
                                                       {1e-7, -3},
                                                       {5e-6, 0},
                                                       {-2, 1e-6},
                                                       {-2, -1e-6},
                                                       {1, 2},
                                                       {1, -2},
                                                       {-100, 0}}));
    EXPECT_DOUBLE_EQ(r.tolerance, 1e-4);
    EXPECT_EQ(r.count(ModeType::POM), 1);
    EXPECT_EQ(r.count(ModeType::RBM), 1);
    EXPECT_EQ(r.count(ModeType::SNM), 3);
    EXPECT_EQ(r.count(ModeType::UOM), 1);
    EXPECT_EQ(r.count(ModeType::SOM), 0);
    EXPECT_EQ(r.count(ModeType::UNM), 0);
    ASSERT_EQ(r.modes.size(), 8u);
    // UOM pair first (+Im first), then the zero-real modes by magnitude, then the stable ones.
    EXPECT_EQ(r.modes[0].type, ModeType::UOM);
    EXPECT_GT(r.modes[0].im, 0);
    EXPECT_EQ(r.modes[1].type, ModeType::UOM);
    EXPECT_EQ(r.modes[2].type, ModeType::POM);
    EXPECT_EQ(r.modes[2].re, 0.0);
    EXPECT_TRUE(std::isinf(r.modes[2].doublingTime));
    EXPECT_NEAR(r.modes[2].period, 2 * M_PI / 3, 1e-15);
    EXPECT_EQ(r.modes[2].dampingRatio, 0.0);
    EXPECT_EQ(r.modes[4].type, ModeType::RBM);
    EXPECT_TRUE(std::isnan(r.modes[4].dampingRatio));
    EXPECT_EQ(r.modes[4].naturalFrequency, 0.0);
    EXPECT_EQ(r.modes[5].type, ModeType::SNM);
    EXPECT_EQ(r.modes[5].im, 0.0);
    EXPECT_EQ(r.modes[7].re, -100.0);
}

TEST(StabilityClassification, KnownMatrices) {
    // Undamped oscillator [0 1; -4 0]: +-2i. Damped [0 1; -4 -2]: -1 +- sqrt(3) i.
    // Saddle diag(3, -3). Double integrator [0 1; 0 0]: two RBMs.
    auto classify = [](Eigen::Matrix2d A) {
        Eigen::EigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(A), false);
        return classifyEigenvalues(es.eigenvalues());
    };
    Eigen::Matrix2d A;
    A << 0, 1, -4, 0;
    StabilityReport r = classify(A);
    EXPECT_EQ(r.count(ModeType::POM), 1);
    EXPECT_NEAR(r.modes[0].im, 2.0, 1e-14);
    A << 0, 1, -4, -2;
    r = classify(A);
    EXPECT_EQ(r.count(ModeType::SOM), 1);
    EXPECT_NEAR(r.modes[0].re, -1.0, 1e-14);
    EXPECT_NEAR(r.modes[0].im, std::sqrt(3.0), 1e-14);
    EXPECT_NEAR(r.modes[0].dampingRatio, 0.5, 1e-14);
    EXPECT_NEAR(r.modes[0].naturalFrequency, 2.0, 1e-14);
    A << 3, 0, 0, -3;
    r = classify(A);
    EXPECT_EQ(r.count(ModeType::UNM), 1);
    EXPECT_EQ(r.count(ModeType::SNM), 1);
    EXPECT_EQ(r.modes[0].re, 3.0);
    A << 0, 1, 0, 0;
    r = classify(A);
    EXPECT_EQ(r.count(ModeType::RBM), 2);
}

TEST(StabilityLinearisation, HangingRodIsAPureOscillatoryPair) {
    const RodSpec s;
    dynamics::Simulation sim(rod(false, s));
    const StabilityReport r = analyzeStability(sim);
    ASSERT_EQ(r.modes.size(), 2u);
    EXPECT_TRUE(r.atEquilibrium);
    EXPECT_EQ(r.count(ModeType::POM), 1);
    const double w = s.omega();  // sqrt(m g d / I_pivot)
    EXPECT_NEAR(r.modes[0].im / w - 1, 0, 1e-6) << "got " << r.modes[0].im << ", want " << w;
    EXPECT_NEAR(r.modes[1].im / -w - 1, 0, 1e-6);
    RecordProperty("pom_relative_error", sci(std::abs(r.modes[0].im / w - 1)));
    // The linearisation itself: [0 1; -w^2 0].
    EXPECT_DOUBLE_EQ(r.A(0, 1), 1.0);
    EXPECT_NEAR(r.A(1, 0) / (-w * w) - 1, 0, 1e-8);
    EXPECT_NEAR(r.A(1, 1), 0, 1e-9);
    EXPECT_DOUBLE_EQ(sim.position(0), 0.0);  // state restored
    EXPECT_DOUBLE_EQ(sim.velocity(0), 0.0);
}

TEST(StabilityLinearisation, InvertedRodIsOneUnstableAndOneStableRealMode) {
    const RodSpec s;
    dynamics::Simulation sim(rod(true, s));
    const StabilityReport r = analyzeStability(sim);
    ASSERT_EQ(r.modes.size(), 2u);
    EXPECT_EQ(r.count(ModeType::UNM), 1);
    EXPECT_EQ(r.count(ModeType::SNM), 1);
    const double w = s.omega();
    EXPECT_EQ(r.modes[0].type, ModeType::UNM);
    EXPECT_NEAR(r.modes[0].re / w - 1, 0, 1e-6);
    EXPECT_NEAR(r.modes[1].re / -w - 1, 0, 1e-6);
    EXPECT_NEAR(r.modes[0].doublingTime, std::log(2.0) / w, 1e-6);
    RecordProperty("unm_relative_error", sci(std::abs(r.modes[0].re / w - 1)));
    RecordProperty("snm_relative_error", sci(std::abs(r.modes[1].re / -w - 1)));
    EXPECT_DOUBLE_EQ(r.maxGrowthRate(), r.modes[0].re);
}

TEST(StabilityLinearisation, FreeTranslationIsRigidBodyModes) {
    dynamics::Simulation sim(freeSlider());
    const StabilityReport r = analyzeStability(sim);
    ASSERT_EQ(r.modes.size(), 2u);
    EXPECT_EQ(r.count(ModeType::RBM), 2);  // a double zero: position and velocity
    EXPECT_EQ(r.modes[0].re, 0.0);
    EXPECT_EQ(r.modes[0].im, 0.0);
    EXPECT_NEAR(r.A(1, 0), 0.0, 1e-12);
    EXPECT_NEAR(r.A(1, 1), 0.0, 1e-12);
}

TEST(StabilityLinearisation, MuscleDampingTurnsTheHangingPairIntoAStableOscillatoryPair) {
    const DampedRodSpec s;
    dynamics::Simulation sim(dampedRod(s));
    const StabilityReport r = analyzeStability(sim);
    ASSERT_EQ(r.modes.size(), 2u);
    EXPECT_TRUE(r.atEquilibrium) << r.maxAcceleration;
    EXPECT_EQ(r.count(ModeType::SOM), 1);
    // I q'' + c q' + k q = 0: lambda = -c / 2I +- i sqrt(k / I - (c / 2I)^2).
    const double I = s.rod.ipivot(), c = s.damping(), k = s.rod.stiffness();
    const double re = -c / (2 * I), im = std::sqrt(k / I - re * re);
    EXPECT_NEAR(r.modes[0].re / re - 1, 0, 1e-6) << r.modes[0].re << " vs " << re;
    EXPECT_NEAR(r.modes[0].im / im - 1, 0, 1e-6) << r.modes[0].im << " vs " << im;
    EXPECT_NEAR(r.modes[0].dampingRatio, c / (2 * std::sqrt(k * I)), 1e-6);
    RecordProperty("som_re_relative_error", sci(std::abs(r.modes[0].re / re - 1)));
    RecordProperty("som_im_relative_error", sci(std::abs(r.modes[0].im / im - 1)));
}

TEST(StabilityLinearisation, WarnsAwayFromEquilibrium) {
    model::Model m = rod(false);
    m.bodies[0].dofs[0].position = 0.3;  // released at 0.3 rad: accelerating
    dynamics::Simulation sim(m);
    const StabilityReport r = analyzeStability(sim);
    EXPECT_FALSE(r.atEquilibrium);
    EXPECT_GT(r.maxAcceleration, 1.0);
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_NE(r.warnings[0].find("not a stability verdict"), std::string::npos);
    EXPECT_DOUBLE_EQ(sim.position(0), 0.3);  // state restored exactly
}

TEST(StabilityLinearisation, LockedModelHasNoModes) {
    model::Model m = rod(false);
    m.bodies[0].dofs[0].locked = true;
    dynamics::Simulation sim(m);
    const StabilityReport r = analyzeStability(sim);
    EXPECT_TRUE(r.modes.empty());
    EXPECT_EQ(r.A.rows(), 0);
    ASSERT_FALSE(r.warnings.empty());
}

TEST(StabilityLinearisation, InverseDynamicsColumnsAreTheForwardDynamicsDifferences) {
    // Without feedback the accelerations' columns come from the inverse dynamics with the
    // muscles that span the moved DOF only, and at rest the velocity columns from those
    // muscles' tensions alone. They must be the forward dynamics' central differences
    // (every muscle, every column): away from equilibrium, at rest and moving (so the
    // Coriolis terms and M'(q) udot count), with a locked DOF, a force fixed in a moving
    // body, and a body with a rotation and a translation.
    auto compare = [](dynamics::Simulation& sim, const std::string& name) {
        for (const bool moving : {false, true}) {
            const std::string what = name + (moving ? "_moving" : "_at_rest");
            for (int d : sim.unlockedDofs()) sim.setVelocity(d, moving ? 0.4 + 0.1 * d : 0.0);
            StabilityOptions full;
            full.inverseDynamics = false;
            const Eigen::MatrixXd a = analyzeStability(sim).A, b = analyzeStability(sim, full).A;
            ASSERT_EQ(a.rows(), b.rows()) << what;
            ASSERT_GT(a.rows(), 0) << what;
            const double scale = b.cwiseAbs().maxCoeff();
            EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-7 * scale) << what;
            const auto n = a.rows() / 2;  // the muscles' damping is in the velocity columns
            EXPECT_GT(b.bottomRightCorner(n, n).cwiseAbs().maxCoeff(), 1e-4 * scale) << what;
            RecordProperty(what + "_relative_difference",
                           sci((a - b).cwiseAbs().maxCoeff() / scale));
        }
    };
    {
        dynamics::Simulation sim(shippedAt(20));
        compare(sim, "shipped");
    }
    {
        model::Model m = muscleChain(5, 12, 200);
        m.bodies[2].dofs[0].locked = true;
        model::Perturbation push;
        push.name = "Push";
        push.body = push.frame = 3;
        push.point = {0, 0.05, 0};
        push.eqWrench = {0.3, -0.2, 0};
        m.perturbations.push_back(push);
        m.bodies[1].dofs.push_back(trans("link2tx", {1, 0.5, 0}, 0.01));
        dynamics::Simulation sim(m);
        ASSERT_EQ(sim.unlockedDofs().size(), 5u);
        compare(sim, "chain");
        // The locked DOF moved by a Motion: never "at rest", as it has a velocity.
        model::Perturbation sway;
        sway.name = "Sway";
        sway.type = model::PerturbationType::Motion;
        sway.dof = 3;  // link3rz: link1rz, link2rz, link2tx come first
        model::PerturbationShape sine;
        sine.type = model::ShapeType::SineWave;
        sine.rows = {{1.0, 0.0, 0.05}};  // 1 Hz from phase 0: moving at t = 0
        sway.shapes.push_back(sine);
        m.perturbations.push_back(sway);
        dynamics::Simulation swaying(m);
        ASSERT_EQ(swaying.dofName(3), "link3rz");
        EXPECT_GT(std::abs(swaying.velocity(3)), 0.1);
        compare(swaying, "swaying_chain");
    }
}
