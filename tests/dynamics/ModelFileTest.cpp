// The shipped body files (models/*.nmcb), compiled by the model layer, through the dynamics.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/model/Compiler.h"

using namespace sinew;
using namespace sinew::dynamics;

namespace {

model::Model load(const std::string& name) {
    auto loaded = model::loadModel(std::string(SINEW_MODELS) + "/" + name);
    EXPECT_TRUE(loaded.compiled.ok()) << loaded.compiled.diagnostics.format();
    if (!loaded.compiled.ok()) throw std::runtime_error("cannot load " + name);
    return *loaded.compiled.model;
}

double deg(double d) { return d * M_PI / 180; }

void setAll(Simulation& sim, double q) {
    for (const char* n : {"link1rz", "link2rz", "link3rz"})
        if (sim.findDof(n) >= 0) sim.setPosition(sim.findDof(n), q);
}

}  // namespace

TEST(ModelFiles, PendulumHangingPeriod) {
    const model::Model m = load("pendulum.nmcb");
    const auto& link = m.bodies[m.findBody("link1")];
    const double d = link.centerOfMass.norm();
    const double ipivot = link.inertiaMatrix()(2, 2) + link.mass * d * d;
    const double T = 2 * M_PI * std::sqrt(ipivot / (link.mass * 9.80665 * d));
    Simulation sim(m);
    const int q = sim.findDof("link1rz");
    sim.setPosition(q, M_PI + 0.01);  // hanging, just off the bottom
    SimulationSettings set;
    set.duration = 4.2 * T;
    set.outputInterval = 1e-3;
    set.accuracy = 1e-8;
    const auto r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    std::vector<double> up;
    for (size_t i = 1; i < r.samples.size(); ++i) {
        const double a = r.samples[i - 1].positions[q] - M_PI, b = r.samples[i].positions[q] - M_PI;
        if (a > 0 && b <= 0) {
            const double ta = r.samples[i - 1].time, tb = r.samples[i].time;
            up.push_back(ta + (tb - ta) * a / (a - b));
        }
    }
    ASSERT_GE(up.size(), 4u);
    const double measured = (up.back() - up.front()) / (up.size() - 1);
    const double err = std::abs(measured - T) / T;
    std::cout << "[measured] pendulum.nmcb hanging period " << measured << " s, theory " << T
              << " s, relative error " << err << "\n";
    EXPECT_LT(err, 1e-3);
}

TEST(ModelFiles, PendulumGravityTorqueFromItsHeader) {
    Simulation sim(load("pendulum.nmcb"));
    sim.setPosition(sim.findDof("link1rz"), deg(20));
    // The file's header: m g (L/2) sin(angle) = 0.0675 N m at 20 deg, tipping it further over
    // (positive rotation tips toward -x, and gravity pushes the same way).
    ASSERT_EQ(sim.gravityForces().size(), 1);
    EXPECT_NEAR(sim.gravityForces()[0], 0.1676 * 9.80665 * 0.12 * std::sin(deg(20)), 1e-6);
    EXPECT_NEAR(sim.gravityForces()[0], 0.0675, 5e-5);
}

TEST(ModelFiles, PendulumEnergyDriftTenSeconds) {
    Simulation sim(load("pendulum.nmcb"));
    sim.setPosition(sim.findDof("link1rz"), deg(30));
    const double e0 = sim.kineticEnergy() + sim.potentialEnergy();
    const double scale = 0.1676 * 9.80665 * 0.12;  // m g d
    SimulationSettings set;
    set.duration = 10;
    set.accuracy = 1e-8;
    double worst = 0;
    const auto r = Simulator(set).run(sim, nullptr, [&](const Sample&) {
        worst = std::max(worst, std::abs(sim.kineticEnergy() + sim.potentialEnergy() - e0));
    });
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    std::cout << "[measured] pendulum.nmcb energy drift over 10 s: " << worst / std::abs(e0)
              << " of E0 (" << worst / scale << " of m g d), accuracy 1e-8\n";
    EXPECT_LT(worst / std::abs(e0), 1e-6);
}

TEST(ModelFiles, ThreeLinkEnergyAndLockedBase) {
    Simulation sim(load("three_link_pendulum.nmcb"));
    setAll(sim, deg(20));
    const double e0 = sim.kineticEnergy() + sim.potentialEnergy();
    SimulationSettings set;
    set.duration = 2;
    set.accuracy = 1e-8;
    double worst = 0, base = 0;
    const auto r = Simulator(set).run(sim, nullptr, [&](const Sample& s) {
        worst = std::max(worst, std::abs(sim.kineticEnergy() + sim.potentialEnergy() - e0));
        for (int i = 0; i < 6; ++i) base = std::max({base, std::abs(s.positions[i]), std::abs(s.velocities[i])});
    });
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    EXPECT_EQ(base, 0.0);
    std::cout << "[measured] three_link_pendulum.nmcb energy drift over 2 s: "
              << worst / std::abs(e0) << " of E0\n";
    EXPECT_LT(worst / std::abs(e0), 1e-6);
}

TEST(ModelFiles, SeedAccelerationsAtTwentyDegrees) {
    // The seed's equilibration log at 20 deg per joint: BEQ = 7.52927 -39.05015 11.36277,
    // i.e. (beq = -(udot - Aeq F)) the accelerations with every muscle force removed.
    Simulation sim(load("three_link_pendulum_muscles.nmcb"));
    setAll(sim, deg(20));
    ASSERT_EQ(sim.muscleCount(), 10);
    Eigen::VectorXd F(sim.muscleCount());
    for (int i = 0; i < sim.muscleCount(); ++i) F[i] = sim.muscleState(i).force;
    const Eigen::VectorXd a = sim.accelerations();
    const auto free = sim.unlockedDofs();
    ASSERT_EQ(free.size(), 3u);
    Eigen::Vector3d udot(a[free[0]], a[free[1]], a[free[2]]);
    const Eigen::Vector3d beq = -(udot - sim.accelerationPerUnitForce() * F);
    std::cout << "[measured] seed BEQ at 20 deg: " << beq.transpose()
              << " (seed 7.52927 -39.05015 11.36277)\n";
    EXPECT_NEAR(beq[0], 7.52927, 1e-5);
    EXPECT_NEAR(beq[1], -39.05015, 1e-5);
    EXPECT_NEAR(beq[2], 11.36277, 1e-5);
    // Same thing from M and G directly.
    const Eigen::Vector3d fromG = sim.massMatrix().ldlt().solve(sim.gravityForces());
    EXPECT_LT((fromG + beq).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(ModelFiles, SeedMuscleBoundsFromTheForceLaw) {
    // The seed's LB/UB columns are the force law at activations 0.01 and 0.95:
    // MuscleLink1A 0.787 / 74.800, MuscleLink1B 4.689 / 74.668, MuscleLink12B 3.040 / 75.554.
    Simulation sim(load("three_link_pendulum_muscles.nmcb"));
    setAll(sim, deg(20));
    struct Row { const char* name; double lb, ub; };
    for (const Row& row : {Row{"MuscleLink1A", 0.787, 74.800}, Row{"MuscleLink1B", 4.689, 74.668},
                           Row{"MuscleLink12A", 0.777, 73.852}, Row{"MuscleLink12B", 3.040, 75.554}}) {
        const int m = sim.model().findMuscle(row.name);
        ASSERT_GE(m, 0) << row.name;
        const int n = sim.model().muscles[m].neuron;
        sim.setNeuronSynapse(n, 0.01);
        EXPECT_NEAR(sim.muscleState(m).force, row.lb, 5e-4) << row.name;
        sim.setNeuronSynapse(n, 0.95);
        EXPECT_NEAR(sim.muscleState(m).force, row.ub, 5e-4) << row.name;
    }
}

TEST(ModelFiles, MomentArmsAndAeqOnTheSeedModel) {
    Simulation sim(load("three_link_pendulum_muscles.nmcb"));
    setAll(sim, deg(20));
    sim.setVelocity(sim.findDof("link2rz"), 0.4);
    const auto free = sim.unlockedDofs();
    double worst = 0;
    const double h = 1e-5;
    for (int mu = 0; mu < sim.muscleCount(); ++mu) {
        const Eigen::VectorXd r = sim.muscleState(mu).momentArms;
        for (size_t k = 0; k < free.size(); ++k) {
            const double q = sim.position(free[k]);
            sim.setPosition(free[k], q + h);
            const double lp = sim.muscleState(mu).length;
            sim.setPosition(free[k], q - h);
            const double lm = sim.muscleState(mu).length;
            sim.setPosition(free[k], q);
            worst = std::max(worst, std::abs(-(lp - lm) / (2 * h) - r[k]));
        }
    }
    std::cout << "[measured] seed model moment arms vs central differences: max error " << worst
              << " m\n";
    EXPECT_LT(worst, 1e-6);

    Eigen::VectorXd F0(sim.muscleCount());
    for (int i = 0; i < sim.muscleCount(); ++i) F0[i] = sim.muscleState(i).force;
    const Eigen::MatrixXd A = sim.accelerationPerUnitForce();
    const Eigen::VectorXd a0 = sim.accelerations();
    Eigen::Vector3d u0(a0[free[0]], a0[free[1]], a0[free[2]]);
    const Eigen::VectorXd base = u0 - A * F0;
    for (int n = 0; n < static_cast<int>(sim.model().neurons.size()); ++n)
        sim.setNeuronSynapse(n, n % 2 ? 0.8 : 0.02);
    Eigen::VectorXd F1(sim.muscleCount());
    for (int i = 0; i < sim.muscleCount(); ++i) F1[i] = sim.muscleState(i).force;
    const Eigen::VectorXd a1 = sim.accelerations();
    Eigen::Vector3d u1(a1[free[0]], a1[free[1]], a1[free[2]]);
    EXPECT_LT((A * F1 + base - u1).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(ModelFiles, MusclesSlowTheFallOfTheSeedModel) {
    auto excursion = [](const std::string& file) {
        Simulation sim(load(file));
        setAll(sim, deg(20));
        SimulationSettings set;
        set.duration = 0.5;
        const auto r = Simulator(set).run(sim);
        EXPECT_EQ(r.status, RunStatus::Completed) << r.message;
        double e = 0;
        for (int d : sim.unlockedDofs()) e += std::abs(sim.position(d) - deg(20));
        return e;
    };
    const double with = excursion("three_link_pendulum_muscles.nmcb");
    const double without = excursion("three_link_pendulum.nmcb");
    std::cout << "[measured] seed model joint excursion after 0.5 s: " << with
              << " rad with muscles, " << without << " rad without\n";
    EXPECT_LT(with, 0.8 * without);
}

TEST(ModelFiles, AllMuscleStatesAtOnceAreEachMusclesState) {
    // muscleStates() evaluates the network once for every muscle; each entry is what
    // muscleState(i) gives, with feedback between the neurons too.
    for (const char* file :
         {"three_link_pendulum_muscles.nmcb", "three_link_pendulum_feedback.nmcb"}) {
        Simulation sim(load(file));
        setAll(sim, deg(20));
        for (int d : sim.unlockedDofs()) sim.setVelocity(d, 0.3);
        const std::vector<MuscleState> all = sim.muscleStates();
        ASSERT_EQ(static_cast<int>(all.size()), sim.muscleCount()) << file;
        ASSERT_GT(all.size(), 0u);
        for (int i = 0; i < sim.muscleCount(); ++i) {
            const MuscleState one = sim.muscleState(i);
            const MuscleState& s = all[static_cast<std::size_t>(i)];
            EXPECT_EQ(s.length, one.length) << file << " muscle " << i;
            EXPECT_EQ(s.velocity, one.velocity) << file << " muscle " << i;
            EXPECT_EQ(s.activation, one.activation) << file << " muscle " << i;
            EXPECT_EQ(s.force, one.force) << file << " muscle " << i;
            EXPECT_EQ(s.momentArms, one.momentArms) << file << " muscle " << i;
        }
    }
}

TEST(ModelFiles, ForceImbalanceIsZeroAtTheForwardDynamicsAccelerations) {
    // The inverse dynamics at the accelerations the forward dynamics gives balances: with
    // every muscle it is zero; without a muscle, it is short by that muscle's generalised
    // force (moment arms times tension), and a muscle that spans no moved DOF is listed
    // by no DOF.
    Simulation sim(load("three_link_pendulum_muscles.nmcb"));
    setAll(sim, deg(20));
    for (int d : sim.unlockedDofs()) sim.setVelocity(d, 0.7);
    Eigen::VectorXd tension, activation;
    sim.muscleForces(tension, activation);
    std::vector<int> all(static_cast<std::size_t>(sim.muscleCount()));
    for (int m = 0; m < sim.muscleCount(); ++m) all[static_cast<std::size_t>(m)] = m;
    const Eigen::VectorXd udot = sim.accelerations();  // the six locked base DOFs first
    const Eigen::VectorXd balanced = sim.forceImbalance(udot, all, activation);
    const Eigen::VectorXd inertial = sim.massMatrix() * udot(Eigen::seqN(6, 3));
    ASSERT_EQ(balanced.size(), 3);
    EXPECT_LT(balanced.cwiseAbs().maxCoeff(), 1e-12 * (1 + inertial.cwiseAbs().maxCoeff()));
    const Eigen::VectorXd none = sim.forceImbalance(udot, {}, activation);
    Eigen::VectorXd muscles = Eigen::VectorXd::Zero(3);
    for (int m = 0; m < sim.muscleCount(); ++m)
        muscles += sim.muscleState(m).momentArms * tension[m];
    EXPECT_LT((none - balanced - muscles).cwiseAbs().maxCoeff(), 1e-12 * muscles.norm());
    for (int d : sim.unlockedDofs())
        for (int m : sim.musclesSpanning(d))
            EXPECT_NE(sim.muscleState(m).momentArms[d - 6], 0.0) << sim.dofName(d);
    int spanning = 0;
    for (int d : sim.unlockedDofs()) spanning += static_cast<int>(sim.musclesSpanning(d).size());
    EXPECT_EQ(spanning, 6 * 1 + 4 * 2);  // the shipped model: 6 mono- and 4 bi-articular
}
