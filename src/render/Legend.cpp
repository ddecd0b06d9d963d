#include "Legend.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "BitmapFont.h"
#include "Drawing.h"

namespace sinew::render::detail {
namespace {

std::string label(double value, const std::string& unit) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", std::abs(value) < 1e-12 ? 0.0 : value);
    std::string s = buf;
    if (!unit.empty()) s += " " + unit;
    return s;
}

}  // namespace

void drawLegend(Image& image, const ColorLegend& legend, const Color& background) {
    if (!legend.visible || image.empty()) return;
    // One font unit in pixels: about 3 at 1080 rows, never below 1.2 so text stays legible.
    const double u = std::max(1.2, 2.8 * image.height / 1080.0);
    const double pad = 5 * u, margin = 8 * u;
    const double barW = 6 * u, barH = std::max(30 * u, std::min(64 * u, 0.3 * image.height));
    const std::string hi = label(legend.high, legend.unit);
    const std::string mid = label(0.5 * (legend.low + legend.high), legend.unit);
    const std::string lo = label(legend.low, legend.unit);
    const int labelUnits = std::max({textWidthUnits(hi), textWidthUnits(mid), textWidthUnits(lo)});
    const double gap = 3 * u;
    const double titleW = textWidthUnits(legend.title) * u;
    const double bodyW = barW + gap + labelUnits * u;
    const double panelW = std::max(titleW, bodyW) + 2 * pad;
    const double titleH = kFontLineUnits * u;
    const double halfText = 0.5 * kFontAscentUnits * u;
    const double panelH = pad + titleH + halfText + barH + halfText + pad;
    const double px = image.width - margin - panelW, py = margin;

    const Color ink{0.15, 0.15, 0.17};
    const Color panel = lerp(background, {1, 1, 1}, 0.7);
    const Color border = lerp(background, ink, 0.25);
    fillRect(image, px - u, py - u, px + panelW + u, py + panelH + u, border);
    fillRect(image, px, py, px + panelW, py + panelH, panel);
    drawText(image, px + pad, py + pad, legend.title, u, ink);

    const double bx = px + pad, by = py + pad + titleH + halfText;
    // The ramp: row by row the exact colours of the rule (low at the bottom).
    const int top = static_cast<int>(std::lround(by)), bottom = static_cast<int>(std::lround(by + barH));
    for (int y = top; y < bottom; ++y) {
        const double t = bottom - 1 > top ? static_cast<double>(bottom - 1 - y) / (bottom - 1 - top) : 1.0;
        fillRect(image, bx, y, bx + barW, y + 1, lerp(legend.lowColor, legend.highColor, t));
    }
    const double lx = bx + barW + gap;
    const std::string labels[3] = {hi, mid, lo};
    for (int k = 0; k < 3; ++k) {
        const double y = by + barH * k / 2.0;
        drawText(image, lx, y - halfText, labels[k], u, ink);
    }
}

void drawCaption(Image& image, const std::string& text, const Color& background) {
    if (text.empty() || image.empty()) return;
    const double u = std::max(1.2, 2.8 * image.height / 1080.0);  // as the legend's
    const double pad = 5 * u, margin = 8 * u;
    const double w = textWidthUnits(text) * u + 2 * pad, h = kFontAscentUnits * u + 2 * pad;
    const Color ink{0.15, 0.15, 0.17};
    fillRect(image, margin - u, margin - u, margin + w + u, margin + h + u,
             lerp(background, ink, 0.25));
    fillRect(image, margin, margin, margin + w, margin + h, lerp(background, {1, 1, 1}, 0.7));
    drawText(image, margin + pad, margin + pad, text, u, ink);
}

}  // namespace sinew::render::detail
