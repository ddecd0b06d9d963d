#pragma once
// The picture's annotations. The colour legend: a panel in the top-right corner with the
// title, a vertical ramp from the low colour (bottom) to the high colour (top) and the low,
// middle and high values. The caption: one line on a panel in the top-left corner.
#include <string>

#include "sinew/render/Image.h"
#include "sinew/render/Scene.h"

namespace sinew::render::detail {

void drawLegend(Image& image, const ColorLegend& legend, const Color& background);
void drawCaption(Image& image, const std::string& text, const Color& background);

}  // namespace sinew::render::detail
