#include "QpActiveSet.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>

#include "QpCommon.h"

namespace sinew::analysis::detail {

namespace {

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

// A penalty that makes the elastic problem's s negligible: 1e8 times f's curvature over
// the rows' scale squared.
double elasticWeight(const QuadraticProgram& qp) {
    const double a = maxAbs(Eigen::Map<const Eigen::VectorXd>(qp.Aeq.data(), qp.Aeq.size()));
    const double q = maxAbs(Eigen::Map<const Eigen::VectorXd>(qp.Q.data(), qp.Q.size()));
    return 1e8 * (q > 0 ? q : 1.0) / (a > 0 ? a * a : 1.0);
}

}  // namespace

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
                int* iterationsTaken) {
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
            if (m > 0)
                lambda = qp.Aeq.transpose().completeOrthogonalDecomposition().solve(qp.gradient(x));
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
        const Eigen::VectorXd step =
            AF.completeOrthogonalDecomposition().solve(qp.beq - qp.Aeq * z);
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

}  // namespace sinew::analysis::detail
