#pragma once
// Models built in code for the analysis tests, each with an answer known by hand.
#include <cmath>
#include <string>
#include <vector>

#include "sinew/model/Compiler.h"
#include "sinew/model/Model.h"
#include "SeedModelParts.h"
#include "TestModels.h"

namespace sinew::testing {

// A rod pivoting about z at the ground origin: mass m, centre of mass at distance d below
// (hanging) or above (inverted) the pivot, I_com about z. Small oscillations / falls
// follow I_pivot q'' = -+ m g d q.
struct RodSpec {
    double mass = 1.0, d = 0.5, icom = 1.0 / 12.0;
    double ipivot() const { return icom + mass * d * d; }
    double stiffness() const { return mass * kG * d; }          // m g d
    double omega() const { return std::sqrt(stiffness() / ipivot()); }  // sqrt(m g d / I)
};

inline model::RigidBody rodBody(const RodSpec& s, bool inverted) {
    model::RigidBody b;
    b.name = "rod";
    b.parent = model::kGround;
    b.mass = s.mass;
    b.centerOfMass = {0, inverted ? s.d : -s.d, 0};
    b.inertia << s.icom, 1e-3, s.icom, 0, 0, 0;
    model::DegreeOfFreedom q;
    q.name = "rodrz";
    q.type = model::DofType::Rotation;
    q.axis = {0, 0, 1};
    b.dofs.push_back(q);
    return b;
}

inline model::Model rod(bool inverted, const RodSpec& s = {}) {
    model::Model m;
    m.bodies.push_back(rodBody(s, inverted));
    return m;
}

// A block sliding along x (gravity along -y does no work on it): a free translation.
inline model::Model freeSlider() {
    model::Model m;
    model::RigidBody b;
    b.name = "block";
    b.mass = 2.0;
    b.inertia << 0.01, 0.01, 0.01, 0, 0, 0;
    model::DegreeOfFreedom x;
    x.name = "blocktx";
    x.type = model::DofType::Translation;
    x.axis = {1, 0, 0};
    b.dofs.push_back(x);
    m.bodies.push_back(b);
    return m;
}

// The hanging rod with one muscle from the ground point (a, h) straight down to the rod
// point (a, 0): moment arm a about the pivot. Its fibre is slack (L_F/L_F0 = 0.45: no
// passive elastic force) and its neuron silent (synapse 0), so all it does is the passive
// damping F_max eta dL/V_max, a viscous torque -c q' with c = F_max eta a^2 / V_max.
struct DampedRodSpec {
    RodSpec rod;
    double a = 0.05, h = 0.1;
    double maxForce = 4000, eta = 0.1, optimalFiberLength = 0.2, timescale = 0.1;
    double vmax() const { return optimalFiberLength / timescale; }
    double damping() const { return maxForce * eta * a * a / vmax(); }  // c
};

inline model::Model dampedRod(const DampedRodSpec& s = {}) {
    model::Model m = rod(false, s.rod);
    addStandardCurves(m);
    m.neurons.push_back(neuron("silent", 0.0));
    model::Muscle mu;
    mu.name = "damper";
    mu.neuron = 0;
    mu.params.maxForce = s.maxForce;
    mu.params.tendonSlackLength = 0.01;
    mu.params.optimalFiberLength = s.optimalFiberLength;
    mu.params.pennationAngle = 0;
    mu.params.passiveDamping = s.eta;
    mu.params.timescale = s.timescale;
    mu.activeForceLength = 0;
    mu.passiveForceLength = 1;
    mu.forceVelocity = 2;
    mu.path = {model::PathPoint{model::kGround, {s.a, s.h, 0}, 0},
               model::PathPoint{0, {s.a, 0, 0}, 0}};
    m.muscles.push_back(mu);
    return m;
}

// A chain of n links standing on the ground, each turning about z at the top of the one
// below and tilted by `degrees`, with a flexor and an extensor across every joint (the
// shipped model's layout, scaled): n DOFs, 2n muscles. For timing and scale tests.
inline model::Model muscleChain(int n, double degrees, double maxForce = 20000) {
    model::Model m;
    addStandardCurves(m);
    const double L = 0.1, mass = 0.05, w = 0.02;
    for (int k = 0; k < n; ++k) {
        model::RigidBody b;
        b.name = "link" + std::to_string(k + 1);
        b.parent = k == 0 ? model::kGround : k - 1;
        b.frameLocation = {0, k == 0 ? 0.0 : L, 0};
        b.mass = mass;
        b.centerOfMass = {0, L / 2, 0};
        b.inertia << mass * L * L / 12, 1e-6, mass * L * L / 12, 0, 0, 0;
        model::DegreeOfFreedom q;
        q.name = b.name + "rz";
        q.type = model::DofType::Rotation;
        q.axis = {0, 0, 1};
        q.position = degrees * M_PI / 180;
        b.dofs.push_back(q);
        m.bodies.push_back(b);
        for (int side = 0; side < 2; ++side) {
            const double x = side == 0 ? -w : w;
            model::Neuron nn = neuron("Neuron" + b.name + (side == 0 ? "A" : "B"), 0.1);
            m.neurons.push_back(nn);
            model::Muscle mu;
            mu.name = "Muscle" + b.name + (side == 0 ? "A" : "B");
            mu.neuron = static_cast<int>(m.neurons.size()) - 1;
            mu.params.maxForce = maxForce;
            mu.params.tendonSlackLength = 0.005;
            mu.params.optimalFiberLength = 0.05;
            mu.params.passiveDamping = 1e-4;
            mu.params.timescale = 0.1;
            mu.activeForceLength = 0;
            mu.passiveForceLength = 1;
            mu.forceVelocity = 2;
            const int parent = k == 0 ? model::kGround : k - 1;
            mu.path = {model::PathPoint{parent, {x, k == 0 ? 0.0 : L, 0}, 0},
                       model::PathPoint{k, {0, L / 2, 0}, 0}};
            m.muscles.push_back(mu);
        }
    }
    return m;
}

inline std::string shippedMuscleModel() {
    return std::string(SINEW_MODELS) + "/three_link_pendulum_muscles.nmcb";
}

// The shipped ten-muscle model with every unlocked DOF at `degrees`.
inline model::Model shippedAt(double degrees) {
    auto loaded = model::loadModel(shippedMuscleModel());
    model::Model m = *loaded.compiled.model;
    for (auto& b : m.bodies)
        for (auto& d : b.dofs)
            if (!d.locked) d.position = degrees * M_PI / 180.0;
    return m;
}

}  // namespace sinew::testing
