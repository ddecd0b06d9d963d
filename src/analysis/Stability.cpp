#include "sinew/analysis/Stability.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sinew/dynamics/Simulation.h"

namespace sinew::analysis {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd unlockedAccelerations(const dynamics::Simulation& sim, const std::vector<int>& dofs) {
    const Eigen::VectorXd a = sim.accelerations();
    Eigen::VectorXd out(static_cast<Eigen::Index>(dofs.size()));
    for (size_t k = 0; k < dofs.size(); ++k) out[k] = a[dofs[k]];
    return out;
}

// Scales v so that its largest position component (the first n) is 1, or its largest
// component when no position moves.
Eigen::VectorXcd normalizedShape(Eigen::VectorXcd v, Eigen::Index n) {
    Eigen::Index at = 0;
    const Eigen::Index range = v.head(n).cwiseAbs().maxCoeff() > 0 ? n : v.size();
    v.head(range).cwiseAbs().maxCoeff(&at);
    if (std::abs(v[at]) > 0) v /= v[at];
    return v;
}

// Each mode's shape. Without delays: A's eigenvectors, each mode taking that of the nearest
// eigenvalue not yet taken (the report's eigenvalues are classified, tiny parts set to
// zero, and sorted). With delays: the right singular vector of Delta(lambda)'s smallest
// singular value (a repeated root's copies share it).
void findShapes(StabilityReport& r, const LinearDelaySystem& sys, Eigen::Index n) {
    const Eigen::Index dim = sys.A0.rows();
    if (dim == 0 || r.modes.empty()) return;
    if (sys.delayed.empty()) {
        Eigen::EigenSolver<Eigen::MatrixXd> es(sys.A0, true);
        if (es.info() != Eigen::Success) return;
        const Eigen::VectorXcd values = es.eigenvalues();
        const Eigen::MatrixXcd vectors = es.eigenvectors();  // built on each call: once
        std::vector<bool> taken(static_cast<size_t>(dim), false);
        for (Mode& m : r.modes) {
            const std::complex<double> want(m.re, m.im);
            Eigen::Index best = -1;
            for (Eigen::Index i = 0; i < dim; ++i)
                if (!taken[i] &&
                    (best < 0 || std::abs(values[i] - want) < std::abs(values[best] - want)))
                    best = i;
            if (best < 0) break;
            taken[best] = true;
            m.shape = normalizedShape(vectors.col(best), n);
        }
        return;
    }
    for (Mode& m : r.modes) {
        const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(characteristicMatrix(sys, {m.re, m.im}),
                                                     Eigen::ComputeFullV);
        m.shape = normalizedShape(svd.matrixV().col(dim - 1), n);
    }
}

// d(udot)/d[q; u] of the unlocked DOFs (n x 2n) without the forward dynamics. M(q) udot =
// f(q, u) holds at every state, so d udot/dx = -M^-1 dr/dx at x0 for the inverse dynamics'
// imbalance r(x) = M(q) udot0 + c(q, u) - f(q, u) at x0's accelerations udot0. Moving one
// DOF changes the tensions of the muscles that span it only, so each column evaluates
// those few and Simbody's O(N) inverse dynamics, where the forward dynamics evaluates
// every muscle and the articulated-body inertias. The activations must not depend on the
// state: they are held at x0's.
//
// At rest (every velocity 0, no push) a velocity column needs no dynamics at all: the
// Coriolis and gyroscopic terms are quadratic in u, so their central difference about
// u = 0 is exactly 0, and the forces that depend on u are the spanning muscles' tensions,
// whose lengthening velocities are -r_m' u at the rest posture's moment arms r_m.
Eigen::MatrixXd accelerationJacobian(dynamics::Simulation& sim, const std::vector<int>& dofs,
                                     const Eigen::VectorXd& x0, double relativeStep) {
    const int n = static_cast<int>(dofs.size());
    const Eigen::VectorXd udot = sim.accelerations();
    const Eigen::MatrixXd M = sim.massMatrix();
    Eigen::VectorXd tensions, activations;
    sim.muscleForces(tensions, activations);
    // Locked DOFs count too: one a Motion moves has its prescribed velocity.
    bool atRest = true;
    for (int d = 0; d < sim.dofCount(); ++d) atRest = atRest && sim.velocity(d) == 0;
    Eigen::Vector3d pushForce, pushPoint;
    atRest = atRest && !sim.pushLoad(pushForce, pushPoint);
    const std::vector<dynamics::MuscleState> rest =
        atRest ? sim.muscleStates() : std::vector<dynamics::MuscleState>();
    std::vector<std::vector<int>> spanning;  // per unlocked DOF: its position and velocity columns
    for (int dof : dofs) spanning.push_back(sim.musclesSpanning(dof));
    Eigen::MatrixXd dr(n, 2 * n);
    for (int j = 0; j < 2 * n; ++j) {
        const int dof = dofs[j % n];
        const std::vector<int>& muscles = spanning[static_cast<size_t>(j % n)];
        auto set = [&](double v) { j < n ? sim.setPosition(dof, v) : sim.setVelocity(dof, v); };
        const double x = x0[j];
        const double h = relativeStep * std::max(1.0, std::abs(x));
        const double xp = x + h, xm = x - h;
        if (atRest && j >= n) {
            dr.col(j).setZero();
            for (int m : muscles) {
                const dynamics::MuscleState& s = rest[static_cast<size_t>(m)];
                const double r = s.momentArms[j - n];
                const double up = sim.muscleTension(m, s.length, -r * xp, activations[m]);
                const double down = sim.muscleTension(m, s.length, -r * xm, activations[m]);
                dr.col(j) -= s.momentArms * ((up - down) / (xp - xm));
            }
            continue;
        }
        set(xp);
        const Eigen::VectorXd rp = sim.forceImbalance(udot, muscles, activations);
        set(xm);
        const Eigen::VectorXd rm = sim.forceImbalance(udot, muscles, activations);
        set(x);
        dr.col(j) = (rp - rm) / (xp - xm);
    }
    return -M.ldlt().solve(dr);
}

}  // namespace

const char* toString(ModeType t) {
    switch (t) {
        case ModeType::RBM: return "RBM";
        case ModeType::POM: return "POM";
        case ModeType::SNM: return "SNM";
        case ModeType::SOM: return "SOM";
        case ModeType::UNM: return "UNM";
        case ModeType::UOM: return "UOM";
    }
    return "RBM";
}

double StabilityReport::maxGrowthRate() const {
    double g = 0;
    for (const auto& m : modes)
        if (m.type == ModeType::UNM || m.type == ModeType::UOM) g = std::max(g, m.re);
    return g;
}

double StabilityReport::rightmostRealPart() const {
    if (modes.empty()) return 0;
    double r = -std::numeric_limits<double>::infinity();
    for (const auto& m : modes) r = std::max(r, m.re);
    return r;
}

StabilityReport classifyEigenvalues(const Eigen::VectorXcd& eigenvalues,
                                    const StabilityOptions& options) {
    StabilityReport r;
    double largest = 0;
    for (Eigen::Index i = 0; i < eigenvalues.size(); ++i)
        largest = std::max(largest, std::abs(eigenvalues[i]));
    const double tol = std::max(options.relativeTolerance * largest, options.absoluteTolerance);
    r.tolerance = tol;
    for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
        double re = eigenvalues[i].real(), im = eigenvalues[i].imag();
        Mode m;
        const bool zeroRe = std::abs(re) <= tol, zeroIm = std::abs(im) <= tol;
        if (zeroRe && zeroIm) {
            m.type = ModeType::RBM;
            re = im = 0;
        } else if (zeroRe) {
            m.type = ModeType::POM;
            re = 0;
        } else if (zeroIm) {
            m.type = re < 0 ? ModeType::SNM : ModeType::UNM;
            im = 0;
        } else {
            m.type = re < 0 ? ModeType::SOM : ModeType::UOM;
        }
        m.re = re;
        m.im = im;
        m.doublingTime = re == 0 ? kInf : std::log(2.0) / re;
        m.period = im == 0 ? kInf : 2 * M_PI / std::abs(im);
        m.naturalFrequency = std::hypot(re, im);
        m.dampingRatio = m.naturalFrequency == 0 ? std::numeric_limits<double>::quiet_NaN()
                                                 : -re / m.naturalFrequency;
        r.modes.push_back(m);
        const bool oscillatory =
            m.type == ModeType::POM || m.type == ModeType::SOM || m.type == ModeType::UOM;
        if (!oscillatory || im > 0) ++r.counts[static_cast<int>(m.type)];
    }
    // The seed's order: fastest growth first, down to the fastest decay; equal real parts
    // by magnitude, a pair's +Im first.
    std::stable_sort(r.modes.begin(), r.modes.end(), [](const Mode& a, const Mode& b) {
        if (a.re != b.re) return a.re > b.re;
        if (a.naturalFrequency != b.naturalFrequency) return a.naturalFrequency > b.naturalFrequency;
        return a.im > b.im;
    });
    return r;
}

LinearDelaySystem linearize(dynamics::Simulation& sim, const StabilityOptions& options,
                            std::vector<std::string>* warnings) {
    const std::vector<int> dofs = sim.unlockedDofs();
    const int n = static_cast<int>(dofs.size());
    const int nz = sim.activationStateCount();
    const int dim = 2 * n + nz;
    LinearDelaySystem sys;
    sys.A0 = Eigen::MatrixXd::Zero(dim, dim);
    if (dim == 0) return sys;
    sys.A0.block(0, n, n, n).setIdentity();  // dq/dt = u (one Pin or Slider per DOF)
    // The delayed inputs are held at their values here while the state moves (their effect
    // comes a delay later, through their sources).
    const auto& inputs = sim.network().delayedInputs();
    const int m = static_cast<int>(inputs.size());
    const Eigen::VectorXd w0 = sim.delayedInputValues();
    if (m > 0) sim.setDelayedInputs(&w0);
    Eigen::VectorXd x0(dim);
    for (int k = 0; k < n; ++k) {
        x0[k] = sim.position(dofs[k]);
        x0[n + k] = sim.velocity(dofs[k]);
    }
    for (int k = 0; k < nz; ++k) x0[2 * n + k] = sim.activationState(k);
    if (options.inverseDynamics && m == 0 && nz == 0 && !sim.network().hasFeedback()) {
        sys.A0.bottomRows(n) = accelerationJacobian(sim, dofs, x0, options.relativeStep);
        return sys;
    }
    auto set = [&](int j, double v) {
        if (j < n) sim.setPosition(dofs[j], v);
        else if (j < 2 * n) sim.setVelocity(dofs[j - n], v);
        else sim.setActivationState(j - 2 * n, v);
    };
    // The rates of u and a (dq/dt = u is exact).
    auto rates = [&]() {
        Eigen::VectorXd f(n + nz);
        f.head(n) = unlockedAccelerations(sim, dofs);
        if (nz > 0) f.tail(nz) = sim.activationRates();
        return f;
    };
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(m, dim);  // d(delayed sources)/dx
    // By central differences. The step actually taken is (x + h) - (x - h) as represented,
    // so the quotient has no representation error.
    for (int j = 0; j < dim; ++j) {
        const double x = x0[j];
        const double h = options.relativeStep * std::max(1.0, std::abs(x));
        const double xp = x + h, xm = x - h;
        set(j, xp);
        const Eigen::VectorXd fp = rates();
        const Eigen::VectorXd sp = m > 0 ? sim.delayedSourceValues() : Eigen::VectorXd();
        set(j, xm);
        const Eigen::VectorXd fm = rates();
        const Eigen::VectorXd sm = m > 0 ? sim.delayedSourceValues() : Eigen::VectorXd();
        set(j, x);
        sys.A0.block(n, j, n + nz, 1) = (fp - fm) / (xp - xm);
        if (m > 0) C.col(j) = (sp - sm) / (xp - xm);
    }
    // d(udot, adot)/dw_k, and whether a source depends on the delayed inputs itself.
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(dim, m);
    double coupling = 0;
    for (int k = 0; k < m; ++k) {
        const double h = options.relativeStep * std::max(1.0, std::abs(w0[k]));
        Eigen::VectorXd w = w0;
        w[k] = w0[k] + h;
        const double wp = w[k];
        sim.setDelayedInputs(&w);
        const Eigen::VectorXd fp = rates(), sp = sim.delayedSourceValues();
        w[k] = w0[k] - h;
        const double wm = w[k];
        sim.setDelayedInputs(&w);
        const Eigen::VectorXd fm = rates(), sm = sim.delayedSourceValues();
        B.block(n, k, n + nz, 1) = (fp - fm) / (wp - wm);
        coupling = std::max(coupling, ((sp - sm) / (wp - wm)).cwiseAbs().maxCoeff());
    }
    if (m > 0) sim.setDelayedInputs(nullptr);
    if (coupling > 1e-6 && warnings)
        warnings->push_back(
            "A delayed synapse reads a value (a neuron's output, or a muscle's force or "
            "activation without ActivationTimeConstant) that itself depends on delayed inputs; "
            "the stability analysis leaves that dependence out, so its modes are approximate.");
    // Grouped by delay: A_tau = sum over the inputs with that delay of B_k C_k.
    for (int k = 0; k < m; ++k) {
        const double tau = inputs[k].delay;
        auto it = std::find_if(sys.delayed.begin(), sys.delayed.end(),
                               [&](const DelayTerm& t) { return t.delay == tau; });
        if (it == sys.delayed.end()) {
            sys.delayed.push_back({tau, Eigen::MatrixXd::Zero(dim, dim)});
            it = sys.delayed.end() - 1;
        }
        it->A += B.col(k) * C.row(k);
    }
    return sys;
}

namespace {

StabilityReport linearizeAndClassify(dynamics::Simulation& sim, const StabilityOptions& options) {
    const std::vector<int> dofs = sim.unlockedDofs();
    const Eigen::VectorXd a = unlockedAccelerations(sim, dofs);
    const double maxAcc = a.size() ? a.cwiseAbs().maxCoeff() : 0.0;
    std::vector<std::string> warnings;
    const LinearDelaySystem sys = linearize(sim, options, &warnings);
    const Eigen::MatrixXd& A = sys.A0;
    Eigen::VectorXcd lambda(0);
    DelayEigenResult roots;
    if (!sys.delayed.empty()) {
        roots = rightmostEigenvalues(sys, options.delay);
        lambda = roots.eigenvalues;
    } else if (A.rows() > 0) {
        Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
        if (es.info() == Eigen::Success) lambda = es.eigenvalues();
    }
    StabilityReport r = classifyEigenvalues(lambda, options);
    if (options.modeShapes) findShapes(r, sys, static_cast<Eigen::Index>(dofs.size()));
    r.A = A;
    r.delayed = sys.delayed;
    for (int d : dofs) r.dofs.push_back(sim.dofName(d));
    for (int k = 0; k < sim.activationStateCount(); ++k)
        r.activationStates.push_back(
            sim.model().neurons[sim.network().activationStateNeuron(k)].name);
    r.maxAcceleration = maxAcc;
    r.atEquilibrium = maxAcc <= options.equilibriumTolerance;
    if (!sys.delayed.empty()) {
        std::ostringstream m;
        m << roots.method << ". Shown: the " << options.delay.count
          << " rightmost roots and every one with real part above "
          << -options.delay.cutoffPerDelay / sys.longestDelay() << " 1/s (-"
          << options.delay.cutoffPerDelay << " / the longest delay).";
        r.method = m.str();
        r.nodes = roots.nodes;
        r.maxResidual = roots.maxResidual;
        r.converged = roots.converged;
        if (!roots.converged)
            r.warnings.push_back(
                "The delay equation's roots did not converge (the "
                "discretisations disagree): the table may miss modes.");
    } else if (sim.network().hasFeedback() || !r.activationStates.empty()) {
        r.method = "eigenvalues of the state matrix (positions, velocities" +
                   std::string(r.activationStates.empty() ? "" : ", activations") +
                   "; the feedback has no delay)";
    }
    r.warnings.insert(r.warnings.end(), warnings.begin(), warnings.end());
    if (dofs.empty()) r.warnings.push_back("Every degree of freedom is locked: no modes.");
    if (A.rows() > 0 && lambda.size() == 0)
        r.warnings.push_back("The eigenvalue solver did not converge.");
    if (!r.atEquilibrium) {
        std::ostringstream w;
        w << "The accelerations are not zero here (max " << maxAcc
          << "): this is the linearisation of a moving state, not a stability verdict. "
             "Equilibrate first.";
        r.warnings.push_back(w.str());
    }
    return r;
}

}  // namespace

StabilityReport analyzeStability(dynamics::Simulation& sim, const StabilityOptions& options) {
    std::vector<double> q, u;
    for (int d = 0; d < sim.dofCount(); ++d) {
        q.push_back(sim.position(d));
        u.push_back(sim.velocity(d));
    }
    std::vector<double> z;
    for (int k = 0; k < sim.activationStateCount(); ++k) z.push_back(sim.activationState(k));
    try {
        return linearizeAndClassify(sim, options);
    } catch (const std::exception& e) {
        // A library's exception is a failed analysis, and the state is put back.
        for (int d = 0; d < sim.dofCount(); ++d) {
            sim.setPosition(d, q[d]);
            sim.setVelocity(d, u[d]);
        }
        for (size_t k = 0; k < z.size(); ++k) sim.setActivationState(static_cast<int>(k), z[k]);
        sim.setDelayedInputs(nullptr);
        StabilityReport r;
        for (int d : sim.unlockedDofs()) r.dofs.push_back(sim.dofName(d));
        r.atEquilibrium = false;
        r.warnings.push_back(std::string("The stability analysis failed: ") + e.what());
        return r;
    }
}

}  // namespace sinew::analysis
