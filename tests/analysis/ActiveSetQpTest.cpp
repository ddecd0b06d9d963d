// The two QP solvers side by side: the dense active-set method (small problems, warm
// starts) and Ipopt with its polish (the solver of record) must agree on random problems,
// feasible and infeasible, and every certified answer must pass the KKT check.
#include <gtest/gtest.h>

#include "PortableRandom.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/QuadraticProgram.h"
#include "sinew/dynamics/Simulation.h"
#include "AnalysisModels.h"

using namespace sinew;
using namespace sinew::analysis;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using sinew::testing::Random;

// A random convex QP shaped like an equilibration: n forces in boxes (some fixed, some
// one-sided), m dense rows, Q positive definite, diagonal or semi-definite. feasible:
// beq is reached by a point inside the box; otherwise one row is pushed out of reach of
// the box only jointly (each row alone stays reachable, so the cheap row test does not
// catch it and both solvers really run).
QuadraticProgram randomProblem(Random& r, int n, int m, int kind, bool feasible) {
    QuadraticProgram qp;
    Eigen::MatrixXd B(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) B(i, j) = r.uniform(-1, 1);
    if (kind == 0) qp.Q = B * B.transpose() + 0.05 * Eigen::MatrixXd::Identity(n, n);
    else {
        qp.Q = Eigen::MatrixXd::Zero(n, n);
        for (int i = 0; i < n; ++i) qp.Q(i, i) = r.uniform(0.1, 3);
        if (kind == 2) qp.Q(0, 0) = 0;  // semi-definite
    }
    qp.c.resize(n);
    qp.lb.resize(n);
    qp.ub.resize(n);
    for (int i = 0; i < n; ++i) {
        qp.c[i] = r.uniform(-3, 3);
        qp.lb[i] = r.uniform(-2, 0);
        qp.ub[i] = qp.lb[i] + r.uniform(0.2, 3);
    }
    if (n > 3) qp.ub[1] = qp.lb[1];  // a fixed variable
    if (n > 4) qp.ub[2] = kInf;      // one-sided
    qp.Aeq.resize(m, n);
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < n; ++j) qp.Aeq(i, j) = r.uniform(-1, 1);
    Eigen::VectorXd inside(n);
    for (int i = 0; i < n; ++i)
        inside[i] = std::isfinite(qp.ub[i]) ? qp.lb[i] + r.uniform() * (qp.ub[i] - qp.lb[i])
                                            : qp.lb[i] + r.uniform(0, 2);
    qp.beq = qp.Aeq * inside;
    if (!feasible && m >= 2) {
        // Rows 0 and 1 made equal on the left and contradictory on the right: each can be
        // met alone, not both.
        qp.Aeq.row(1) = qp.Aeq.row(0);
        qp.beq[1] = qp.beq[0] + 1.0;
    }
    return qp;
}

QpOptions withMethod(QpMethod method) {
    QpOptions o;
    o.method = method;
    return o;
}

void expectCertified(const QuadraticProgram& qp, const QpSolution& s, const std::string& what) {
    ASSERT_EQ(s.status, QpStatus::Solved) << what << ": " << s.message;
    EXPECT_TRUE(s.polished) << what;
    EXPECT_EQ(kktViolation(qp, s.x, s.lambda, s.zL, s.zU, 1e-9), "") << what;
    EXPECT_LT(s.maxResidual, 1e-9) << what;
}

}  // namespace

TEST(ActiveSetQp, AgreesWithIpoptOnRandomFeasibleProblems) {
    Random r(20261215);
    int activeSetWins = 0;
    for (int trial = 0; trial < 120; ++trial) {
        const int n = 2 + r.below(30), m = 1 + r.below(std::min(n, 8));
        const QuadraticProgram qp = randomProblem(r, n, m, trial % 3, true);
        const std::string what = "trial " + std::to_string(trial) + " (" + std::to_string(n) +
                                 " x " + std::to_string(m) + ")";
        const QpSolution a = solveQuadraticProgram(qp, withMethod(QpMethod::ActiveSet));
        const QpSolution b = solveQuadraticProgram(qp, withMethod(QpMethod::Ipopt));
        ASSERT_EQ(b.status, QpStatus::Solved) << what << ": " << b.message;
        expectCertified(qp, a, what);
        EXPECT_EQ(b.solver, "Ipopt") << what;
        EXPECT_NEAR(a.f, b.f, 1e-9 * (1 + std::abs(b.f))) << what;
        activeSetWins += a.solver == "active-set";
        // Strictly convex: the optimum is unique, so the points agree too.
        if (trial % 3 == 0) {
            EXPECT_LT((a.x - b.x).cwiseAbs().maxCoeff(), 1e-6) << what;
        }
    }
    // The active-set method itself solves (almost) all of them, not its Ipopt fallback.
    EXPECT_GE(activeSetWins, 110);
}

TEST(ActiveSetQp, InfeasibleProblemsEndInfeasibleEitherWay) {
    Random r(77);
    for (int trial = 0; trial < 30; ++trial) {
        const int n = 3 + r.below(20), m = 2 + r.below(4);
        const QuadraticProgram qp = randomProblem(r, n, m, trial % 3, false);
        const std::string what = "trial " + std::to_string(trial);
        const QpSolution a = solveQuadraticProgram(qp, withMethod(QpMethod::ActiveSet));
        const QpSolution b = solveQuadraticProgram(qp, withMethod(QpMethod::Ipopt));
        EXPECT_EQ(a.status, QpStatus::Infeasible) << what << ": " << a.message;
        EXPECT_EQ(b.status, QpStatus::Infeasible) << what << ": " << b.message;
        EXPECT_FALSE(a.polished) << what;
        ASSERT_EQ(a.x.size(), n) << what;
        for (int i = 0; i < n; ++i) {
            EXPECT_GE(a.x[i], qp.lb[i] - 1e-9) << what;
            EXPECT_LE(a.x[i], qp.ub[i] + 1e-9) << what;
        }
    }
}

TEST(ActiveSetQp, WarmStartFromANearbyProblemTakesFewerIterations) {
    // A sequence of problems whose right-hand side drifts a little, as the gravity torques
    // do when the posture changes: each warm-started solve equals the cold one and needs
    // fewer active-set iterations in total.
    Random r(5);
    const int n = 24, m = 6;
    QuadraticProgram qp = randomProblem(r, n, m, 1, true);
    const Eigen::VectorXd drift = Eigen::VectorXd::Random(m) * 0.01;
    int cold = 0, warm = 0;
    QpSolution previous = solveQuadraticProgram(qp);
    ASSERT_EQ(previous.status, QpStatus::Solved);
    for (int k = 0; k < 20; ++k) {
        qp.beq += drift;
        QpOptions o;
        o.warmStart = warmStartFrom(previous);
        const QpSolution w = solveQuadraticProgram(qp, o);
        const QpSolution c = solveQuadraticProgram(qp);
        expectCertified(qp, w, "step " + std::to_string(k));
        expectCertified(qp, c, "step " + std::to_string(k));
        EXPECT_NEAR(w.f, c.f, 1e-9 * (1 + std::abs(c.f)));
        EXPECT_EQ(w.solver, "active-set");
        warm += w.activeSetIterations;
        cold += c.activeSetIterations;
        previous = w;
    }
    EXPECT_LT(warm, cold);
}

TEST(ActiveSetQp, WarmStartOfTheWrongSizeIsIgnored) {
    Random r(9);
    const QuadraticProgram qp = randomProblem(r, 8, 3, 0, true);
    QpOptions o;
    o.warmStart = QpStart{Eigen::VectorXd::Ones(5), Eigen::VectorXd::Zero(5),
                          Eigen::VectorXd::Constant(5, std::nan(""))};
    expectCertified(qp, solveQuadraticProgram(qp, o), "wrong-size warm start");
}

TEST(ActiveSetQp, LargeProblemsGoToIpoptUnlessAsked) {
    Random r(3);
    const QuadraticProgram qp = randomProblem(r, 70, 10, 1, true);
    const QpSolution automatic = solveQuadraticProgram(qp);
    expectCertified(qp, automatic, "automatic");
    EXPECT_EQ(automatic.solver, "Ipopt");
    const QpSolution forced = solveQuadraticProgram(qp, withMethod(QpMethod::ActiveSet));
    expectCertified(qp, forced, "forced");
    EXPECT_EQ(forced.solver, "active-set");
    EXPECT_NEAR(forced.f, automatic.f, 1e-9 * (1 + std::abs(automatic.f)));
}

TEST(ActiveSetQp, KktCheckRejectsWrongAnswers) {
    // min 1/2 |x|^2 s.t. x1 + x2 = 2, x1 >= 1.5: x = (1.5, 0.5), lambda = 0.5, zL1 = 1.
    QuadraticProgram qp;
    qp.Q = Eigen::Matrix2d::Identity();
    qp.c = Eigen::Vector2d::Zero();
    qp.Aeq = Eigen::RowVector2d(1, 1);
    qp.beq = Eigen::VectorXd::Constant(1, 2);
    qp.lb = Eigen::Vector2d(1.5, -kInf);
    qp.ub = Eigen::Vector2d(kInf, kInf);
    const Eigen::Vector2d x(1.5, 0.5), zL(1, 0), zU(0, 0);
    const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(1, 0.5);
    EXPECT_EQ(kktViolation(qp, x, lambda, zL, zU, 1e-12), "");
    EXPECT_NE(kktViolation(qp, Eigen::Vector2d(1, 1), lambda, zL, zU, 1e-12), "");  // out of box
    EXPECT_NE(kktViolation(qp, Eigen::Vector2d(1.6, 0.5), lambda, zL, zU, 1e-12), "");  // Aeq
    EXPECT_NE(kktViolation(qp, Eigen::Vector2d(1.6, 0.4), lambda, zL, zU, 1e-12), "");  // compl.
    EXPECT_NE(kktViolation(qp, x, Eigen::VectorXd::Constant(1, 0.4), zL, zU, 1e-12), "");
    EXPECT_NE(kktViolation(qp, x, lambda, Eigen::Vector2d(-1, 0), zU, 1e-12), "");
}

TEST(ActiveSetQp, TutorialEquilibrationIsSolvedByTheActiveSetMethod) {
    // F6 of the tutorial at 20 degrees per joint: the active-set method answers, with the
    // same forces as Ipopt's solve.
    dynamics::Simulation sim(sinew::testing::shippedAt(20));
    EquilibrationOptions fast, slow;
    fast.apply = slow.apply = false;
    slow.qp.method = QpMethod::Ipopt;
    const EquilibrationResult a = equilibrate(sim, fast);
    const EquilibrationResult b = equilibrate(sim, slow);
    ASSERT_TRUE(a.solved()) << a.message;
    ASSERT_TRUE(b.solved()) << b.message;
    EXPECT_TRUE(a.polished);
    EXPECT_EQ(a.iterations, 0);  // Ipopt did not run
    ASSERT_EQ(a.muscles.size(), b.muscles.size());
    for (size_t i = 0; i < a.muscles.size(); ++i)
        EXPECT_NEAR(a.muscles[i].x, b.muscles[i].x, 1e-6 * (1 + std::abs(b.muscles[i].x)))
            << a.muscles[i].name;
    EXPECT_LT(a.maxResidual, 1e-9);
}
