// DOF chains: any mix of translations and rotations, each axis in the frame made by the
// DOFs before it; inertia with products and an off-origin COM.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "TestModels.h"
#include "sinew/dynamics/Simulation.h"

using namespace sinew;
using namespace sinew::dynamics;
using namespace sinew::testing;

namespace {

Eigen::Matrix3d R(const Eigen::Vector3d& axis, double angle) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Global position of a point p fixed in body b, from the snapshot's pose.
Eigen::Vector3d pointInGround(const Simulation& sim, int b, const Eigen::Vector3d& p) {
    const auto snap = sim.snapshot();
    return snap.bodies[b].origin + snap.bodies[b].rotation * p;
}

}  // namespace

TEST(DofChain, TranslationsThenRotation) {
    model::Model m;
    auto b = body("slider", model::kGround, {0.1, 0.2, 0.3}, 1.0, {0, 0, 0}, inertia6(1, 1, 1));
    b.dofs = {trans("tx", {1, 0, 0}, 0.4), trans("ty", {0, 1, 0}, -0.7),
              rot("rz", {0, 0, 1}, 0.6)};
    m.bodies.push_back(b);
    Simulation sim(m);
    const Eigen::Vector3d p(0.5, -0.2, 0.9);
    const Eigen::Vector3d expected =
        Eigen::Vector3d(0.1, 0.2, 0.3) + Eigen::Vector3d(0.4, -0.7, 0) + R({0, 0, 1}, 0.6) * p;
    EXPECT_LT((pointInGround(sim, 0, p) - expected).norm(), 1e-14);
}

TEST(DofChain, ThreeRotationsAreIntrinsic) {
    model::Model m;
    auto b = body("ball", model::kGround, {0, 1, 0}, 1.0, {0, 0, 0}, inertia6(1, 1, 1));
    b.dofs = {rot("rx", {1, 0, 0}, 0.3), rot("ry", {0, 1, 0}, -0.5), rot("rz", {0, 0, 1}, 1.1)};
    m.bodies.push_back(b);
    Simulation sim(m);
    const Eigen::Vector3d p(0.2, 0.3, -0.4);
    // Each axis in the frame made by the DOFs before it: R = Rx(a) Ry(b) Rz(c).
    const Eigen::Vector3d expected = Eigen::Vector3d(0, 1, 0) + R({1, 0, 0}, 0.3) *
                                                                    R({0, 1, 0}, -0.5) *
                                                                    R({0, 0, 1}, 1.1) * p;
    EXPECT_LT((pointInGround(sim, 0, p) - expected).norm(), 1e-14);
}

TEST(DofChain, RotationThenTranslationAlongAnObliqueAxis) {
    // rz first, then a slide along (1,1,0) (normalised) of the rotated frame; the body is
    // listed before its parent.
    model::Model m;
    auto child = body("child", 1, {0, 0.5, 0}, 1.0, {0, 0, 0}, inertia6(1, 1, 1));
    child.dofs = {rot("crz", {0, 0, 1}, 0.4), trans("cs", {1, 1, 0}, 0.3),
                  rot("cry", {0, 1, 0}, 0.2)};
    auto parent = body("parent", model::kGround, {1, 0, 0}, 1.0, {0, 0, 0}, inertia6(1, 1, 1));
    parent.dofs = {rot("prx", {1, 0, 0}, -0.3)};
    m.bodies = {child, parent};
    Simulation sim(m);
    EXPECT_EQ(sim.dofName(0), "crz");  // state order = file order
    EXPECT_EQ(sim.dofName(3), "prx");
    const Eigen::Vector3d p(0.1, 0.2, 0.3);
    const Eigen::Vector3d a = Eigen::Vector3d(1, 1, 0).normalized();
    const Eigen::Matrix3d Rp = R({1, 0, 0}, -0.3);
    const Eigen::Vector3d expected =
        Eigen::Vector3d(1, 0, 0) +
        Rp * (Eigen::Vector3d(0, 0.5, 0) +
              R({0, 0, 1}, 0.4) * (0.3 * a + R({0, 1, 0}, 0.2) * p));
    EXPECT_LT((pointInGround(sim, 0, p) - expected).norm(), 1e-14);
}

TEST(DofChain, WeldedBodyFollowsItsParent) {
    model::Model m;
    auto parent = body("parent", model::kGround, {0, 0, 0}, 1.0, {0, 0, 0}, inertia6(1, 1, 1));
    parent.dofs = {rot("prz", {0, 0, 1}, M_PI / 2)};
    auto welded = body("welded", 0, {1, 0, 0}, 2.0, {0, 0, 0}, inertia6(1, 1, 1));
    m.bodies = {parent, welded};
    Simulation sim(m);
    EXPECT_EQ(sim.dofCount(), 1);
    EXPECT_LT((pointInGround(sim, 1, {0, 0, 0}) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
    // The welded mass counts: M = I_parent,zz + I_welded,zz + m_w * 1^2.
    EXPECT_NEAR(sim.massMatrix()(0, 0), 1 + 1 + 2.0, 1e-14);
}

TEST(DofChain, MassMatrixWithProductsOfInertiaAndOffsetCom) {
    // A free-ish body: tx, ty, then rx, ry, rz, with a full inertia tensor about an off-origin
    // COM. Hand computation: M = m Jv^T Jv + Jw^T (R I_c R^T) Jw, with Jv the COM velocity
    // and Jw the angular velocity per unit rate of each DOF.
    const double mass = 2.5;
    const Eigen::Vector3d com(0.1, -0.3, 0.2);
    const auto I6 = inertia6(0.40, 0.50, 0.60, 0.05, -0.03, 0.02);  // xx yy zz xy yz xz
    model::Model m;
    auto b = body("b", model::kGround, {0, 0, 0}, mass, com, I6);
    const double q[5] = {0.2, -0.1, 0.7, -0.4, 0.9};
    b.dofs = {trans("tx", {1, 0, 0}, q[0]), trans("ty", {0, 1, 0}, q[1]),
              rot("rx", {1, 0, 0}, q[2]), rot("ry", {0, 1, 0}, q[3]), rot("rz", {0, 0, 1}, q[4])};
    m.bodies.push_back(b);
    Simulation sim(m);

    Eigen::Matrix3d Ic;
    Ic << I6[0], I6[3], I6[5], I6[3], I6[1], I6[4], I6[5], I6[4], I6[2];
    const Eigen::Matrix3d R1 = R({1, 0, 0}, q[2]);
    const Eigen::Matrix3d R2 = R1 * R({0, 1, 0}, q[3]);
    const Eigen::Matrix3d Rb = R2 * R({0, 0, 1}, q[4]);
    const Eigen::Vector3d c = Rb * com;  // COM relative to the rotation centre, ground axes
    Eigen::Matrix<double, 3, 5> Jv = Eigen::Matrix<double, 3, 5>::Zero();
    Eigen::Matrix<double, 3, 5> Jw = Eigen::Matrix<double, 3, 5>::Zero();
    Jv.col(0) = Eigen::Vector3d::UnitX();
    Jv.col(1) = Eigen::Vector3d::UnitY();
    const Eigen::Vector3d w[3] = {Eigen::Vector3d::UnitX(), R1 * Eigen::Vector3d::UnitY(),
                                  R2 * Eigen::Vector3d::UnitZ()};
    for (int k = 0; k < 3; ++k) {
        Jw.col(2 + k) = w[k];
        Jv.col(2 + k) = w[k].cross(c);
    }
    const Eigen::Matrix<double, 5, 5> expected =
        mass * Jv.transpose() * Jv + Jw.transpose() * (Rb * Ic * Rb.transpose()) * Jw;
    const Eigen::MatrixXd M = sim.massMatrix();
    ASSERT_EQ(M.rows(), 5);
    EXPECT_LT((M - expected).cwiseAbs().maxCoeff(), 1e-13) << M << "\n\n" << expected;

    // The snapshot reports the inertia about the COM in body axes, as given.
    EXPECT_LT((sim.snapshot().bodies[0].inertia - Ic).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((sim.snapshot().bodies[0].centerOfMass - (Eigen::Vector3d(q[0], q[1], 0) + c)).norm(),
              1e-14);
}

TEST(DofChain, ImpossibleInertiaIsAnError) {
    model::Model m;
    auto b = body("b", model::kGround, {0, 0, 0}, 1, {0, 0, 0}, inertia6(1, 1, 5));
    b.dofs = {rot("r", {0, 0, 1})};
    m.bodies.push_back(b);
    try {
        Simulation sim(m);
        FAIL() << "expected an error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("'b'"), std::string::npos) << e.what();
    }
}

// A locked DOF is built into the fixed frames beside its neighbours instead of being a
// mobilizer. Every lock pattern must give the free chain's poses, its mass matrix and
// gravity forces restricted to the unlocked DOFs, its moment arms, and the accelerations
// of the free chain's equations with the locked rows and columns struck out.
TEST(DofChain, LockedDofsFoldIntoTheFixedFramesExactly) {
    model::Model m;
    auto parent = body("parent", model::kGround, {0.1, 0.2, -0.1}, 1.3, {0.05, 0.3, -0.02},
                       inertia6(0.02, 0.03, 0.04, 0.004, -0.003, 0.002));
    parent.dofs = {trans("ptx", {1, 0, 0}, 0.3), rot("prz", {0, 0, 1}, 0.5),
                   trans("pty", {0, 1, 0}, -0.2), rot("prx", {1, 0, 0}, 0.4)};
    auto child = body("child", 0, {0, 0.4, 0}, 0.7, {0.02, 0.15, 0.01},
                      inertia6(0.01, 0.005, 0.012, 0.001, 0.0005, -0.0008));
    child.dofs = {rot("cry", {0, 1, 0}, 0.7), trans("cs", {1, 1, 0}, 0.1)};
    m.bodies = {parent, child};
    addStandardCurves(m);
    m.neurons.push_back(neuron("n", 0.4));
    m.muscles.push_back(zajac("m", 0, 50, 0.3,
                              {model::PathPoint{model::kGround, {0.3, -0.2, 0.1}, 0},
                               model::PathPoint{0, {0.05, 0.2, 0.03}, 0},
                               model::PathPoint{1, {0.02, 0.25, -0.04}, 0}}));

    const Simulation free(m);
    const int n = free.dofCount();
    ASSERT_EQ(n, 6);
    const Eigen::MatrixXd M = free.massMatrix();
    const Eigen::VectorXd g = free.gravityForces();
    const Eigen::VectorXd f = M * free.accelerations();  // all generalised forces at rest
    const Eigen::VectorXd r = free.muscleState(0).momentArms;
    const Snapshot pose = free.snapshot();

    for (int pattern = 1; pattern < (1 << n); ++pattern) {
        model::Model locked = m;
        int k = 0;
        for (auto& b : locked.bodies)
            for (auto& d : b.dofs) d.locked = (pattern >> k++) & 1;
        const Simulation sim(locked);
        const std::vector<int> u = sim.unlockedDofs();
        SCOPED_TRACE("lock pattern " + std::to_string(pattern));
        ASSERT_EQ(static_cast<int>(u.size()), n - __builtin_popcount(pattern));

        const Snapshot s = sim.snapshot();
        for (size_t b = 0; b < s.bodies.size(); ++b) {
            EXPECT_LT((s.bodies[b].origin - pose.bodies[b].origin).norm(), 1e-14);
            EXPECT_LT((s.bodies[b].rotation - pose.bodies[b].rotation).norm(), 1e-14);
            EXPECT_LT((s.bodies[b].jointLocation - pose.bodies[b].jointLocation).norm(), 1e-14);
        }
        EXPECT_NEAR(s.muscles[0].force, pose.muscles[0].force, 1e-12);
        for (int i = 0; i < n; ++i) EXPECT_EQ(sim.position(i), free.position(i));

        const Eigen::Index nu = static_cast<Eigen::Index>(u.size());
        Eigen::MatrixXd Muu(nu, nu);
        Eigen::VectorXd gu(nu), fu(nu), ru(nu);
        for (Eigen::Index a = 0; a < nu; ++a) {
            gu[a] = g[u[a]];
            fu[a] = f[u[a]];
            ru[a] = r[u[a]];
            for (Eigen::Index b = 0; b < nu; ++b) Muu(a, b) = M(u[a], u[b]);
        }
        if (nu == 0) continue;
        EXPECT_LT((sim.massMatrix() - Muu).cwiseAbs().maxCoeff(), 1e-13);
        EXPECT_LT((sim.gravityForces() - gu).cwiseAbs().maxCoeff(), 1e-13);
        EXPECT_LT((sim.muscleState(0).momentArms - ru).cwiseAbs().maxCoeff(), 1e-13);
        const Eigen::VectorXd expected = Muu.ldlt().solve(fu);
        const Eigen::VectorXd a = sim.accelerations();
        for (Eigen::Index i = 0; i < nu; ++i) EXPECT_NEAR(a[u[i]], expected[i], 1e-11);
        for (int i = 0; i < n; ++i)
            if (sim.isLocked(i)) {
                EXPECT_EQ(a[i], 0.0);
            }
    }
}
