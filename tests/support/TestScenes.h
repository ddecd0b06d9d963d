#pragma once
// Hand-made Snapshots for the render tests: no Simbody, just poses and paths.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sinew/dynamics/Snapshot.h"
#include "sinew/render/Image.h"

namespace sinew::testing {

// Three upright 0.3 m links on a base at the origin, bent by `angles` (rad, about +Z, each
// relative to the previous link), with the seed's ten muscles (six mono-, four
// bi-articular) near the joints, carrying the forces of the seed's first equilibration.
inline dynamics::Snapshot threeLinkPendulum(const Eigen::Vector3d& angles = Eigen::Vector3d(0.25, -0.45, 0.35)) {
    using Eigen::Vector3d;
    dynamics::Snapshot s;
    const double L = 0.3;
    dynamics::BodySnapshot base;
    base.name = "base";
    base.parent = "ground";
    base.origin = base.centerOfMass = base.jointLocation = Vector3d::Zero();
    base.rotation = Eigen::Matrix3d::Identity();
    base.mass = 0.00418;
    base.inertia = 1.6755e-7 * Eigen::Matrix3d::Identity();
    s.bodies.push_back(base);

    std::vector<Eigen::Matrix3d> R(4, Eigen::Matrix3d::Identity());
    std::vector<Vector3d> joint(5, Vector3d::Zero());
    double total = 0;
    for (int i = 1; i <= 3; ++i) {
        total += angles[i - 1];
        R[i] = Eigen::AngleAxisd(total, Vector3d::UnitZ()).toRotationMatrix();
        joint[i + 1] = joint[i] + R[i] * Vector3d(0, L, 0);
    }
    s.bodies[0].childJointLocations = {joint[1]};
    for (int i = 1; i <= 3; ++i) {
        dynamics::BodySnapshot b;
        b.name = "link" + std::to_string(i);
        b.parent = i == 1 ? "base" : "link" + std::to_string(i - 1);
        b.origin = b.jointLocation = joint[i];
        b.rotation = R[i];
        b.centerOfMass = joint[i] + R[i] * Vector3d(0, L / 2, 0);
        b.mass = 1;
        b.inertia = Eigen::Vector3d(L * L / 12, 1e-4, L * L / 12).asDiagonal();
        if (i < 3) b.childJointLocations = {joint[i + 1]};
        s.bodies.push_back(b);
    }
    // A point fixed in body k (0 = base) at local (x, y).
    auto at = [&](int k, double x, double y) -> Vector3d { return joint[k] + R[k] * Vector3d(x, y, 0); };
    struct M { const char* name; int from; double fx, fy; int to; double tx, ty; double force; };
    const M muscles[] = {
        {"MuscleLink1A", 0, -0.06, 0.0, 1, -0.03, 0.10, 0.787},
        {"MuscleLink1B", 0, 0.06, 0.0, 1, 0.03, 0.10, 4.689},
        {"MuscleLink2A", 1, -0.03, L - 0.10, 2, -0.03, 0.10, 14.606},
        {"MuscleLink2B", 1, 0.03, L - 0.10, 2, 0.03, 0.10, 4.689},
        {"MuscleLink3A", 2, -0.03, L - 0.10, 3, -0.03, 0.10, 0.787},
        {"MuscleLink3B", 2, 0.03, L - 0.10, 3, 0.03, 0.10, 4.689},
        {"MuscleLink12A", 0, -0.09, 0.0, 2, -0.05, 0.13, 0.777},
        {"MuscleLink12B", 0, 0.09, 0.0, 2, 0.05, 0.13, 28.905},
        {"MuscleLink23A", 1, -0.05, L - 0.13, 3, -0.05, 0.13, 0.777},
        {"MuscleLink23B", 1, 0.05, L - 0.13, 3, 0.05, 0.13, 3.449},
    };
    for (const M& m : muscles) {
        dynamics::MuscleSnapshot ms;
        ms.name = m.name;
        const Vector3d a = at(m.from, m.fx, m.fy), b = at(m.to, m.tx, m.ty);
        // A bi-articular muscle runs past the middle of the link between its two joints.
        const int mid = m.from + 1;
        const Vector3d c = at(mid, m.tx < 0 ? m.tx - 0.01 : m.tx + 0.01, L / 2);
        ms.path = m.to - m.from == 2 ? std::vector<Vector3d>{a, c, b} : std::vector<Vector3d>{a, b};
        ms.maxForce = 80;
        ms.force = m.force;
        ms.activation = m.force / 80;
        s.muscles.push_back(ms);
    }
    return s;
}

// One straight vertical muscle (and no bodies) per entry of `maxForces`, spaced along X.
inline dynamics::Snapshot verticalMuscles(const std::vector<double>& maxForces,
                                          const std::vector<double>& forces = {}) {
    dynamics::Snapshot s;
    for (std::size_t i = 0; i < maxForces.size(); ++i) {
        dynamics::MuscleSnapshot m;
        m.name = "muscle" + std::to_string(i);
        const double x = 0.1 * (static_cast<double>(i) - 0.5 * (maxForces.size() - 1.0));
        m.path = {Eigen::Vector3d(x, 0.1, 0), Eigen::Vector3d(x, 0.5, 0)};
        m.maxForce = maxForces[i];
        m.force = i < forces.size() ? forces[i] : 0;
        m.activation = 0;
        s.muscles.push_back(m);
    }
    return s;
}

inline bool near(const std::uint8_t* p, int r, int g, int b, int tolerance) {
    return std::abs(p[0] - r) <= tolerance && std::abs(p[1] - g) <= tolerance && std::abs(p[2] - b) <= tolerance;
}

}  // namespace sinew::testing
