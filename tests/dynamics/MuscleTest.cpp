// Zajac muscles on the three-link pendulum: force law, moment arms, activation, the QP rows.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "TestModels.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"

using namespace sinew;
using namespace sinew::dynamics;
using namespace sinew::testing;

namespace {

double deg(double d) { return d * M_PI / 180; }

double muscleLength(Simulation& sim, int muscle) { return sim.muscleState(muscle).length; }

}  // namespace

TEST(Muscles, ForceAtInitialStateMatchesTheForceLawByHand) {
    const ThreeLinkSpec s;
    const double q1 = deg(20);
    Simulation sim(threeLinkMuscles(q1, deg(10), deg(-15), 0.11, s));
    ASSERT_EQ(sim.muscleCount(), 10);
    const model::Model& m = sim.model();
    // MuscleLink1B: base (0.03, 0, 0) to link1 (0.03, 0.12, 0); link1 turned q1 about z.
    const Eigen::Vector2d a(0.03, 0);
    const Eigen::Vector2d b(0.03 * std::cos(q1) - 0.12 * std::sin(q1),
                            0.03 * std::sin(q1) + 0.12 * std::cos(q1));
    const double L = (b - a).norm();
    const auto& mu = m.muscles[1];
    ASSERT_EQ(mu.name, "MuscleLink1B");
    const double lf = (L - 0.01) / 0.11;
    const double afl = m.splines[0].curve.value(lf), pfl = m.splines[1].curve.value(lf);
    const double fv = m.splines[2].curve.value(0.0);
    const double F = 80 * (afl * fv * 0.11 + pfl);  // at rest: no damping term
    const MuscleState st = sim.muscleState(1);
    EXPECT_NEAR(st.length, L, 1e-15);
    EXPECT_EQ(st.velocity, 0.0);
    EXPECT_NEAR(st.normalizedFiberLength, lf, 1e-14);
    EXPECT_NEAR(st.afl, afl, 1e-15);
    EXPECT_NEAR(st.pfl, pfl, 1e-15);
    EXPECT_DOUBLE_EQ(st.fv, 1.0);
    EXPECT_DOUBLE_EQ(st.activation, 0.11);
    EXPECT_NEAR(st.force, F, 1e-12);
    std::cout << "[measured] MuscleLink1B at q1 = 20 deg: L = " << L << ", F = " << st.force
              << " N (hand " << F << ")\n";
    // The snapshot agrees.
    const Snapshot snap = sim.snapshot();
    EXPECT_NEAR(snap.muscles[1].force, F, 1e-12);
    ASSERT_EQ(snap.muscles[1].path.size(), 2u);
    EXPECT_NEAR(snap.muscles[1].path[1].x(), b.x(), 1e-15);
    EXPECT_EQ(snap.muscles[1].maxForce, 80);
    EXPECT_EQ(snap.muscles[7].path.size(), 3u);
}

TEST(Muscles, VelocityEntersTheForceLaw) {
    Simulation sim(threeLinkMuscles(deg(20), deg(20), deg(20)));
    sim.setVelocity(6, 1.5);
    const MuscleState st = sim.muscleState(1);  // extensor of joint 1, turning +z shortens? check sign
    // dL/dt = -(moment arm) * qdot for the only DOF it crosses.
    EXPECT_NEAR(st.velocity, -st.momentArms[0] * 1.5, 1e-14);
    const model::Model& m = sim.model();
    const double vmax = 0.11 / 0.1;
    const double lf = st.normalizedFiberLength;
    const double expected = 80 * (m.splines[0].curve.value(lf) *
                                      m.splines[2].curve.value(st.velocity / vmax) * 0.11 +
                                  m.splines[1].curve.value(lf) + 1e-4 * st.velocity / vmax);
    EXPECT_NEAR(st.force, expected, 1e-12);
}

TEST(Muscles, MomentArmsMatchFiniteDifferences) {
    Simulation sim(threeLinkMuscles(deg(20), deg(-30), deg(45)));
    const auto free = sim.unlockedDofs();
    ASSERT_EQ(free.size(), 3u);
    const double h = 1e-5;
    double worst = 0;
    for (int mu = 0; mu < sim.muscleCount(); ++mu) {
        const Eigen::VectorXd r = sim.muscleState(mu).momentArms;
        ASSERT_EQ(r.size(), 3);
        for (size_t k = 0; k < free.size(); ++k) {
            const int d = free[k];
            const double q = sim.position(d);
            sim.setPosition(d, q + h);
            const double lp = muscleLength(sim, mu);
            sim.setPosition(d, q - h);
            const double lm = muscleLength(sim, mu);
            sim.setPosition(d, q);
            const double fd = -(lp - lm) / (2 * h);
            worst = std::max(worst, std::abs(fd - r[k]));
            EXPECT_NEAR(r[k], fd, 1e-6) << sim.model().muscles[mu].name << " " << sim.dofName(d);
        }
    }
    std::cout << "[measured] moment arms vs central differences (h = 1e-5): max error " << worst
              << " m\n";
    // Mono-articular muscles do not cross the other joints.
    const Eigen::VectorXd r1 = sim.muscleState(0).momentArms;
    EXPECT_EQ(r1[1], 0.0);
    EXPECT_EQ(r1[2], 0.0);
    const Eigen::VectorXd r12 = sim.muscleState(6).momentArms;  // MuscleLink12A
    EXPECT_NE(r12[0], 0.0);
    EXPECT_NE(r12[1], 0.0);
    EXPECT_EQ(r12[2], 0.0);
}

// A DOF above both ends of a muscle moves them alike: exactly no moment arm, not the
// rounding noise of J^T F (which would make the equilibration's constraint matrix dense).
TEST(Muscles, MomentArmsAboutDofsAMuscleDoesNotSpanAreExactlyZero) {
    Simulation sim(threeLinkMuscles(deg(23), deg(-41), deg(67)));
    for (int base = 0; base < 6; ++base) sim.setLocked(base, false);
    sim.setPosition(3, 0.3);
    sim.setPosition(5, -0.7);
    ASSERT_EQ(sim.unlockedDofs().size(), 9u);
    const auto arms = [&](const char* muscle) {
        for (int i = 0; i < sim.muscleCount(); ++i)
            if (sim.model().muscles[i].name == muscle) return sim.muscleState(i).momentArms;
        ADD_FAILURE() << muscle;
        return Eigen::VectorXd();
    };
    const Eigen::VectorXd r3 = arms("MuscleLink3A"), r23 = arms("MuscleLink23B"),
                          r1 = arms("MuscleLink1B");
    for (int d = 0; d < 8; ++d) EXPECT_EQ(r3[d], 0.0) << sim.dofName(d);
    EXPECT_NE(r3[8], 0.0);
    for (int d = 0; d < 7; ++d) EXPECT_EQ(r23[d], 0.0) << sim.dofName(d);
    EXPECT_NE(r23[7], 0.0);
    EXPECT_NE(r23[8], 0.0);
    for (int d = 0; d < 6; ++d) EXPECT_EQ(r1[d], 0.0) << sim.dofName(d);
    EXPECT_NE(r1[6], 0.0);
    EXPECT_EQ(r1[7], 0.0);
}

TEST(Muscles, MomentArmsOnlyForUnlockedDofs) {
    Simulation sim(threeLinkMuscles(deg(20), deg(20), deg(20)));
    sim.setLocked(7, true);
    EXPECT_EQ(sim.muscleState(0).momentArms.size(), 2);
    EXPECT_EQ(sim.accelerationPerUnitForce().rows(), 2);
    EXPECT_EQ(sim.accelerationPerUnitForce().cols(), 10);
}

TEST(Muscles, SynapseSetsActivationThroughOutputBounds) {
    Simulation sim(threeLinkMuscles(deg(20), deg(20), deg(20)));
    const int n = sim.model().muscles[2].neuron;
    EXPECT_DOUBLE_EQ(sim.neuronSynapse(n), 0.11);
    const Eigen::VectorXd before = sim.accelerations();
    sim.setNeuronSynapse(n, 1.7);  // saturates at OutputBounds' upper 1
    EXPECT_DOUBLE_EQ(sim.neuronSynapse(n), 1.7);
    EXPECT_DOUBLE_EQ(sim.activation(2), 1.0);
    EXPECT_DOUBLE_EQ(sim.muscleState(2).activation, 1.0);
    const Eigen::VectorXd after = sim.accelerations();  // cached dynamics invalidated
    EXPECT_GT((after - before).norm(), 1.0);
    sim.setNeuronSynapse(n, -3);
    EXPECT_DOUBLE_EQ(sim.activation(2), 0.0);
    EXPECT_THROW(sim.setNeuronSynapse(99, 0.5), std::out_of_range);
}

TEST(Muscles, AeqRowsAreConsistentWithSimbodyAccelerations) {
    Simulation sim(threeLinkMuscles(deg(20), deg(20), deg(20)));
    sim.setVelocity(6, 0.3);  // velocities too: they stay in udot_u(0)
    sim.setVelocity(8, -0.2);
    const auto free = sim.unlockedDofs();
    auto forces = [&] {
        Eigen::VectorXd F(sim.muscleCount());
        for (int i = 0; i < sim.muscleCount(); ++i) F[i] = sim.muscleState(i).force;
        return F;
    };
    auto udotFree = [&] {
        const Eigen::VectorXd a = sim.accelerations();
        Eigen::VectorXd out(static_cast<Eigen::Index>(free.size()));
        for (size_t i = 0; i < free.size(); ++i) out[i] = a[free[i]];
        return out;
    };
    const Eigen::MatrixXd Aeq = sim.accelerationPerUnitForce();
    const Eigen::VectorXd F0 = forces();
    const Eigen::VectorXd udot0 = udotFree() - Aeq * F0;  // beq = -udot0
    // New synapses: different forces, same posture and velocities.
    for (int n = 0; n < static_cast<int>(sim.model().neurons.size()); ++n)
        sim.setNeuronSynapse(n, 0.05 + 0.09 * n);
    const Eigen::VectorXd F1 = forces();
    EXPECT_GT((F1 - F0).norm(), 10.0);
    const Eigen::VectorXd predicted = Aeq * F1 + udot0;
    const Eigen::VectorXd simbody = udotFree();
    const double err = (predicted - simbody).cwiseAbs().maxCoeff();
    std::cout << "[measured] Aeq*F + udot(0) vs Simbody udot: max error " << err << " (|udot| "
              << simbody.cwiseAbs().maxCoeff() << ")\n";
    EXPECT_LT(err, 1e-10);
    // Aeq = M_uu^-1 * moment arms.
    Eigen::MatrixXd R(free.size(), sim.muscleCount());
    for (int i = 0; i < sim.muscleCount(); ++i) R.col(i) = sim.muscleState(i).momentArms;
    EXPECT_LT((sim.massMatrix() * Aeq - R).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Muscles, MusclesSlowTheFall) {
    SimulationSettings set;
    set.duration = 0.3;
    auto fall = [&](const model::Model& m) {
        Simulation sim(m);
        const auto r = Simulator(set).run(sim);
        EXPECT_EQ(r.status, RunStatus::Completed) << r.message;
        // Tip height drop of the chain.
        const auto snap0 = r.samples.front();
        double drop = 0;
        for (int i = 6; i < 9; ++i) drop += std::abs(r.samples.back().positions[i] - snap0.positions[i]);
        return drop;
    };
    const double withMuscles = fall(threeLinkMuscles(deg(20), deg(20), deg(20)));
    const double without = fall(threeLink(deg(20), deg(20), deg(20)));
    std::cout << "[measured] joint excursion after 0.3 s: " << withMuscles
              << " rad with muscles, " << without << " rad without\n";
    EXPECT_LT(withMuscles, 0.8 * without);
}

TEST(Muscles, PathPointsFixedInGround) {
    // A muscle from a ground point to the pendulum bob; its moment arm by hand.
    model::Model m = pendulum(0.0);
    addStandardCurves(m);
    m.neurons.push_back(neuron("n", 0.5));
    m.muscles.push_back(zajac("pull", 0, 50, 0.2,
                              {model::PathPoint{model::kGround, {0.3, -0.25, 0}, 0},
                               model::PathPoint{0, {0, -0.25, 0}, 0}}));
    Simulation sim(m);
    const MuscleState st = sim.muscleState(0);
    EXPECT_NEAR(st.length, 0.3, 1e-15);
    // Pulling the bob toward +x turns the pendulum about +z: moment arm = 0.25.
    EXPECT_NEAR(st.momentArms[0], 0.25, 1e-15);
    EXPECT_NEAR(sim.accelerations()[0], st.force * 0.25 / sim.massMatrix()(0, 0), 1e-10);
}
