#pragma once
// The stability atlas: F6 and the stability analysis at every posture of a grid over one or
// more DOFs, the other DOFs as the model gives them. Each posture starts from the model's
// state (never from a neighbour's solution), so the table is the same whatever the number
// of threads and the order in which the postures are done.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/Stability.h"
#include "sinew/model/Model.h"

namespace sinew::analysis {

// One swept DOF: `count` values evenly from `from` to `to` (both included; one value when
// count is 1). Radians for rotations, model units for translations.
struct AtlasAxis {
    std::string dof;
    double from = 0, to = 0;
    int count = 1;
    double value(int k) const;
};

// "link1rz=-30deg:30deg:13" (DofSetting's units: radians, or a deg suffix on each bound).
// False with a message when the text is not NAME=FROM:TO:N with finite bounds and
// 1 <= N <= 10000.
[[nodiscard]] bool parseAtlasAxis(const std::string& text, AtlasAxis& out, std::string* error);

struct AtlasPoint {
    bool computed = false;        // false: not reached before the atlas was stopped
    std::vector<double> posture;  // the swept DOFs' values, in the axes' order
    EquilibrationStatus status = EquilibrationStatus::Failed;
    std::string message;                      // F6's sentence when not solved
    std::vector<std::string> unbalancedDofs;  // on Infeasible (as F6 says)
    double f = 0;                             // the cost, when solved
    double maxResidual = 0;                   // max |Aeq x - beq|, when solved
    double maxRealPart = 0;                   // the rightmost eigenvalue's real part
    int unstableModes = 0;                    // eigenvalues (UNM) plus pairs (UOM)
    std::vector<double> activations;          // per muscle, Model order, when solved
    bool solved() const { return computed && status == EquilibrationStatus::Solved; }
};

struct AtlasOptions {
    EquilibrationOptions equilibration;  // apply is forced on: stability needs the synapses
    StabilityOptions stability;
    int threads = 0;  // 0: one per core
    // Called from the worker threads (serialised) after each posture: done of total.
    std::function<void(std::size_t done, std::size_t total)> progress;
    // Called likewise (serialised, before progress) with each posture as it finishes: its
    // index in StabilityAtlas::points and the point as the table will hold it, so a view can
    // fill in while the rest is computed.
    std::function<void(std::size_t index, const AtlasPoint& point)> pointDone;
    // Set by another thread (Ctrl+C) to stop; the points not begun stay !computed.
    const std::atomic<bool>* stop = nullptr;
};

struct [[nodiscard]] StabilityAtlas {
    std::vector<AtlasAxis> axes;
    std::vector<std::string> muscles;  // Model order: the columns of activations
    // Every posture, the first axis varying slowest (row-major over the axes).
    std::vector<AtlasPoint> points;
    std::size_t computed = 0;
    bool stopped = false;
    int threads = 1;  // the worker threads used
    double seconds = 0;
    std::string error;  // non-empty: nothing was computed (an unknown DOF, a model that
                        // cannot be simulated)
    std::size_t index(const std::vector<int>& k) const;  // k[i] < axes[i].count
};

// Computes the atlas, one Simulation per worker thread built with dynamics::makeSimulation.
StabilityAtlas computeStabilityAtlas(const model::Model& model, const std::vector<AtlasAxis>& axes,
                                     const AtlasOptions& options = {});

}  // namespace sinew::analysis
