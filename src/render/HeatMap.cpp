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

}  // namespace

Image drawHeatMap(const HeatMap& map, int width, int height) {
    const std::size_t nx = map.x.size(), ny = map.y.size();
    if (nx == 0 || ny == 0 || map.values.size() != nx * ny || map.cells.size() != nx * ny)
        return {};
    width = std::max(width, 200);
    height = std::max(height, 150);
    Image image(width, height);
    const Color paper{1, 1, 1}, ink{0.15, 0.15, 0.17}, grid{0.55, 0.55, 0.58};
    const Color infeasible{0.45, 0.45, 0.47}, cross{0.25, 0.25, 0.27};
    fillRect(image, 0, 0, width, height, paper);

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
    double low = 0, high = 0;
    if (map.limit > 0) {
        low = high = map.limit;
    } else {
        for (std::size_t i = 0; i < map.values.size(); ++i)
            if (map.cells[i] == HeatCell::Value && std::isfinite(map.values[i])) {
                low = std::max(low, -map.values[i]);
                high = std::max(high, map.values[i]);
            }
        if (!(low > 0)) low = high;  // one-sided data: a symmetric scale
        if (!(high > 0)) high = low;
        low = roundUp(low);
        high = roundUp(high);
    }
    auto colorOf = [&](double v) { return divergingColor(v, v < 0 ? low : high); };

    const double u = std::max(1.5, height / 300.0);  // pixels per font unit
    const double line = kFontLineUnits * u, ascent = kFontAscentUnits * u, pad = 6 * u;
    const bool oneRow = ny == 1;
    double x0, x1, y0, y1;
    extent(map.x, x0, x1);
    extent(map.y, y0, y1);
    const std::vector<double> xt = ticks(x0, x1),
                              yt = oneRow ? std::vector<double>{} : ticks(y0, y1);
    int yTickUnits = 0;
    for (double v : yt) yTickUnits = std::max(yTickUnits, textWidthUnits(number(v)));

    // Colour bar on the right: +high at the top, 0 in the middle, -low at the bottom.
    const double barTicks[5] = {-low, -low / 2, 0, high / 2, high};
    int barUnits = 0;
    for (double v : barTicks) barUnits = std::max(barUnits, textWidthUnits(number(v)));
    const double barW = 5 * u, tick = 2 * u;
    const double barLabelW =
        std::max(barW + tick + 2 * u + barUnits * u,
                 static_cast<double>(textWidthUnits("infeasible")) * u + 8 * u);
    const double right = width - pad - barLabelW - 4 * u;  // plot area's right edge
    const double left = pad + yTickUnits * u + tick + 2 * u;
    const double top = pad + 2 * line + 2 * u;
    const double bottom = height - pad - 2 * line - tick;
    if (right - left < 20 || bottom - top < 20) return image;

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
    for (double v : xt) {
        const double x = px(v);
        fillRect(image, x - 0.5, bottom, x + 0.5, bottom + tick, ink);
        const std::string s = number(v);
        drawText(image, x - 0.5 * textWidthUnits(s) * u, bottom + tick + u, s, u, ink);
    }
    for (double v : yt) {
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
        for (double v : barTicks) {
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
