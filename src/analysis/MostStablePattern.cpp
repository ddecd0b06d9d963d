#include "sinew/analysis/MostStablePattern.h"

#include <Eigen/Dense>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

#include "QpIpopt.h"
#include "sinew/dynamics/Simulation.h"

namespace sinew::analysis {

double smoothSpectralAbscissa(const StabilityReport& report, double beta) {
    if (report.modes.empty()) return 0;
    double top = -std::numeric_limits<double>::infinity();
    for (const Mode& m : report.modes) top = std::max(top, m.re);
    double sum = 0;  // log-sum-exp around the largest term: no overflow
    for (const Mode& m : report.modes) sum += std::exp(beta * (m.re - top));
    return top + std::log(sum) / beta;
}

namespace {

constexpr double kIpoptInf = 2e19;

// Ipopt's view: minimise s(x0 + N z) subject to LB - x0 <= N z <= UB - x0.
class MostStableTnlp : public Ipopt::TNLP {
public:
    MostStableTnlp(dynamics::Simulation& sim, const QuadraticProgram& problem,
                   const EquilibrationResult& posed, const StabilityOptions& stability,
                   Eigen::VectorXd x0, Eigen::MatrixXd N)
        : sim_(sim),
          problem_(problem),
          posed_(posed),
          stability_(stability),
          x0_(std::move(x0)),
          N_(std::move(N)) {
        // Central differences: a step small against the forces, large against the
        // linearisation's own rounding (its eigenvalues carry ~1e-8 relative noise).
        h_ = 1e-5 * (1 + x0_.cwiseAbs().maxCoeff());
    }

    bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnzJac, Ipopt::Index& nnzHess,
                      IndexStyleEnum& style) override {
        n = static_cast<Ipopt::Index>(N_.cols());
        m = static_cast<Ipopt::Index>(N_.rows());
        nnzJac = n * m;
        nnzHess = 0;
        style = C_STYLE;
        return true;
    }
    bool get_bounds_info(Ipopt::Index n, Ipopt::Number* zl, Ipopt::Number* zu, Ipopt::Index m,
                         Ipopt::Number* gl, Ipopt::Number* gu) override {
        for (int j = 0; j < n; ++j) zl[j] = -kIpoptInf, zu[j] = kIpoptInf;
        for (int i = 0; i < m; ++i) {
            gl[i] = std::isfinite(problem_.lb[i]) ? problem_.lb[i] - x0_[i] : -kIpoptInf;
            gu[i] = std::isfinite(problem_.ub[i]) ? problem_.ub[i] - x0_[i] : kIpoptInf;
        }
        return true;
    }
    bool get_constraints_linearity(Ipopt::Index m, LinearityType* types) override {
        for (int i = 0; i < m; ++i) types[i] = LINEAR;
        return true;
    }
    bool get_starting_point(Ipopt::Index n, bool initX, Ipopt::Number* z, bool initZ,
                            Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool initLambda,
                            Ipopt::Number*) override {
        if (initZ || initLambda) return false;
        if (initX) std::fill(z, z + n, 0.0);
        return true;
    }
    bool eval_f(Ipopt::Index n, const Ipopt::Number* z, bool, Ipopt::Number& f) override {
        f = measure(Eigen::Map<const Eigen::VectorXd>(z, n));
        return std::isfinite(f);
    }
    bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* z, bool, Ipopt::Number* g) override {
        Eigen::VectorXd zz = Eigen::Map<const Eigen::VectorXd>(z, n);
        for (int j = 0; j < n; ++j) {
            const double zj = zz[j];
            zz[j] = zj + h_;
            const double up = measure(zz);
            zz[j] = zj - h_;
            const double down = measure(zz);
            zz[j] = zj;
            g[j] = (up - down) / (2 * h_);
            if (!std::isfinite(g[j])) return false;
        }
        return true;
    }
    bool eval_g(Ipopt::Index n, const Ipopt::Number* z, bool, Ipopt::Index,
                Ipopt::Number* g) override {
        Eigen::Map<Eigen::VectorXd>(g, N_.rows()) = N_ * Eigen::Map<const Eigen::VectorXd>(z, n);
        return true;
    }
    bool eval_jac_g(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Index m, Ipopt::Index,
                    Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
        Ipopt::Index e = 0;
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < n; ++j, ++e) {
                if (values) values[e] = N_(i, j);
                else iRow[e] = i, jCol[e] = j;
            }
        return true;
    }
    void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* z,
                           const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                           const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                           const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
        z_ = Eigen::Map<const Eigen::VectorXd>(z, n);
    }

    // The pattern of z, within the bounds (Ipopt's iterates may cross them by its
    // tolerance).
    Eigen::VectorXd pattern(const Eigen::VectorXd& z) const {
        Eigen::VectorXd x = x0_ + N_ * z;
        for (Eigen::Index i = 0; i < x.size(); ++i)
            x[i] = std::clamp(x[i], problem_.lb[i], problem_.ub[i]);
        return x;
    }
    double measure(const Eigen::VectorXd& z) {
        sim_.resetToInitialState();
        // Only the synapses it sets in sim_ matter here, not the result's table.
        (void)applyMuscleForces(sim_, problem_, posed_, pattern(z), false);
        return smoothSpectralAbscissa(analyzeStability(sim_, stability_));
    }

    Eigen::VectorXd z_;

private:
    dynamics::Simulation& sim_;
    const QuadraticProgram& problem_;
    const EquilibrationResult& posed_;
    const StabilityOptions& stability_;
    Eigen::VectorXd x0_;
    Eigen::MatrixXd N_;
    double h_ = 0;
};

const char* statusName(Ipopt::ApplicationReturnStatus s) {
    using namespace Ipopt;
    switch (s) {
        case Solve_Succeeded: return "Solve_Succeeded";
        case Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
        case Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
        case Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
        case Restoration_Failed: return "Restoration_Failed";
        case Invalid_Number_Detected: return "Invalid_Number_Detected";
        default: return "Ipopt_Stopped";
    }
}

}  // namespace

PatternRefinement refineMostStable(dynamics::Simulation& sim, const QuadraticProgram& problem,
                                   const EquilibrationResult& posed, const PatternResult& start,
                                   const StabilityOptions& stability) {
    PatternRefinement r;
    r.before = start;
    r.after = start;
    if (!start.computed || start.forces.size() != problem.variables()) {
        r.message = "No pattern to refine.";
        return r;
    }
    // An orthonormal basis of Aeq's null space: the directions that keep the balance.
    Eigen::MatrixXd N;
    if (problem.Aeq.rows() == 0) {
        N = Eigen::MatrixXd::Identity(problem.variables(), problem.variables());
    } else {
        Eigen::FullPivLU<Eigen::MatrixXd> lu(problem.Aeq);
        N = lu.kernel();
        if (N.cols() == 1 && N.norm() == 0) N.resize(problem.variables(), 0);
        if (N.cols() > 0)
            N = Eigen::HouseholderQR<Eigen::MatrixXd>(N).householderQ() *
                Eigen::MatrixXd::Identity(N.rows(), N.cols());
    }
    if (N.cols() == 0) {
        r.message = "The posture leaves the muscles no freedom: one pattern holds it.";
        return r;
    }
    r.attempted = true;
    Ipopt::SmartPtr<MostStableTnlp> tnlp =
        new MostStableTnlp(sim, problem, posed, stability, start.forces, N);
    r.smoothBefore = tnlp->measure(Eigen::VectorXd::Zero(N.cols()));
    Ipopt::ApplicationReturnStatus status;
    int iterations = 0;
    {
        const std::lock_guard<std::mutex> lock(detail::ipoptMutex());
        Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false, false);
        auto o = app->Options();
        o->SetIntegerValue("print_level", 0);
        o->SetStringValue("sb", "yes");
        o->SetStringValue("hessian_approximation", "limited-memory");
        o->SetStringValue("jac_c_constant", "yes");
        o->SetStringValue("jac_d_constant", "yes");
        o->SetNumericValue("tol", 1e-6);
        o->SetNumericValue("acceptable_tol", 1e-4);
        o->SetIntegerValue("max_iter", 100);
        o->SetIntegerValue("mumps_mem_percent", 5);
        if (app->Initialize(std::string()) != Ipopt::Solve_Succeeded) {
            r.message = "Ipopt could not be set up; the sampled pattern is kept.";
            return r;
        }
        status = app->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));
        if (auto stats = app->Statistics(); Ipopt::IsValid(stats))
            iterations = stats->IterationCount();
    }
    r.iterations = iterations;
    r.status = statusName(status);
    const Eigen::VectorXd z =
        tnlp->z_.size() == N.cols() ? tnlp->z_ : Eigen::VectorXd::Zero(N.cols());
    PatternResult after = evaluatePattern(sim, problem, posed, tnlp->pattern(z), stability);
    r.smoothAfter = tnlp->measure(z);
    std::ostringstream m;
    if (after.computed && std::isfinite(after.maxRealPart) &&
        after.maxRealPart < start.maxRealPart) {
        r.improved = true;
        r.after = after;
        m << "Refined by Ipopt (" << r.status << ", " << iterations
          << " iterations): the rightmost real part went from " << start.maxRealPart << " to "
          << after.maxRealPart << " 1/s.";
    } else {
        m << "Ipopt (" << r.status << ", " << iterations
          << " iterations) found no more stable pattern nearby; the sampled one is kept.";
    }
    r.message = m.str();
    // sim ends with the kept pattern applied.
    evaluatePattern(sim, problem, posed, r.after.forces, stability);
    return r;
}

}  // namespace sinew::analysis
