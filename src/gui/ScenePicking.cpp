#include "ScenePicking.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sinew::gui {

namespace {

constexpr double kDegrees = 3.14159265358979323846 / 180.0;

// Smallest t > 0 with |o + t d - c| = r (d unit), if any.
std::optional<double> sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                             const Eigen::Vector3d& c, double r) {
    const Eigen::Vector3d oc = o - c;
    const double b = oc.dot(d), q = oc.squaredNorm() - r * r, disc = b * b - q;
    if (disc < 0) return std::nullopt;
    const double s = std::sqrt(disc);
    for (double t : {-b - s, -b + s})
        if (t > 1e-9) return t;
    return std::nullopt;
}

// A capsule: the cylinder between a and b and the spheres at its ends.
std::optional<double> capsule(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                              const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
    std::optional<double> best;
    auto keep = [&](std::optional<double> t) {
        if (t && (!best || *t < *best)) best = t;
    };
    keep(sphere(o, d, a, r));
    keep(sphere(o, d, b, r));
    const Eigen::Vector3d axis = b - a;
    const double len = axis.norm();
    if (len < 1e-12) return best;
    const Eigen::Vector3d u = axis / len;
    // The ray's part across the axis: |(o - a)_perp + t d_perp| = r.
    const Eigen::Vector3d oa = o - a;
    const Eigen::Vector3d dp = d - d.dot(u) * u, op = oa - oa.dot(u) * u;
    const double A = dp.squaredNorm(), B = 2 * op.dot(dp), C = op.squaredNorm() - r * r;
    if (A > 1e-15) {
        const double disc = B * B - 4 * A * C;
        if (disc >= 0) {
            const double s = std::sqrt(disc);
            for (double t : {(-B - s) / (2 * A), (-B + s) / (2 * A)}) {
                const double along = (oa + t * d).dot(u);
                if (t > 1e-9 && along >= 0 && along <= len) {
                    keep(t);
                    break;
                }
            }
        }
    }
    return best;
}

std::optional<double> ellipsoid(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                const render::Primitive& p) {
    const Eigen::Vector3d s = p.semiAxes.cwiseMax(1e-12);
    // In the ellipsoid's axes, scaled to the unit sphere.
    const Eigen::Vector3d o2 = (p.axes.transpose() * (o - p.points[0])).cwiseQuotient(s);
    const Eigen::Vector3d d2 = (p.axes.transpose() * d).cwiseQuotient(s);
    const double A = d2.squaredNorm(), B = 2 * o2.dot(d2), C = o2.squaredNorm() - 1;
    const double disc = B * B - 4 * A * C;
    if (A < 1e-30 || disc < 0) return std::nullopt;
    const double r = std::sqrt(disc);
    for (double t : {(-B - r) / (2 * A), (-B + r) / (2 * A)})
        if (t > 1e-9) return t;
    return std::nullopt;
}

}  // namespace

Ray rayThrough(const render::Camera& camera, double x, double y, int width, int height) {
    const double tanY = std::tan(std::clamp(camera.fieldOfViewDegrees, 1.0, 170.0) * kDegrees / 2);
    const double aspect = static_cast<double>(width) / std::max(height, 1);
    const double nx = 2 * x / std::max(width, 1) - 1, ny = 1 - 2 * y / std::max(height, 1);
    const Eigen::Vector3d d =
        -camera.backward() + nx * tanY * aspect * camera.right() + ny * tanY * camera.up();
    return {camera.eye(), d.normalized()};
}

std::optional<Eigen::Vector3d> hitObject(const render::Scene& scene, int object, const Ray& ray) {
    std::optional<double> best;
    for (const render::Primitive& p : scene.primitives) {
        if (p.object != object || p.points.empty() ||
            (p.role != render::PrimitiveRole::Body && p.role != render::PrimitiveRole::Joint))
            continue;
        std::optional<double> t;
        switch (p.kind) {
            case render::PrimitiveKind::Sphere:
                t = sphere(ray.origin, ray.direction, p.points[0], p.radius);
                break;
            case render::PrimitiveKind::Capsule:
                if (p.points.size() >= 2)
                    t = capsule(ray.origin, ray.direction, p.points[0], p.points[1], p.radius);
                break;
            case render::PrimitiveKind::Ellipsoid:
                t = ellipsoid(ray.origin, ray.direction, p);
                break;
            default: break;
        }
        if (t && (!best || *t < *best)) best = t;
    }
    if (!best) return std::nullopt;
    return ray.origin + *best * ray.direction;
}

Eigen::Vector3d onViewPlane(const Ray& ray, const Eigen::Vector3d& point,
                            const Eigen::Vector3d& normal) {
    const double along = ray.direction.dot(normal);
    if (std::abs(along) < 1e-12) return point;
    return ray.origin + ((point - ray.origin).dot(normal) / along) * ray.direction;
}

}  // namespace sinew::gui
