// Infeasible quadratic programs never crash the solver: each ends as a clean Infeasible with
// the closest point inside the bounds. Ipopt's Mehrotra mode used to dereference a null
// pointer when an infeasible problem sent it into its restoration phase (issue 12).
#include <gtest/gtest.h>

#include "PortableRandom.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/QuadraticProgram.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/model/Compiler.h"

using namespace sinew;
using namespace sinew::analysis;

namespace {

using sinew::testing::Random;

void expectCleanInfeasible(const QuadraticProgram& qp, const QpSolution& s,
                           const std::string& what) {
    ASSERT_EQ(s.status, QpStatus::Infeasible)
        << what << ": " << s.message << " (" << s.ipoptStatus << ")";
    ASSERT_EQ(s.x.size(), qp.variables()) << what;
    for (int i = 0; i < qp.variables(); ++i) {
        EXPECT_GE(s.x[i], qp.lb[i] - 1e-9 * (1 + std::abs(qp.lb[i]))) << what;
        EXPECT_LE(s.x[i], qp.ub[i] + 1e-9 * (1 + std::abs(qp.ub[i]))) << what;
    }
    EXPECT_FALSE(s.unbalancedRows.empty() && s.unreachableRows.empty()) << what;
}

// Makes beq infeasible for Aeq over the box, with a certificate: for a direction y, y'Aeq x
// stays within [lo, hi] over the box, and beq = Aeq x_inside moved along y until y'beq =
// hi + margin. Of a few random directions it takes one that leaves every row reachable on
// its own when there is one (then only Ipopt can tell: the case that crashed).
void makeInfeasible(QuadraticProgram& qp, Random& r) {
    const int n = qp.variables(), m = static_cast<int>(qp.Aeq.rows());
    Eigen::VectorXd inside(n);
    for (int i = 0; i < n; ++i) inside[i] = qp.lb[i] + r.uniform() * (qp.ub[i] - qp.lb[i]);
    auto range = [&](const Eigen::VectorXd& g, double& lo, double& hi) {  // of g'x over the box
        lo = hi = 0;
        for (int i = 0; i < n; ++i) {
            lo += std::min(g[i] * qp.lb[i], g[i] * qp.ub[i]);
            hi += std::max(g[i] * qp.lb[i], g[i] * qp.ub[i]);
        }
    };
    Eigen::VectorXd best;
    for (int attempt = 0; attempt < 30; ++attempt) {
        Eigen::VectorXd y(m);
        for (int k = 0; k < m; ++k) y[k] = r.uniform(-1, 1);
        if (y.squaredNorm() == 0) y[0] = 1;
        double lo, hi;
        range(qp.Aeq.transpose() * y, lo, hi);
        const double margin = 0.01 * (hi - lo) + 1e-4 * (1 + std::abs(hi));
        Eigen::VectorXd beq = qp.Aeq * inside;
        beq += (hi + margin - y.dot(beq)) / y.squaredNorm() * y;
        if (best.size() == 0) best = beq;
        bool rowsReachable = true;
        for (int k = 0; k < m && rowsReachable; ++k) {
            double rlo, rhi;
            range(qp.Aeq.row(k).transpose(), rlo, rhi);
            rowsReachable = beq[k] > rlo && beq[k] < rhi;
        }
        if (rowsReachable) {
            best = beq;
            break;
        }
    }
    qp.beq = best;
}

// An equilibration-shaped QP: muscles (variables, forces in N, lb >= 0, some fixed) against
// the generalised forces of a few DOFs, with sparse moment arms of a few centimetres, and
// Q as each EquilibrationType builds it (UserDefined: any EqQCost, often none: an LP).
QuadraticProgram equilibrationShaped(model::EquilibrationType type, Random& r) {
    const int nd = 1 + r.below(4), nm = 2 + r.below(11);
    QuadraticProgram qp;
    qp.lb.resize(nm);
    qp.ub.resize(nm);
    qp.c.resize(nm);
    qp.Q = Eigen::MatrixXd::Zero(nm, nm);
    const bool lp = r.below(2) == 0;
    for (int i = 0; i < nm; ++i) {
        const double fmax = r.uniform(1, 2000);
        qp.lb[i] = fmax * (r.below(3) == 0 ? 0.0 : r.uniform(0, 0.5));
        qp.ub[i] = r.below(6) == 0 ? qp.lb[i] : qp.lb[i] + fmax * r.uniform(0, 0.5);
        qp.c[i] = r.below(2) == 0 ? 0.0 : qp.lb[i] + r.uniform() * (qp.ub[i] - qp.lb[i]);
        switch (type) {
            case model::EquilibrationType::MinimumActivation:
                qp.Q(i, i) = qp.ub[i] > 0 ? 1.0 / (qp.ub[i] * qp.ub[i]) : 1.0;
                break;
            case model::EquilibrationType::MinimumForce: qp.Q(i, i) = 1.0; break;
            case model::EquilibrationType::UserDefined:
                qp.Q(i, i) = lp || r.below(2) == 0 ? 0.0 : r.uniform(0, 2);
                break;
        }
    }
    qp.Aeq = Eigen::MatrixXd::Zero(nd, nm);
    for (int k = 0; k < nd; ++k)
        for (int i = 0; i < nm; ++i)
            if (r.below(3) != 0)
                qp.Aeq(k, i) = r.uniform(-0.05, 0.05) * std::pow(10.0, r.uniform(-3, 0));
    if (nd > 1 && r.below(4) == 0)
        qp.Aeq.row(nd - 1) = qp.Aeq.row(0) * r.uniform(-2, 2);  // dependent
    makeInfeasible(qp, r);
    return qp;
}

}  // namespace

namespace {

// Problems that crashed Ipopt, found by random testing (the dense generator below): a
// linear program or a QP with diagonal Q, fixed variables, coefficients from 1e-4 to 1e2.
struct Recorded {
    int rows;
    std::vector<double> q, c, aeq, beq, lb, ub;  // q: Q's diagonal; aeq row by row
};
const std::vector<Recorded> kCrashed = {
    {3,
     {0, 0},
     {-1.0971646702870808, 7.3638435363387345},
     {-6.578359777395379, 0, -1.1757174677413873, 0, 3.7493913160301426, 0.0034411955314909378},
     {-234.74369667626874, -41.95457134662081, 133.92818825337042},
     {20.890047077215932, 13.101377652753376},
     {43.056654389487846, 28.436622068346516}},
    {2,
     {0.95091755659874266, 0.66724283905045056, 0.37130176407344639, 0.10272175529363659,
      0.84657864978048902},
     {0, 0, 8.3722430360509943, -6.0456544909950685, 0},
     {-0.47504828085511019, 0, 0, 0.001714557965632346, 151.99495463009498, -6.96671207255529, 0, 0,
      0, 0.11634268738520351},
     {8022.8631610736738, -258.71218912245729},
     {38.018937483669966, 0.49164874612728227, 39.626255714081751, 24.598812119682954,
      34.721140465064494},
     {38.018937483669966, 7.8698261642449143, 46.965432411765931, 63.549246962745272,
      55.072444867251768}},
    {4,
     {0, 0.71401596854427085, 0},
     {0, -5.5520331890298591, 0},
     {-0.00019015807087471157, 0.48202174142892484, 0, -13.807253996555168, 0,
      -0.0046345626866945181, 0, 11.295385845080393, 0, 0, 0, 0},
     {9.0357530545482376, -266.17972204182053, 211.82379749070478, 0},
     {18.866638292576209, 4.1185003317433857, 37.874324846670824},
     {20.689484047903427, 20.293031560903891, 59.973619612896542}},
    {2,
     {0.2023514987611239, 0.23850449041957567, 0, 0, 0, 0, 0},
     {-1.8305353666995527, 0, 0, -1.0640544934340712, -8.5967538664452245, 2.599439020337837, 0},
     {49.141864796188422, 0, -2.363476194399567, 0, -285.08348442148315, 0, 7.4172090343318722, 0,
      -0.095734518965553156, 0.00047717081983573555, -845.689800813891, -0.80193684885851002, 0,
      0.17074631398432891},
     {-11697.554083344152, -23422.09394648132},
     {36.114661990471575, 19.804909108489127, 14.165979298714005, 27.652445985712827,
      39.252464283668417, 38.988069549863155, 26.972578936137847},
     {36.114661990471575, 19.804909108489127, 19.537028321269332, 27.652445985712827,
      51.258712576224937, 56.996941377427831, 26.972578936137847}},
    {3,
     {0.75395685917968303, 0, 0},
     {0, 8.6267839286977441, -7.4262625820974613},
     {0, 49.607090525732609, 0.022832320116601579, 0, 2.8128789775587864, -0.013517995841393489, 0,
      -95.173263093580942, 0},
     {2061.8139304310298, 116.69630365639723, -3955.0396279397801},
     {7.6436826132214861, 39.454918299537908, 22.808107888082489},
     {46.40802760382055, 56.579012376683387, 52.941235849668814}},
};

QuadraticProgram fromRecord(const Recorded& r) {
    const int n = static_cast<int>(r.c.size());
    QuadraticProgram qp;
    qp.Q = Eigen::VectorXd::Map(r.q.data(), n).asDiagonal();
    qp.c = Eigen::VectorXd::Map(r.c.data(), n);
    qp.Aeq =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            r.aeq.data(), r.rows, n);
    qp.beq = Eigen::VectorXd::Map(r.beq.data(), r.rows);
    qp.lb = Eigen::VectorXd::Map(r.lb.data(), n);
    qp.ub = Eigen::VectorXd::Map(r.ub.data(), n);
    return qp;
}

// Not solved (these have no solution), the point inside the bounds, a reason given.
void expectCleanFailure(const QuadraticProgram& qp, const QpSolution& s, const std::string& what) {
    ASSERT_TRUE(s.status == QpStatus::Infeasible || s.status == QpStatus::Failed)
        << what << ": " << toString(s.status) << " " << s.message;
    EXPECT_FALSE(s.message.empty()) << what;
    ASSERT_EQ(s.x.size(), qp.variables()) << what;
    for (int i = 0; i < qp.variables(); ++i) {
        EXPECT_GE(s.x[i], qp.lb[i] - 1e-9 * (1 + std::abs(qp.lb[i]))) << what;
        EXPECT_LE(s.x[i], qp.ub[i] + 1e-9 * (1 + std::abs(qp.ub[i]))) << what;
    }
}

}  // namespace

TEST(InfeasibleQp, TheProblemsThatCrashedIpoptEndCleanly) {
    for (size_t k = 0; k < kCrashed.size(); ++k) {
        const QuadraticProgram qp = fromRecord(kCrashed[k]);
        const QpSolution s = solveQuadraticProgram(qp);
        expectCleanFailure(qp, s, "recorded problem " + std::to_string(k));
        EXPECT_NE(s.ipoptStatus, "not run");  // every row alone is reachable: Ipopt ran
    }
    // The first one is clearly infeasible (x2 would need 40, above its bound 28.4).
    const QuadraticProgram lp = fromRecord(kCrashed[0]);
    expectCleanInfeasible(lp, solveQuadraticProgram(lp), "the first recorded LP");
}

TEST(InfeasibleQp, RandomProblemsLikeThoseThatCrashedEndCleanly) {
    // The generator that found the problems above (about 1 in 300 crashed Ipopt): beq from
    // a point partly outside the box, coefficients over six decades.
    Random r(2);  // this sequence crashes Ipopt without the fix (as do about 1 in 3 seeds)
    for (int trial = 0; trial < 1000; ++trial) {
        const int n = 2 + r.below(10), m = 1 + r.below(4);
        QuadraticProgram qp;
        qp.Q = Eigen::MatrixXd::Zero(n, n);
        const int kind = r.below(3);
        for (int i = 0; i < n; ++i)
            qp.Q(i, i) = kind == 0   ? 1.0
                         : kind == 1 ? r.uniform(0, 1e-3)
                                     : (r.below(2) ? 0 : r.uniform());
        qp.c = Eigen::VectorXd::Zero(n);
        for (int i = 0; i < n; ++i)
            if (r.below(2)) qp.c[i] = r.uniform(-10, 10);
        qp.Aeq = Eigen::MatrixXd::Zero(m, n);
        for (int k = 0; k < m; ++k)
            for (int j = 0; j < n; ++j)
                if (r.below(2)) qp.Aeq(k, j) = std::pow(10.0, r.uniform(-3, 3)) * r.uniform(-1, 1);
        qp.lb.resize(n);
        qp.ub.resize(n);
        Eigen::VectorXd point(n);
        for (int i = 0; i < n; ++i) {
            qp.lb[i] = r.uniform(0, 50);
            qp.ub[i] = qp.lb[i] + (r.below(4) == 0 ? 0 : r.uniform(0, 50));
            point[i] = qp.lb[i] + r.uniform() * (qp.ub[i] - qp.lb[i]);
            if (r.below(3) == 0)
                point[i] = r.below(2) ? qp.lb[i] - r.uniform(0, 20) : qp.ub[i] + r.uniform(0, 20);
        }
        qp.beq = qp.Aeq * point;
        const QpSolution s = solveQuadraticProgram(qp);
        const std::string what = "trial " + std::to_string(trial);
        ASSERT_NE(s.status, QpStatus::Invalid) << what << ": " << s.message;
        if (s.status != QpStatus::Solved) expectCleanFailure(qp, s, what);
    }
}

TEST(InfeasibleQp, RandomInfeasibleProblemsOfEveryEquilibrationTypeAreInfeasible) {
    int ipoptRuns = 0, total = 0;
    for (auto type :
         {model::EquilibrationType::MinimumActivation, model::EquilibrationType::MinimumForce,
          model::EquilibrationType::UserDefined}) {
        Random r(1000 + static_cast<std::uint32_t>(type));
        for (int trial = 0; trial < 150; ++trial) {
            const QuadraticProgram qp = equilibrationShaped(type, r);
            const QpSolution s = solveQuadraticProgram(qp);
            expectCleanInfeasible(qp, s,
                                  std::string(toString(type)) + " trial " + std::to_string(trial));
            ipoptRuns += s.ipoptStatus != "not run";
            ++total;
        }
    }
    // Most must reach Ipopt (no row out of reach on its own), or this tests little.
    EXPECT_GT(ipoptRuns, total / 3) << ipoptRuns << " of " << total;
}

TEST(InfeasibleQp, RandomThreeLinkModelsWithoutInertiaEquilibrateCleanly) {
    // The tutorial's ten-muscle pendulum with two links stripped of their inertia, random
    // EqBounds, costs and postures, through each EquilibrationType: solved or infeasible,
    // and when not solved the Simulation is left as it was.
    model::LoadedModel loaded = model::loadModel(SINEW_MODELS "/three_link_pendulum_muscles.nmcb");
    ASSERT_TRUE(loaded.compiled.ok());
    const model::Model base = *loaded.compiled.model;
    Random r(12);
    int infeasible = 0, solved = 0;
    for (int trial = 0; trial < 40; ++trial) {
        model::Model m = base;
        const int keep = 1 + r.below(3);
        for (int b = 1; b <= 3; ++b)
            if (b != keep) m.bodies[b].inertia.setZero();
        for (auto& n : m.neurons) {
            n.eqLower = r.below(2) == 0 ? 0.01 : r.uniform() * r.uniform();
            n.eqUpper = r.below(2) == 0
                            ? 0.95
                            : n.eqLower + (r.below(6) == 0 ? 0 : r.uniform(0, 1 - n.eqLower));
            n.eqCCost = r.below(2) == 0 ? 0 : r.uniform();
            n.eqQCost = 0.0;
        }
        for (int b = 1; b <= 3; ++b) m.bodies[b].dofs[0].position = r.uniform(-1, 1);
        for (auto type :
             {model::EquilibrationType::MinimumActivation, model::EquilibrationType::MinimumForce,
              model::EquilibrationType::UserDefined}) {
            dynamics::Simulation sim(m);
            std::vector<double> before;
            for (int n = 0; n < static_cast<int>(m.neurons.size()); ++n)
                before.push_back(sim.neuronSynapse(n));
            EquilibrationOptions o;
            o.type = type;
            const EquilibrationResult res = equilibrate(sim, o);
            const std::string what =
                std::string(toString(type)) + " trial " + std::to_string(trial);
            ASSERT_TRUE(res.status == EquilibrationStatus::Solved ||
                        res.status == EquilibrationStatus::Infeasible)
                << what << ": " << res.message;
            if (res.solved()) {
                ++solved;
                continue;
            }
            ++infeasible;
            for (int n = 0; n < static_cast<int>(m.neurons.size()); ++n)
                EXPECT_EQ(sim.neuronSynapse(n), before[n]) << what;
        }
    }
    EXPECT_GT(infeasible, 10);
    EXPECT_GT(solved, 3);
}
