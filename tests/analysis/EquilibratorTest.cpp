// Equilibration on the shipped ten-muscle model (the seed's tutorial) and on small cases.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "AnalysisModels.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/model/Compiler.h"
#include "sinew/model/DocumentEdits.h"
#include "sinew/physiology/ZajacMuscle.h"

using namespace sinew;
using namespace sinew::analysis;
using namespace sinew::testing;

namespace {

std::string sci(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3e", v);
    return b;
}

physiology::ZajacState forceLaw(const dynamics::Simulation& sim, int i) {
    const model::Model& m = sim.model();
    const model::Muscle& mu = m.muscles[i];
    physiology::ZajacMuscle law(mu.params, m.splines[mu.activeForceLength].curve,
                                m.splines[mu.passiveForceLength].curve,
                                m.splines[mu.forceVelocity].curve);
    const auto ms = sim.muscleState(i);
    return law.evaluate(ms.length, ms.velocity);
}

bool isBiarticular(const std::string& name) {
    return name.find("12") != std::string::npos || name.find("23") != std::string::npos;
}

// KKT conditions of min 1/2 x'Qx + c'x s.t. Aeq x = beq, lb <= x <= ub at the result:
// grad f = Aeq' lambda + mu, lambda by least squares on the free variables, mu = 0 on the
// free ones, mu >= 0 at a lower bound, mu <= 0 at an upper bound. Returns the worst
// violation relative to |grad f|.
double kktViolation(const EquilibrationResult& r) {
    const int n = static_cast<int>(r.muscles.size());
    Eigen::VectorXd x(n), c(n), lb(n), ub(n);
    for (int i = 0; i < n; ++i) {
        x[i] = r.muscles[i].x;
        c[i] = r.muscles[i].c;
        lb[i] = r.muscles[i].lb;
        ub[i] = r.muscles[i].ub;
    }
    const Eigen::VectorXd g = r.Q * x + c;
    std::vector<int> freeVars;
    std::vector<int> state(n, 0);
    for (int i = 0; i < n; ++i) {
        const double tol = 1e-7 * (1 + std::abs(x[i]));
        if (x[i] - lb[i] <= tol) state[i] = -1;
        else if (ub[i] - x[i] <= tol) state[i] = 1;
        else freeVars.push_back(i);
    }
    Eigen::MatrixXd AF(r.Aeq.rows(), freeVars.size());
    Eigen::VectorXd gF(freeVars.size());
    for (size_t k = 0; k < freeVars.size(); ++k) {
        AF.col(k) = r.Aeq.col(freeVars[k]);
        gF[k] = g[freeVars[k]];
    }
    const Eigen::VectorXd lambda =
        AF.transpose().completeOrthogonalDecomposition().solve(gF);
    const Eigen::VectorXd mu = g - r.Aeq.transpose() * lambda;
    const double scale = 1 + g.cwiseAbs().maxCoeff();
    double worst = 0;
    for (int i = 0; i < n; ++i) {
        if (state[i] == 0) worst = std::max(worst, std::abs(mu[i]) / scale);
        if (state[i] < 0) worst = std::max(worst, -mu[i] / scale);
        if (state[i] > 0) worst = std::max(worst, mu[i] / scale);
    }
    return worst;
}

class ShippedModel : public ::testing::Test {
protected:
    void SetUp() override {
        if (!std::filesystem::exists(shippedMuscleModel()))
            FAIL() << "missing " << shippedMuscleModel();
    }
};

}  // namespace

TEST_F(ShippedModel, At20DegreesReproducesTheSeedsTable) {
    dynamics::Simulation sim(shippedAt(20));
    const EquilibrationResult r = equilibrate(sim);
    ASSERT_EQ(r.status, EquilibrationStatus::Solved) << r.message;
    ASSERT_EQ(r.muscles.size(), 10u);
    ASSERT_EQ(r.dofs.size(), 3u);
    EXPECT_EQ(r.type, model::EquilibrationType::MinimumActivation);
    // Every LB, UB and C is the force law applied to EqBounds and EqCCost.
    for (int i = 0; i < 10; ++i) {
        const auto z = forceLaw(sim, i);
        const auto& n = sim.model().neurons[sim.model().muscles[i].neuron];
        const auto& e = r.muscles[i];
        EXPECT_NEAR(e.lb, z.force(n.eqLower), 1e-12 * e.ub) << e.name;
        EXPECT_NEAR(e.ub, z.force(n.eqUpper), 1e-12 * e.ub) << e.name;
        EXPECT_NEAR(e.c, z.force(n.eqCCost), 1e-12 * e.ub) << e.name;
        EXPECT_NEAR(e.q, 1.0 / (e.ub * e.ub), 1e-15) << e.name;
        EXPECT_GE(e.x, e.lb - 1e-9) << e.name;
        EXPECT_LE(e.x, e.ub + 1e-9) << e.name;
    }
    EXPECT_LT(r.maxResidual, 1e-9);
    EXPECT_LT(r.maxAccelerationAfter, 1e-9);
    RecordProperty("max_residual", sci(r.maxResidual));
    // The seed's printed numbers (3 decimals; BEQ 5).
    const double lb[] = {0.787, 4.689, 0.787, 4.689, 0.787, 4.689, 0.777, 3.040, 0.777, 3.040};
    const double ub[] = {74.800, 74.668, 74.800, 74.668, 74.800, 74.668, 73.852, 75.554, 73.852, 75.554};
    const double c[] = {0, 3.944, 0, 3.944, 0, 3.944, 0, 2.268, 0, 2.268};
    const double x[] = {0.787, 4.689, 14.606, 4.689, 0.787, 4.689, 0.777, 28.905, 0.777, 3.449};
    for (int i = 0; i < 10; ++i) {
        EXPECT_NEAR(r.muscles[i].lb, lb[i], 5e-4) << i;
        EXPECT_NEAR(r.muscles[i].ub, ub[i], 5e-4) << i;
        EXPECT_NEAR(r.muscles[i].c, c[i], 5e-4) << i;
        EXPECT_NEAR(r.muscles[i].x, x[i], 5e-4) << i;
    }
    EXPECT_NEAR(r.beq[0], 7.52927, 5e-6);
    EXPECT_NEAR(r.beq[1], -39.05015, 5e-6);
    EXPECT_NEAR(r.beq[2], 11.36277, 5e-6);
    EXPECT_NEAR(r.f, 128.9606, 5e-4);
    // The synapses are set: each muscle makes exactly x_i.
    for (int i = 0; i < 10; ++i) {
        const auto& e = r.muscles[i];
        EXPECT_DOUBLE_EQ(sim.neuronSynapse(e.neuronIndex), e.activation);
        EXPECT_NEAR(sim.muscleState(i).force, e.x, 1e-10 * e.ub) << e.name;
        EXPECT_GE(e.activation, 0.01 - 1e-9);
        EXPECT_LE(e.activation, 0.95 + 1e-9);
        EXPECT_FALSE(e.outsideOutputBounds);
    }
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_TRUE(r.polished);
}

TEST_F(ShippedModel, BiarticularCostDrivesThemToTheirLowerBounds) {
    model::Model m = shippedAt(20);
    for (auto& n : m.neurons)
        if (isBiarticular(n.name)) n.eqCCost = 1;
    dynamics::Simulation sim(m);
    const EquilibrationResult r = equilibrate(sim);
    ASSERT_EQ(r.status, EquilibrationStatus::Solved) << r.message;
    for (const auto& e : r.muscles) {
        if (!isBiarticular(e.name)) continue;
        EXPECT_NEAR(e.x, e.lb, 1e-9) << e.name;
        EXPECT_NEAR(e.c, forceLaw(sim, e.muscleIndex).force(1.0), 1e-12 * e.ub);
    }
    // The seed's second table: C 77.739 / 79.411, X 33.415, 17.614, 5.143 for 1B, 2B, 3B.
    EXPECT_NEAR(r.muscles[6].c, 77.739, 5e-4);
    EXPECT_NEAR(r.muscles[7].c, 79.411, 5e-4);
    EXPECT_NEAR(r.muscles[1].x, 33.415, 5e-4);
    EXPECT_NEAR(r.muscles[3].x, 17.614, 5e-4);
    EXPECT_NEAR(r.muscles[5].x, 5.143, 5e-4);
    EXPECT_LT(r.maxResidual, 1e-9);
}

TEST_F(ShippedModel, EquilibratedPendulumHoldsStill) {
    dynamics::Simulation sim(shippedAt(20));
    const EquilibrationResult r = equilibrate(sim);
    ASSERT_TRUE(r.solved()) << r.message;
    const StabilityReport st = analyzeStability(sim);
    ASSERT_TRUE(st.atEquilibrium);
    // 1 s, or as long as double precision allows against the fastest unstable mode
    // (a 1e-16 disturbance grows 1000-fold in ln(1000) / Re lambda_max).
    const double growth = st.maxGrowthRate();
    const double duration = growth > 0 ? std::min(1.0, std::log(1000.0) / growth) : 1.0;
    dynamics::SimulationSettings settings;
    settings.duration = duration;
    settings.outputInterval = 0.01;
    dynamics::Simulator simulator(settings);
    const std::vector<int> dofs = sim.unlockedDofs();
    std::vector<double> q0;
    for (int d : dofs) q0.push_back(sim.position(d));
    const auto result = simulator.run(sim);
    ASSERT_EQ(result.status, dynamics::RunStatus::Completed) << result.message;
    double worst = 0;
    for (const auto& s : result.samples)
        for (size_t k = 0; k < dofs.size(); ++k)
            worst = std::max(worst, std::abs(s.positions[dofs[k]] - q0[k]));
    EXPECT_LT(worst, 1e-6) << "over " << duration << " s";
    EXPECT_NEAR(result.samples.back().time, duration, 1e-9);
    RecordProperty("hold_still_drift_rad", sci(worst));
}

TEST_F(ShippedModel, EveryTypeSatisfiesItsOptimalityConditions) {
    for (auto type : {model::EquilibrationType::MinimumActivation,
                      model::EquilibrationType::MinimumForce,
                      model::EquilibrationType::UserDefined}) {
        for (double degrees : {20.0, -15.0}) {
            model::Model m = shippedAt(degrees);
            // UserDefined reads EqQCost: a few different weights, one muscle left at zero.
            for (size_t i = 0; i + 1 < m.neurons.size(); ++i) m.neurons[i].eqQCost = 0.001 * (i + 1);
            dynamics::Simulation sim(m);
            EquilibrationOptions o;
            o.type = type;
            const EquilibrationResult r = equilibrate(sim, o);
            ASSERT_TRUE(r.solved()) << toString(type) << ": " << r.message;
            EXPECT_EQ(r.type, type);
            EXPECT_LT(r.maxResidual, 1e-9) << toString(type);
            for (int i = 0; i < 10; ++i) {
                const double want = type == model::EquilibrationType::MinimumActivation
                                        ? 1.0 / (r.muscles[i].ub * r.muscles[i].ub)
                                    : type == model::EquilibrationType::MinimumForce
                                        ? 1.0
                                        : (i < 9 ? 0.001 * (i + 1) : 0.0);
                EXPECT_DOUBLE_EQ(r.Q(i, i), want) << toString(type) << " " << i;
            }
            EXPECT_EQ((r.Q - Eigen::MatrixXd(r.Q.diagonal().asDiagonal())).norm(), 0.0);
            const double kkt = kktViolation(r);
            EXPECT_LT(kkt, 1e-7) << toString(type) << " at " << degrees;
            RecordProperty(std::string("kkt_") + toString(type) + (degrees > 0 ? "_20deg" : "_m15deg"), sci(kkt));
        }
    }
}

TEST_F(ShippedModel, MinimumForceMatchesTheClosedFormWhenNoBoundIsActive) {
    // With wide bounds nothing is active: x = argmin 1/2|x|^2 + c'x s.t. Aeq x = beq
    //   = -c + Aeq' (Aeq Aeq')^-1 (beq + Aeq c).
    model::Model m = shippedAt(20);
    for (auto& n : m.neurons) {
        n.eqLower = -5;  // a pushing muscle, only to make every bound inactive
        n.eqUpper = 5;
    }
    dynamics::Simulation sim(m);
    EquilibrationOptions o;
    o.type = model::EquilibrationType::MinimumForce;
    const EquilibrationResult r = equilibrate(sim, o);
    ASSERT_TRUE(r.solved()) << r.message;
    Eigen::VectorXd c(10), x(10);
    for (int i = 0; i < 10; ++i) c[i] = r.muscles[i].c, x[i] = r.muscles[i].x;
    const Eigen::MatrixXd& A = r.Aeq;
    const Eigen::VectorXd want = -c + A.transpose() * (A * A.transpose()).ldlt().solve(r.beq + A * c);
    EXPECT_LT((x - want).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(ShippedModel, ImpossiblePostureIsInfeasibleAndChangesNothing) {
    model::Model m = shippedAt(20);
    for (auto& mu : m.muscles) mu.params.maxForce = 0.01;
    dynamics::Simulation sim(m);
    std::vector<double> before;
    for (int n = 0; n < static_cast<int>(m.neurons.size()); ++n) before.push_back(sim.neuronSynapse(n));
    const Eigen::VectorXd accBefore = sim.accelerations();
    const EquilibrationResult r = equilibrate(sim);
    EXPECT_EQ(r.status, EquilibrationStatus::Infeasible) << r.message;
    EXPECT_FALSE(r.unbalancedDofs.empty());
    EXPECT_NE(r.message.find("cannot be balanced"), std::string::npos) << r.message;
    for (const auto& d : r.unbalancedDofs) EXPECT_NE(r.message.find(d), std::string::npos);
    for (int n = 0; n < static_cast<int>(m.neurons.size()); ++n)
        EXPECT_EQ(sim.neuronSynapse(n), before[n]);
    EXPECT_EQ((sim.accelerations() - accBefore).norm(), 0.0);
    EXPECT_GT(r.maxResidual, 1.0);  // the closest the muscles get still leaves rad/s^2
    // The Document is not touched either.
    auto loaded = model::loadModel(shippedMuscleModel());
    const std::string text = loaded.document->toString();
    EXPECT_FALSE(writeEquilibrium(r, *loaded.document));
    EXPECT_EQ(loaded.document->toString(), text);
}

TEST_F(ShippedModel, WriteEquilibriumPutsTheSynapsesInTheDocument) {
    auto loaded = model::loadModel(shippedMuscleModel());
    ASSERT_TRUE(loaded.compiled.ok());
    for (const char* dof : {"link1rz", "link2rz", "link3rz"})
        ASSERT_TRUE(model::setDofState(*loaded.document, dof, 20 * M_PI / 180, 0));
    auto compiled = model::compile(*loaded.document);
    ASSERT_TRUE(compiled.ok());
    dynamics::Simulation sim(*compiled.model);
    const EquilibrationResult r = equilibrate(sim);
    ASSERT_TRUE(r.solved());
    ASSERT_TRUE(writeEquilibrium(r, *loaded.document));
    auto again = model::compile(*loaded.document);
    ASSERT_TRUE(again.ok());
    for (const auto& e : r.muscles)
        EXPECT_NEAR(again.model->neurons[e.neuronIndex].synapse, e.activation,
                    1e-15 * (1 + e.activation))
            << e.neuron;
    // The saved model, built afresh, is in equilibrium.
    dynamics::Simulation fresh(*again.model);
    const Eigen::VectorXd a = fresh.accelerations();
    for (int d : fresh.unlockedDofs()) EXPECT_LT(std::abs(a[d]), 1e-9);
}

TEST_F(ShippedModel, LockedEverywhereIsNoUnlockedDofs) {
    model::Model m = shippedAt(20);
    for (auto& b : m.bodies)
        for (auto& d : b.dofs) d.locked = true;
    dynamics::Simulation sim(m);
    const EquilibrationResult r = equilibrate(sim);
    EXPECT_EQ(r.status, EquilibrationStatus::NoUnlockedDofs);
    EXPECT_FALSE(r.message.empty());
    EXPECT_EQ(r.statesBefore.size(), 18u);
}

TEST_F(ShippedModel, MovingStateIsEquilibratedWithAWarning) {
    model::Model m = shippedAt(20);
    m.bodies[1].dofs[0].velocity = 0.5;
    dynamics::Simulation sim(m);
    const EquilibrationResult r = equilibrate(sim);
    ASSERT_TRUE(r.solved()) << r.message;
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_NE(r.warnings[0].find("velocities are not zero"), std::string::npos);
    EXPECT_LT(r.maxAccelerationAfter, 1e-9);
    EXPECT_DOUBLE_EQ(r.statesBefore[6].value, 0.5);  // velocity row of link1rz
}

TEST_F(ShippedModel, ReversedEqBoundsAreAnInvalidProblem) {
    model::Model m = shippedAt(20);
    m.neurons[2].eqLower = 0.9;
    m.neurons[2].eqUpper = 0.1;
    dynamics::Simulation sim(m);
    const EquilibrationResult r = equilibrate(sim);
    EXPECT_EQ(r.status, EquilibrationStatus::InvalidProblem);
    EXPECT_NE(r.message.find(m.neurons[2].name), std::string::npos);
}

TEST(Equilibrator, NoMusclesIsAClearMessage) {
    dynamics::Simulation sim(rod(true));
    const EquilibrationResult r = equilibrate(sim);
    EXPECT_EQ(r.status, EquilibrationStatus::NoMuscles);
    EXPECT_NE(r.message.find("rodrz"), std::string::npos) << r.message;
    EXPECT_EQ(r.statesBefore.size(), 2u);
    EXPECT_EQ(r.statesAfter.size(), 2u);
}

TEST(Equilibrator, ParsesTypesCaseInsensitively) {
    EXPECT_EQ(model::parseEquilibrationType("minimumforce"),
              model::EquilibrationType::MinimumForce);
    EXPECT_EQ(model::parseEquilibrationType("MINIMUMACTIVATION"),
              model::EquilibrationType::MinimumActivation);
    EXPECT_EQ(model::parseEquilibrationType("UserDefined"), model::EquilibrationType::UserDefined);
    EXPECT_FALSE(model::parseEquilibrationType("Minimum").has_value());
}

TEST(EquilibratorScale, HundredLinkChainIsSolved) {
    // 100 DOFs, 200 muscles: the mass matrix is badly conditioned (light distal links), so
    // the accelerations are balanced to ~1e-9 rad/s^2 rather than 1e-13.
    dynamics::Simulation sim(muscleChain(100, 1.0));
    const EquilibrationResult r = equilibrate(sim);
    ASSERT_TRUE(r.solved()) << r.message;
    EXPECT_TRUE(r.polished);
    EXPECT_LT(r.maxAccelerationAfter, 1e-8);
    RecordProperty("chain100_max_acceleration_after", sci(r.maxAccelerationAfter));
    for (const auto& e : r.muscles) {
        EXPECT_GE(e.x, e.lb - 1e-9);
        EXPECT_LE(e.x, e.ub + 1e-9);
    }
    EXPECT_LT(kktViolation(r), 1e-7);
    const StabilityReport st = analyzeStability(sim);
    ASSERT_EQ(st.modes.size(), 200u);
    EXPECT_TRUE(st.atEquilibrium);
}
