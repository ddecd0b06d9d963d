#pragma once
// The force element of the mouse push (Simulation::requestPush): a spring and damper from a
// point of a body to a target point in space. Private to the dynamics layer. What acts is
// changed only between integrator runs (Simulation::latchPush), so an integrator step never
// sees the cursor move under it.
#include <Simbody.h>

#include <optional>

namespace sinew::dynamics {

struct ActivePush {
    SimTK::MobilizedBodyIndex body;
    SimTK::Vec3 station;                // in the body's frame
    SimTK::Vec3 target;                 // in Ground
    double stiffness = 0, damping = 0;  // N/m, N s/m
    friend bool operator==(const ActivePush& a, const ActivePush& b) {
        return a.body == b.body && a.station == b.station && a.target == b.target &&
               a.stiffness == b.stiffness && a.damping == b.damping;
    }
};

class PushSpring : public SimTK::Force::Custom::Implementation {
public:
    explicit PushSpring(const SimTK::SimbodyMatterSubsystem& matter) : matter_(matter) {}

    // The caller invalidates the State's Dynamics stage after a change.
    void set(const std::optional<ActivePush>& push) { push_ = push; }
    const std::optional<ActivePush>& get() const { return push_; }

    // The force in Ground (N) and its point in Ground (Stage::Velocity); false when none acts.
    bool load(const SimTK::State& s, SimTK::Vec3& force, SimTK::Vec3& point) const;

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    const SimTK::SimbodyMatterSubsystem& matter_;
    std::optional<ActivePush> push_;
};

}  // namespace sinew::dynamics
