// NaturalCubicSpline against hand-derived values and the seed's curves; the Zajac force
// law on hand-computed numbers; the motor neuron's saturation.
#include <gtest/gtest.h>

#include <cmath>

#include "sinew/model/Compiler.h"
#include "sinew/model/NaturalCubicSpline.h"
#include "sinew/physiology/MotorNeuron.h"
#include "sinew/physiology/ZajacMuscle.h"

using sinew::model::NaturalCubicSpline;

TEST(NaturalCubicSpline, ThreePointNaturalSplineMatchesHandSolution) {
    // Through (0,0) (1,1) (2,0) with m0 = m2 = 0: 4 m1 = 6 (-1 - 1) so m1 = -3.
    NaturalCubicSpline s({0, 1, 2}, {0, 1, 0});
    // S(0.5) = 0.5 + (0.125 - 0.5)(-3)/6 = 0.6875 ; S'(0.25) = 1 - (3*0.5625 - 1)(-3)/6 ... by hand:
    EXPECT_NEAR(s.value(0.5), 0.6875, 1e-14);
    EXPECT_NEAR(s.value(1.5), 0.6875, 1e-14);  // symmetric
    // S'(x) on [0,1] = 1 + (3x^2 - 1)(-3)/6 = 1.5 - 1.5 x^2 ; at x = 0.25: 1.40625
    EXPECT_NEAR(s.derivative(0.25), 1.40625, 1e-14);
    EXPECT_NEAR(s.derivative(1.0 - 1e-12), 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(s.value(0), 0);
    EXPECT_DOUBLE_EQ(s.value(1), 1);
}

TEST(NaturalCubicSpline, EndSecondDerivativesAreHonoured) {
    // Constant second derivative 6 through (0,0) (1,1): y = 3x^2 - 2x.
    NaturalCubicSpline s({0, 1}, {0, 1}, 6, 6);
    EXPECT_NEAR(s.value(0.5), -0.25, 1e-14);
    EXPECT_NEAR(s.derivative(0.5), 1.0, 1e-14);
    // With four knots on the same parabola the interior solution is the parabola too.
    NaturalCubicSpline p({0, 1, 2, 3}, {0, 1, 8, 21}, 6, 6);
    EXPECT_NEAR(p.value(2.5), 3 * 6.25 - 2 * 2.5, 1e-12);
    EXPECT_NEAR(p.derivative(0.7), 6 * 0.7 - 2, 1e-12);
}

TEST(NaturalCubicSpline, HoldsEndValuesOutsideTheKnots) {
    NaturalCubicSpline s({0, 1, 2}, {3, 1, 5});
    EXPECT_DOUBLE_EQ(s.value(-10), 3);
    EXPECT_DOUBLE_EQ(s.value(10), 5);
    EXPECT_DOUBLE_EQ(s.derivative(-10), 0);
    EXPECT_DOUBLE_EQ(s.derivative(10), 0);
}

class SeedCurves : public ::testing::Test {
protected:
    void SetUp() override {
        loaded = sinew::model::loadModel(std::string(SINEW_MODELS) + "/three_link_pendulum_muscles.nmcb");
        ASSERT_TRUE(loaded.compiled.ok()) << loaded.compiled.diagnostics.format();
        const auto& m = *loaded.compiled.model;
        afl = &m.splines[m.findSpline("activeforcelengthcurve")].curve;
        pfl = &m.splines[m.findSpline("passiveforcelengthcurve")].curve;
        fv = &m.splines[m.findSpline("velocityforcecurve")].curve;
    }
    sinew::model::LoadedModel loaded;
    const NaturalCubicSpline *afl = nullptr, *pfl = nullptr, *fv = nullptr;
};

TEST_F(SeedCurves, InterpolateTheirKnots) {
    EXPECT_DOUBLE_EQ(fv->value(0.0), 1.0);
    EXPECT_NEAR(afl->value(1.045), 0.99333, 1e-12);
    EXPECT_NEAR(pfl->value(1.5), 1.17, 1e-12);
    EXPECT_NEAR(fv->value(-1.0), 0.0, 1e-12);
    EXPECT_NEAR(fv->value(1.0), 1.7745, 1e-12);
    // Between the far padding knot (-5) and the knee (0.998) the cubic rings a little
    // below zero; the force law clamps it (next test).
    EXPECT_LT(pfl->value(0.5), 0.0);
    EXPECT_GT(pfl->value(0.5), -1e-3);
}

TEST_F(SeedCurves, ForceLawClampsTheRingingPassiveCurveAtZero) {
    sinew::model::ZajacParameters p{80, 0.01, 0.11, 0, 1e-4, 0.1};
    sinew::physiology::ZajacMuscle m(p, *afl, *pfl, *fv);
    const auto s = m.evaluate(0.01 + 0.11 * 0.9, 0.0);  // L_F / L_F0 = 0.9, isometric
    EXPECT_LT(pfl->value(0.9), 0.0);
    EXPECT_DOUBLE_EQ(s.pfl, 0.0);
    EXPECT_DOUBLE_EQ(s.passiveForce, 0.0);
    EXPECT_NEAR(s.afl, afl->value(0.9), 1e-15);
}

TEST_F(SeedCurves, AreSmoothBetweenAndAcrossKnots) {
    for (const NaturalCubicSpline* s : {afl, pfl, fv}) {
        const auto& x = s->knots();
        for (size_t i = 1; i + 1 < x.size(); ++i) {
            const double h = 1e-7 * (x[i + 1] - x[i - 1]);
            // First derivative continuous at a knot: left and right slopes agree.
            const double left = (s->value(x[i]) - s->value(x[i] - h)) / h;
            const double right = (s->value(x[i] + h) - s->value(x[i])) / h;
            const double scale = 1 + std::abs(left);
            EXPECT_NEAR(left, right, 1e-3 * scale) << "knot " << x[i];
            // derivative() agrees with a central difference between knots.
            const double mid = 0.5 * (x[i] + x[i + 1]);
            const double hm = 1e-6 * (x[i + 1] - x[i]);
            EXPECT_NEAR(s->derivative(mid), (s->value(mid + hm) - s->value(mid - hm)) / (2 * hm),
                        1e-5 * (1 + std::abs(s->derivative(mid))));
        }
    }
}

TEST(ZajacMuscle, ForceLawOnHandComputedNumbers) {
    // Linear curves so every number is computable by hand:
    // afl(x) = x, pfl(x) = x/2, fv(v) = 1 + v.
    NaturalCubicSpline afl({0, 2}, {0, 2}), pfl({0, 2}, {0, 1}), fv({-1, 1}, {0, 2});
    sinew::model::ZajacParameters p;
    p.maxForce = 80;
    p.tendonSlackLength = 0.01;
    p.optimalFiberLength = 0.1;
    p.pennationAngle = 0.3;
    p.passiveDamping = 0.01;
    p.timescale = 0.1;
    sinew::physiology::ZajacMuscle m(p, afl, pfl, fv);
    const auto s = m.evaluate(0.15, -0.2);
    // L_F = (0.15 - 0.01) / cos 0.3 ; V_max = 0.1 / 0.1 = 1
    EXPECT_NEAR(s.fiberLength, 0.14654522421533198, 1e-15);
    EXPECT_NEAR(s.maxShorteningVelocity, 1.0, 1e-15);
    EXPECT_NEAR(s.normalizedFiberLength, 1.4654522421533196, 1e-14);
    EXPECT_NEAR(s.fv, 0.8, 1e-14);
    EXPECT_NEAR(m.force(0.15, -0.2, 0.0), 55.847146161739886, 1e-11);
    EXPECT_NEAR(m.force(0.15, -0.2, 0.5), 100.6471461617399, 1e-11);
    EXPECT_NEAR(m.force(0.15, -0.2, 1.0), 145.44714616173988, 1e-11);
    EXPECT_NEAR(m.activationForForce(0.15, -0.2, 100.6471461617399), 0.5, 1e-12);
}

TEST(ZajacMuscle, SeedMuscleAtOptimalLengthIsometric) {
    // The seed's parameters, L_F = 1.045 L_F0 (an afl knot), at rest: F = 80 (0.99333 a + pfl).
    NaturalCubicSpline afl({0.9, 1.045, 1.2}, {0.9, 0.99333, 0.8});
    NaturalCubicSpline pfl({0, 2}, {0, 0});
    NaturalCubicSpline fv({-1, 0, 1}, {0, 1, 1.8});
    sinew::model::ZajacParameters p{80, 0.01, 0.11, 0, 1e-4, 0.1};
    sinew::physiology::ZajacMuscle m(p, afl, pfl, fv);
    const double L = 0.01 + 0.11 * 1.045;
    EXPECT_NEAR(m.force(L, 0, 0.11), 80 * 0.99333 * 0.11, 1e-10);
    // Shortening at V_max / 2 with the damping term: eta * (-0.5) enters unscaled by a.
    const double vmax = 0.11 / 0.1;
    const double fvHalf = fv.value(-0.5);
    EXPECT_NEAR(m.force(L, -0.5 * vmax, 1.0), 80 * (0.99333 * fvHalf + 1e-4 * -0.5), 1e-10);
}

TEST(MotorNeuron, SaturatesIntoOutputBounds) {
    EXPECT_DOUBLE_EQ(sinew::physiology::motorNeuronOutput(0.11, 0, 1), 0.11);
    EXPECT_DOUBLE_EQ(sinew::physiology::motorNeuronOutput(1.1, 0, 1), 1.0);  // the seed's example
    EXPECT_DOUBLE_EQ(sinew::physiology::motorNeuronOutput(-0.2, 0, 1), 0.0);
}
