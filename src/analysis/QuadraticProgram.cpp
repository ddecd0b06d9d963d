#include "sinew/analysis/QuadraticProgram.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "QpActiveSet.h"
#include "QpCommon.h"
#include "QpIpopt.h"

// solveQuadraticProgram: the small problems by the active-set method (QpActiveSet.cpp), the
// rest by Ipopt (QpIpopt.cpp) and the active-set polish, and, when there is no solution,
// the infeasibility diagnosis: the rows no point of the box can balance, and the point of
// the box closest to Aeq x = beq.
namespace sinew::analysis {

using namespace detail;

namespace {

// Which rows of Aeq x = beq no x in the box can satisfy, each row on its own.
std::vector<int> unreachable(const QuadraticProgram& qp, double tol) {
    std::vector<int> out;
    for (int i = 0; i < qp.constraints(); ++i) {
        double lo = 0, hi = 0, scale = std::abs(qp.beq[i]);
        for (int j = 0; j < qp.variables(); ++j) {
            const double a = qp.Aeq(i, j);
            if (a == 0) continue;
            const double p = a * qp.lb[j], q = a * qp.ub[j];
            lo += std::isnan(p) ? 0 : std::min(p, q);
            hi += std::isnan(q) ? 0 : std::max(p, q);
            if (std::isfinite(p)) scale = std::max(scale, std::abs(p));
            if (std::isfinite(q)) scale = std::max(scale, std::abs(q));
        }
        const double t = tol * std::max(1.0, scale);
        if (qp.beq[i] < lo - t || qp.beq[i] > hi + t) out.push_back(i);
    }
    return out;
}

}  // namespace

QpStart warmStartFrom(const QpSolution& solution) {
    return QpStart{solution.x, solution.zL, solution.zU};
}

std::string kktViolation(const QuadraticProgram& qp, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& lambda, const Eigen::VectorXd& zL,
                         const Eigen::VectorXd& zU, double feasibilityTolerance, double tol) {
    const int n = qp.variables(), m = qp.constraints();
    if (x.size() != n || lambda.size() != m || zL.size() != n || zU.size() != n)
        return "the solution's sizes do not match the problem";
    if (!x.allFinite() || !lambda.allFinite() || !zL.allFinite() || !zU.allFinite())
        return "the solution holds a NaN or an infinity";
    std::ostringstream e;
    for (int i = 0; i < n; ++i)
        if (x[i] < qp.lb[i] || x[i] > qp.ub[i]) {
            e << "variable " << i + 1 << " = " << x[i] << " is outside [" << qp.lb[i] << ", "
              << qp.ub[i] << "]";
            return e.str();
        }
    if (const double r = maxAbs(qp.Aeq * x - qp.beq); r > feasibilityTolerance) {
        e << "|Aeq x - beq| = " << r << " > " << feasibilityTolerance;
        return e.str();
    }
    const Eigen::VectorXd g = qp.gradient(x);
    const Eigen::VectorXd Atl = qp.Aeq.transpose() * lambda;
    const double scale = 1 + std::max(maxAbs(g), maxAbs(Atl));
    if (const double s = maxAbs(g - Atl - zL + zU); s > tol * scale) {
        e << "stationarity: |grad f - Aeq' lambda - zL + zU| = " << s;
        return e.str();
    }
    for (int i = 0; i < n; ++i) {
        if (zL[i] < 0 || zU[i] < 0) {
            e << "bound multiplier of variable " << i + 1 << " is negative";
            return e.str();
        }
        // A multiplier beyond rounding needs its bound exactly active.
        if (zL[i] > tol * scale && x[i] != qp.lb[i]) {
            e << "complementarity: variable " << i + 1 << " is off its lower bound by "
              << x[i] - qp.lb[i] << " with multiplier " << zL[i];
            return e.str();
        }
        if (zU[i] > tol * scale && x[i] != qp.ub[i]) {
            e << "complementarity: variable " << i + 1 << " is off its upper bound by "
              << qp.ub[i] - x[i] << " with multiplier " << zU[i];
            return e.str();
        }
    }
    return {};
}

double QuadraticProgram::objective(const Eigen::VectorXd& x) const {
    const Eigen::VectorXd d = x0.size() ? Eigen::VectorXd(x - x0) : x;
    return 0.5 * d.dot(Q * d) + c.dot(d);
}

Eigen::VectorXd QuadraticProgram::gradient(const Eigen::VectorXd& x) const {
    const Eigen::VectorXd d = x0.size() ? Eigen::VectorXd(x - x0) : x;
    return 0.5 * (Q + Q.transpose()) * d + c;
}

std::string QuadraticProgram::validate() const {
    const int n = variables(), m = constraints();
    std::ostringstream e;
    if (Q.rows() != n || Q.cols() != n) e << "Q is " << Q.rows() << "x" << Q.cols() << ", not " << n << "x" << n << ". ";
    if (x0.size() && x0.size() != n) e << "x0 has " << x0.size() << " entries, not " << n << ". ";
    if (Aeq.rows() != m || Aeq.cols() != n) e << "Aeq is " << Aeq.rows() << "x" << Aeq.cols() << ", not " << m << "x" << n << ". ";
    if (lb.size() != n || ub.size() != n) e << "bounds have " << lb.size() << "/" << ub.size() << " entries, not " << n << ". ";
    if (!e.str().empty()) return e.str();
    if (!Q.allFinite() || !c.allFinite() || !Aeq.allFinite() || !beq.allFinite() ||
        (x0.size() && !x0.allFinite()))
        e << "the problem holds a NaN or an infinity. ";
    for (int i = 0; i < n; ++i) {
        if (std::isnan(lb[i]) || std::isnan(ub[i])) e << "bound " << i + 1 << " is NaN. ";
        else if (lb[i] > ub[i]) e << "variable " << i + 1 << " has LB " << lb[i] << " > UB " << ub[i] << ". ";
    }
    return e.str();
}

const char* toString(QpStatus s) {
    switch (s) {
        case QpStatus::Solved: return "solved";
        case QpStatus::Infeasible: return "infeasible";
        case QpStatus::Failed: return "failed";
        case QpStatus::Invalid: return "invalid";
    }
    return "failed";
}

QpSolution solveQuadraticProgram(const QuadraticProgram& qp, const QpOptions& options) {
    QpSolution sol;
    const int n = qp.variables(), m = qp.constraints();
    if (std::string problem = qp.validate(); !problem.empty()) {
        sol.status = QpStatus::Invalid;
        sol.message = problem;
        return sol;
    }
    auto finish = [&](QpSolution& s) {
        s.f = s.x.size() ? qp.objective(s.x) : 0.0;
        s.residual = s.x.size() ? Eigen::VectorXd(qp.Aeq * s.x - qp.beq) : Eigen::VectorXd(-qp.beq);
        s.maxResidual = maxAbs(s.residual);
    };
    if (n == 0) {
        sol.x = Eigen::VectorXd(0);
        sol.zL = sol.zU = Eigen::VectorXd(0);
        sol.lambda = Eigen::VectorXd::Zero(m);
        finish(sol);
        sol.status = sol.maxResidual <= options.feasibilityTolerance ? QpStatus::Solved
                                                                      : QpStatus::Infeasible;
        sol.message = sol.status == QpStatus::Solved ? "no variables" : "no variables to satisfy the constraints";
        for (int i = 0; i < m; ++i)
            if (std::abs(qp.beq[i]) > options.feasibilityTolerance) sol.unreachableRows.push_back(i), sol.unbalancedRows.push_back(i);
        sol.closestResidual = sol.residual;
        return sol;
    }

    // The closest the box can get to Aeq x = beq (bounded least squares): says which rows
    // cannot be balanced when the problem is infeasible. Posed as
    //   min 1/2 |s|^2  s.t.  Aeq x - s = beq,  lb <= x <= ub,  s free
    // rather than with Aeq'Aeq, which would square the conditioning.
    auto diagnose = [&](QpSolution& s) {
        const QuadraticProgram ls = elastic(qp, false, 1.0);
        std::vector<int> rows(m);
        for (int i = 0; i < m; ++i) rows[i] = i;
        IpoptRun run = runIpopt(ls, rows, interiorStart(ls), 1e-12, options.maxIterations, false,
                                options.ipoptOptions);
        s.iterations += run.iterations;
        Eigen::VectorXd closest = run.finalized ? clampToBox(qp, run.x.head(n))
                                                : clampToBox(qp, interiorStart(qp));
        s.closestResidual = qp.Aeq * closest - qp.beq;
        const double scale = std::max(1.0, maxAbs(qp.beq));
        for (int i = 0; i < m; ++i)
            if (std::abs(s.closestResidual[i]) > 1e-6 * scale) s.unbalancedRows.push_back(i);
        return closest;
    };

    sol.unreachableRows = unreachable(qp, 1e-12);
    if (!sol.unreachableRows.empty()) {
        sol.x = diagnose(sol);
        if (sol.unbalancedRows.empty()) sol.unbalancedRows = sol.unreachableRows;
        sol.status = QpStatus::Infeasible;
        sol.message = "some constraint rows cannot be reached within the bounds";
        sol.ipoptStatus = "not run";
        sol.solver = "Ipopt";  // its bounded least squares found the closest point
        sol.zL = sol.zU = Eigen::VectorXd::Zero(n);
        sol.lambda = Eigen::VectorXd::Zero(m);
        finish(sol);
        return sol;
    }

    const bool small = n + m <= options.activeSetMaxSize;
    if (options.method == QpMethod::ActiveSet || (options.method == QpMethod::Automatic && small)) {
        if (solveActiveSet(qp, options, sol)) {
            finish(sol);
            sol.status = QpStatus::Solved;
            sol.message = "optimal solution found";
            return sol;
        }
    }
    sol.solver = "Ipopt";

    std::vector<int> freeCols;
    for (int j = 0; j < n; ++j)
        if (!(qp.ub[j] - qp.lb[j] <= 0)) freeCols.push_back(j);
    const std::vector<int> rows = independentRows(qp.Aeq, freeCols);

    // First try: Mehrotra's predictor-corrector (fast on convex QPs) at the requested
    // tolerance, then the polish. It accepts every step and so can wander on an
    // infeasible problem: few iterations, then the default globalised method (the one that
    // detects infeasibility) at a tight tolerance.
    IpoptRun run;
    auto attempt = [&](double tol, int maxIter, bool mehrotra) {
        run = runIpopt(qp, rows, interiorStart(qp), tol, maxIter, mehrotra, options.ipoptOptions);
        sol.iterations += run.iterations;
        sol.ipoptStatus = run.status;
        if (run.finalized) {
            sol.x = run.x;
            sol.zL = run.zL;
            sol.zU = run.zU;
            sol.lambda = run.lambda;
        } else {
            sol.x = clampToBox(qp, interiorStart(qp));
            sol.zL = sol.zU = Eigen::VectorXd::Zero(n);
            sol.lambda = Eigen::VectorXd::Zero(m);
        }
        if (!run.succeeded) return false;
        sol.polished = false;
        if (options.polish) {
            Polished p = polish(qp, sol.x, sol.zL, sol.zU, sol.lambda, 2 * n + 10);
            if (p.accepted) {
                sol.x = p.x;
                sol.lambda = p.lambda;
                sol.zL = p.zL;
                sol.zU = p.zU;
                sol.polished = p.certified && kktViolation(qp, p.x, p.lambda, p.zL, p.zU,
                                                           options.feasibilityTolerance)
                                                  .empty();
            }
        }
        finish(sol);
        return sol.maxResidual <= options.feasibilityTolerance;
    };
    bool solved = attempt(options.tolerance, std::min(options.maxIterations, 50), options.mehrotra);
    if (!solved) solved = attempt(std::min(options.tolerance, 1e-12), options.maxIterations, false);
    if (solved) {
        sol.status = QpStatus::Solved;
        sol.message = "optimal solution found";
        return sol;
    }
    // Not solved: is it infeasible, or did Ipopt just not get there?
    const Eigen::VectorXd closest = diagnose(sol);
    if (!sol.unbalancedRows.empty()) {
        sol.status = QpStatus::Infeasible;
        sol.x = closest;
        sol.message = "no point within the bounds satisfies Aeq x = beq";
    } else {
        sol.status = QpStatus::Failed;
        std::ostringstream msg;
        msg << "Ipopt stopped with " << sol.ipoptStatus;
        if (run.succeeded)
            msg << " but the constraint residual is " << maxAbs(qp.Aeq * sol.x - qp.beq);
        sol.message = msg.str();
    }
    finish(sol);
    return sol;
}

}  // namespace sinew::analysis
