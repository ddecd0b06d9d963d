#include "QpIpopt.h"

#include <Eigen/Dense>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>

namespace sinew::analysis::detail {

namespace {

constexpr double kIpoptInf = 2e19;  // beyond Ipopt's nlp_{lower,upper}_bound_inf (1e19)

// Ipopt's view of the QP. Only the rows in `rows` are given to Ipopt (a linearly
// independent subset of Aeq: Ipopt dislikes dependent equality rows).
class QpTnlp : public Ipopt::TNLP {
public:
    QpTnlp(const QuadraticProgram& qp, const std::vector<int>& rows, const Eigen::VectorXd& start)
        : qp_(qp), rows_(rows), start_(start) {
        const int n = qp.variables();
        for (int k = 0; k < static_cast<int>(rows_.size()); ++k)
            for (int j = 0; j < n; ++j)
                if (qp.Aeq(rows_[k], j) != 0.0) {
                    jac_.push_back({k, j});
                    jacValue_.push_back(qp.Aeq(rows_[k], j));
                }
        for (int i = 0; i < n; ++i)
            for (int j = 0; j <= i; ++j)
                if (qp.Q(i, j) != 0.0 || qp.Q(j, i) != 0.0) {
                    hess_.push_back({i, j});
                    hessValue_.push_back(0.5 * (qp.Q(i, j) + qp.Q(j, i)));
                }
        x0_ = qp.x0.size() ? qp.x0 : Eigen::VectorXd::Zero(n);
    }

    bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnzJac, Ipopt::Index& nnzHess,
                      IndexStyleEnum& style) override {
        n = qp_.variables();
        m = static_cast<Ipopt::Index>(rows_.size());
        nnzJac = static_cast<Ipopt::Index>(jac_.size());
        nnzHess = static_cast<Ipopt::Index>(hess_.size());
        style = C_STYLE;
        return true;
    }

    bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                         Ipopt::Number* gl, Ipopt::Number* gu) override {
        for (int i = 0; i < n; ++i) {
            xl[i] = std::isfinite(qp_.lb[i]) ? qp_.lb[i] : -kIpoptInf;
            xu[i] = std::isfinite(qp_.ub[i]) ? qp_.ub[i] : kIpoptInf;
        }
        for (int k = 0; k < m; ++k) gl[k] = gu[k] = qp_.beq[rows_[k]];
        return true;
    }

    bool get_variables_linearity(Ipopt::Index n, LinearityType* types) override {
        for (int i = 0; i < n; ++i) types[i] = NON_LINEAR;  // quadratic
        return true;
    }
    bool get_constraints_linearity(Ipopt::Index m, LinearityType* types) override {
        for (int k = 0; k < m; ++k) types[k] = LINEAR;
        return true;
    }

    bool get_starting_point(Ipopt::Index n, bool initX, Ipopt::Number* x, bool initZ,
                            Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool initLambda,
                            Ipopt::Number*) override {
        if (initZ || initLambda) return false;
        if (initX)
            for (int i = 0; i < n; ++i) x[i] = start_[i];
        return true;
    }

    // The objective, its gradient and the rows from their nonzeros: the dense products
    // were most of the callbacks' cost at a few hundred variables (the 100-link chain).
    bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
        const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(x, n) - x0_;
        f = qp_.c.dot(d);
        for (size_t e = 0; e < hess_.size(); ++e) {
            const int i = hess_[e].first, j = hess_[e].second;
            f += (i == j ? 0.5 : 1.0) * hessValue_[e] * d[i] * d[j];
        }
        return true;
    }
    bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
        const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(x, n) - x0_;
        Eigen::Map<Eigen::VectorXd> grad(g, n);
        grad = qp_.c;
        for (size_t e = 0; e < hess_.size(); ++e) {
            const int i = hess_[e].first, j = hess_[e].second;
            grad[i] += hessValue_[e] * d[j];
            if (i != j) grad[j] += hessValue_[e] * d[i];
        }
        return true;
    }
    bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m,
                Ipopt::Number* g) override {
        std::fill(g, g + m, 0.0);
        for (size_t e = 0; e < jac_.size(); ++e)
            g[jac_[e].first] += jacValue_[e] * x[jac_[e].second];
        return true;
    }
    bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                    Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
        if (!values) {
            for (size_t e = 0; e < jac_.size(); ++e) {
                iRow[e] = jac_[e].first;
                jCol[e] = jac_[e].second;
            }
        } else {
            std::copy(jacValue_.begin(), jacValue_.end(), values);
        }
        return true;
    }
    bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number objFactor, Ipopt::Index,
                const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
                Ipopt::Number* values) override {
        if (!values) {
            for (size_t e = 0; e < hess_.size(); ++e) {
                iRow[e] = hess_[e].first;
                jCol[e] = hess_[e].second;
            }
        } else {
            for (size_t e = 0; e < hess_.size(); ++e) values[e] = objFactor * hessValue_[e];
        }
        return true;
    }

    void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                           const Ipopt::Number* zL, const Ipopt::Number* zU, Ipopt::Index m,
                           const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                           const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
        x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
        zL_ = Eigen::Map<const Eigen::VectorXd>(zL, n);
        zU_ = Eigen::Map<const Eigen::VectorXd>(zU, n);
        lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
        for (int i = 0; i < n; ++i) {
            if (!std::isfinite(qp_.lb[i])) zL_[i] = 0;
            if (!std::isfinite(qp_.ub[i])) zU_[i] = 0;
        }
        finalized_ = true;
    }

    bool finalized_ = false;
    Eigen::VectorXd x_, zL_, zU_, lambda_;  // Ipopt's sign convention for lambda

private:
    const QuadraticProgram& qp_;
    const std::vector<int>& rows_;
    Eigen::VectorXd start_;
    Eigen::VectorXd x0_;
    std::vector<std::pair<int, int>> jac_, hess_;  // nonzeros: Aeq's rows, Q's lower triangle
    std::vector<double> jacValue_, hessValue_;     // their values, Q symmetrised
};

const char* ipoptStatusName(Ipopt::ApplicationReturnStatus s) {
    using namespace Ipopt;
    switch (s) {
        case Solve_Succeeded: return "Solve_Succeeded";
        case Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
        case Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
        case Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
        case Diverging_Iterates: return "Diverging_Iterates";
        case User_Requested_Stop: return "User_Requested_Stop";
        case Feasible_Point_Found: return "Feasible_Point_Found";
        case Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
        case Restoration_Failed: return "Restoration_Failed";
        case Error_In_Step_Computation: return "Error_In_Step_Computation";
        case Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
        case Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
        case Invalid_Problem_Definition: return "Invalid_Problem_Definition";
        case Invalid_Option: return "Invalid_Option";
        case Invalid_Number_Detected: return "Invalid_Number_Detected";
        case Unrecoverable_Exception: return "Unrecoverable_Exception";
        case NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
        case Insufficient_Memory: return "Insufficient_Memory";
        case Internal_Error: return "Internal_Error";
    }
    return "Unknown_Ipopt_Status";
}

}  // namespace

std::mutex& ipoptMutex() {
    static std::mutex m;
    return m;
}

// One Ipopt solve of qp restricted to `rows`. No console journal at all: Ipopt writes
// nothing to stdout.
IpoptRun runIpopt(const QuadraticProgram& qp, const std::vector<int>& rows,
                  const Eigen::VectorXd& start, double tol, int maxIter, bool mehrotra,
                  const std::vector<std::pair<std::string, std::string>>& extra) {
    const std::lock_guard<std::mutex> lock(ipoptMutex());
    IpoptRun run;
    Ipopt::SmartPtr<QpTnlp> tnlp = new QpTnlp(qp, rows, start);
    // One application per thread and algorithm, kept: creating one registers every Ipopt
    // option (a noticeable part of a tiny solve). Mehrotra's mode sets further options in
    // the list it runs with, so it gets an application of its own.
    thread_local Ipopt::SmartPtr<Ipopt::IpoptApplication> apps[2];
    Ipopt::SmartPtr<Ipopt::IpoptApplication>& app = apps[mehrotra ? 1 : 0];
    const bool fresh = Ipopt::IsNull(app);
    if (fresh) app = new Ipopt::IpoptApplication(false, false);
    auto opts = app->Options();
    // The application is kept, and with it its options: each solve starts from none, so
    // that one solve's expert options (a time limit, an unknown name) do not stay set for
    // every later solve on this thread.
    opts->clear();
    opts->SetIntegerValue("print_level", 0);
    opts->SetStringValue("sb", "yes");
    opts->SetStringValue("print_timing_statistics", "no");
    opts->SetNumericValue("tol", tol);
    opts->SetNumericValue("constr_viol_tol", tol);
    opts->SetNumericValue("acceptable_tol", tol * 100);
    opts->SetIntegerValue("max_iter", maxIter);
    opts->SetStringValue("jac_c_constant", "yes");
    opts->SetStringValue("jac_d_constant", "yes");
    opts->SetStringValue("hessian_constant", "yes");
    if (mehrotra) {
        opts->SetStringValue("mehrotra_algorithm", "yes");
        // The restoration phase inherits mehrotra_algorithm, but only the main algorithm's
        // probing mu oracle computes the affine step that Mehrotra's search direction reads
        // (PDSearchDirCalculator::ComputeSearchDirection): a restoration step dereferences a
        // null delta_aff and crashes (Ipopt 3.11, an infeasible LP or QP whose step
        // computation fails). The restoration phase is a plain interior-point method.
        opts->SetStringValue("resto.mehrotra_algorithm", "no");
    }
    // Speed on tiny dense problems: MUMPS's default workspace (+1000%) is mostly page
    // faults here, and the final polish makes a refinement step of every solve unneeded.
    opts->SetIntegerValue("mumps_mem_percent", 5);
    opts->SetIntegerValue("min_refinement_steps", 0);
    for (const auto& [key, value] : extra) {  // expert overrides, as Ipopt's text options
        char* end = nullptr;
        const long asInt = std::strtol(value.c_str(), &end, 10);
        if (end && *end == 0 && !value.empty()) {
            opts->SetIntegerValue(key, static_cast<Ipopt::Index>(asInt));
            continue;
        }
        const double asNum = std::strtod(value.c_str(), &end);
        if (end && *end == 0 && !value.empty()) opts->SetNumericValue(key, asNum);
        else opts->SetStringValue(key, value);
    }
    // A bound may equal another (a fixed force): treat it as a parameter.
    opts->SetStringValue("fixed_variable_treatment", "make_parameter");
    // No options file: an ipopt.opt in the working folder must not change results.
    if (fresh && app->Initialize(std::string()) != Ipopt::Solve_Succeeded) {
        app = nullptr;
        run.status = ipoptStatusName(Ipopt::Invalid_Option);
        return run;
    }
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));
    run.status = ipoptStatusName(status);
    run.succeeded = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
    if (auto stats = app->Statistics(); Ipopt::IsValid(stats))
        run.iterations = stats->IterationCount();
    run.finalized = tnlp->finalized_;
    if (run.finalized) {
        run.x = tnlp->x_;
        run.zL = tnlp->zL_;
        run.zU = tnlp->zU_;
        run.lambda = Eigen::VectorXd::Zero(qp.constraints());
        for (size_t k = 0; k < rows.size(); ++k) run.lambda[rows[k]] = -tnlp->lambda_[k];
    }
    return run;
}

// A linearly independent subset of the rows of A restricted to the columns in cols.
std::vector<int> independentRows(const Eigen::MatrixXd& A, const std::vector<int>& cols) {
    const int m = static_cast<int>(A.rows());
    std::vector<int> rows;
    if (m == 0) return rows;
    Eigen::MatrixXd At(cols.size(), m);
    for (size_t j = 0; j < cols.size(); ++j) At.row(j) = A.col(cols[j]).transpose();
    if (cols.empty()) return rows;
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(At);
    qr.setThreshold(1e-12);
    const int rank = static_cast<int>(qr.rank());
    for (int k = 0; k < rank; ++k) rows.push_back(qr.colsPermutation().indices()[k]);
    std::sort(rows.begin(), rows.end());
    return rows;
}

}  // namespace sinew::analysis::detail
