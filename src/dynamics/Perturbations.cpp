#include "Perturbations.h"

namespace sinew::dynamics {

SimTK::Vec3 PerturbationForces::load(const SimTK::State& s, const AppliedLoad& l) const {
    const model::Perturbation& p = *l.perturbation;
    Eigen::Vector3d v = p.eqWrench;
    if (shapesActive_)
        v += model::evaluate(p, s.getTime(), s.getTime() == leftLimitAt_).value * p.direction;
    const SimTK::Vec3 inFrame(v.x(), v.y(), v.z());
    return matter_.getMobilizedBody(l.frame).getBodyRotation(s) * inFrame;
}

void PerturbationForces::calcForce(const SimTK::State& s,
                                   SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                   SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
    for (const AppliedLoad& l : loads_) {
        const SimTK::Vec3 v = load(s, l);
        const model::Perturbation& p = *l.perturbation;
        if (p.type == model::PerturbationType::Force) {
            const SimTK::Vec3 station(p.point.x(), p.point.y(), p.point.z());
            matter_.getMobilizedBody(l.body).applyForceToBodyPoint(s, station, v, bodyForces);
        } else {
            matter_.getMobilizedBody(l.body).applyBodyTorque(s, v, bodyForces);
        }
    }
}

void PrescribedDof::calcPrescribedPosition(const SimTK::State& s, int, SimTK::Real* q) const {
    q[0] = held_ + model::evaluate(p_, s.getTime()).value;
}
void PrescribedDof::calcPrescribedPositionDot(const SimTK::State& s, int, SimTK::Real* qdot) const {
    qdot[0] = model::evaluate(p_, s.getTime()).rate;
}
void PrescribedDof::calcPrescribedPositionDotDot(const SimTK::State& s, int,
                                                 SimTK::Real* qdotdot) const {
    qdotdot[0] = model::evaluate(p_, s.getTime()).acceleration;
}

}  // namespace sinew::dynamics
