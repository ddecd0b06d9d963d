#include "sinew/analysis/QuadraticProgram.h"

#include <Eigen/Dense>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <sstream>

namespace sinew::analysis {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kIpoptInf = 2e19;  // beyond Ipopt's nlp_{lower,upper}_bound_inf (1e19)

double maxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// Ipopt's view of the QP. Only the rows in `rows` are given to Ipopt (a linearly
// independent subset of Aeq: Ipopt dislikes dependent equality rows).
class QpTnlp : public Ipopt::TNLP {
public:
    QpTnlp(const QuadraticProgram& qp, const std::vector<int>& rows, const Eigen::VectorXd& start)
        : qp_(qp), rows_(rows), start_(start) {
        const int n = qp.variables();
        for (int k = 0; k < static_cast<int>(rows_.size()); ++k)
            for (int j = 0; j < n; ++j)
                if (qp.Aeq(rows_[k], j) != 0.0) jac_.push_back({k, j});
        for (int i = 0; i < n; ++i)
            for (int j = 0; j <= i; ++j)
                if (qp.Q(i, j) != 0.0 || qp.Q(j, i) != 0.0) hess_.push_back({i, j});
        x0_ = qp.x0.size() ? qp.x0 : Eigen::VectorXd::Zero(n);
    }

    bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnzJac,
                      Ipopt::Index& nnzHess, IndexStyleEnum& style) override {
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

    bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
        f = qp_.objective(Eigen::Map<const Eigen::VectorXd>(x, n));
        return true;
    }
    bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
        Eigen::Map<Eigen::VectorXd>(g, n) = qp_.gradient(Eigen::Map<const Eigen::VectorXd>(x, n));
        return true;
    }
    bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
                Ipopt::Number* g) override {
        Eigen::Map<const Eigen::VectorXd> xv(x, n);
        for (int k = 0; k < m; ++k) g[k] = qp_.Aeq.row(rows_[k]).dot(xv);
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
            for (size_t e = 0; e < jac_.size(); ++e)
                values[e] = qp_.Aeq(rows_[jac_[e].first], jac_[e].second);
        }
        return true;
    }
    bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number objFactor, Ipopt::Index,
                const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* iRow,
                Ipopt::Index* jCol, Ipopt::Number* values) override {
        if (!values) {
            for (size_t e = 0; e < hess_.size(); ++e) {
                iRow[e] = hess_[e].first;
                jCol[e] = hess_[e].second;
            }
        } else {
            for (size_t e = 0; e < hess_.size(); ++e) {
                const int i = hess_[e].first, j = hess_[e].second;
                values[e] = objFactor * 0.5 * (qp_.Q(i, j) + qp_.Q(j, i));
            }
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
    std::vector<std::pair<int, int>> jac_, hess_;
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

struct IpoptRun {
    Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
    int iterations = 0;
    bool finalized = false;
    Eigen::VectorXd x, zL, zU, lambda;  // lambda in our convention, all rows of Aeq
};

// One Ipopt solve of qp restricted to `rows`. No console journal at all: Ipopt writes
// nothing to stdout.
IpoptRun runIpopt(const QuadraticProgram& qp, const std::vector<int>& rows,
                  const Eigen::VectorXd& start, double tol, int maxIter, bool mehrotra,
                  const std::vector<std::pair<std::string, std::string>>& extra) {
    // One Ipopt solve at a time in the process: MUMPS, Ipopt's linear solver, is not
    // thread-safe (Ipopt 3.14 serialises its calls the same way; Debian's 3.11 does not),
    // and threads do solve concurrently (the atlas's workers, Python threads without the GIL).
    static std::mutex ipoptMutex;
    const std::lock_guard<std::mutex> lock(ipoptMutex);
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
        run.status = Ipopt::Invalid_Option;
        return run;
    }
    run.status = app->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));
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

bool succeeded(Ipopt::ApplicationReturnStatus s) {
    return s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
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

Eigen::VectorXd clampToBox(const QuadraticProgram& qp, Eigen::VectorXd x) {
    for (int i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], qp.lb[i], qp.ub[i]);
    return x;
}

// A strictly interior point of the box, for Ipopt's start.
Eigen::VectorXd interiorStart(const QuadraticProgram& qp) {
    const int n = qp.variables();
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) {
        const double l = qp.lb[i], u = qp.ub[i];
        if (std::isfinite(l) && std::isfinite(u)) x[i] = 0.5 * (l + u);
        else if (std::isfinite(l)) x[i] = std::max(l + 1.0, 0.0);
        else if (std::isfinite(u)) x[i] = std::min(u - 1.0, 0.0);
        else x[i] = 0;
    }
    return x;
}

struct Polished {
    bool accepted = false;   // x is better than Ipopt's
    bool certified = false;  // ... and carries an optimality certificate
    Eigen::VectorXd x, lambda, zL, zU;
};

// Solves the symmetric (indefinite) KKT system K y = rhs after a symmetric Ruiz scaling,
// so that a tiny Q (MinimumActivation's 1/UB^2) beside O(1) constraint rows stays exact.
// False when K is singular on the right-hand side's range.
bool solveKkt(const Eigen::MatrixXd& K, const Eigen::VectorXd& rhs, Eigen::VectorXd& y) {
    const Eigen::Index N = K.rows();
    Eigen::VectorXd d = Eigen::VectorXd::Ones(N);
    Eigen::MatrixXd S = K;
    for (int pass = 0; pass < 4; ++pass) {
        for (Eigen::Index i = 0; i < N; ++i) {
            const double r = S.row(i).cwiseAbs().maxCoeff();
            const double f = r > 0 ? 1.0 / std::sqrt(r) : 1.0;
            d[i] *= f;
            S.row(i) *= f;
            S.col(i) *= f;
        }
    }
    const Eigen::VectorXd b = d.cwiseProduct(rhs);
    Eigen::VectorXd z = S.partialPivLu().solve(b);
    if (!z.allFinite() || maxAbs(S * z - b) > 1e-10 * (1 + maxAbs(b)))
        z = S.completeOrthogonalDecomposition().solve(b);
    y = d.cwiseProduct(z);
    return y.allFinite() && maxAbs(K * y - rhs) <= 1e-9 * (1 + maxAbs(rhs));
}

// Polish Ipopt's point into the exact optimum: a primal active-set method started from it
// (Ipopt's point snapped into the box, its nearly-active bounds fixed). Each step solves
// the equality-constrained QP on the free variables exactly (its KKT system), stops at the
// first bound it meets (ratio test), and releases the bound whose multiplier has the
// wrong sign; it ends with an optimality certificate (every variable in its bounds,
// Aeq x = beq, every active bound's multiplier of the right sign). Interior-point
// complementarity cannot tell a weakly active bound from a nearly active one; this can.
// Without a certificate: project onto Aeq x = beq along Ipopt's free variables only.
// The same method is the solver of small problems (solveActiveSet), started from a warm
// start or from the middle of the box.
Polished polish(const QuadraticProgram& qp, const Eigen::VectorXd& xIn, const Eigen::VectorXd& zL,
                const Eigen::VectorXd& zU, const Eigen::VectorXd& lambdaIn, int maxIterations,
                int* iterationsTaken = nullptr) {
    const int n = qp.variables(), m = qp.constraints();
    Polished out;
    std::vector<int> active(n, 0);  // -1 lower, +1 upper, 0 free
    std::vector<bool> fixed(n, false);
    Eigen::VectorXd x = clampToBox(qp, xIn);
    for (int i = 0; i < n; ++i) {
        const double l = qp.lb[i], u = qp.ub[i];
        const double range = std::isfinite(l) && std::isfinite(u) ? u - l : 1.0;
        const double near = 1e-12 * (1 + std::max(std::isfinite(l) ? std::abs(l) : 0.0,
                                                  std::isfinite(u) ? std::abs(u) : 0.0)) +
                            1e-7 * std::max(1.0, range);
        if (std::isfinite(l) && std::isfinite(u) && u - l <= 0) active[i] = -1, fixed[i] = true;
        else if (std::isfinite(l) && (x[i] - l <= near || (zL.size() && zL[i] > x[i] - l)))
            active[i] = -1;
        else if (std::isfinite(u) && (u - x[i] <= near || (zU.size() && zU[i] > u - x[i])))
            active[i] = 1;
        if (active[i] < 0) x[i] = l;
        if (active[i] > 0) x[i] = u;
    }
    const std::vector<int> initialActive = active;
    const Eigen::VectorXd xStart = x;
    const double r0 = maxAbs(qp.Aeq * xIn - qp.beq);
    const Eigen::MatrixXd Qs = 0.5 * (qp.Q + qp.Q.transpose());
    auto freeSet = [&]() {
        std::vector<int> F;
        for (int i = 0; i < n; ++i)
            if (!active[i]) F.push_back(i);
        return F;
    };
    auto finish = [&](const Eigen::VectorXd& y, const Eigen::VectorXd& lambda) {
        out.x = y;
        out.lambda = lambda;
        const Eigen::VectorXd mu = qp.gradient(y) - qp.Aeq.transpose() * lambda;
        out.zL = Eigen::VectorXd::Zero(n);
        out.zU = Eigen::VectorXd::Zero(n);
        for (int i = 0; i < n; ++i) {
            if (!active[i]) continue;
            out.zL[i] = std::max(mu[i], 0.0);
            out.zU[i] = std::max(-mu[i], 0.0);
        }
        out.accepted = true;
    };

    for (int iteration = 0; iteration < maxIterations; ++iteration) {
        if (iterationsTaken) *iterationsTaken = iteration + 1;
        const std::vector<int> F = freeSet();
        const int nf = static_cast<int>(F.size());
        Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
        Eigen::VectorXd d = Eigen::VectorXd::Zero(nf);
        if (nf > 0) {
            // KKT of the face: [Q_FF A_F'; A_F 0] [d; nu] = [-g_F; r], lambda = -nu.
            const Eigen::VectorXd g = qp.gradient(x);
            Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nf + m, nf + m);
            Eigen::VectorXd rhs(nf + m);
            for (int a = 0; a < nf; ++a) {
                for (int b = 0; b < nf; ++b) K(a, b) = Qs(F[a], F[b]);
                K.block(a, nf, 1, m) = qp.Aeq.col(F[a]).transpose();
                K.block(nf, a, m, 1) = qp.Aeq.col(F[a]);
                rhs[a] = -g[F[a]];
            }
            rhs.tail(m) = qp.beq - qp.Aeq * x;
            Eigen::VectorXd sol;
            if (!solveKkt(K, rhs, sol))
                break;  // singular face (e.g. an LP's): no certificate  // singular face (e.g. an
                        // LP's): no certificate
            d = sol.head(nf);
            lambda = -sol.tail(m);
        } else {
            if (maxAbs(qp.Aeq * x - qp.beq) > std::max(r0, 1e-12 * (1 + maxAbs(qp.beq)))) break;
            if (m > 0) lambda = qp.Aeq.transpose().completeOrthogonalDecomposition().solve(qp.gradient(x));
        }
        // Ratio test: go as far along d as the bounds allow.
        double alpha = 1;
        int block = -1, side = 0;
        for (int k = 0; k < nf; ++k) {
            const int i = F[k];
            if (d[k] < 0 && std::isfinite(qp.lb[i])) {
                const double a = (qp.lb[i] - x[i]) / d[k];
                if (a < alpha) alpha = std::max(a, 0.0), block = i, side = -1;
            } else if (d[k] > 0 && std::isfinite(qp.ub[i])) {
                const double a = (qp.ub[i] - x[i]) / d[k];
                if (a < alpha) alpha = std::max(a, 0.0), block = i, side = 1;
            }
        }
        for (int k = 0; k < nf; ++k) x[F[k]] += alpha * d[k];
        if (block >= 0) {
            active[block] = side;
            x[block] = side < 0 ? qp.lb[block] : qp.ub[block];
            continue;
        }
        // At the face's optimum: release the active bound whose multiplier is most wrong.
        const Eigen::VectorXd g = qp.gradient(x);
        const Eigen::VectorXd mu = g - qp.Aeq.transpose() * lambda;
        const double tolMu = 1e-9 * (1 + maxAbs(g));
        int release = -1;
        double worst = tolMu;
        for (int i = 0; i < n; ++i) {
            if (fixed[i] || !active[i]) continue;
            const double wrong = active[i] < 0 ? -mu[i] : mu[i];
            if (wrong > worst) worst = wrong, release = i;
        }
        if (release >= 0) {
            active[release] = 0;
            continue;
        }
        finish(x, lambda);
        out.certified = true;
        return out;
    }

    // No certificate: the smallest change of Ipopt's free variables that restores
    // Aeq x = beq.
    active = initialActive;
    const std::vector<int> F = freeSet();
    const int nf = static_cast<int>(F.size());
    Eigen::VectorXd z = xStart;
    if (nf > 0) {
        Eigen::MatrixXd AF(m, nf);
        for (int k = 0; k < nf; ++k) AF.col(k) = qp.Aeq.col(F[k]);
        const Eigen::VectorXd step = AF.completeOrthogonalDecomposition().solve(qp.beq - qp.Aeq * z);
        for (int k = 0; k < nf; ++k) z[F[k]] += step[k];
    }
    for (int i : F) {
        const double t = 1e-12 * (1 + std::abs(z[i]));
        if (z[i] < qp.lb[i] - t || z[i] > qp.ub[i] + t) return out;
    }
    if (maxAbs(qp.Aeq * z - qp.beq) <= r0) finish(z, lambdaIn);
    return out;
}

// The elastic form of qp: Aeq x - s = beq with s free and rho/2 |s|^2 added to f (to zero
// when !keepObjective: the bounded least squares of the infeasibility diagnosis). Any x in
// the box is feasible for it (s = Aeq x - beq), so the active-set method started there never
// meets a face on which Aeq x = beq has no solution; its active bounds are qp's when rho is
// large (s = lambda / rho is then tiny).
QuadraticProgram elastic(const QuadraticProgram& qp, bool keepObjective, double rho) {
    const int n = qp.variables(), m = qp.constraints();
    QuadraticProgram e;
    e.Q = Eigen::MatrixXd::Zero(n + m, n + m);
    e.Q.bottomRightCorner(m, m).diagonal().setConstant(rho);
    e.c = Eigen::VectorXd::Zero(n + m);
    if (keepObjective) {
        e.Q.topLeftCorner(n, n) = qp.Q;
        e.c.head(n) = qp.c;
        if (qp.x0.size()) {
            e.x0 = Eigen::VectorXd::Zero(n + m);
            e.x0.head(n) = qp.x0;
        }
    }
    e.Aeq.resize(m, n + m);
    e.Aeq << qp.Aeq, -Eigen::MatrixXd::Identity(m, m);
    e.beq = qp.beq;
    e.lb.resize(n + m);
    e.ub.resize(n + m);
    e.lb << qp.lb, Eigen::VectorXd::Constant(m, -kInf);
    e.ub << qp.ub, Eigen::VectorXd::Constant(m, kInf);
    return e;
}

// A penalty that makes the elastic problem's s negligible: 1e8 times f's curvature over
// the rows' scale squared.
double elasticWeight(const QuadraticProgram& qp) {
    const double a = maxAbs(Eigen::Map<const Eigen::VectorXd>(qp.Aeq.data(), qp.Aeq.size()));
    const double q = maxAbs(Eigen::Map<const Eigen::VectorXd>(qp.Q.data(), qp.Q.size()));
    return 1e8 * (q > 0 ? q : 1.0) / (a > 0 ? a * a : 1.0);
}

// Small problems: the active-set method on its own. From the warm start when there is one
// (its active bounds the first guess: one or two iterations when the problem changed a
// little); else, or when that gives no certificate, from the middle of the box through the
// elastic problem, whose active bounds then start the method on qp itself. True, with sol
// filled, only when the result passes the KKT check.
bool solveActiveSet(const QuadraticProgram& qp, const QpOptions& options, QpSolution& sol) {
    const int n = qp.variables(), m = qp.constraints();
    const int maxIterations = 3 * (n + m) + 20;
    auto accept = [&](const Polished& p) {
        if (!p.certified ||
            !kktViolation(qp, p.x, p.lambda, p.zL, p.zU, options.feasibilityTolerance).empty())
            return false;
        sol.x = p.x;
        sol.lambda = p.lambda;
        sol.zL = p.zL;
        sol.zU = p.zU;
        sol.polished = true;
        sol.solver = "active-set";
        sol.ipoptStatus = "not run";
        return true;
    };
    int iterations = 0;
    const std::optional<QpStart>& w = options.warmStart;
    if (w && w->x.size() == n && w->zL.size() == n && w->zU.size() == n && w->x.allFinite() &&
        w->zL.allFinite() && w->zU.allFinite()) {
        const Polished p =
            polish(qp, w->x, w->zL, w->zU, Eigen::VectorXd::Zero(m), maxIterations, &iterations);
        sol.activeSetIterations += iterations;
        if (accept(p)) return true;
    }
    const QuadraticProgram e = elastic(qp, true, elasticWeight(qp));
    Eigen::VectorXd start(n + m);
    start.head(n) = interiorStart(qp);
    start.tail(m) = qp.Aeq * start.head(n) - qp.beq;
    const Eigen::VectorXd empty;
    const Polished pe =
        polish(e, start, empty, empty, Eigen::VectorXd::Zero(m), maxIterations, &iterations);
    sol.activeSetIterations += iterations;
    if (!pe.accepted) return false;
    const Polished p = polish(qp, pe.x.head(n), pe.zL.head(n), pe.zU.head(n), pe.lambda,
                              maxIterations, &iterations);
    sol.activeSetIterations += iterations;
    return accept(p);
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
        sol.ipoptStatus = ipoptStatusName(run.status);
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
        if (!succeeded(run.status)) return false;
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
        if (succeeded(run.status)) msg << " but the constraint residual is " << maxAbs(qp.Aeq * sol.x - qp.beq);
        sol.message = msg.str();
    }
    finish(sol);
    return sol;
}

}  // namespace sinew::analysis
