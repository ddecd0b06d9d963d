#pragma once
// The stability atlas of one or two swept DOFs as a heat map of the rightmost eigenvalue's
// real part: the one picture `sinew atlas --png` writes and the GUI's atlas dock shows, from
// a finished table or one still filling in (points not computed yet are blank cells).
#include <cstddef>
#include <string>
#include <vector>

#include "sinew/analysis/StabilityAtlas.h"
#include "sinew/model/Model.h"
#include "sinew/render/HeatMap.h"

namespace sinew::render {

// How a swept DOF's values are shown: degrees for a rotation, the model's unit (m) for a
// translation (and for a name the model does not have).
struct AxisUnit {
    double scale = 1;  // shown value = radians (or m) * scale
    const char* name = "m";
};
AxisUnit axisUnit(const model::Model& model, const std::string& dof);

struct AtlasHeatMap {
    HeatMap map;
    // Per cell of map.values: the index of its posture in StabilityAtlas::points (the axes
    // increase in the picture even when a sweep runs from high to low).
    std::vector<std::size_t> points;
};

// x is the last (fastest) axis, y the first when there are two. A solved posture with a
// finite max Re(lambda) is a Value cell, any other computed one Infeasible, the rest Missing.
// An empty map (no cells) for no axes or more than two.
AtlasHeatMap atlasHeatMap(const analysis::StabilityAtlas& atlas, const model::Model& model);

}  // namespace sinew::render
