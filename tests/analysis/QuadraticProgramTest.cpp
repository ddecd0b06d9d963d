// The QP solver on problems solvable by hand.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "sinew/analysis/QuadraticProgram.h"

using namespace sinew::analysis;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

QuadraticProgram make(int n, int m) {
    QuadraticProgram qp;
    qp.Q = Eigen::MatrixXd::Identity(n, n);
    qp.c = Eigen::VectorXd::Zero(n);
    qp.Aeq = Eigen::MatrixXd::Zero(m, n);
    qp.beq = Eigen::VectorXd::Zero(m);
    qp.lb = Eigen::VectorXd::Constant(n, -kInf);
    qp.ub = Eigen::VectorXd::Constant(n, kInf);
    return qp;
}

}  // namespace

TEST(QuadraticProgram, UnconstrainedMinimumIsMinusQInverseC) {
    // f = 1/2 (2 x1^2 + 4 x2^2) + (-2 x1 + 8 x2): minimum at x = (1, -2), f = -9.
    QuadraticProgram qp = make(2, 0);
    qp.Q.diagonal() << 2, 4;
    qp.c << -2, 8;
    QpSolution s = solveQuadraticProgram(qp);
    ASSERT_EQ(s.status, QpStatus::Solved) << s.message;
    EXPECT_NEAR(s.x[0], 1.0, 1e-9);
    EXPECT_NEAR(s.x[1], -2.0, 1e-9);
    EXPECT_NEAR(s.f, -9.0, 1e-9);
}

TEST(QuadraticProgram, EqualityConstraintMinimumNormPoint) {
    // min 1/2 |x|^2 s.t. x1 + x2 + x3 = 3: x = (1,1,1), lambda = 1.
    QuadraticProgram qp = make(3, 1);
    qp.Aeq << 1, 1, 1;
    qp.beq << 3;
    QpSolution s = solveQuadraticProgram(qp);
    ASSERT_EQ(s.status, QpStatus::Solved) << s.message;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.x[i], 1.0, 1e-12);
    EXPECT_NEAR(s.lambda[0], 1.0, 1e-9);
    EXPECT_LT(s.maxResidual, 1e-13);
}

TEST(QuadraticProgram, ActiveBoundsAndEquality) {
    // min 1/2 |x|^2 s.t. x1 + x2 = 2, x1 >= 1.5 -> x = (1.5, 0.5); lambda = 0.5, zL1 = 1.
    QuadraticProgram qp = make(2, 1);
    qp.Aeq << 1, 1;
    qp.beq << 2;
    qp.lb << 1.5, -kInf;
    QpSolution s = solveQuadraticProgram(qp);
    ASSERT_EQ(s.status, QpStatus::Solved) << s.message;
    EXPECT_NEAR(s.x[0], 1.5, 1e-12);
    EXPECT_NEAR(s.x[1], 0.5, 1e-12);
    EXPECT_NEAR(s.lambda[0], 0.5, 1e-9);
    EXPECT_NEAR(s.zL[0], 1.0, 1e-8);
    EXPECT_TRUE(s.polished);
    EXPECT_LT(s.maxResidual, 1e-14);
}

TEST(QuadraticProgram, UpperBoundActiveWithLinearCost) {
    // min 1/2 (x1^2 + x2^2) - 10 x1 - 10 x2 with x <= (3, 20), x1 - x2 = -1:
    // unconstrained optimum (10,10) violates x1 <= 3... on the line x2 = x1 + 1 the optimum is
    // x1 = 9.5 > 3, so x1 = 3, x2 = 4.
    QuadraticProgram qp = make(2, 1);
    qp.c << -10, -10;
    qp.Aeq << 1, -1;
    qp.beq << -1;
    qp.ub << 3, 20;
    QpSolution s = solveQuadraticProgram(qp);
    ASSERT_EQ(s.status, QpStatus::Solved) << s.message;
    EXPECT_NEAR(s.x[0], 3.0, 1e-12);
    EXPECT_NEAR(s.x[1], 4.0, 1e-12);
    // grad f = (3-10, 4-10) = (-7, -6) = Aeq' lambda + zL - zU -> lambda = 6, zU1 = 13.
    EXPECT_NEAR(s.lambda[0], 6.0, 1e-8);
    EXPECT_NEAR(s.zU[0], 13.0, 1e-8);
    EXPECT_TRUE(s.polished);
    EXPECT_LT(s.maxResidual, 1e-14);
}

TEST(QuadraticProgram, LinearProgramWithZeroQ) {
    // min x1 + 2 x2 s.t. x1 + x2 = 1, 0 <= x <= 1 -> x = (1, 0), f = 1.
    QuadraticProgram qp = make(2, 1);
    qp.Q.setZero();
    qp.c << 1, 2;
    qp.Aeq << 1, 1;
    qp.beq << 1;
    qp.lb.setZero();
    qp.ub.setOnes();
    QpSolution s = solveQuadraticProgram(qp);
    ASSERT_EQ(s.status, QpStatus::Solved) << s.message;
    EXPECT_NEAR(s.x[0], 1.0, 1e-9);
    EXPECT_NEAR(s.x[1], 0.0, 1e-9);
    EXPECT_NEAR(s.f, 1.0, 1e-9);
}

TEST(QuadraticProgram, ShiftedTargetX0) {
    // f = 1/2 |x - x0|^2 with x0 = (2, 3) inside the box: x = x0, f = 0.
    QuadraticProgram qp = make(2, 0);
    qp.x0 = Eigen::Vector2d(2, 3);
    qp.lb.setZero();
    qp.ub.setConstant(10);
    QpSolution s = solveQuadraticProgram(qp);
    ASSERT_EQ(s.status, QpStatus::Solved) << s.message;
    EXPECT_NEAR(s.x[0], 2.0, 1e-8);
    EXPECT_NEAR(s.x[1], 3.0, 1e-8);
    EXPECT_NEAR(s.f, 0.0, 1e-12);
}

TEST(QuadraticProgram, DependentRowsAreHandled) {
    // The same constraint twice (and once scaled): x1 + x2 = 2 -> (1, 1).
    QuadraticProgram qp = make(2, 3);
    qp.Aeq << 1, 1, 1, 1, 2, 2;
    qp.beq << 2, 2, 4;
    QpSolution s = solveQuadraticProgram(qp);
    ASSERT_EQ(s.status, QpStatus::Solved) << s.message;
    EXPECT_NEAR(s.x[0], 1.0, 1e-12);
    EXPECT_NEAR(s.x[1], 1.0, 1e-12);
}

TEST(QuadraticProgram, FixedVariable) {
    // x1 fixed at 2 by its bounds; x1 + x2 = 5 -> x2 = 3.
    QuadraticProgram qp = make(2, 1);
    qp.Aeq << 1, 1;
    qp.beq << 5;
    qp.lb << 2, 0;
    qp.ub << 2, 10;
    QpSolution s = solveQuadraticProgram(qp);
    ASSERT_EQ(s.status, QpStatus::Solved) << s.message;
    EXPECT_NEAR(s.x[0], 2.0, 1e-12);
    EXPECT_NEAR(s.x[1], 3.0, 1e-12);
}

TEST(QuadraticProgram, RowOutOfReachIsInfeasible) {
    // 0 <= x <= 1, x1 + x2 = 3: the row cannot reach 3 (max 2).
    QuadraticProgram qp = make(2, 2);
    qp.Aeq << 1, 1, 1, -1;
    qp.beq << 3, 0;
    qp.lb.setZero();
    qp.ub.setOnes();
    QpSolution s = solveQuadraticProgram(qp);
    EXPECT_EQ(s.status, QpStatus::Infeasible);
    ASSERT_EQ(s.unreachableRows.size(), 1u);
    EXPECT_EQ(s.unreachableRows[0], 0);
    ASSERT_EQ(s.unbalancedRows.size(), 1u);
    EXPECT_EQ(s.unbalancedRows[0], 0);
    // Closest point (1, 1): residual -1 in row 0, 0 in row 1.
    EXPECT_NEAR(s.closestResidual[0], -1.0, 1e-6);
    EXPECT_NEAR(s.closestResidual[1], 0.0, 1e-6);
}

TEST(QuadraticProgram, JointlyInfeasibleRows) {
    // Each row reachable alone, not together: x1 + x2 = 2 and x1 - x2 = 1 with 0 <= x <= 1
    // need x = (1.5, 0.5).
    QuadraticProgram qp = make(2, 2);
    qp.Aeq << 1, 1, 1, -1;
    qp.beq << 2, 1;
    qp.lb.setZero();
    qp.ub.setOnes();
    QpSolution s = solveQuadraticProgram(qp);
    EXPECT_EQ(s.status, QpStatus::Infeasible) << s.message;
    EXPECT_TRUE(s.unreachableRows.empty());
    EXPECT_FALSE(s.unbalancedRows.empty());
    // Bounded least squares: the closest point is x = (1, 0.5) with residual (-0.5, -0.5).
    EXPECT_NEAR(s.closestResidual[0], -0.5, 1e-6);
    EXPECT_NEAR(s.closestResidual[1], -0.5, 1e-6);
}

TEST(QuadraticProgram, MalformedProblemIsInvalid) {
    QuadraticProgram qp = make(2, 1);
    qp.beq.resize(2);
    QpSolution s = solveQuadraticProgram(qp);
    EXPECT_EQ(s.status, QpStatus::Invalid);
    EXPECT_FALSE(s.message.empty());
}

namespace {

// The exact optimum by enumerating every active set (each variable free, at its lower or
// at its upper bound) and keeping the best feasible KKT point: the reference for small
// random QPs. Returns +inf when no pattern is feasible.
double bruteForceOptimum(const QuadraticProgram& qp) {
    const int n = qp.variables(), m = qp.constraints();
    double best = kInf;
    int patterns = 1;
    for (int i = 0; i < n; ++i) patterns *= 3;
    for (int p = 0; p < patterns; ++p) {
        std::vector<int> state(n);
        for (int i = 0, code = p; i < n; ++i, code /= 3) state[i] = code % 3;  // 0 free, 1 lb, 2 ub
        Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
        std::vector<int> F;
        for (int i = 0; i < n; ++i) {
            if (state[i] == 1) x[i] = qp.lb[i];
            else if (state[i] == 2) x[i] = qp.ub[i];
            else F.push_back(i);
        }
        const int nf = static_cast<int>(F.size());
        Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nf + m, nf + m);
        Eigen::VectorXd rhs(nf + m);
        const Eigen::VectorXd g0 = qp.gradient(x);
        for (int a = 0; a < nf; ++a) {
            for (int b = 0; b < nf; ++b) K(a, b) = qp.Q(F[a], F[b]);
            K.block(a, nf, 1, m) = qp.Aeq.col(F[a]).transpose();
            K.block(nf, a, m, 1) = qp.Aeq.col(F[a]);
            rhs[a] = -g0[F[a]];
        }
        rhs.tail(m) = qp.beq - qp.Aeq * x;
        Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
        if (nf + m > 0 && !lu.isInvertible()) continue;
        const Eigen::VectorXd sol = nf + m > 0 ? Eigen::VectorXd(lu.solve(rhs)) : Eigen::VectorXd();
        for (int k = 0; k < nf; ++k) x[F[k]] += sol[k];
        bool ok = (qp.Aeq * x - qp.beq).cwiseAbs().maxCoeff() < 1e-9;
        for (int i = 0; i < n && ok; ++i) ok = x[i] >= qp.lb[i] - 1e-9 && x[i] <= qp.ub[i] + 1e-9;
        if (ok) best = std::min(best, qp.objective(x));
    }
    return best;
}

}  // namespace

TEST(QuadraticProgram, RandomProblemsMatchActiveSetEnumeration) {
    // 60 random QPs with 6 variables, 2 equality rows, boxes, some fixed variables, and
    // Q positive definite, diagonal, or only semi-definite (a zero entry). The solver's
    // optimum equals the best vertex/face of the enumeration.
    std::srand(12345);
    int solved = 0, infeasible = 0;
    double worst = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const int n = 6, m = 2;
        QuadraticProgram qp = make(n, m);
        Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
        if (trial % 3 == 0) qp.Q = B * B.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
        else qp.Q = (Eigen::VectorXd::Random(n).cwiseAbs() * 2).asDiagonal();
        if (trial % 3 == 2) qp.Q(0, 0) = 0;  // semi-definite
        qp.c = Eigen::VectorXd::Random(n) * 3;
        qp.Aeq = Eigen::MatrixXd::Random(m, n);
        qp.lb = Eigen::VectorXd::Random(n) - Eigen::VectorXd::Constant(n, 1.0);
        qp.ub = qp.lb + Eigen::VectorXd::Random(n).cwiseAbs() * 2;
        if (trial % 5 == 0) qp.ub[3] = qp.lb[3];  // a fixed variable
        // A right-hand side reachable from inside the box most of the time.
        const Eigen::VectorXd inside = qp.lb + (qp.ub - qp.lb).cwiseProduct(
                                                   (Eigen::VectorXd::Random(n) + Eigen::VectorXd::Ones(n)) / 2);
        qp.beq = qp.Aeq * inside;
        if (trial % 7 == 0) qp.beq[0] += 20;  // out of reach
        const double reference = bruteForceOptimum(qp);
        const QpSolution s = solveQuadraticProgram(qp);
        if (!std::isfinite(reference)) {
            EXPECT_EQ(s.status, QpStatus::Infeasible) << "trial " << trial;
            ++infeasible;
            continue;
        }
        ASSERT_EQ(s.status, QpStatus::Solved) << "trial " << trial << ": " << s.message;
        ++solved;
        EXPECT_LT(s.maxResidual, 1e-12) << "trial " << trial;
        for (int i = 0; i < n; ++i) {
            EXPECT_GE(s.x[i], qp.lb[i] - 1e-12) << "trial " << trial;
            EXPECT_LE(s.x[i], qp.ub[i] + 1e-12) << "trial " << trial;
        }
        const double err = std::abs(s.f - reference) / (1 + std::abs(reference));
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-9) << "trial " << trial << ": " << s.f << " vs " << reference;
        EXPECT_TRUE(s.polished) << "trial " << trial;
    }
    EXPECT_GT(solved, 30);
    EXPECT_GT(infeasible, 3);
    char text[32];
    std::snprintf(text, sizeof text, "%.3e", worst);
    RecordProperty("worst_relative_objective_error", text);
}

// Ipopt's application is kept from solve to solve (it registers every option when made):
// an expert option given to one solve must not stay set for the next ones. Before the
// options were cleared, the time limit below stopped every later Ipopt solve on the thread
// at once, and the linear solver Debian's Ipopt does not have made them all fail.
TEST(QuadraticProgram, IpoptOptionsOfOneSolveDoNotStayForTheNext) {
    QuadraticProgram qp = make(3, 1);
    qp.Aeq << 1, 1, 1;
    qp.beq << 1;
    qp.lb.setZero();
    QpOptions ipopt;
    ipopt.method = QpMethod::Ipopt;
    ipopt.polish = false;
    const QpSolution plain = solveQuadraticProgram(qp, ipopt);
    ASSERT_EQ(plain.status, QpStatus::Solved) << plain.message;

    for (const std::pair<std::string, std::string>& option :
         {std::pair<std::string, std::string>{"max_cpu_time", "1e-12"},
          std::pair<std::string, std::string>{"linear_solver", "ma27"}}) {  // not in Debian
        QpOptions expert = ipopt;
        expert.ipoptOptions = {option};
        const QpSolution limited = solveQuadraticProgram(qp, expert);
        EXPECT_NE(limited.ipoptStatus, "Solve_Succeeded") << option.first;

        const QpSolution after = solveQuadraticProgram(qp, ipopt);
        ASSERT_EQ(after.status, QpStatus::Solved)
            << "after " << option.first << ": " << after.message;
        EXPECT_EQ(after.ipoptStatus, "Solve_Succeeded") << option.first;
        EXPECT_EQ(after.iterations, plain.iterations) << option.first;
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(after.x[i], 1.0 / 3, 1e-7);
    }
}
