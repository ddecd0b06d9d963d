#pragma once
// A small dense convex quadratic program:
//   minimise  f(x) = 1/2 (x - x0)' Q (x - x0) + c' (x - x0)
//   subject to Aeq x = beq,  lb <= x <= ub.
// Small problems go to a dense primal active-set method (tens of microseconds, optionally
// warm-started from a previous solution); large ones, and any small one the active-set
// method cannot certify, to Ipopt (interior point), whose point is then polished on the
// active set it found. Either way a solution reported Solved with polished = true passes
// the same optimality check (KKT conditions: feasibility, stationarity, multiplier signs).
// Q must be symmetric positive semi-definite (zero is allowed: a linear program).
// Nothing here knows about muscles; the Equilibrator builds one of these.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sinew::analysis {

struct QuadraticProgram {
    Eigen::MatrixXd Q;    // n x n, symmetric PSD
    Eigen::VectorXd c;    // n
    Eigen::VectorXd x0;   // n; empty means zero
    Eigen::MatrixXd Aeq;  // m x n (m may be 0)
    Eigen::VectorXd beq;  // m
    Eigen::VectorXd lb;   // n (-inf allowed)
    Eigen::VectorXd ub;   // n (+inf allowed)

    int variables() const { return static_cast<int>(c.size()); }
    int constraints() const { return static_cast<int>(beq.size()); }
    double objective(const Eigen::VectorXd& x) const;
    Eigen::VectorXd gradient(const Eigen::VectorXd& x) const;
    // Empty when the dimensions agree and every number is finite (bounds may be infinite).
    std::string validate() const;
};

enum class QpStatus {
    Solved,      // optimal, |Aeq x - beq| within tolerance
    Infeasible,  // no x in the bounds satisfies Aeq x = beq
    Failed,      // Ipopt stopped for another reason (see message)
    Invalid,     // the problem itself is malformed (see message)
};
const char* toString(QpStatus s);

enum class QpMethod {
    Automatic,  // the active-set method up to activeSetMaxSize, else (and as fallback) Ipopt
    ActiveSet,  // the active-set method whatever the size; Ipopt only as fallback
    Ipopt,      // Ipopt and the polish only
};

// Where the active-set method starts: a previous solution of a problem of the same shape
// (the last posture's, when the posture changes a little). Its active bounds, read from x
// and the bound multipliers, are the first guess.
struct QpStart {
    Eigen::VectorXd x, zL, zU;
};

struct QpOptions {
    QpMethod method = QpMethod::Automatic;
    // Automatic: the active-set method when variables + constraints are at most this. Each
    // of its iterations factorises a dense KKT matrix of that size: the 10-link chain's QP
    // (48) is in and 4x faster than Ipopt, the 30-link chain's (148) stays with Ipopt.
    int activeSetMaxSize = 60;
    std::optional<QpStart> warmStart;  // used when its sizes match the problem's
    double tolerance = 1e-8;  // Ipopt's tol for the first try (the polish goes further)
    double feasibilityTolerance = 1e-9;  // max |Aeq x - beq| accepted as solved
    // Per Ipopt run. Tiny convex QPs take 5 to 30; more means trouble (an infeasible or
    // badly scaled problem), better reported than waited for.
    int maxIterations = 200;
    // After Ipopt: an active-set method from its point to the exact optimum (with an
    // optimality certificate), else a projection onto Aeq x = beq.
    bool polish = true;
    bool mehrotra = true;  // Mehrotra predictor-corrector (convex QPs)
    // Expert: further Ipopt options by name ("max_cpu_time", "30"), applied last.
    std::vector<std::pair<std::string, std::string>> ipoptOptions;
};

struct [[nodiscard]] QpSolution {
    QpStatus status = QpStatus::Failed;
    std::string message;     // Ipopt's status in words, or why it is infeasible
    std::string ipoptStatus;  // Ipopt's ApplicationReturnStatus name
    Eigen::VectorXd x;       // the solution (on Infeasible: the closest point found)
    double f = 0;            // objective at x
    Eigen::VectorXd lambda;  // equality multipliers: grad f = Aeq' lambda + zL - zU
    Eigen::VectorXd zL, zU;  // bound multipliers (>= 0)
    Eigen::VectorXd residual;  // Aeq x - beq
    double maxResidual = 0;    // max |residual|
    int iterations = 0;        // Ipopt iterations (all runs)
    int activeSetIterations = 0;  // iterations of the active-set method (0: not used)
    // "active-set" when the active-set method found and certified x, else "Ipopt".
    std::string solver;
    bool polished = false;  // x passed the optimality check (KKT) as the exact optimum
    // On Infeasible: the rows that cannot be satisfied within the bounds.
    std::vector<int> unreachableRows;   // beq_i outside [min, max] of Aeq_i x over the box
    std::vector<int> unbalancedRows;    // rows whose residual stays large at the closest
                                        // point (bounded least squares on Aeq x = beq)
    Eigen::VectorXd closestResidual;    // Aeq x - beq at that closest point
};

QpSolution solveQuadraticProgram(const QuadraticProgram& qp, const QpOptions& options = {});

// A solution's point and bound multipliers, as the warm start of the next solve.
QpStart warmStartFrom(const QpSolution& solution);

// The optimality certificate: empty when (x, lambda, zL, zU) satisfy the KKT conditions of
// the convex QP within tol (relative), else the first condition that fails, in words.
std::string kktViolation(const QuadraticProgram& qp, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& lambda, const Eigen::VectorXd& zL,
                         const Eigen::VectorXd& zU, double feasibilityTolerance, double tol = 1e-8);

}  // namespace sinew::analysis
