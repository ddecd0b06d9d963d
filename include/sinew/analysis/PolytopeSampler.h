#pragma once
// Uniform random points of the polytope P = {x : A x = b, lb <= x <= ub} (the muscle-force
// patterns that hold a posture within their EqBounds) by hit-and-run (Smith 1984): from a
// point of P, pick a direction uniformly on the sphere of A's null space, then a point
// uniformly on the chord of P along it. The chain's distribution tends to the uniform one
// on P from any start; `burnIn` steps are taken before the first sample and `thinning`
// steps between samples.
#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace sinew::analysis {

struct PolytopeSamplerOptions {
    std::uint64_t seed = 1;  // the same seed, the same samples
    // Defaults (-1): burn-in 200 d steps, thinning d steps, d the dimension of P (the
    // number of free variables minus the rank of A). The chord moves every coordinate, so
    // d steps decorrelate successive samples on well-rounded polytopes; elongated ones
    // need more (see docs/equilibration.md, "activation patterns").
    int burnIn = -1;
    int thinning = -1;
    double tolerance = 1e-9;  // feasibility of the start, relative to the bounds' scale
};

struct PolytopeSamples {
    Eigen::MatrixXd x;  // one sample per column
    int dimension = 0;  // of P; 0 means P is the start point alone (every column equal)
    std::string error;  // non-empty: nothing sampled (an infeasible start, sizes that differ)
};

PolytopeSamples samplePolytope(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                               const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                               const Eigen::VectorXd& start, int count,
                               const PolytopeSamplerOptions& options = {});

}  // namespace sinew::analysis
