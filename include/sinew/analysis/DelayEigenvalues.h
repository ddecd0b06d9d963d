#pragma once
// The rightmost characteristic roots of a linear delay differential equation
//   x'(t) = A0 x(t) + sum_k A_k x(t - tau_k),   tau_k > 0,
// i.e. the roots of det(Delta(lambda)) = 0, Delta(lambda) = lambda I - A0 - sum A_k e^(-lambda
// tau_k). Method: the Chebyshev pseudospectral discretisation of the solution operator's
// infinitesimal generator on [-tau_max, 0] (Breda, Maset and Vermiglio, SIAM J. Sci.
// Comput. 27, 2005) with N + 1 nodes, whose eigenvalues converge spectrally to the
// rightmost roots; each is then refined by Newton's method on Delta(lambda) v = 0 and kept
// only when Newton converges near it (roots the discretisation does not resolve yet are
// dropped). N doubles (32, 64, ... 512) until two discretisations give the same reported
// roots to 1e-8 relative: that agreement is the convergence check.
#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

namespace sinew::analysis {

struct DelayTerm {
    double delay = 0;   // tau_k > 0 (s)
    Eigen::MatrixXd A;  // d x d
};

struct LinearDelaySystem {
    Eigen::MatrixXd A0;              // d x d
    std::vector<DelayTerm> delayed;  // may be empty: then the roots are A0's eigenvalues
    double longestDelay() const;
};

struct DelayEigenOptions {
    // Reported: every root with real part above -cutoffPerDelay / tau_max (a mode that
    // decays by less than that many e-folds over the longest delay), and at least the
    // `count` rightmost (a conjugate pair is never split; without delay, all of A's).
    int count = 20;
    double cutoffPerDelay = 1;
    // A root is accepted when the relative residual of Delta(lambda) is below this.
    double residualTolerance = 1e-10;
    int maximumNodes = 512;
    // N stops doubling before the discretisation's eigenproblem, d (N + 1) unknowns, would
    // exceed this: 2500 is seconds on one core.
    int maximumUnknowns = 2500;
};

struct DelayEigenResult {
    Eigen::VectorXcd eigenvalues;  // rightmost first, conjugate pairs both present
    int nodes = 0;                 // N of the discretisation that converged (0: no delay)
    double maxResidual = 0;        // the largest relative residual of a reported root
    bool converged = true;         // two discretisations agreed (always true without delay)
    std::string method;            // for the report: method, discretisation, check
};

// Delta(lambda) = lambda I - A0 - sum A_k e^(-lambda tau_k).
Eigen::MatrixXcd characteristicMatrix(const LinearDelaySystem& sys, std::complex<double> lambda);
// sigma_min(Delta(lambda)) / (|lambda| + ||A0|| + sum ||A_k||): zero at a root, and its size
// says how far lambda is from being one, relative to the terms of the equation.
double characteristicResidual(const LinearDelaySystem& sys, std::complex<double> lambda);

DelayEigenResult rightmostEigenvalues(const LinearDelaySystem& sys,
                                      const DelayEigenOptions& options = {});

}  // namespace sinew::analysis
