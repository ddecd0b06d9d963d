#pragma once
// Models built in code for the dynamics tests, so each test knows every number by hand.
#include <cmath>
#include <string>
#include <vector>

#include "sinew/model/Model.h"
#include "SeedModelParts.h"

namespace sinew::testing {

inline constexpr double kG = 9.80665;

inline model::DegreeOfFreedom dof(const std::string& name, model::DofType type,
                                  Eigen::Vector3d axis, double q = 0, double u = 0,
                                  bool locked = false) {
    model::DegreeOfFreedom d;
    d.name = name;
    d.type = type;
    d.axis = axis.normalized();
    d.position = q;
    d.velocity = u;
    d.locked = locked;
    return d;
}
inline model::DegreeOfFreedom rot(const std::string& name, Eigen::Vector3d axis, double q = 0,
                                  double u = 0, bool locked = false) {
    return dof(name, model::DofType::Rotation, axis, q, u, locked);
}
inline model::DegreeOfFreedom trans(const std::string& name, Eigen::Vector3d axis, double q = 0,
                                    double u = 0, bool locked = false) {
    return dof(name, model::DofType::Translation, axis, q, u, locked);
}

inline model::RigidBody body(const std::string& name, int parent, Eigen::Vector3d at,
                             double mass, Eigen::Vector3d com,
                             Eigen::Matrix<double, 6, 1> inertia) {
    model::RigidBody b;
    b.name = name;
    b.parent = parent;
    b.frameLocation = at;
    b.mass = mass;
    b.centerOfMass = com;
    b.inertia = inertia;
    return b;
}

inline Eigen::Matrix<double, 6, 1> inertia6(double xx, double yy, double zz, double xy = 0,
                                            double yz = 0, double xz = 0) {
    Eigen::Matrix<double, 6, 1> I;
    I << xx, yy, zz, xy, yz, xz;
    return I;
}

// Single pendulum hanging from the ground origin: rod of length 0.5 along -y, about z.
struct PendulumSpec {
    double mass = 0.5, comDistance = 0.25, izz = 0.5 * 0.5 * 0.5 / 12.0;
    double ipivot() const { return izz + mass * comDistance * comDistance; }
    double smallAnglePeriod() const {
        return 2 * M_PI * std::sqrt(ipivot() / (mass * kG * comDistance));
    }
};
inline model::Model pendulum(double angle, const PendulumSpec& p = {}) {
    model::Model m;
    auto b = body("link1", model::kGround, {0, 0, 0}, p.mass, {0, -p.comDistance, 0},
                  inertia6(p.izz, 1e-4, p.izz));
    b.dofs.push_back(rot("link1rz", {0, 0, 1}, angle));
    m.bodies.push_back(b);
    return m;
}

// Three upright links (length L along +y) on a base with six locked DOFs, each link
// turning about z at the top of the one below.
struct ThreeLinkSpec {
    double length = 0.15, mass = 0.1, com = 0.075;
    double izz() const { return mass * length * length / 12.0; }
};
inline model::Model threeLink(double q1, double q2, double q3, const ThreeLinkSpec& s = {}) {
    model::Model m;
    auto base = body("base", model::kGround, {0, 0, 0}, 0.00418, {0, 0, 0},
                     inertia6(1.6755e-7, 1.6755e-7, 1.6755e-7));
    const char* axesNames[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i)
        base.dofs.push_back(trans(std::string("base1t") + axesNames[i],
                                  Eigen::Vector3d::Unit(i), 0, 0, true));
    for (int i = 0; i < 3; ++i)
        base.dofs.push_back(rot(std::string("base1r") + axesNames[i], Eigen::Vector3d::Unit(i),
                                0, 0, true));
    m.bodies.push_back(base);
    const double q[3] = {q1, q2, q3};
    for (int i = 0; i < 3; ++i) {
        auto link = body("link" + std::to_string(i + 1), i, {0, i == 0 ? 0 : s.length, 0},
                         s.mass, {0, s.com, 0}, inertia6(s.izz(), 1e-6, s.izz()));
        link.dofs.push_back(rot("link" + std::to_string(i + 1) + "rz", {0, 0, 1}, q[i]));
        m.bodies.push_back(link);
    }
    return m;
}

inline model::Muscle zajac(const std::string& name, int neuron, double maxForce,
                           double optimalFiberLength, std::vector<model::PathPoint> path) {
    model::Muscle mu;
    mu.name = name;
    mu.neuron = neuron;
    mu.params.maxForce = maxForce;
    mu.params.tendonSlackLength = 0.01;
    mu.params.optimalFiberLength = optimalFiberLength;
    mu.params.pennationAngle = 0;
    mu.params.passiveDamping = 1e-4;
    mu.params.timescale = 0.1;
    mu.activeForceLength = 0;
    mu.passiveForceLength = 1;
    mu.forceVelocity = 2;
    mu.path = std::move(path);
    return mu;
}

// The seed's ten muscles on the three-link pendulum: a flexor (A, -x side) and an extensor
// (B, +x side) per joint, and bi-articular muscles across joints 1-2 and 2-3 with a via
// point on the middle link.
inline model::Model threeLinkMuscles(double q1, double q2, double q3, double synapse = 0.11,
                                     const ThreeLinkSpec& s = {}) {
    model::Model m = threeLink(q1, q2, q3, s);
    addStandardCurves(m);
    const double L = s.length, h = 0.12, w = 0.03;
    auto pt = [](int body, double x, double y) { return model::PathPoint{body, {x, y, 0}, 0}; };
    // Joint i (i = 1..3) sits at y = 0 of body i and y = (i == 1 ? 0 : L) of body i-1.
    for (int i = 1; i <= 3; ++i) {
        const double jointY = i == 1 ? 0 : L;
        for (int side = 0; side < 2; ++side) {
            const double x = side == 0 ? -w : w;
            const std::string name =
                "MuscleLink" + std::to_string(i) + (side == 0 ? "A" : "B");
            m.neurons.push_back(neuron("Neuron" + name.substr(6), synapse));
            m.muscles.push_back(zajac(name, static_cast<int>(m.neurons.size()) - 1, 80, 0.11,
                                      {pt(i - 1, x, jointY), pt(i, x, h)}));
        }
    }
    for (int i = 1; i <= 2; ++i) {
        const double jointY = i == 1 ? 0 : L;
        for (int side = 0; side < 2; ++side) {
            const double x = side == 0 ? -w : w;
            const std::string name = "MuscleLink" + std::to_string(i) + std::to_string(i + 1) +
                                     (side == 0 ? "A" : "B");
            m.neurons.push_back(neuron("Neuron" + name.substr(6), synapse));
            m.muscles.push_back(zajac(name, static_cast<int>(m.neurons.size()) - 1, 80, 0.26,
                                      {pt(i - 1, x, jointY), pt(i, x, L), pt(i + 1, x, h)}));
        }
    }
    return m;
}

}  // namespace sinew::testing
