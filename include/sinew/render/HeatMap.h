#pragma once
// A heat map of values on a grid (the stability atlas's picture): cells coloured on a
// diverging scale centred on 0 (blue below, white at 0, red above), cells without a value
// marked apart (infeasible: grey, crossed; not computed: blank), axes with tick labels, a
// colour bar with its unit, and a title.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sinew/render/Color.h"
#include "sinew/render/Image.h"

namespace sinew::render {

enum class HeatCell : std::uint8_t { Value, Infeasible, Missing };

struct HeatMap {
    std::string title;
    std::string xLabel, yLabel;  // with their units, e.g. "link1rz (deg)"
    std::vector<double> x, y;    // cell centres, increasing and evenly spaced; y may hold one
    // y.size() rows of x.size() cells, the first row at the smallest y.
    std::vector<double> values;
    std::vector<HeatCell> cells;  // same size as values; Value cells must be finite
    std::string valueLabel;       // the colour bar's title, e.g. "max Re(lambda) (1/s)"
    // The scale runs from -limit to +limit; 0: from the most negative value to the largest,
    // two slopes meeting at 0 (each end rounded up to 1, 2, 2.5 or 5 times a power of ten).
    double limit = 0;
};

// The picture, width x height pixels (each at least 200 x 150). An empty image when the
// sizes of x, y, values and cells do not agree.
Image drawHeatMap(const HeatMap& map, int width, int height);

// Where drawHeatMap(map, width, height) puts the cells, for a view that finds the cell under
// the mouse: the plot area in pixels (x to the right, y down), x.size() columns of y.size()
// rows, the first row at the bottom.
struct HeatMapLayout {
    bool valid = false;  // false: the sizes disagree or the picture has no room for a plot
    double left = 0, right = 0, top = 0, bottom = 0;
    std::size_t columns = 0, rows = 0;
    // The cell (its index in values: row * columns + column) under pixel (px, py), -1 outside.
    long cellAt(double px, double py) const;
    // The centre of cell k, in pixels.
    double centreX(std::size_t k) const;
    double centreY(std::size_t k) const;
};
HeatMapLayout layoutHeatMap(const HeatMap& map, int width, int height);

// The colour drawHeatMap gives value v in this map: its limit, or the two slopes its values
// set.
Color heatMapColor(const HeatMap& map, double v);

// The colour of value v on the scale [-limit, limit] (clamped): blue, white at 0, red.
Color divergingColor(double v, double limit);

}  // namespace sinew::render
