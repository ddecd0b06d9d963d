#include "Mesh.h"

#include <algorithm>
#include <cmath>

namespace sinew::render::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kBodySlices = 48;   // around spheres, capsules, ellipsoids
constexpr int kTubeSlices = 36;   // around fusiform muscles
constexpr int kCapStacks = 12;    // per hemisphere
constexpr int kJoinSegments = 20; // round line joins

using V3 = Eigen::Vector3d;

struct Paint {
    std::uint8_t c[4];
};

void put(Batch& out, const V3& p, const V3& n, const Paint& paint) {
    Vertex v;
    v.p[0] = static_cast<float>(p.x()), v.p[1] = static_cast<float>(p.y()), v.p[2] = static_cast<float>(p.z());
    v.n[0] = static_cast<float>(n.x()), v.n[1] = static_cast<float>(n.y()), v.n[2] = static_cast<float>(n.z());
    std::copy(paint.c, paint.c + 4, v.c);
    out.vertices.push_back(v);
}

void triangle(Batch& out, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    out.indices.push_back(a);
    out.indices.push_back(b);
    out.indices.push_back(c);
}

void perpendicular(const V3& t, V3& u, V3& v) {
    const V3 a = std::abs(t.x()) < 0.9 ? V3::UnitX() : V3::UnitY();
    u = t.cross(a).normalized();
    v = t.cross(u);
}

// cos/sin of k * 2 pi / n, k = 0..n (the last equals the first, closing the seam).
const std::vector<std::pair<double, double>>& circle(int n) {
    static const auto make = [](int count) {
        std::vector<std::pair<double, double>> t(count + 1);
        for (int k = 0; k <= count; ++k) t[k] = {std::cos(2 * kPi * k / count), std::sin(2 * kPi * k / count)};
        t[count] = t[0];
        return t;
    };
    static const std::vector<std::pair<double, double>> body = make(kBodySlices), tube = make(kTubeSlices),
                                                        join = make(kJoinSegments);
    return n == kBodySlices ? body : n == kTubeSlices ? tube : join;
}

// A ring of a swept surface: centre, its plane (u, v), the sweep direction t, radius, and
// the surface normal as radial/axial weights.
struct Ring {
    V3 centre, u, v, t;
    double radius;
    double nr, nt;
};

void sweep(const std::vector<Ring>& rings, int slices, const Paint& paint, Batch& out) {
    const auto& cs = circle(slices);
    const std::uint32_t first = out.next();
    const std::uint32_t stride = static_cast<std::uint32_t>(slices + 1);
    out.vertices.reserve(out.vertices.size() + rings.size() * stride);
    for (const Ring& r : rings)
        for (int k = 0; k <= slices; ++k) {
            const V3 radial = cs[k].first * r.u + cs[k].second * r.v;
            put(out, r.centre + r.radius * radial, r.nr * radial + r.nt * r.t, paint);
        }
    out.indices.reserve(out.indices.size() + (rings.size() - 1) * slices * 6);
    for (std::uint32_t i = 0; i + 1 < rings.size(); ++i)
        for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(slices); ++k) {
            const std::uint32_t a0 = first + i * stride + k, a1 = a0 + 1;
            const std::uint32_t b0 = a0 + stride, b1 = b0 + 1;
            triangle(out, a0, b0, b1);
            triangle(out, a0, b1, a1);
        }
}

// Hemisphere rings about `centre`: from the pole at -t to the equator (sign -1) or from
// the equator to the pole at +t (sign +1), so that rings run in order along t.
void hemisphere(const V3& centre, const V3& u, const V3& v, const V3& t, double r, int sign,
                std::vector<Ring>& rings) {
    for (int k = 0; k <= kCapStacks; ++k) {
        const double phi = sign < 0 ? -kPi / 2 + kPi / 2 * k / kCapStacks : kPi / 2 * k / kCapStacks;
        rings.push_back({centre + r * std::sin(phi) * t, u, v, t, r * std::cos(phi), std::cos(phi), std::sin(phi)});
    }
}

void sphere(const V3& c, double r, const Paint& paint, Batch& out) {
    V3 u, v;
    const V3 t = V3::UnitY();
    perpendicular(t, u, v);
    std::vector<Ring> rings;
    hemisphere(c, u, v, t, r, -1, rings);
    hemisphere(c, u, v, t, r, +1, rings);
    sweep(rings, kBodySlices, paint, out);
}

void capsule(const V3& a, const V3& b, double r, const Paint& paint, Batch& out) {
    const V3 d = b - a;
    if (d.norm() <= 0) return sphere(a, r, paint, out);
    const V3 t = d.normalized();
    V3 u, v;
    perpendicular(t, u, v);
    std::vector<Ring> rings;
    hemisphere(a, u, v, t, r, -1, rings);
    hemisphere(b, u, v, t, r, +1, rings);
    sweep(rings, kBodySlices, paint, out);
}

void ellipsoid(const V3& c, const Eigen::Matrix3d& axes, const V3& semi, const Paint& paint, Batch& out) {
    const std::uint32_t first = out.next();
    sphere(V3::Zero(), 1.0, paint, out);
    const Eigen::Matrix3d m = axes * semi.asDiagonal();
    const Eigen::Matrix3d n = axes * semi.cwiseInverse().asDiagonal();
    for (std::size_t i = first; i < out.vertices.size(); ++i) {
        Vertex& vx = out.vertices[i];
        const V3 p = c + m * V3(vx.p[0], vx.p[1], vx.p[2]);
        const V3 nn = (n * V3(vx.n[0], vx.n[1], vx.n[2])).normalized();
        for (int k = 0; k < 3; ++k) vx.p[k] = static_cast<float>(p[k]), vx.n[k] = static_cast<float>(nn[k]);
    }
}

void tube(const std::vector<V3>& pts, const std::vector<double>& radii, const Paint& paint, Batch& out) {
    const std::size_t n = pts.size();
    if (n < 2 || radii.size() != n) return;
    std::vector<V3> tangent(n);
    std::vector<double> s(n, 0.0);
    for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + (pts[i] - pts[i - 1]).norm();
    for (std::size_t i = 0; i < n; ++i) {
        const V3 d = (i + 1 < n ? pts[i + 1] : pts[i]) - (i > 0 ? pts[i - 1] : pts[i]);
        tangent[i] = d.norm() > 0 ? d.normalized() : (i > 0 ? tangent[i - 1] : V3::UnitY());
    }
    std::vector<Ring> rings;
    rings.reserve(n + 4);
    V3 u, v;
    perpendicular(tangent[0], u, v);
    // Flat end cap at the start.
    rings.push_back({pts[0], u, v, tangent[0], 0.0, 0.0, -1.0});
    rings.push_back({pts[0], u, v, tangent[0], radii[0], 0.0, -1.0});
    for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) {  // parallel transport of the ring frame
            V3 w = u - u.dot(tangent[i]) * tangent[i];
            u = w.norm() > 1e-12 ? w.normalized() : u;
            v = tangent[i].cross(u);
        }
        const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < n ? i + 1 : i;
        const double ds = s[b] - s[a];
        const double slope = ds > 0 ? (radii[b] - radii[a]) / ds : 0.0;
        const double norm = std::sqrt(1 + slope * slope);
        rings.push_back({pts[i], u, v, tangent[i], radii[i], 1 / norm, -slope / norm});
    }
    rings.push_back({pts[n - 1], u, v, tangent[n - 1], radii[n - 1], 0.0, 1.0});
    rings.push_back({pts[n - 1], u, v, tangent[n - 1], 0.0, 0.0, 1.0});
    sweep(rings, kTubeSlices, paint, out);
}

// Camera-facing ribbons, and discs for round joins and caps.
class Ribbons {
public:
    Ribbons(const ViewInfo& view, double widthPixels)
        : view_(view), halfWidth_(0.5 * widthPixels * view.lineScale * view.worldPerPixelAtDepth1) {}

    void segment(V3 a, V3 b, const Paint& paint, Batch& out) const {
        double da = depth(a), db = depth(b);
        const double nearest = view_.nearDepth * 1.001;
        if (da < nearest && db < nearest) return;
        if (da < nearest) a = a + (b - a) * ((nearest - da) / (db - da)), da = nearest;
        if (db < nearest) b = b + (a - b) * ((nearest - db) / (da - db)), db = nearest;
        const V3 mid = 0.5 * (a + b);
        V3 side = (b - a).cross(mid - view_.eye);
        if (side.norm() <= 0) return;
        side.normalize();
        const V3 n = -view_.forward;
        const std::uint32_t i = out.next();
        put(out, a - side * halfWidth_ * da, n, paint);
        put(out, b - side * halfWidth_ * db, n, paint);
        put(out, b + side * halfWidth_ * db, n, paint);
        put(out, a + side * halfWidth_ * da, n, paint);
        triangle(out, i, i + 1, i + 2);
        triangle(out, i, i + 2, i + 3);
    }

    void disc(const V3& c, const Paint& paint, Batch& out) const {
        const double d = depth(c);
        if (d < view_.nearDepth * 1.001) return;
        const V3 ray = (c - view_.eye).normalized();
        V3 u, v;
        perpendicular(ray, u, v);
        const double r = halfWidth_ * d;
        const V3 n = -ray;
        const auto& cs = circle(kJoinSegments);
        const std::uint32_t centre = out.next();
        put(out, c, n, paint);
        for (int k = 0; k < kJoinSegments; ++k) put(out, c + r * (cs[k].first * u + cs[k].second * v), n, paint);
        for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(kJoinSegments); ++k)
            triangle(out, centre, centre + 1 + k, centre + 1 + (k + 1) % kJoinSegments);
    }

private:
    double depth(const V3& p) const { return (p - view_.eye).dot(view_.forward); }
    const ViewInfo& view_;
    double halfWidth_;
};

Paint paintOf(const Color& c) { return {{toByte(c.r), toByte(c.g), toByte(c.b), 255}}; }

}  // namespace

namespace {

bool isSolid(PrimitiveKind k) { return k != PrimitiveKind::Polyline && k != PrimitiveKind::Lines; }

bool wanted(const Primitive& p, MeshColoring coloring) {
    if (p.opacity < 1 && coloring != MeshColoring::Display) return false;  // ghosts: seen only
    return coloring != MeshColoring::Highlight || p.highlighted;
}

Paint paintFor(const Primitive& p, MeshColoring coloring) {
    Paint paint = paintOf(p.color);
    if (coloring == MeshColoring::ObjectId) encodeId(p.object, paint.c);
    if (coloring == MeshColoring::Highlight) paint = {{255, 255, 255, 255}};
    if (coloring == MeshColoring::Display && p.opacity < 1) paint.c[3] = toByte(p.opacity);
    return paint;
}

// FNV-1a over raw bytes.
struct Hasher {
    std::uint64_t h = 1469598103934665603ull;
    void bytes(const void* data, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    }
    template <class T>
    void value(const T& v) { bytes(&v, sizeof v); }
};

}  // namespace

std::uint64_t solidsKey(const Scene& scene, MeshColoring coloring) {
    Hasher k;
    k.value(static_cast<int>(coloring));
    for (const Primitive& p : scene.primitives) {
        if (!isSolid(p.kind) || !wanted(p, coloring)) continue;
        k.value(static_cast<int>(p.kind));
        k.value(p.radius);
        for (const V3& q : p.points) k.bytes(q.data(), sizeof(double) * 3);
        k.value(p.points.size());
        for (double r : p.radii) k.value(r);
        k.value(p.radii.size());
        k.bytes(p.axes.data(), sizeof(double) * 9);
        k.bytes(p.semiAxes.data(), sizeof(double) * 3);
        k.value(p.color.r), k.value(p.color.g), k.value(p.color.b);
        k.value(p.lit), k.value(p.object), k.value(p.highlighted), k.value(p.opacity);
    }
    return k.h;
}

Mesh buildSolids(const Scene& scene, MeshColoring coloring) {
    Mesh mesh;
    for (const Primitive& p : scene.primitives) {
        if (!isSolid(p.kind) || !wanted(p, coloring)) continue;
        const Paint paint = paintFor(p, coloring);
        Batch& out = p.opacity < 1                                ? mesh.translucent
                     : p.lit && coloring == MeshColoring::Display ? mesh.lit
                                                                  : mesh.unlit;
        switch (p.kind) {
            case PrimitiveKind::Sphere:
                if (!p.points.empty()) sphere(p.points[0], p.radius, paint, out);
                break;
            case PrimitiveKind::Ellipsoid:
                if (!p.points.empty()) ellipsoid(p.points[0], p.axes, p.semiAxes, paint, out);
                break;
            case PrimitiveKind::Capsule:
                if (p.points.size() >= 2) capsule(p.points[0], p.points[1], p.radius, paint, out);
                break;
            case PrimitiveKind::Tube:
                tube(p.points, p.radii, paint, out);
                break;
            default:
                break;
        }
    }
    return mesh;
}

Batch buildRibbons(const Scene& scene, const ViewInfo& view, MeshColoring coloring) {
    Batch out;
    for (const Primitive& p : scene.primitives) {
        if (isSolid(p.kind) || !wanted(p, coloring)) continue;
        const Paint paint = paintFor(p, coloring);
        const Ribbons ribbons(view, p.lineWidth);
        if (p.kind == PrimitiveKind::Polyline) {
            for (std::size_t i = 0; i + 1 < p.points.size(); ++i)
                ribbons.segment(p.points[i], p.points[i + 1], paint, out);
            for (const V3& q : p.points) ribbons.disc(q, paint, out);
        } else {
            for (std::size_t i = 0; i + 1 < p.points.size(); i += 2) {
                Paint segPaint = paint;
                if (coloring == MeshColoring::Display && i / 2 < p.colors.size()) segPaint = paintOf(p.colors[i / 2]);
                ribbons.segment(p.points[i], p.points[i + 1], segPaint, out);
            }
        }
    }
    return out;
}

}  // namespace sinew::render::detail


