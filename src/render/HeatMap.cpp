#include "sinew/render/HeatMap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "BitmapFont.h"
#include "Drawing.h"

namespace sinew::render {

Color divergingColor(double v, double limit) {
    // Blue (stable) through white to red (unstable), a ColorBrewer RdBu-like pair of ends.
    const Color blue{0.13, 0.40, 0.67}, white{0.97, 0.97, 0.97}, red{0.70, 0.09, 0.17};
    const double t = limit > 0 && std::isfinite(v) ? std::clamp(v / limit, -1.0, 1.0) : 0.0;
    return t < 0 ? lerp(white, blue, -t) : lerp(white, red, t);
}

namespace {

using detail::drawText;
using detail::fillRect;
using detail::kFontAscentUnits;
using detail::kFontLineUnits;
using detail::textWidthUnits;

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
    return buf;
}

// Round tick values (1, 2 or 5 times a power of ten) inside [lo, hi], about five of them.
std::vector<double> ticks(double lo, double hi) {
    std::vector<double> t;
    if (!(hi > lo) || !std::isfinite(hi - lo)) return t;
    const double raw = (hi - lo) / 5;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    double step = p;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) {
            step = m * p;
            break;
        }
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
        t.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
    return t;
}

// The extent of evenly spaced cell centres c: half a spacing beyond the first and last.
void extent(const std::vector<double>& c, double& lo, double& hi) {
    const double half = c.size() > 1 ? 0.5 * (c.back() - c.front()) / (c.size() - 1) : 0.5;
    lo = c.front() - half;
    hi = c.back() + half;
}

// The scale's two ends: -low (blue) to +high (red).
struct Scale {
    double low = 1, high = 1;
};

Scale scaleOf(const HeatMap& map) {
    // Two slopes meeting at 0 (white): the negative side spans to the most negative value,
    // the positive side to the largest, each up to a round number, so that a stable region
    // of small negative values still shows blue beside fast unstable ones.
    auto roundUp = [](double v) {
        if (!(v > 0)) return 1.0;
        const double p = std::pow(10.0, std::floor(std::log10(v)));
        for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
            if (m * p >= v * (1 - 1e-12)) return m * p;
        return 10 * p;
    };
    Scale s;
    if (map.limit > 0) {
        s.low = s.high = map.limit;
        return s;
    }
    double low = 0, high = 0;
    const std::size_t n = std::min(map.values.size(), map.cells.size());
    for (std::size_t i = 0; i < n; ++i)
        if (map.cells[i] == HeatCell::Value && std::isfinite(map.values[i])) {
            low = std::max(low, -map.values[i]);
            high = std::max(high, map.values[i]);
        }
    if (!(low > 0)) low = high;  // one-sided data: a symmetric scale
    if (!(high > 0)) high = low;
    s.low = roundUp(low);
    s.high = roundUp(high);
    return s;
}

// Everything drawHeatMap places, in pixels: one computation for the picture and for
// layoutHeatMap, so a view's hit test never drifts from what is drawn.
struct Frame {
    bool sizesAgree = false, room = false;
    int width = 0, height = 0;
    Scale scale;
    double u = 0, line = 0, ascent = 0, pad = 0, tick = 0, barW = 0;
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // the axes' extents (data units)
    std::vector<double> xt, yt;             // tick values
    double left = 0, right = 0, top = 0, bottom = 0;
};

Frame frameOf(const HeatMap& map, int width, int height) {
    Frame f;
    const std::size_t nx = map.x.size(), ny = map.y.size();
    if (nx == 0 || ny == 0 || map.values.size() != nx * ny || map.cells.size() != nx * ny) return f;
    f.sizesAgree = true;
    f.width = width = std::max(width, 200);
    f.height = height = std::max(height, 150);
    f.scale = scaleOf(map);
    const double u = f.u = std::max(1.5, height / 300.0);  // pixels per font unit
    f.line = kFontLineUnits * u;
    f.ascent = kFontAscentUnits * u;
    f.pad = 6 * u;
    const bool oneRow = ny == 1;
    extent(map.x, f.x0, f.x1);
    extent(map.y, f.y0, f.y1);
    f.xt = ticks(f.x0, f.x1);
    if (!oneRow) f.yt = ticks(f.y0, f.y1);
    int yTickUnits = 0;
    for (double v : f.yt) yTickUnits = std::max(yTickUnits, textWidthUnits(number(v)));

    // Colour bar on the right: +high at the top, 0 in the middle, -low at the bottom.
    const double low = f.scale.low, high = f.scale.high;
    const double barTicks[5] = {-low, -low / 2, 0, high / 2, high};
    int barUnits = 0;
    for (double v : barTicks) barUnits = std::max(barUnits, textWidthUnits(number(v)));
    f.barW = 5 * u;
    f.tick = 2 * u;
    const double barLabelW =
        std::max(f.barW + f.tick + 2 * u + barUnits * u,
                 static_cast<double>(textWidthUnits("infeasible")) * u + 8 * u);
    f.right = width - f.pad - barLabelW - 4 * u;  // plot area's right edge
    f.left = f.pad + yTickUnits * u + f.tick + 2 * u;
    f.top = f.pad + 2 * f.line + 2 * u;
    f.bottom = height - f.pad - 2 * f.line - f.tick;
    f.room = f.right - f.left >= 20 && f.bottom - f.top >= 20;
    return f;
}

}  // namespace

Color heatMapColor(const HeatMap& map, double v) {
    const Scale s = scaleOf(map);
    return divergingColor(v, v < 0 ? s.low : s.high);
}

HeatMapLayout layoutHeatMap(const HeatMap& map, int width, int height) {
    const Frame f = frameOf(map, width, height);
    HeatMapLayout l;
    if (!f.sizesAgree || !f.room) return l;
    l.valid = true;
    l.left = f.left;
    l.right = f.right;
    l.top = f.top;
    l.bottom = f.bottom;
    l.columns = map.x.size();
    l.rows = map.y.size();
    return l;
}

long HeatMapLayout::cellAt(double px, double py) const {
    if (!valid || px < left || px >= right || py <= top || py > bottom) return -1;
    const double cw = (right - left) / columns, ch = (bottom - top) / rows;
    const auto i = std::min(columns - 1, static_cast<std::size_t>((px - left) / cw));
    const auto j = std::min(rows - 1, static_cast<std::size_t>((bottom - py) / ch));
    return static_cast<long>(j * columns + i);
}

double HeatMapLayout::centreX(std::size_t k) const {
    return left + (k % columns + 0.5) * (right - left) / columns;
}

double HeatMapLayout::centreY(std::size_t k) const {
    return bottom - (k / columns + 0.5) * (bottom - top) / rows;
}

Image drawHeatMap(const HeatMap& map, int width, int height) {
    const Frame fr = frameOf(map, width, height);
    if (!fr.sizesAgree) return {};
    width = fr.width;
    height = fr.height;
    const std::size_t nx = map.x.size(), ny = map.y.size();
    Image image(width, height);
    const Color paper{1, 1, 1}, ink{0.15, 0.15, 0.17}, grid{0.55, 0.55, 0.58};
    const Color infeasible{0.45, 0.45, 0.47}, cross{0.25, 0.25, 0.27};
    fillRect(image, 0, 0, width, height, paper);
    const double low = fr.scale.low, high = fr.scale.high;
    auto colorOf = [&](double v) { return divergingColor(v, v < 0 ? low : high); };
    const double u = fr.u, line = fr.line, ascent = fr.ascent, pad = fr.pad, tick = fr.tick,
                 barW = fr.barW;
    const double x0 = fr.x0, x1 = fr.x1, y0 = fr.y0, y1 = fr.y1;
    const double left = fr.left, right = fr.right, top = fr.top, bottom = fr.bottom;
    const bool oneRow = ny == 1;
    const double barTicks[5] = {-low, -low / 2, 0, high / 2, high};
    if (!fr.room) return image;

    drawText(image, pad, pad, map.title, u, ink);
    if (!oneRow) drawText(image, pad, pad + line, map.yLabel, u, ink);

    auto px = [&](double v) { return left + (v - x0) / (x1 - x0) * (right - left); };
    auto py = [&](double v) { return bottom - (v - y0) / (y1 - y0) * (bottom - top); };
    const double cw = (right - left) / nx, ch = (bottom - top) / ny;
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
            const std::size_t k = j * nx + i;
            const double cx0 = left + i * cw, cy1 = bottom - j * ch;
            const double cx1 = cx0 + cw, cy0 = cy1 - ch;
            switch (map.cells[k]) {
                case HeatCell::Value:
                    fillRect(image, cx0, cy0, cx1, cy1, colorOf(map.values[k]));
                    break;
                case HeatCell::Infeasible: {
                    fillRect(image, cx0, cy0, cx1, cy1, infeasible);
                    // A cross from corner to corner, so the mark does not depend on colour.
                    const int steps = static_cast<int>(std::max(cw, ch));
                    const double w = std::max(1.0, 0.6 * u);
                    for (int s = 0; s <= steps; ++s) {
                        const double f = static_cast<double>(s) / std::max(steps, 1);
                        const double xx = cx0 + f * cw;
                        fillRect(image, xx - w / 2, cy0 + f * ch - w / 2, xx + w / 2,
                                 cy0 + f * ch + w / 2, cross);
                        fillRect(image, xx - w / 2, cy1 - f * ch - w / 2, xx + w / 2,
                                 cy1 - f * ch + w / 2, cross);
                    }
                    break;
                }
                case HeatCell::Missing: break;
            }
        }
    // The frame and the ticks.
    fillRect(image, left - 1, top - 1, right + 1, top, grid);
    fillRect(image, left - 1, bottom, right + 1, bottom + 1, grid);
    fillRect(image, left - 1, top - 1, left, bottom + 1, grid);
    fillRect(image, right, top - 1, right + 1, bottom + 1, grid);
    for (double v : fr.xt) {
        const double x = px(v);
        fillRect(image, x - 0.5, bottom, x + 0.5, bottom + tick, ink);
        const std::string s = number(v);
        drawText(image, x - 0.5 * textWidthUnits(s) * u, bottom + tick + u, s, u, ink);
    }
    for (double v : fr.yt) {
        const double y = py(v);
        fillRect(image, left - tick, y - 0.5, left, y + 0.5, ink);
        const std::string s = number(v);
        drawText(image, left - tick - 2 * u - textWidthUnits(s) * u, y - 0.5 * ascent, s, u, ink);
    }
    drawText(image, 0.5 * (left + right) - 0.5 * textWidthUnits(map.xLabel) * u,
             bottom + tick + u + line, map.xLabel, u, ink);

    // The colour bar: the scale's exact colours row by row.
    const double bx = right + 4 * u + 2 * u;
    drawText(image, std::max(pad, width - pad - textWidthUnits(map.valueLabel) * u), pad + line,
             map.valueLabel, u, ink);
    const double by0 = top, by1 = bottom - 3 * line;
    if (by1 - by0 > 10) {
        for (int y = static_cast<int>(by0); y < static_cast<int>(by1); ++y) {
            const double f = 1 - 2 * (y - by0) / (by1 - by0);  // 1 at the top, -1 at the bottom
            fillRect(image, bx, y, bx + barW, y + 1, colorOf(f > 0 ? f * high : f * low));
        }
        // A short bar (a low picture, as in a docked window) has room for its ends and 0 only.
        const bool tickRoom = by1 - by0 >= 6 * line;
        for (double v : barTicks) {
            if (!tickRoom && v != 0 && v != -low && v != high) continue;
            const double f = v > 0 ? v / high : v / low;
            const double y = by0 + (1 - f) / 2 * (by1 - by0);
            fillRect(image, bx + barW, y - 0.5, bx + barW + tick, y + 0.5, ink);
            drawText(image, bx + barW + tick + 2 * u, y - 0.5 * ascent, number(v), u, ink);
        }
        // The key for cells without a value.
        const double ky = by1 + line;
        fillRect(image, bx, ky, bx + barW, ky + ascent, infeasible);
        drawText(image, bx + barW + 2 * u, ky, "infeasible", u, ink);
    }
    return image;
}

}  // namespace sinew::render
