// The activation-pattern study against an answer written by hand: an inverted rod held
// upright by two antagonist muscles. Every pattern that balances it is a co-contraction
// F_A = F_B = F, and its stability follows from the muscles' force-length and
// force-velocity slopes:
//   I q'' + D q' + K q = 0,  K = -m g d + 2 a^2 dF/dL,  D = 2 a^2 dF/dL',
// so the rod is stable exactly when the co-contraction is strong enough (K > 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include "AnalysisModels.h"
#include "sinew/analysis/ActivationPatterns.h"
#include "sinew/analysis/MostStablePattern.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/dynamics/Simulation.h"

using namespace sinew;
using namespace sinew::analysis;
using namespace sinew::testing;

namespace {

// The rod turns about z at the ground origin, its centre of mass d above the pivot. Muscle
// A runs from the ground point (a, h) down to the rod point (a, 0), B from (-a, h) to
// (-a, 0): upright, each is h long with moment arm a (dL_A/dq = -a, dL_B/dq = +a, and
// d2L/dq2 = 0 there), so A pulls the rod one way and B the other.
struct AntagonistSpec {
    RodSpec rod;
    double a = 0.05, h = 0.1;
    double maxForce = 400, tendonSlack = 0.01, optimalFiber = 0.1125;  // L_F/L_F0 = 0.8
    double eta = 0.01, timescale = 0.1;
    double vmax() const { return optimalFiber / timescale; }
    double normalizedLength() const { return (h - tendonSlack) / optimalFiber; }
};

model::Model antagonistRod(const AntagonistSpec& s) {
    model::Model m = rod(true, s.rod);
    addStandardCurves(m);
    for (int side = 0; side < 2; ++side) {
        const double x = side == 0 ? s.a : -s.a;
        m.neurons.push_back(neuron(side == 0 ? "NeuronA" : "NeuronB", 0.1));
        model::Muscle mu;
        mu.name = side == 0 ? "MuscleA" : "MuscleB";
        mu.neuron = side;
        mu.params.maxForce = s.maxForce;
        mu.params.tendonSlackLength = s.tendonSlack;
        mu.params.optimalFiberLength = s.optimalFiber;
        mu.params.pennationAngle = 0;
        mu.params.passiveDamping = s.eta;
        mu.params.timescale = s.timescale;
        mu.activeForceLength = 0;
        mu.passiveForceLength = 1;
        mu.forceVelocity = 2;
        mu.path = {model::PathPoint{model::kGround, {x, s.h, 0}, 0},
                   model::PathPoint{0, {x, 0, 0}, 0}};
        m.muscles.push_back(mu);
    }
    return m;
}

// The hand-written answer for the co-contraction F.
struct HandAnswer {
    double activation = 0, K = 0, D = 0, maxRealPart = 0;
};

HandAnswer byHand(const model::Model& m, const AntagonistSpec& s, double F) {
    const auto& afl = m.splines[0].curve;
    const auto& pfl = m.splines[1].curve;
    const auto& fv = m.splines[2].curve;
    const double l = s.normalizedLength();
    // The curves are clamped at zero: where a value is not positive its slope is zero.
    const double pflValue = std::max(0.0, pfl.value(l));
    const double pflSlope = pfl.value(l) > 0 ? pfl.derivative(l) : 0.0;
    HandAnswer h;
    h.activation = (F / s.maxForce - pflValue) / (afl.value(l) * fv.value(0));
    const double dFdL =
        s.maxForce * (h.activation * afl.derivative(l) * fv.value(0) + pflSlope) / s.optimalFiber;
    const double dFdv =
        s.maxForce * (h.activation * afl.value(l) * fv.derivative(0) + s.eta) / s.vmax();
    h.K = -s.rod.stiffness() + 2 * s.a * s.a * dFdL;
    h.D = 2 * s.a * s.a * dFdv;
    const double I = s.rod.ipivot();
    const std::complex<double> root =
        (-h.D + std::sqrt(std::complex<double>(h.D * h.D - 4 * I * h.K))) / (2 * I);
    h.maxRealPart = root.real();
    return h;
}

// The co-contraction at which K = 0.
double thresholdForce(const model::Model& m, const AntagonistSpec& s) {
    const auto& afl = m.splines[0].curve;
    const double l = s.normalizedLength();
    const double activation =
        s.rod.stiffness() * s.optimalFiber /
        (2 * s.a * s.a * s.maxForce * afl.derivative(l) * m.splines[2].curve.value(0));
    return s.maxForce * activation * afl.value(l) * m.splines[2].curve.value(0);
}

}  // namespace

TEST(ActivationPatterns, EveryPatternOfTheAntagonistRodMatchesTheHandWrittenStability) {
    const AntagonistSpec spec;
    const model::Model m = antagonistRod(spec);
    PatternStudyOptions options;
    options.samples = 400;
    options.threads = 1;
    const PatternStudy s = studyActivationPatterns(m, options);
    ASSERT_TRUE(s.error.empty()) << s.error;
    ASSERT_EQ(s.patterns.size(), 400u);
    EXPECT_EQ(s.computed, 400u);
    EXPECT_EQ(s.dimension, 1);  // two forces, one balance: the co-contraction line
    ASSERT_EQ(s.dofs.size(), 1u);

    const double fStar = thresholdForce(m, spec);
    const double lo = s.equilibrium.muscles[0].lb, hi = s.equilibrium.muscles[0].ub;
    ASSERT_GT(fStar, lo);
    ASSERT_LT(fStar, hi);  // both stable and unstable patterns hold the rod
    double worst = 0;
    int stable = 0, checked = 0;
    for (const PatternResult& p : s.patterns) {
        ASSERT_TRUE(p.computed);
        const double F = p.forces[0];
        EXPECT_NEAR(p.forces[1], F, 1e-9 * hi);  // balanced: F_A = F_B
        EXPECT_GE(F, lo - 1e-9 * hi);
        EXPECT_LE(F, hi + 1e-9 * hi);
        EXPECT_LT(p.maxAcceleration, 1e-9);
        const HandAnswer h = byHand(m, spec, F);
        EXPECT_NEAR(p.activations[0], h.activation, 1e-9);
        const double err = std::abs(p.maxRealPart - h.maxRealPart) / (1 + std::abs(h.maxRealPart));
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-5) << "F = " << F << ": " << p.maxRealPart << " vs " << h.maxRealPart;
        if (std::abs(F - fStar) > 1e-3 * hi) {
            EXPECT_EQ(p.stable(), F > fStar) << "F = " << F << ", F* = " << fStar;
            ++checked;
        }
        stable += p.stable();
    }
    EXPECT_EQ(static_cast<std::size_t>(stable), s.stableCount());
    // Uniform on the segment [lo, hi]: the stable fraction is (hi - F*) / (hi - lo), to
    // within four standard deviations of 400 draws.
    const double expected = (hi - fStar) / (hi - lo);
    const double fraction = static_cast<double>(stable) / 400;
    EXPECT_NEAR(fraction, expected, 4 * std::sqrt(expected * (1 - expected) / 400));
    std::printf(
        "[measured] antagonist rod: %d of 400 patterns stable (expected fraction %.3f), "
        "max relative error of max Re(lambda) vs the hand answer %.2e\n",
        stable, expected, worst);
    EXPECT_GT(checked, 390);

    // F6 (minimum activation) takes the weakest co-contraction: unstable.
    EXPECT_NEAR(s.f6.forces[0], lo, 1e-9 * hi);
    EXPECT_FALSE(s.f6.stable());
    // The most stable pattern is the strongest co-contraction sampled, and the refinement
    // moves it to the bound (the answer by hand: max Re(lambda) falls as F grows).
    ASSERT_LT(s.mostStable, s.patterns.size());
    double strongest = 0;
    for (const auto& p : s.patterns) strongest = std::max(strongest, p.forces[0]);
    EXPECT_EQ(s.patterns[s.mostStable].forces[0], strongest);
    ASSERT_TRUE(s.refinement.attempted) << s.refinement.message;
    EXPECT_LE(s.refinement.after.maxRealPart, s.refinement.before.maxRealPart);
    const double refined = s.refinement.after.forces[0];
    EXPECT_GT(refined, strongest - 1e-9 * hi);
    EXPECT_NEAR(refined, hi, 1e-3 * hi) << s.refinement.message;
    EXPECT_NEAR(s.refinement.after.maxRealPart, byHand(m, spec, hi).maxRealPart, 1e-3)
        << s.refinement.message;
    // The chosen pattern, applied, is an equilibrium with its synapses set.
    ASSERT_TRUE(s.best.solved());
    EXPECT_LT(s.best.maxAccelerationAfter, 1e-9);
    EXPECT_NEAR(s.best.muscles[0].x, s.refinement.improved ? refined : strongest, 1e-9 * hi);
}

TEST(ActivationPatterns, TheStudyIsTheSameWhateverTheThreads) {
    const model::Model m = shippedAt(20);
    PatternStudyOptions options;
    options.samples = 60;
    options.refine = false;
    options.threads = 1;
    const PatternStudy one = studyActivationPatterns(m, options);
    options.threads = 3;
    const PatternStudy three = studyActivationPatterns(m, options);
    ASSERT_TRUE(one.error.empty()) << one.error;
    ASSERT_EQ(one.patterns.size(), three.patterns.size());
    EXPECT_EQ(three.threads, 3);
    for (std::size_t i = 0; i < one.patterns.size(); ++i) {
        EXPECT_EQ(one.patterns[i].forces, three.patterns[i].forces) << i;
        EXPECT_EQ(one.patterns[i].maxRealPart, three.patterns[i].maxRealPart) << i;
    }
    EXPECT_EQ(one.mostStable, three.mostStable);
    // The tutorial's posture: F6's pattern is the tutorial's (2 UNM, 4.11 1/s), and every
    // sampled pattern holds the posture.
    EXPECT_EQ(one.f6.unstableModes, 2);
    EXPECT_NEAR(one.f6.maxRealPart, 4.11, 0.01);
    for (const auto& p : one.patterns) EXPECT_LT(p.maxAcceleration, 1e-6);
}

TEST(ActivationPatterns, EachPatternIsWhatApplyingItByHandGives) {
    const model::Model m = shippedAt(20);
    PatternStudyOptions options;
    options.samples = 5;
    options.refine = false;
    const PatternStudy s = studyActivationPatterns(m, options);
    ASSERT_TRUE(s.error.empty()) << s.error;
    for (const PatternResult& p : s.patterns) {
        // By hand: a fresh Simulation, the neurons set for these forces, the analysis.
        model::Diagnostics d;
        auto sim = dynamics::makeSimulation(m, d);
        ASSERT_TRUE(sim);
        EquilibrationResult posed;
        const QuadraticProgram qp = buildEquilibrationProblem(*sim, {}, posed);
        const EquilibrationResult r = applyMuscleForces(*sim, qp, posed, p.forces);
        ASSERT_TRUE(r.solved());
        EXPECT_LT(r.maxAccelerationAfter, 1e-6);
        EXPECT_LT((qp.Aeq * p.forces - qp.beq).cwiseAbs().maxCoeff(), 1e-6);
        const StabilityReport rep = analyzeStability(*sim);
        double rightmost = -1e300;
        for (const Mode& mode : rep.modes) rightmost = std::max(rightmost, mode.re);
        EXPECT_NEAR(p.maxRealPart, rightmost, 1e-9 * (1 + std::abs(rightmost)));
        EXPECT_EQ(p.unstableModes, rep.count(ModeType::UNM) + rep.count(ModeType::UOM));
    }
}

TEST(ActivationPatterns, RefusesWhatCannotBeSampled) {
    PatternStudyOptions options;
    options.samples = 0;
    EXPECT_NE(studyActivationPatterns(shippedAt(20), options).error.find("between 1 and"),
              std::string::npos);
    // A posture the muscles cannot hold: F6's message, and nothing sampled.
    model::Model weak = shippedAt(20);
    for (auto& mu : weak.muscles) mu.params.maxForce = 1e-3;
    options.samples = 10;
    const PatternStudy s = studyActivationPatterns(weak, options);
    EXPECT_NE(s.error.find("F6 found no pattern"), std::string::npos) << s.error;
    EXPECT_TRUE(s.patterns.empty());
}

TEST(SmoothSpectralAbscissa, BoundsTheRightmostRealPartFromAboveWithinLogNOverBeta) {
    StabilityReport r;
    for (double re : {-3.0, -1.0, 0.5, 0.5, -20.0}) {
        Mode m;
        m.re = re;
        r.modes.push_back(m);
    }
    const double s = smoothSpectralAbscissa(r, 10);
    EXPECT_GT(s, 0.5);
    EXPECT_LE(s, 0.5 + std::log(5.0) / 10);
    EXPECT_NEAR(s, 0.5 + std::log(2 + std::exp(-15.0) + std::exp(-35.0) + std::exp(-205.0)) / 10,
                1e-12);
}
