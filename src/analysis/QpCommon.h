#pragma once
// Small pieces the quadratic-program solvers share (QuadraticProgram.cpp, QpIpopt.cpp,
// QpActiveSet.cpp): private to the analysis layer.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sinew/analysis/QuadraticProgram.h"

namespace sinew::analysis::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline double maxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

inline Eigen::VectorXd clampToBox(const QuadraticProgram& qp, Eigen::VectorXd x) {
    for (int i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], qp.lb[i], qp.ub[i]);
    return x;
}

// A strictly interior point of the box, for Ipopt's start.
inline Eigen::VectorXd interiorStart(const QuadraticProgram& qp) {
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

// The elastic form of qp (QpActiveSet.cpp): Aeq x - s = beq with s free.
QuadraticProgram elastic(const QuadraticProgram& qp, bool keepObjective, double rho);

}  // namespace sinew::analysis::detail
