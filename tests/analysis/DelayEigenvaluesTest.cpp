// The delay-equation roots against answers known in closed form: the scalar equation's
// Lambert W branches, and the delayed PD-controlled inverted pendulum's stability region.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "sinew/analysis/DelayEigenvalues.h"

using namespace sinew::analysis;
using Complex = std::complex<double>;

namespace {

// W_k(z), the k-th branch of Lambert W, by Halley's iteration from the asymptotic series
// (independent of the solver under test). Checked: w e^w = z.
Complex lambertW(int k, Complex z) {
    const Complex twoPiIk(0, 2 * M_PI * k);
    Complex w;
    if (k == 0 && std::abs(z) < 0.3) {
        w = z;  // W_0 near 0
    } else {
        const Complex L1 = std::log(z) + twoPiIk;
        w = L1 - std::log(L1);
    }
    if (k == 0 && std::abs(z + std::exp(-1.0)) < 0.3) {  // near the branch point -1/e
        const Complex p = std::sqrt(2.0 * (M_E * z + 1.0));
        w = -1.0 + p - p * p / 3.0;
    }
    for (int it = 0; it < 100; ++it) {
        const Complex ew = std::exp(w);
        const Complex f = w * ew - z;
        const Complex step = f / (ew * (w + 1.0) - (w + 2.0) * f / (2.0 * w + 2.0));
        w -= step;
        if (std::abs(step) < 1e-16 * (1 + std::abs(w))) break;
    }
    return w;
}

// Whether `got` holds `want` (one of its entries within tol, relative).
bool contains(const Eigen::VectorXcd& got, Complex want, double tol, double* error = nullptr) {
    double best = 1e300;
    for (Eigen::Index i = 0; i < got.size(); ++i)
        best = std::min(best, std::abs(got[i] - want) / (1 + std::abs(want)));
    if (error) *error = best;
    return best <= tol;
}

LinearDelaySystem scalar(double a, double b, double tau) {
    LinearDelaySystem s;
    s.A0 = Eigen::MatrixXd::Constant(1, 1, a);
    s.delayed.push_back({tau, Eigen::MatrixXd::Constant(1, 1, b)});
    return s;
}

// I theta'' = mgl theta - kp theta(t - tau) - kd theta'(t - tau), as x = (theta, theta').
LinearDelaySystem invertedPendulum(double I, double mgl, double kp, double kd, double tau) {
    LinearDelaySystem s;
    s.A0 = Eigen::MatrixXd::Zero(2, 2);
    s.A0(0, 1) = 1;
    s.A0(1, 0) = mgl / I;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2);
    A(1, 0) = -kp / I;
    A(1, 1) = -kd / I;
    s.delayed.push_back({tau, A});
    return s;
}

}  // namespace

TEST(DelayEigenvalues, LambertWOfTheTestIsRight) {
    for (int k = -3; k <= 3; ++k)
        for (Complex z : {Complex(-2, 0), Complex(0.5, 0), Complex(-0.1, 0.4), Complex(3, -1)}) {
            const Complex w = lambertW(k, z);
            EXPECT_LT(std::abs(w * std::exp(w) - z), 1e-12 * (1 + std::abs(z))) << k << " " << z;
        }
}

// x' = a x + b x(t - tau): the roots are a + W_k(b tau e^(-a tau)) / tau.
TEST(DelayEigenvalues, ScalarEquationMatchesLambertWBranches) {
    struct Case {
        double a, b, tau;
    };
    double worst = 0, worstResidual = 0;
    for (const Case c : {Case{-1, -2, 1}, Case{0.5, -1, 0.8}, Case{-1, 0.5, 0.1}, Case{0, -3, 0.05},
                         Case{2, -2.5, 0.3}}) {
        const LinearDelaySystem sys = scalar(c.a, c.b, c.tau);
        const DelayEigenResult r = rightmostEigenvalues(sys);
        ASSERT_TRUE(r.converged) << r.method;
        ASSERT_GE(r.eigenvalues.size(), 20) << r.method;
        // The exact roots, rightmost first.
        const Complex z = c.b * c.tau * std::exp(-c.a * c.tau);
        std::vector<Complex> exact;
        for (int k = -40; k <= 40; ++k) exact.push_back(c.a + lambertW(k, z) / c.tau);
        std::sort(exact.begin(), exact.end(),
                  [](Complex x, Complex y) { return x.real() > y.real(); });
        // Every reported root is one of them ...
        for (Eigen::Index i = 0; i < r.eigenvalues.size(); ++i) {
            double e = 0;
            Eigen::VectorXcd all = Eigen::Map<Eigen::VectorXcd>(exact.data(), exact.size());
            EXPECT_TRUE(contains(all, r.eigenvalues[i], 1e-10, &e))
                << "a=" << c.a << " b=" << c.b << " tau=" << c.tau << ": " << r.eigenvalues[i]
                << " is no root (nearest " << e << ")";
            worst = std::max(worst, e);
            worstResidual = std::max(worstResidual, characteristicResidual(sys, r.eigenvalues[i]));
        }
        // ... and the 20 rightmost exact roots are all reported.
        for (int i = 0; i < 20; ++i)
            EXPECT_TRUE(contains(r.eigenvalues, exact[i], 1e-10))
                << "a=" << c.a << " b=" << c.b << " tau=" << c.tau << ": missing " << exact[i];
        EXPECT_LT(r.maxResidual, 1e-12);
        std::printf(
            "[measured] x' = %g x + %g x(t - %g): %d roots, N = %d, max |error| vs "
            "Lambert W so far %.2e (relative)\n",
            c.a, c.b, c.tau, static_cast<int>(r.eigenvalues.size()), r.nodes, worst);
    }
    std::printf("[measured] scalar DDE: max relative error vs Lambert W %.2e, max residual %.2e\n",
                worst, worstResidual);
}

// The cap on the eigenproblem's size stops the doubling of N, and the report says the
// discretisation did not converge rather than pretending it did.
TEST(DelayEigenvalues, TheUnknownsCapStopsRefinementAndSaysSo) {
    const LinearDelaySystem sys = scalar(0.5, -1, 0.8);
    DelayEigenOptions tiny;
    tiny.maximumUnknowns = 20;  // d = 1: N = 16 (17 unknowns) is allowed, 32 is not
    const DelayEigenResult t = rightmostEigenvalues(sys, tiny);
    EXPECT_EQ(t.nodes, 16);
    EXPECT_FALSE(t.converged);
    EXPECT_NE(t.method.find("NOT converged: only N = 16 fits"), std::string::npos) << t.method;
    DelayEigenOptions some;
    some.maximumUnknowns = 40;  // N = 32 allowed, 64 not
    EXPECT_LE(rightmostEigenvalues(sys, some).nodes, 32);
}

TEST(DelayEigenvalues, WithoutDelayTheyAreTheMatrixEigenvalues) {
    LinearDelaySystem sys;
    sys.A0 = Eigen::MatrixXd::Zero(2, 2);
    sys.A0 << 0, 1, -4, -0.4;
    const DelayEigenResult r = rightmostEigenvalues(sys);
    ASSERT_EQ(r.eigenvalues.size(), 2);
    EXPECT_TRUE(contains(r.eigenvalues, Complex(-0.2, std::sqrt(4 - 0.04)), 1e-14));
    EXPECT_EQ(r.nodes, 0);
}

namespace {

// The stable region of the delayed PD pendulum: bounded by kp = mgl and the curve
// (kp, kd) = (I w^2 + mgl)(cos w tau, sin(w tau)/w) for w from 0 to where it crosses kp =
// mgl again. Returns that closed boundary as a polygon (empty when the region is empty).
std::vector<std::pair<double, double>> stableRegion(double I, double mgl, double tau) {
    std::vector<std::pair<double, double>> poly;
    for (int i = 1; i < 200000; ++i) {
        const double w = i * 1e-4 / tau;
        const double kp = (I * w * w + mgl) * std::cos(w * tau);
        const double kd = (I * w * w + mgl) * std::sin(w * tau) / w;
        if (kp < mgl) break;
        poly.push_back({kp, kd});
    }
    if (poly.size() < 3) return {};
    poly.insert(poly.begin(), {mgl, mgl * tau});  // w -> 0
    return poly;                                  // closed by the segment along kp = mgl
}

bool inside(const std::vector<std::pair<double, double>>& poly, double x, double y) {
    bool in = false;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const auto [xi, yi] = poly[i];
        const auto [xj, yj] = poly[j];
        if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
    }
    return in;
}

double distanceToBoundary(const std::vector<std::pair<double, double>>& poly, double x, double y,
                          double sx, double sy) {
    double best = 1e300;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const double ax = poly[j].first / sx, ay = poly[j].second / sy;
        const double bx = poly[i].first / sx, by = poly[i].second / sy;
        const double px = x / sx, py = y / sy;
        const double dx = bx - ax, dy = by - ay;
        const double len = dx * dx + dy * dy;
        const double t =
            len > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / len, 0.0, 1.0) : 0;
        best = std::min(best, std::hypot(px - ax - t * dx, py - ay - t * dy));
    }
    return best;
}

}  // namespace

// A rod (m = 1 kg, l = 1 m about its end: I = 1/3, mgl = m g l/2) balanced by delayed PD.
TEST(DelayEigenvalues, InvertedPendulumStableRegionMatchesTheBoundaryCurve) {
    const double I = 1.0 / 3.0, mgl = 9.80665 * 0.5, tau = 0.1;
    const auto poly = stableRegion(I, mgl, tau);
    ASSERT_FALSE(poly.empty());
    double kpMax = 0, kdMax = 0;
    for (const auto& [kp, kd] : poly) {
        kpMax = std::max(kpMax, kp);
        kdMax = std::max(kdMax, kd);
    }
    DelayEigenOptions o;
    o.count = 2;  // the verdict needs the rightmost root only
    int checked = 0, stableCount = 0;
    for (int i = 0; i <= 14; ++i)
        for (int j = 0; j <= 14; ++j) {
            const double kp = 0.5 * mgl + i * (1.2 * kpMax - 0.5 * mgl) / 14;
            const double kd = j * 1.2 * kdMax / 14;
            if (distanceToBoundary(poly, kp, kd, kpMax, kdMax) < 0.02) continue;
            const DelayEigenResult r =
                rightmostEigenvalues(invertedPendulum(I, mgl, kp, kd, tau), o);
            ASSERT_TRUE(r.converged) << r.method;
            double re = -1e300;
            for (Eigen::Index k = 0; k < r.eigenvalues.size(); ++k)
                re = std::max(re, r.eigenvalues[k].real());
            const bool stable = re < 0;
            EXPECT_EQ(stable, inside(poly, kp, kd))
                << "kp=" << kp << " kd=" << kd << ": rightmost Re " << re;
            ++checked;
            stableCount += stable;
        }
    std::printf(
        "[measured] delayed PD pendulum (tau = %g s): %d grid points, %d stable, every "
        "verdict as the boundary curve says\n",
        tau, checked, stableCount);
    EXPECT_GT(stableCount, 5);
}

TEST(DelayEigenvalues, InvertedPendulumOnTheCurveHasARootAtIOmega) {
    const double I = 1.0 / 3.0, mgl = 9.80665 * 0.5, tau = 0.1;
    double worst = 0;
    for (double w : {0.5, 2.0, 4.0, 6.0}) {
        const double kp = (I * w * w + mgl) * std::cos(w * tau);
        const double kd = (I * w * w + mgl) * std::sin(w * tau) / w;
        const DelayEigenResult r = rightmostEigenvalues(invertedPendulum(I, mgl, kp, kd, tau));
        ASSERT_TRUE(r.converged) << r.method;
        double e = 0;
        EXPECT_TRUE(contains(r.eigenvalues, Complex(0, w), 1e-10, &e)) << "w = " << w;
        worst = std::max(worst, e);
    }
    // On the line kp = mgl, lambda = 0 is a root.
    const DelayEigenResult r = rightmostEigenvalues(invertedPendulum(I, mgl, mgl, 0.3, tau));
    EXPECT_TRUE(contains(r.eigenvalues, Complex(0, 0), 1e-10));
    std::printf("[measured] delayed PD pendulum on its boundary: root at i*omega found to %.2e\n",
                worst);
}

TEST(DelayEigenvalues, InvertedPendulumCannotBeStabilisedPastTheCriticalDelay) {
    const double I = 1.0 / 3.0, mgl = 9.80665 * 0.5;
    const double critical = std::sqrt(2 * I / mgl);  // 0.369 s
    EXPECT_TRUE(stableRegion(I, mgl, 1.05 * critical).empty());
    DelayEigenOptions o;
    o.count = 2;
    double leastGrowth = 1e300;
    for (int i = 0; i <= 12; ++i)
        for (int j = 0; j <= 12; ++j) {
            const double kp = mgl * (1 + 0.1 * i), kd = 0.1 * mgl * j;
            const auto r =
                rightmostEigenvalues(invertedPendulum(I, mgl, kp, kd, 1.05 * critical), o);
            ASSERT_TRUE(r.converged) << r.method;
            double re = -1e300;
            for (Eigen::Index k = 0; k < r.eigenvalues.size(); ++k)
                re = std::max(re, r.eigenvalues[k].real());
            EXPECT_GT(re, 0) << "kp=" << kp << " kd=" << kd;
            leastGrowth = std::min(leastGrowth, re);
        }
    std::printf(
        "[measured] tau = 1.05 x sqrt(2I/mgl) = %.3f s: no gains stabilise (least "
        "growth rate on the grid %.3g 1/s)\n",
        1.05 * critical, leastGrowth);
}
