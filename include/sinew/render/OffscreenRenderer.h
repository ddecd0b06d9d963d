#pragma once
// Draws a Scene through one OSMesa (Mesa llvmpipe, software) OpenGL context into an RGBA8
// Image: depth-buffered, per-pixel lit, anti-aliased by supersampling (render at 2x or 3x
// and box-downsample, which is deterministic: the same scene gives the same bytes). Images
// larger than one OpenGL viewport are drawn in tiles. The same pixels serve the GUI
// viewport, screenshots and `sinew render`.
//
// Threads: the context is made current on the calling thread at every call, so any thread
// may use a renderer, but one renderer must be used by one thread at a time. Separate
// renderers may run on separate threads.
#include <memory>
#include <string>

#include "sinew/render/Camera.h"
#include "sinew/render/Image.h"
#include "sinew/render/Scene.h"

namespace sinew::render {

struct RenderOptions {
    // Samples per pixel along each axis; 0 = automatic (3 up to about 1920x1080 pixels,
    // 2 above). 1 = no anti-aliasing.
    int supersampling = 0;
    bool drawLegend = true;     // the colour legend, when the scene has one
    bool drawHighlight = true;  // the outline of highlighted primitives
    std::string caption;        // one line of text at the top left, on a panel ("" = none)
};

class OffscreenRenderer {
public:
    static constexpr int kMaxImageSize = 16384;  // per side

    OffscreenRenderer();
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    // False when no OSMesa context could be made; error() says why.
    bool valid() const;
    // The last error ("" when the last call succeeded).
    const std::string& error() const;

    // An empty Image (and error()) on an invalid renderer or a size outside 1..kMaxImageSize.
    Image render(const Scene& scene, const Camera& camera, int width, int height);
    Image render(const Scene& scene, const Camera& camera, int width, int height,
                 const RenderOptions& options);

    // The object (body or muscle) drawn at pixel (x, y) of a width x height image
    // (x right, y down from the top-left corner), -1 for none (background, grid) or a pixel
    // outside the image. Samples the pixel centre with the exact geometry of render().
    int pickObject(const Scene& scene, const Camera& camera, int width, int height, int x, int y);
    // Its name, "" for none.
    std::string pick(const Scene& scene, const Camera& camera, int width, int height, int x,
                     int y);

    // The id of the object at every pixel (width * height, row-major from the top, -1 for
    // none), one sample per pixel centre. For tests and tools (e.g. a selection mask).
    std::vector<int> objectIds(const Scene& scene, const Camera& camera, int width, int height);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace sinew::render
