#pragma once
// Scene primitives as triangles for OpenGL. Thick lines become camera-facing ribbons with
// round joins, sized so they keep a constant width in pixels, which is why a mesh is made
// for one camera and image height.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sinew/render/Scene.h"

namespace sinew::render::detail {

struct Vertex {
    float p[3];
    float n[3];
    std::uint8_t c[4];
};

// Indexed triangles.
struct Batch {
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;
    std::uint32_t next() const { return static_cast<std::uint32_t>(vertices.size()); }
};

struct Mesh {
    Batch lit;    // shaded
    Batch unlit;  // drawn in their exact colour
    Batch translucent;  // shaded, blended after the rest (Primitive::opacity < 1)
};

enum class MeshColoring {
    Display,    // the primitives' colours
    ObjectId,   // colour = object + 1 (24-bit), 0 for unpickable primitives; all unlit
    Highlight,  // highlighted primitives only, white, unlit
};

struct ViewInfo {
    Eigen::Vector3d eye;
    Eigen::Vector3d forward;       // unit, the viewing direction
    double worldPerPixelAtDepth1;  // world size of one output pixel at unit depth
    double lineScale;              // max(1, image rows / 1080)
    double nearDepth;              // ribbons are clipped here
};

// Spheres, ellipsoids, capsules and tubes: independent of the camera, so they can be kept
// between frames; solidsKey() identifies their input.
Mesh buildSolids(const Scene& scene, MeshColoring coloring);
std::uint64_t solidsKey(const Scene& scene, MeshColoring coloring);

// Polylines and line sets as camera-facing ribbons (unlit).
Batch buildRibbons(const Scene& scene, const ViewInfo& view, MeshColoring coloring);

// Object id <-> colour for the id pass.
inline void encodeId(int object, std::uint8_t out[4]) {
    const std::uint32_t v = object < 0 ? 0u : static_cast<std::uint32_t>(object) + 1u;
    out[0] = v & 0xff, out[1] = (v >> 8) & 0xff, out[2] = (v >> 16) & 0xff, out[3] = 255;
}
inline int decodeId(const std::uint8_t* rgb) {
    return static_cast<int>(rgb[0] | (rgb[1] << 8) | (rgb[2] << 16)) - 1;
}

}  // namespace sinew::render::detail
