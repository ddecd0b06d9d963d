#include "sinew/render/AtlasHeatMap.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sinew::render {

AxisUnit axisUnit(const model::Model& model, const std::string& dof) {
    const auto ref = model.findDof(dof);
    if (ref && model.dof(*ref).type == model::DofType::Rotation)
        return {180 / std::numbers::pi, "deg"};
    return {};
}

AtlasHeatMap atlasHeatMap(const analysis::StabilityAtlas& a, const model::Model& model) {
    AtlasHeatMap out;
    HeatMap& map = out.map;
    if (a.axes.empty() || a.axes.size() > 2) return out;
    std::size_t total = 1;
    for (const auto& ax : a.axes) total *= static_cast<std::size_t>(std::max(ax.count, 1));
    if (a.points.size() != total) return out;
    map.title = "Stability atlas: the rightmost eigenvalue at each equilibrated posture";
    map.valueLabel = "max Re(lambda) (1/s)";
    const int xi = a.axes.size() == 2 ? 1 : 0;  // x: the last (fastest) axis
    const auto& ax = a.axes[xi];
    const AxisUnit ux = axisUnit(model, ax.dof);
    for (int k = 0; k < ax.count; ++k) map.x.push_back(ax.value(k) * ux.scale);
    map.xLabel = ax.dof + " (" + ux.name + ")";
    if (a.axes.size() == 2) {
        const AxisUnit uy = axisUnit(model, a.axes[0].dof);
        for (int k = 0; k < a.axes[0].count; ++k) map.y.push_back(a.axes[0].value(k) * uy.scale);
        map.yLabel = a.axes[0].dof + " (" + uy.name + ")";
    } else {
        map.y = {0};
    }
    const std::size_t nx = map.x.size(), ny = map.y.size();
    // Bounds that go from high to low would make the picture's axis decrease: keep it
    // increasing by reading that axis backwards.
    const bool flipX = nx > 1 && map.x.back() < map.x.front();
    const bool flipY = ny > 1 && map.y.back() < map.y.front();
    if (flipX) std::reverse(map.x.begin(), map.x.end());
    if (flipY) std::reverse(map.y.begin(), map.y.end());
    map.values.assign(nx * ny, 0);
    map.cells.assign(nx * ny, HeatCell::Missing);
    out.points.resize(nx * ny);
    // Row r of the picture (from the smallest y) is the first axis's index, the point r*nx+i.
    for (std::size_t r = 0; r < ny; ++r)
        for (std::size_t i = 0; i < nx; ++i) {
            const std::size_t k = r * nx + i;
            const std::size_t p = (flipY ? ny - 1 - r : r) * nx + (flipX ? nx - 1 - i : i);
            out.points[k] = p;
            const analysis::AtlasPoint& point = a.points[p];
            if (point.solved() && std::isfinite(point.maxRealPart)) {
                map.cells[k] = HeatCell::Value;
                map.values[k] = point.maxRealPart;
            } else if (point.computed) {
                map.cells[k] = HeatCell::Infeasible;
            }
        }
    return out;
}

}  // namespace sinew::render
