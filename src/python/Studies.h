#pragma once
// The studies of many equilibria behind sinew.Model.patterns and sinew.Model.atlas: each
// runs on a copy of the model in its current state (so the model itself is only changed
// when asked: patterns(apply=True)), on worker threads with the GIL released, and returns
// numpy arrays keyed as the CLI's JSON.
#include <optional>
#include <string>
#include <vector>

#include "Analyses.h"

namespace sinew::python {

struct PatternsArgs {
    int samples = 1000;
    std::uint64_t seed = 1;
    int threads = 0;
    bool refine = true, apply = false;
    std::optional<std::string> type;
    std::optional<int> burnIn, thinning;
};
py::dict patterns(ModelObject& m, const PatternsArgs& args);

struct AtlasSweep {
    std::string dof;
    double from = 0, to = 0;  // radians for rotations, as set_position takes them
    int count = 1;
};
py::dict atlas(ModelObject& m, const std::vector<AtlasSweep>& sweeps,
               const std::optional<std::string>& type, int threads);

}  // namespace sinew::python
