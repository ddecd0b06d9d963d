#include "PushSpring.h"

namespace sinew::dynamics {

bool PushSpring::load(const SimTK::State& s, SimTK::Vec3& force, SimTK::Vec3& point) const {
    if (!push_) return false;
    const SimTK::MobilizedBody& b = matter_.getMobilizedBody(push_->body);
    point = b.findStationLocationInGround(s, push_->station);
    const SimTK::Vec3 velocity = b.findStationVelocityInGround(s, push_->station);
    force = push_->stiffness * (push_->target - point) - push_->damping * velocity;
    return true;
}

void PushSpring::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                           SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
    SimTK::Vec3 force, point;
    if (!load(s, force, point)) return;
    matter_.getMobilizedBody(push_->body)
        .applyForceToBodyPoint(s, push_->station, force, bodyForces);
}

}  // namespace sinew::dynamics
