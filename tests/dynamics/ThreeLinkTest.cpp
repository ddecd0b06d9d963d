// Three-link pendulum on a locked six-DOF base, without muscles.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "TestModels.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"

using namespace sinew;
using namespace sinew::dynamics;
using sinew::testing::kG;
using sinew::testing::ThreeLinkSpec;

namespace {

double totalEnergy(const Simulation& sim) { return sim.kineticEnergy() + sim.potentialEnergy(); }

double deg(double d) { return d * M_PI / 180; }

}  // namespace

TEST(ThreeLink, StateOrderAndLocks) {
    Simulation sim(sinew::testing::threeLink(0.1, 0.2, 0.3));
    ASSERT_EQ(sim.dofCount(), 9);
    EXPECT_EQ(sim.dofName(0), "base1tx");
    EXPECT_EQ(sim.dofName(8), "link3rz");
    EXPECT_EQ(sim.findDof("LINK2RZ"), 7);
    EXPECT_EQ(sim.findDof("nope"), -1);
    EXPECT_TRUE(sim.isRotation(3));
    EXPECT_FALSE(sim.isRotation(0));
    for (int i = 0; i < 6; ++i) EXPECT_TRUE(sim.isLocked(i));
    EXPECT_EQ(sim.unlockedDofs(), (std::vector<int>{6, 7, 8}));
    EXPECT_DOUBLE_EQ(sim.position(8), 0.3);
    EXPECT_EQ(sim.massMatrix().rows(), 3);
}

TEST(ThreeLink, EnergyConservedAndLockedBaseStill) {
    auto m = sinew::testing::threeLink(deg(20), deg(20), deg(20));
    m.bodies[0].dofs[0].position = 0.05;  // a locked base away from the origin
    m.bodies[0].dofs[5].position = 0.1;
    Simulation sim(m);
    const double e0 = totalEnergy(sim);
    SimulationSettings set;
    set.duration = 3;
    set.accuracy = 1e-8;
    double worst = 0, baseMotion = 0;
    const auto result = Simulator(set).run(sim, nullptr, [&](const Sample& s) {
        worst = std::max(worst, std::abs(totalEnergy(sim) - e0));
        baseMotion = std::max({baseMotion, std::abs(s.positions[0] - 0.05),
                               std::abs(s.positions[5] - 0.1)});
        for (int i = 1; i < 5; ++i) baseMotion = std::max(baseMotion, std::abs(s.positions[i]));
        for (int i = 0; i < 6; ++i) baseMotion = std::max(baseMotion, std::abs(s.velocities[i]));
    });
    ASSERT_EQ(result.status, RunStatus::Completed) << result.message;
    // The links really moved (chaotic triple pendulum), the base did not.
    EXPECT_GT(std::abs(result.samples.back().positions[6] - deg(20)), 0.1);
    EXPECT_EQ(baseMotion, 0.0);
    // Scale: the potential energy swing of the whole chain.
    const ThreeLinkSpec s;
    const double scale = 3 * s.mass * kG * 3 * s.length;
    std::cout << "[measured] three-link energy drift over 3 s: " << worst / scale
              << " of m g h (accuracy 1e-8)\n";
    EXPECT_LT(worst / scale, 1e-6);
}

TEST(ThreeLink, GravityForcesMatchHandDerivation) {
    const double q[3] = {deg(20), deg(-35), deg(50)};
    const ThreeLinkSpec s;
    Simulation sim(sinew::testing::threeLink(q[0], q[1], q[2], s));
    // Link j (0-based) points along (-sin phi_j, cos phi_j), phi_j = q_0 + ... + q_j.
    // Height of its COM: sum_{k<j} L cos phi_k + c cos phi_j.  G_i = -dV/dq_i
    //   = m g sum_{j>=i} ( sum_{i<=k<j} L sin phi_k + c sin phi_j ).
    double phi[3];
    phi[0] = q[0];
    phi[1] = phi[0] + q[1];
    phi[2] = phi[1] + q[2];
    Eigen::Vector3d expected;
    for (int i = 0; i < 3; ++i) {
        double g = 0;
        for (int j = i; j < 3; ++j) {
            double dh = s.com * std::sin(phi[j]);
            for (int k = i; k < j; ++k) dh += s.length * std::sin(phi[k]);
            g += s.mass * kG * dh;
        }
        expected[i] = g;
    }
    const Eigen::VectorXd G = sim.gravityForces();
    ASSERT_EQ(G.size(), 3);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(G[i], expected[i], 1e-12) << i;
    // And at rest the accelerations are M^-1 G.
    const Eigen::VectorXd udot = sim.accelerations();
    const Eigen::VectorXd fromM = sim.massMatrix().ldlt().solve(G);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(udot[6 + i], fromM[i], 1e-10);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(udot[i], 0.0);
}

TEST(ThreeLink, MassMatrixMatchesHandDerivation) {
    const double q[3] = {deg(10), deg(30), deg(-40)};
    const ThreeLinkSpec s;
    Simulation sim(sinew::testing::threeLink(q[0], q[1], q[2], s));
    // Planar chain: M_ab = sum_j [ m (J_a^j . J_b^j) + Izz ] over links j >= max(a, b), with
    // J_a^j the COM velocity of link j per unit rate of joint a.
    double phi[3] = {q[0], q[0] + q[1], q[0] + q[1] + q[2]};
    auto jac = [&](int a, int j) {  // d(COM_j)/dq_a, j >= a
        Eigen::Vector2d v(0, 0);
        for (int k = a; k < j; ++k) v += s.length * Eigen::Vector2d(-std::cos(phi[k]), -std::sin(phi[k]));
        v += s.com * Eigen::Vector2d(-std::cos(phi[j]), -std::sin(phi[j]));
        return v;
    };
    Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            for (int j = std::max(a, b); j < 3; ++j)
                expected(a, b) += s.mass * jac(a, j).dot(jac(b, j)) + s.izz();
    const Eigen::MatrixXd M = sim.massMatrix();
    EXPECT_LT((M - expected).cwiseAbs().maxCoeff(), 1e-14) << M << "\n\n" << expected;
}

TEST(ThreeLink, LockAndUnlockWithoutReloading) {
    Simulation sim(sinew::testing::threeLink(deg(20), deg(20), deg(20)));
    const int l2 = sim.findDof("link2rz");
    sim.setLocked(l2, true);
    EXPECT_TRUE(sim.isLocked(l2));
    EXPECT_EQ(sim.unlockedDofs(), (std::vector<int>{6, 8}));
    EXPECT_EQ(sim.massMatrix().rows(), 2);
    SimulationSettings set;
    set.duration = 0.2;
    auto r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    EXPECT_EQ(sim.position(l2), deg(20));  // held exactly
    EXPECT_EQ(sim.velocity(l2), 0.0);
    EXPECT_GT(std::abs(sim.position(6) - deg(20)), 1e-3);  // the others fell

    sim.setLocked(l2, false);
    r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    const double moved = sim.position(l2);
    EXPECT_GT(std::abs(moved - deg(20)), 1e-3);
    EXPECT_NE(sim.velocity(l2), 0.0);

    sim.setLocked(l2, true);  // re-locked where it is now
    EXPECT_EQ(sim.velocity(l2), 0.0);
    r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    EXPECT_EQ(sim.position(l2), moved);
    EXPECT_EQ(sim.velocity(l2), 0.0);
    EXPECT_EQ(sim.accelerations()[l2], 0.0);

    // Unlocking a base DOF makes it move under gravity (free fall of the whole chain in y).
    sim.setLocked(1, false);
    r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    EXPECT_LT(sim.position(1), -0.05);
}

// Locking rebuilds the Simbody system; everything else about the state carries over.
TEST(ThreeLink, LockingKeepsTheRestOfTheState) {
    Simulation sim(sinew::testing::threeLinkMuscles(deg(20), deg(-10), deg(30)));
    sim.setNeuronSynapse(3, 0.6);
    SimulationSettings set;
    set.duration = 0.1;
    ASSERT_EQ(Simulator(set).run(sim).status, RunStatus::Completed);
    const int l2 = sim.findDof("link2rz");
    std::vector<double> q, u;
    for (int i = 0; i < sim.dofCount(); ++i) {
        q.push_back(sim.position(i));
        u.push_back(sim.velocity(i));
    }
    const double t = sim.time();
    ASSERT_NE(u[l2], 0.0);
    sim.setLocked(l2, true);
    EXPECT_EQ(sim.time(), t);
    EXPECT_EQ(sim.neuronSynapse(3), 0.6);
    EXPECT_EQ(sim.activation(3), 0.6);
    for (int i = 0; i < sim.dofCount(); ++i) {
        EXPECT_EQ(sim.position(i), q[i]) << sim.dofName(i);
        EXPECT_EQ(sim.velocity(i), i == l2 ? 0.0 : u[i]) << sim.dofName(i);
    }
    sim.setLocked(l2, false);
    EXPECT_EQ(sim.position(l2), q[l2]);
    EXPECT_EQ(sim.velocity(l2), 0.0);  // unlocked from rest
    EXPECT_EQ(sim.velocity(6), u[6]);
}

TEST(ThreeLink, SetPositionOfLockedDofMovesTheLock) {
    Simulation sim(sinew::testing::threeLink(0, 0, 0));
    sim.setPosition(0, 0.2);  // base1tx, locked
    EXPECT_EQ(sim.position(0), 0.2);
    SimulationSettings set;
    set.duration = 0.05;
    ASSERT_EQ(Simulator(set).run(sim).status, RunStatus::Completed);
    EXPECT_EQ(sim.position(0), 0.2);
    sim.setVelocity(0, 3.0);  // ignored: a locked DOF has zero velocity
    EXPECT_EQ(sim.velocity(0), 0.0);
    const auto snap = sim.snapshot();
    EXPECT_NEAR(snap.bodies[1].origin.x(), 0.2, 1e-15);
}

TEST(ThreeLink, ResetToInitialState) {
    Simulation sim(sinew::testing::threeLink(deg(20), deg(20), deg(20)));
    sim.setPosition(7, deg(5));
    sim.saveInitialState();
    SimulationSettings set;
    set.duration = 0.3;
    ASSERT_EQ(Simulator(set).run(sim).status, RunStatus::Completed);
    EXPECT_NEAR(sim.time(), 0.3, 1e-12);
    sim.setLocked(8, true);
    sim.resetToInitialState();
    EXPECT_EQ(sim.time(), 0.0);
    EXPECT_EQ(sim.position(7), deg(5));
    EXPECT_EQ(sim.velocity(6), 0.0);
    EXPECT_FALSE(sim.isLocked(8));
}

TEST(ThreeLink, SnapshotPosesAndJoints) {
    const ThreeLinkSpec s;
    Simulation sim(sinew::testing::threeLink(deg(90), 0, 0, s));
    const Snapshot snap = sim.snapshot();
    ASSERT_EQ(snap.bodies.size(), 4u);
    EXPECT_EQ(snap.bodies[1].parent, "base");
    EXPECT_EQ(snap.bodies[0].parent, "ground");
    // Link 1 turned 90 deg about z: its +y axis points along -x.
    EXPECT_NEAR(snap.bodies[2].origin.x(), -s.length, 1e-14);
    EXPECT_NEAR(snap.bodies[2].origin.y(), 0, 1e-14);
    EXPECT_NEAR(snap.bodies[3].jointLocation.x(), -2 * s.length, 1e-14);
    EXPECT_NEAR(snap.bodies[1].centerOfMass.x(), -s.com, 1e-14);
    EXPECT_NEAR(snap.bodies[1].rotation(0, 1), -1, 1e-14);
    ASSERT_EQ(snap.bodies[1].childJointLocations.size(), 1u);
    EXPECT_NEAR(snap.bodies[1].childJointLocations[0].x(), -s.length, 1e-14);
    EXPECT_NEAR(snap.bodies[1].inertia(0, 0), s.izz(), 1e-18);
    EXPECT_EQ(snap.muscles.size(), 0u);
}
