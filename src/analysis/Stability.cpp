#include "sinew/analysis/Stability.h"

#include <Eigen/Eigenvalues>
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

Eigen::MatrixXd linearize(dynamics::Simulation& sim, const StabilityOptions& options) {
    const std::vector<int> dofs = sim.unlockedDofs();
    const int n = static_cast<int>(dofs.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    if (n == 0) return A;
    A.topRightCorner(n, n).setIdentity();  // dq/dt = u (one Pin or Slider per DOF)
    Eigen::VectorXd q0(n), u0(n);
    for (int k = 0; k < n; ++k) {
        q0[k] = sim.position(dofs[k]);
        u0[k] = sim.velocity(dofs[k]);
    }
    // d(udot)/dq_j and d(udot)/du_j by central differences. The step actually taken is
    // (x + h) - (x - h) as represented, so the quotient has no representation error.
    for (int j = 0; j < n; ++j) {
        for (int which = 0; which < 2; ++which) {
            const bool position = which == 0;
            const double x = position ? q0[j] : u0[j];
            const double h = options.relativeStep * std::max(1.0, std::abs(x));
            const double xp = x + h, xm = x - h;
            auto set = [&](double v) {
                if (position) sim.setPosition(dofs[j], v);
                else sim.setVelocity(dofs[j], v);
            };
            set(xp);
            const Eigen::VectorXd ap = unlockedAccelerations(sim, dofs);
            set(xm);
            const Eigen::VectorXd am = unlockedAccelerations(sim, dofs);
            set(x);
            A.block(n, (position ? 0 : n) + j, n, 1) = (ap - am) / (xp - xm);
        }
    }
    return A;
}

namespace {

StabilityReport linearizeAndClassify(dynamics::Simulation& sim, const StabilityOptions& options) {
    const std::vector<int> dofs = sim.unlockedDofs();
    const Eigen::VectorXd a = unlockedAccelerations(sim, dofs);
    const double maxAcc = a.size() ? a.cwiseAbs().maxCoeff() : 0.0;
    const Eigen::MatrixXd A = linearize(sim, options);
    Eigen::VectorXcd lambda(0);
    if (A.rows() > 0) {
        Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
        if (es.info() == Eigen::Success) lambda = es.eigenvalues();
    }
    StabilityReport r = classifyEigenvalues(lambda, options);
    r.A = A;
    for (int d : dofs) r.dofs.push_back(sim.dofName(d));
    r.maxAcceleration = maxAcc;
    r.atEquilibrium = maxAcc <= options.equilibriumTolerance;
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
    try {
        return linearizeAndClassify(sim, options);
    } catch (const std::exception& e) {
        // A library's exception is a failed analysis, and the state is put back.
        for (int d = 0; d < sim.dofCount(); ++d) {
            sim.setPosition(d, q[d]);
            sim.setVelocity(d, u[d]);
        }
        StabilityReport r;
        for (int d : sim.unlockedDofs()) r.dofs.push_back(sim.dofName(d));
        r.atEquilibrium = false;
        r.warnings.push_back(std::string("The stability analysis failed: ") + e.what());
        return r;
    }
}

}  // namespace sinew::analysis
