// Hit-and-run against distributions known in closed form: the uniform distribution on a
// triangle (a simplex: each coordinate's marginal is Beta(1, 2)) and on a box.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "sinew/analysis/PolytopeSampler.h"

using namespace sinew::analysis;

TEST(PolytopeSampler, UniformOnTheSimplexFromAVertex) {
    // x1 + x2 + x3 = 1, 0 <= x <= 1: the triangle. Started at the vertex (1, 0, 0).
    Eigen::MatrixXd A(1, 3);
    A << 1, 1, 1;
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(1), lb = Eigen::VectorXd::Zero(3),
                          ub = Eigen::VectorXd::Ones(3);
    Eigen::VectorXd start(3);
    start << 1, 0, 0;
    const int n = 20000;
    const PolytopeSamples s = samplePolytope(A, b, lb, ub, start, n);
    ASSERT_TRUE(s.error.empty()) << s.error;
    EXPECT_EQ(s.dimension, 2);
    for (int c = 0; c < n; ++c) {
        EXPECT_NEAR(s.x.col(c).sum(), 1.0, 1e-12);
        ASSERT_GE(s.x.col(c).minCoeff(), 0.0);
    }
    for (int i = 0; i < 3; ++i) {
        const Eigen::VectorXd xi = s.x.row(i).transpose();
        const double mean = xi.mean();
        const double var = (xi.array() - mean).square().mean();
        // Beta(1, 2): mean 1/3, variance 1/18; P(x < 1/2) = 1 - (1/2)^2 = 3/4.
        EXPECT_NEAR(mean, 1.0 / 3, 0.01) << i;
        EXPECT_NEAR(var, 1.0 / 18, 0.004) << i;
        const double below = (xi.array() < 0.5).cast<double>().mean();
        EXPECT_NEAR(below, 0.75, 0.015) << i;
    }
}

TEST(PolytopeSampler, UniformOnABoxAndTheSameSeedGivesTheSameSamples) {
    const Eigen::MatrixXd A(0, 2);
    const Eigen::VectorXd b(0);
    Eigen::VectorXd lb(2), ub(2), start(2);
    lb << -1, 2;
    ub << 3, 2.5;
    start << 0, 2.1;
    PolytopeSamplerOptions o;
    o.seed = 7;
    const PolytopeSamples s = samplePolytope(A, b, lb, ub, start, 20000, o);
    ASSERT_TRUE(s.error.empty());
    EXPECT_EQ(s.dimension, 2);
    EXPECT_NEAR(s.x.row(0).mean(), 1.0, 0.04);
    EXPECT_NEAR(s.x.row(1).mean(), 2.25, 0.005);
    EXPECT_EQ(samplePolytope(A, b, lb, ub, start, 20000, o).x, s.x);
    o.seed = 8;
    EXPECT_NE(samplePolytope(A, b, lb, ub, start, 20000, o).x, s.x);
}

TEST(PolytopeSampler, FixedVariablesStayAndAPointIsAPoint) {
    // x1 + x2 = 1 with x2 fixed at 0.25 by its bounds: P is one point.
    Eigen::MatrixXd A(1, 2);
    A << 1, 1;
    Eigen::VectorXd b(1), lb(2), ub(2), start(2);
    b << 1;
    lb << 0, 0.25;
    ub << 1, 0.25;
    start << 0.75, 0.25;
    const PolytopeSamples s = samplePolytope(A, b, lb, ub, start, 10);
    ASSERT_TRUE(s.error.empty());
    EXPECT_EQ(s.dimension, 0);
    for (int c = 0; c < 10; ++c) EXPECT_EQ(s.x.col(c), start);
}

TEST(PolytopeSampler, BadStartsAndUnboundedSetsAreRefused) {
    Eigen::MatrixXd A(1, 2);
    A << 1, 1;
    Eigen::VectorXd b(1), lb(2), ub(2), start(2);
    b << 1;
    lb << 0, 0;
    ub << 1, 1;
    start << 0.5, 0.6;  // off the plane
    EXPECT_NE(samplePolytope(A, b, lb, ub, start, 5).error.find("A x = b"), std::string::npos);
    start << 1.5, -0.5;  // outside the bounds
    EXPECT_NE(samplePolytope(A, b, lb, ub, start, 5).error.find("outside"), std::string::npos);
    start << 0.5, 0.5;
    ub[1] = INFINITY;
    EXPECT_NE(samplePolytope(A, b, lb, ub, start, 5).error.find("infinite"), std::string::npos);
    EXPECT_FALSE(samplePolytope(A, b, lb.head(1), ub, start, 5).error.empty());
}
