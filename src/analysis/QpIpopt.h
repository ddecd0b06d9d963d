#pragma once
// The quadratic program through Ipopt (an interior-point method; Debian's Ipopt 3.11 with
// MUMPS): one solve of the problem restricted to a linearly independent subset of its
// equality rows. Ipopt's own types stay in QpIpopt.cpp.
#include <Eigen/Core>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "sinew/analysis/QuadraticProgram.h"

namespace sinew::analysis::detail {

struct IpoptRun {
    bool succeeded = false;                 // Solve_Succeeded or Solved_To_Acceptable_Level
    std::string status = "Internal_Error";  // Ipopt's ApplicationReturnStatus, by name
    int iterations = 0;
    bool finalized = false;
    Eigen::VectorXd x, zL, zU, lambda;  // lambda in our convention, all rows of Aeq
};

// Held during every Ipopt solve in the process: MUMPS, Ipopt's linear solver, is not
// thread-safe (Ipopt 3.14 serialises its calls the same way; Debian's 3.11 does not), and
// threads do solve concurrently (the atlas's workers, Python threads without the GIL).
std::mutex& ipoptMutex();

// One Ipopt solve of qp restricted to `rows`, from `start`, to tolerance `tol`, with
// Mehrotra's predictor-corrector or the default globalised method, and `extra` options
// (Ipopt's names and text values). Solves are serialised process-wide.
IpoptRun runIpopt(const QuadraticProgram& qp, const std::vector<int>& rows,
                  const Eigen::VectorXd& start, double tol, int maxIter, bool mehrotra,
                  const std::vector<std::pair<std::string, std::string>>& extra);

// A linearly independent subset of the rows of A restricted to the columns in cols.
std::vector<int> independentRows(const Eigen::MatrixXd& A, const std::vector<int>& cols);

}  // namespace sinew::analysis::detail
