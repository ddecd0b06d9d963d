#pragma once
// Geometry of picks in the 3-D view: the ray through a pixel, where it meets the surface of
// an object's primitives (spheres, capsules, ellipsoids), and where a point lands on the
// screen. The renderer says which object a pixel shows; this says where on it.
#include <Eigen/Core>
#include <optional>

#include "sinew/render/Camera.h"
#include "sinew/render/Scene.h"

namespace sinew::gui {

struct Ray {
    Eigen::Vector3d origin;
    Eigen::Vector3d direction;  // unit
};

// The ray from the eye through pixel (x, y) of a width x height picture (the inverse of
// render::Camera::project).
Ray rayThrough(const render::Camera& camera, double x, double y, int width, int height);

// The nearest point, in front of the eye, where the ray meets the surface of one of
// `object`'s solid primitives (Body and Joint roles); none when it misses them all.
std::optional<Eigen::Vector3d> hitObject(const render::Scene& scene, int object, const Ray& ray);

// The point of the ray nearest a plane through `point` facing the camera (for drags).
Eigen::Vector3d onViewPlane(const Ray& ray, const Eigen::Vector3d& point,
                            const Eigen::Vector3d& normal);

}  // namespace sinew::gui
