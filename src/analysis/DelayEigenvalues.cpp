#include "sinew/analysis/DelayEigenvalues.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace sinew::analysis {

namespace {

using Complex = std::complex<double>;

// The generator's discretisation on the Chebyshev points theta_j = tau/2 (cos(j pi/N) - 1):
// block row 0 is the equation at theta = 0 (the delayed values interpolated), rows 1..N
// the derivative of the interpolating polynomial at theta_j.
Eigen::MatrixXd generator(const LinearDelaySystem& sys, int N) {
    const Eigen::Index d = sys.A0.rows();
    const double tau = sys.longestDelay();
    Eigen::VectorXd x(N + 1), c(N + 1);
    for (int j = 0; j <= N; ++j) {
        x[j] = std::cos(M_PI * j / N);
        c[j] = ((j == 0 || j == N) ? 2.0 : 1.0) * (j % 2 ? -1.0 : 1.0);
    }
    // Trefethen's differentiation matrix on [-1, 1], then d/dtheta = (2/tau) d/dx.
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(N + 1, N + 1);
    for (int i = 0; i <= N; ++i) {
        for (int j = 0; j <= N; ++j)
            if (i != j) D(i, j) = (c[i] / c[j]) / (x[i] - x[j]);
        D(i, i) = -D.row(i).sum();
    }
    D *= 2.0 / tau;
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(d * (N + 1), d * (N + 1));
    G.topLeftCorner(d, d) = sys.A0;
    for (const DelayTerm& k : sys.delayed) {
        // Barycentric Lagrange weights at x* = 1 - 2 tau_k / tau (theta = -tau_k).
        const double xs = 1 - 2 * k.delay / tau;
        Eigen::VectorXd l = Eigen::VectorXd::Zero(N + 1);
        int at = -1;
        for (int j = 0; j <= N; ++j)
            if (std::abs(xs - x[j]) < 1e-15) at = j;
        if (at >= 0) {
            l[at] = 1;
        } else {
            for (int j = 0; j <= N; ++j)
                l[j] = ((j == 0 || j == N) ? 0.5 : 1.0) * (j % 2 ? -1.0 : 1.0) / (xs - x[j]);
            l /= l.sum();
        }
        for (int j = 0; j <= N; ++j) G.block(0, d * j, d, d) += l[j] * k.A;
    }
    for (int i = 1; i <= N; ++i)
        for (int j = 0; j <= N; ++j)
            G.block(d * i, d * j, d, d) = D(i, j) * Eigen::MatrixXd::Identity(d, d);
    return G;
}

double scale(const LinearDelaySystem& sys) {
    double s = sys.A0.norm();
    for (const auto& k : sys.delayed) s += k.A.norm();
    return s;
}

Eigen::MatrixXcd derivative(const LinearDelaySystem& sys, Complex lambda) {
    const Eigen::Index d = sys.A0.rows();
    Eigen::MatrixXcd M = Eigen::MatrixXcd::Identity(d, d);
    for (const auto& k : sys.delayed)
        M += (k.delay * std::exp(-lambda * k.delay)) * k.A.cast<Complex>();
    return M;
}

// Newton on [Delta(lambda) v; c^H v - 1] = 0 from lambda0; false when it does not converge.
bool refine(const LinearDelaySystem& sys, Complex& lambda) {
    const Eigen::Index d = sys.A0.rows();
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(characteristicMatrix(sys, lambda), Eigen::ComputeFullV);
    Eigen::VectorXcd v = svd.matrixV().col(d - 1);
    const Eigen::VectorXcd c = v;
    Eigen::MatrixXcd J(d + 1, d + 1);
    Eigen::VectorXcd r(d + 1);
    for (int it = 0; it < 40; ++it) {
        const Eigen::MatrixXcd Delta = characteristicMatrix(sys, lambda);
        J.topLeftCorner(d, d) = Delta;
        J.topRightCorner(d, 1) = derivative(sys, lambda) * v;
        J.bottomLeftCorner(1, d) = c.adjoint();
        J(d, d) = 0;
        r.head(d) = Delta * v;
        r[d] = c.dot(v) - 1.0;
        const Eigen::VectorXcd step = J.fullPivLu().solve(-r);
        if (!step.allFinite()) return false;
        v += step.head(d);
        lambda += step[d];
        if (!std::isfinite(lambda.real()) || !std::isfinite(lambda.imag())) return false;
        if (std::abs(step[d]) <= 1e-15 * (1 + std::abs(lambda))) return true;
    }
    return characteristicResidual(sys, lambda) < 1e-12;
}

bool same(Complex a, Complex b, double rel) { return std::abs(a - b) <= rel * (1 + std::abs(a)); }

// The refined roots of one discretisation (Im >= 0), rightmost first, selected as options say.
std::vector<Complex> rootsAt(const LinearDelaySystem& sys, int N, const DelayEigenOptions& o,
                             double& maxResidual) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(generator(sys, N), false);
    std::vector<Complex> found;
    if (es.info() != Eigen::Success) return found;
    std::vector<Complex> estimates;
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
        if (es.eigenvalues()[i].imag() >= 0) estimates.push_back(es.eigenvalues()[i]);
    std::sort(estimates.begin(), estimates.end(),
              [](Complex a, Complex b) { return a.real() > b.real(); });
    for (Complex lambda0 : estimates) {
        Complex lambda = lambda0;
        if (!refine(sys, lambda)) continue;
        // Newton must stay near the estimate: else the discretisation does not resolve it.
        if (!same(lambda0, lambda, 1e-3)) continue;
        if (std::abs(lambda.imag()) <= 1e-10 * (1 + std::abs(lambda))) lambda.imag(0);
        if (lambda.imag() < 0) continue;
        if (characteristicResidual(sys, lambda) > o.residualTolerance) continue;
        if (std::any_of(found.begin(), found.end(),
                        [&](Complex f) { return same(f, lambda, 1e-8); }))
            continue;
        found.push_back(lambda);
    }
    std::sort(found.begin(), found.end(), [](Complex a, Complex b) { return a.real() > b.real(); });
    std::vector<Complex> out;
    const double cutoff = -o.cutoffPerDelay / sys.longestDelay();
    int count = 0;
    for (Complex l : found) {
        if (count >= o.count && l.real() <= cutoff) break;
        out.push_back(l);
        count += l.imag() > 0 ? 2 : 1;
        maxResidual = std::max(maxResidual, characteristicResidual(sys, l));
    }
    return out;
}

bool agree(const std::vector<Complex>& a, const std::vector<Complex>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (!same(a[i], b[i], 1e-8)) return false;
    return true;
}

Eigen::VectorXcd withConjugates(const std::vector<Complex>& roots) {
    std::vector<Complex> all;
    for (Complex l : roots) {
        all.push_back(l);
        if (l.imag() > 0) all.push_back(std::conj(l));
    }
    return Eigen::Map<Eigen::VectorXcd>(all.data(), static_cast<Eigen::Index>(all.size()));
}

}  // namespace

double LinearDelaySystem::longestDelay() const {
    double t = 0;
    for (const auto& k : delayed) t = std::max(t, k.delay);
    return t;
}

Eigen::MatrixXcd characteristicMatrix(const LinearDelaySystem& sys, Complex lambda) {
    const Eigen::Index d = sys.A0.rows();
    Eigen::MatrixXcd M = lambda * Eigen::MatrixXcd::Identity(d, d) - sys.A0.cast<Complex>();
    for (const auto& k : sys.delayed) M -= std::exp(-lambda * k.delay) * k.A.cast<Complex>();
    return M;
}

double characteristicResidual(const LinearDelaySystem& sys, Complex lambda) {
    if (sys.A0.rows() == 0) return 0;
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(characteristicMatrix(sys, lambda));
    return svd.singularValues().minCoeff() / (std::abs(lambda) + scale(sys));
}

DelayEigenResult rightmostEigenvalues(const LinearDelaySystem& sys, const DelayEigenOptions& o) {
    DelayEigenResult r;
    const Eigen::Index d = sys.A0.rows();
    if (d == 0) return r;
    bool anyDelay = false;
    for (const auto& k : sys.delayed)
        if (k.delay > 0 && k.A.norm() > 0) anyDelay = true;
    if (!anyDelay) {  // an ODE: every eigenvalue of A0 + sum A_k
        Eigen::MatrixXd A = sys.A0;
        for (const auto& k : sys.delayed) A += k.A;
        Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
        r.converged = es.info() == Eigen::Success;
        if (r.converged) r.eigenvalues = es.eigenvalues();
        r.method = "eigenvalues of the state matrix (no delay)";
        return r;
    }
    std::vector<Complex> previous;
    double residual = 0;
    int N = 16;
    previous = rootsAt(sys, N, o, residual);
    r.converged = false;
    while (2 * N <= o.maximumNodes && d * (2 * N + 1) <= o.maximumUnknowns) {
        N *= 2;
        double res = 0;
        std::vector<Complex> next = rootsAt(sys, N, o, res);
        const bool ok = agree(previous, next);
        previous = std::move(next);
        residual = res;
        if (ok) {
            r.converged = true;
            break;
        }
    }
    r.nodes = N;
    r.maxResidual = residual;
    r.eigenvalues = withConjugates(previous);
    std::ostringstream m;
    m << "delay equation (longest delay " << sys.longestDelay() * 1000
      << " ms): Chebyshev pseudospectral discretisation of the generator (Breda-Maset-"
         "Vermiglio), N = "
      << N << " nodes, each root refined by Newton; "
      << (r.converged ? "agrees with N = " + std::to_string(N / 2) + " to 1e-8"
          : N == 16   ? "NOT converged: only N = 16 fits the cap of " +
                          std::to_string(o.maximumUnknowns) + " unknowns"
                    : "NOT converged: N = " + std::to_string(N / 2) + " and " + std::to_string(N) +
                          " disagree")
      << "; max relative residual " << residual;
    r.method = m.str();
    return r;
}

}  // namespace sinew::analysis
