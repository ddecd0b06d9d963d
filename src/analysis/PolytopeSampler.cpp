#include "sinew/analysis/PolytopeSampler.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace sinew::analysis {

PolytopeSamples samplePolytope(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                               const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                               const Eigen::VectorXd& start, int count,
                               const PolytopeSamplerOptions& options) {
    PolytopeSamples out;
    const Eigen::Index n = start.size();
    if (lb.size() != n || ub.size() != n || A.cols() != n || A.rows() != b.size() || count < 0) {
        out.error = "the sizes of A, b, the bounds and the start do not agree";
        return out;
    }
    if (!start.allFinite() || !A.allFinite() || !b.allFinite()) {
        out.error = "the start, A or b holds a number that is not finite";
        return out;
    }
    double scale = 1;
    for (Eigen::Index i = 0; i < n; ++i) {
        if (std::isfinite(lb[i])) scale = std::max(scale, std::abs(lb[i]));
        if (std::isfinite(ub[i])) scale = std::max(scale, std::abs(ub[i]));
    }
    const double tol = options.tolerance * scale;
    for (Eigen::Index i = 0; i < n; ++i)
        if (!(start[i] >= lb[i] - tol && start[i] <= ub[i] + tol)) {
            out.error = "the start is outside the bounds at variable " + std::to_string(i + 1);
            return out;
        }
    if (A.rows() > 0 &&
        (A * start - b).cwiseAbs().maxCoeff() > tol * (1 + A.cwiseAbs().maxCoeff())) {
        out.error = "the start does not satisfy A x = b";
        return out;
    }

    // Variables fixed by their bounds do not move: the directions are the null space of A
    // restricted to the others, orthonormal (from the SVD), so a standard normal vector in
    // those coordinates is a uniformly distributed direction.
    std::vector<Eigen::Index> freeVars;
    for (Eigen::Index i = 0; i < n; ++i) {
        if (!std::isfinite(lb[i]) || !std::isfinite(ub[i])) {
            out.error = "variable " + std::to_string(i + 1) +
                        " has an infinite bound: hit-and-run needs a bounded polytope";
            return out;
        }
        if (ub[i] - lb[i] > tol) freeVars.push_back(i);
    }
    const Eigen::Index nf = static_cast<Eigen::Index>(freeVars.size());
    Eigen::MatrixXd Af(A.rows(), nf);
    for (Eigen::Index k = 0; k < nf; ++k) Af.col(k) = A.col(freeVars[k]);
    Eigen::MatrixXd N;  // nf x d
    if (A.rows() == 0 || nf == 0) {
        N = Eigen::MatrixXd::Identity(nf, nf);
    } else {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(Af, Eigen::ComputeFullV);
        svd.setThreshold(1e-10);
        const Eigen::Index rank = svd.rank();
        N = svd.matrixV().rightCols(nf - rank);
    }
    const int d = static_cast<int>(N.cols());
    out.dimension = d;
    out.x.resize(n, count);
    Eigen::VectorXd x = start.cwiseMax(lb).cwiseMin(ub);
    if (d == 0) {
        for (int s = 0; s < count; ++s) out.x.col(s) = x;
        return out;
    }
    const int burnIn = options.burnIn >= 0 ? options.burnIn : 200 * d;
    const int thinning = std::max(1, options.thinning >= 0 ? options.thinning : d);

    std::mt19937_64 rng(options.seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    Eigen::VectorXd z(d), dir(n);
    auto step = [&]() {
        for (int k = 0; k < d; ++k) z[k] = normal(rng);
        const Eigen::VectorXd df = N * z;
        dir.setZero();
        for (Eigen::Index k = 0; k < nf; ++k) dir[freeVars[k]] = df[k];
        // The chord {t : lb <= x + t dir <= ub}.
        double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
        for (Eigen::Index k = 0; k < nf; ++k) {
            const Eigen::Index i = freeVars[k];
            if (std::abs(dir[i]) < 1e-300) continue;
            double t1 = (lb[i] - x[i]) / dir[i], t2 = (ub[i] - x[i]) / dir[i];
            if (t1 > t2) std::swap(t1, t2);
            lo = std::max(lo, t1);
            hi = std::min(hi, t2);
        }
        if (!(hi > lo) || !std::isfinite(hi - lo)) return;  // a point (or unbounded): stay
        x += (lo + (hi - lo) * uniform(rng)) * dir;
        x = x.cwiseMax(lb).cwiseMin(ub);  // rounding only
    };
    for (int k = 0; k < burnIn; ++k) step();
    for (int s = 0; s < count; ++s) {
        for (int k = 0; k < thinning; ++k) step();
        out.x.col(s) = x;
    }
    return out;
}

}  // namespace sinew::analysis
