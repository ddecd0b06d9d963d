#pragma once
// Stability of a Simulation's current state: the state equations (x = positions then
// velocities of the unlocked DOFs, then the activation states of neurons with activation
// dynamics) linearised by central differences on Simbody's accelerations, with the
// neurons' feedback in it: instantaneous feedback in A, each delayed input w_k = s_k(x(t -
// tau_k)) through dx/dt/dw_k times ds_k/dx, grouped by delay into
//   dx/dt = A x(t) + sum_k A_k x(t - tau_k).
// Without delays the modes are A's eigenvalues; with them, the rightmost roots of the delay
// equation (DelayEigenvalues.h). Each eigenvalue (or conjugate pair) is classified the way
// the seed's log does:
//   RBM rigid-body mode (zero), POM pure oscillatory pair (imaginary),
//   SNM / UNM stable / unstable non-oscillatory (real), SOM / UOM stable / unstable
//   oscillatory pair (complex).
#include <Eigen/Core>
#include <array>
#include <complex>
#include <string>
#include <vector>

#include "sinew/analysis/DelayEigenvalues.h"

namespace sinew::dynamics {
class Simulation;
}

namespace sinew::analysis {

enum class ModeType { RBM, POM, SNM, SOM, UNM, UOM };
inline constexpr int kModeTypeCount = 6;
const char* toString(ModeType t);  // "RBM", "POM", ...

struct Mode {
    ModeType type = ModeType::RBM;
    double re = 0, im = 0;  // the eigenvalue (im exactly 0 for RBM, SNM, UNM)
    // ln 2 / Re (negative: halving time); +inf when Re is zero (RBM, POM).
    double doublingTime = 0;
    // 2 pi / |Im|; +inf when real.
    double period = 0;
    // -Re / |lambda|; NaN for a zero eigenvalue.
    double dampingRatio = 0;
    // |lambda| (rad/s).
    double naturalFrequency = 0;
    // The mode's shape (StabilityOptions::modeShapes): v with Delta(lambda) v = 0 over the
    // report's states (x = [q; u; a]), scaled so that its largest position component is 1
    // (the largest component overall when no position moves). The motion near the
    // equilibrium is Re(v e^(lambda t)). Empty when not asked for or not found.
    Eigen::VectorXcd shape;
};

struct StabilityOptions {
    // Central-difference step: h = relativeStep * max(1, |x_j|) for each state x_j.
    double relativeStep = 1e-6;
    // An eigenvalue part counts as zero when below max(relative * max|lambda|, absolute).
    double relativeTolerance = 1e-6;
    double absoluteTolerance = 1e-8;
    // The state is "an equilibrium" when every unlocked |acceleration| is at most this.
    double equilibriumTolerance = 1e-6;
    // Also find each mode's shape (Mode::shape): one eigenvector solve without delays, a
    // null vector of the characteristic matrix per root with them.
    bool modeShapes = false;
    // Where the activations do not depend on the state (no feedback, no activation
    // states), the accelerations' columns from the inverse dynamics with the muscles that
    // span each moved DOF only (linearize); off: from the whole forward dynamics, as with
    // feedback. Both are central differences with the same steps.
    bool inverseDynamics = true;
    // With delays: which roots (DelayEigenOptions: the 20 rightmost and every one with
    // Re > -1 / the longest delay).
    DelayEigenOptions delay;
};

struct StabilityReport {
    std::vector<std::string> dofs;  // the unlocked DOFs, state order (x = [q; u] of these)
    std::vector<std::string> activationStates;  // their neurons (x = [q; u; a])
    Eigen::MatrixXd A;  // dx/dt = A (x - x_eq) + sum delayed[k].A (x(t - tau_k) - x_eq)
    std::vector<DelayTerm> delayed;  // one per distinct delay; empty without delayed feedback
    // How the modes were found; empty for a model without feedback (the seed's log).
    std::string method;
    int nodes = 0;                  // the delay equation's discretisation (0: none)
    double maxResidual = 0;         // the largest relative residual of a reported root
    bool converged = true;          // the delay equation's roots passed their convergence check
    std::vector<Mode> modes;        // every eigenvalue, the seed's order (see sortModes)
    // Counts as in the log's header: RBM, SNM, UNM per eigenvalue; POM, SOM, UOM per pair.
    std::array<int, kModeTypeCount> counts{};
    int count(ModeType t) const { return counts[static_cast<int>(t)]; }
    double tolerance = 0;           // the zero threshold used in the classification
    double maxAcceleration = 0;     // max |udot| of the unlocked DOFs at the state
    bool atEquilibrium = true;      // maxAcceleration <= equilibriumTolerance
    std::vector<std::string> warnings;
    // The fastest growth rate (max Re lambda of the unstable modes), 0 when none.
    double maxGrowthRate() const;
    // The rightmost real part of all modes (1/s; 0 when there are none): the atlas's and
    // the pattern study's measure of stability.
    double rightmostRealPart() const;
    // The unstable modes as the log's header counts them: UNM eigenvalues plus UOM pairs.
    int unstableModeCount() const { return count(ModeType::UNM) + count(ModeType::UOM); }
};

// Classifies eigenvalues (a real matrix's: complex ones in conjugate pairs) and sorts them:
// unstable first, then by real part descending, ties by magnitude descending, a pair's
// positive imaginary part first.
StabilityReport classifyEigenvalues(const Eigen::VectorXcd& eigenvalues,
                                    const StabilityOptions& options = {});

// The linearisation alone: A (2n + activation states square) and the delayed terms; sim is
// restored to its state afterwards. warnings (optional) gets what the linearisation leaves
// out: a delayed input whose source itself depends on delayed inputs (a neuron's output,
// a muscle's force or activation without activation dynamics, read with a delay by a
// neuron that has delayed synapses) is linearised with that dependence dropped.
LinearDelaySystem linearize(dynamics::Simulation& sim, const StabilityOptions& options = {},
                            std::vector<std::string>* warnings = nullptr);

// Linearise, take the eigenvalues (Eigen::EigenSolver) or the delay equation's rightmost
// roots, classify. Warns when the state is not an equilibrium (the linearisation of a
// moving state is no stability verdict).
StabilityReport analyzeStability(dynamics::Simulation& sim, const StabilityOptions& options = {});

}  // namespace sinew::analysis
