#pragma once
// Filled rectangles on an Image: the one primitive the legend and the heat map share.
#include <algorithm>
#include <cmath>

#include "sinew/render/Color.h"
#include "sinew/render/Image.h"

namespace sinew::render::detail {

// Fills [x0, x1) x [y0, y1) (pixel edges, rounded, clipped to the image) opaquely.
inline void fillRect(Image& image, double x0, double y0, double x1, double y1, const Color& c) {
    const int ix0 = std::max(0, static_cast<int>(std::lround(x0)));
    const int iy0 = std::max(0, static_cast<int>(std::lround(y0)));
    const int ix1 = std::min(image.width, static_cast<int>(std::lround(x1)));
    const int iy1 = std::min(image.height, static_cast<int>(std::lround(y1)));
    const std::uint8_t r = toByte(c.r), g = toByte(c.g), b = toByte(c.b);
    for (int y = iy0; y < iy1; ++y)
        for (int x = ix0; x < ix1; ++x) {
            std::uint8_t* p = image.at(x, y);
            p[0] = r, p[1] = g, p[2] = b, p[3] = 255;
        }
}

}  // namespace sinew::render::detail
