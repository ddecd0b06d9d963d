#pragma once
// The activation-pattern study (after Bunderson, Burkholder and Ting 2008): the muscle-force
// patterns that hold the current posture within the EqBounds are the polytope
//   P = {x : Aeq x = beq, LB <= x <= UB}
// of F6's constraints (Equilibrator.h). N patterns are drawn uniformly from P by hit-and-run
// started at F6's solution (PolytopeSampler.h); each is applied as F6 applies its own (every
// motor neuron's synapse set so that its muscle makes x_i) and its closed-loop stability
// analysed (Stability.h). The report: the fraction stable, quantiles of the rightmost real
// part, the most stable pattern, and that pattern refined by Ipopt (MostStablePattern.h).
// The perturbations' shapes are off throughout, as in F6: the muscles balance gravity and
// the EqWrenches.
#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/PolytopeSampler.h"
#include "sinew/analysis/Stability.h"
#include "sinew/model/Model.h"

namespace sinew::analysis {

// One pattern and its stability.
struct PatternResult {
    bool computed = false;
    Eigen::VectorXd forces;           // x (N), Model muscle order, as applied
    std::vector<double> activations;  // the neuron outputs that make them
    double maxRealPart = std::numeric_limits<double>::quiet_NaN();  // rightmost eigenvalue
    int unstableModes = 0;       // UNM eigenvalues plus UOM pairs
    double maxAcceleration = 0;  // max |udot| of the unlocked DOFs once applied
    bool stable() const { return computed && unstableModes == 0; }
};

// The local optimisation of the most stable sampled pattern (MostStablePattern.h).
struct PatternRefinement {
    bool attempted = false;
    bool improved = false;  // `after` is more stable than `before`
    PatternResult before, after;
    double smoothBefore = 0, smoothAfter = 0;  // the smooth measure minimised (1/s)
    int iterations = 0;
    std::string status;   // Ipopt's return status, by name
    std::string message;  // one sentence for the report
};

struct PatternStudyOptions {
    EquilibrationOptions equilibration;  // the F6 whose solution starts the chain
    StabilityOptions stability;
    int samples = 1000;              // 1 ... kMaxPatternSamples
    PolytopeSamplerOptions sampler;  // seed, burn-in, thinning
    int threads = 0;                 // 0: one per core
    bool refine = true;              // refine the most stable pattern found
    // Called from the worker threads (serialised) after each pattern: done of total.
    std::function<void(std::size_t done, std::size_t total)> progress;
    // Set by another thread (Ctrl+C) to stop; the patterns not begun stay !computed.
    const std::atomic<bool>* stop = nullptr;
};
inline constexpr int kMaxPatternSamples = 1'000'000;

struct [[nodiscard]] PatternStudy {
    std::vector<std::string> muscles;     // Model order: the columns of forces
    std::vector<std::string> dofs;        // the unlocked DOFs balanced: the rows of Aeq
    EquilibrationResult equilibrium;      // F6 at the posture: the start of the chain
    PatternResult f6;                     // F6's own pattern, with its stability
    int dimension = 0;                    // of P: muscles free to vary while balancing
    std::vector<PatternResult> patterns;  // in sampling order
    std::size_t computed = 0;
    bool stopped = false;
    std::size_t mostStable = std::numeric_limits<std::size_t>::max();  // index in patterns
    PatternRefinement refinement;
    // The most stable pattern (the refined one when refinement helped) applied as F6
    // applies its solution: its synapses, for writeEquilibrium. Not solved when none.
    EquilibrationResult best;
    int threads = 1;
    double seconds = 0;
    std::string error;  // non-empty: nothing was sampled (F6 not solved, a model that
                        // cannot be simulated)
    std::size_t stableCount() const;
    // The q-quantile (0 <= q <= 1) of maxRealPart over the computed patterns (linear
    // interpolation between order statistics); NaN when none was computed.
    double quantile(double q) const;
};

// Applies the pattern x (applyMuscleForces, from the model's initial state) and analyses the
// stability there. problem and posed come from buildEquilibrationProblem at that state.
PatternResult evaluatePattern(dynamics::Simulation& sim, const QuadraticProgram& problem,
                              const EquilibrationResult& posed, const Eigen::VectorXd& x,
                              const StabilityOptions& stability);

// Equilibrates the model's posture (F6), samples options.samples patterns of its polytope
// and analyses each, one Simulation per worker thread. The same model, options and seed
// give the same study whatever the number of threads.
PatternStudy studyActivationPatterns(const model::Model& model,
                                     const PatternStudyOptions& options = {});

}  // namespace sinew::analysis
