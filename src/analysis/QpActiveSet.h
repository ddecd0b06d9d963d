#pragma once
// The primal active-set method for the quadratic program (Nocedal and Wright, Numerical
// Optimization, 2nd ed., section 16.5): each step solves the equality-constrained problem on
// the free variables exactly through its KKT system (after a symmetric Ruiz scaling), stops
// at the first bound it meets and releases the bound whose multiplier has the wrong sign.
// It polishes Ipopt's point into the exact optimum, and solves small problems on its own.
#include <Eigen/Core>

#include "sinew/analysis/QuadraticProgram.h"

namespace sinew::analysis::detail {

struct Polished {
    bool accepted = false;   // x is better than Ipopt's
    bool certified = false;  // ... and carries an optimality certificate
    Eigen::VectorXd x, lambda, zL, zU;
};

// The active-set method started from xIn (snapped into the box, its nearly-active bounds
// fixed, as judged with the multipliers zL, zU); at most maxIterations steps.
Polished polish(const QuadraticProgram& qp, const Eigen::VectorXd& xIn, const Eigen::VectorXd& zL,
                const Eigen::VectorXd& zU, const Eigen::VectorXd& lambdaIn, int maxIterations,
                int* iterationsTaken = nullptr);

// Small problems: the active-set method on its own. From the warm start when there is one
// (its active bounds the first guess: one or two iterations when the problem changed a
// little); else, or when that gives no certificate, from the middle of the box through the
// elastic problem, whose active bounds then start the method on qp itself. True, with sol
// filled, only when the result passes the KKT check.
bool solveActiveSet(const QuadraticProgram& qp, const QpOptions& options, QpSolution& sol);

}  // namespace sinew::analysis::detail
