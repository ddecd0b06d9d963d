#pragma once
// The body file's perturbations in Simbody: one force element for every Force and Moment
// (each EqWrench plus its shape's value along its direction, in its Parent frame), and a
// prescribed Motion for every locked DOF a Motion perturbation moves (its position is the
// lock's position plus the shape's value; velocity and acceleration are the shape's exact
// derivatives). Private to the dynamics layer: Simulation builds and owns them.
#include <Simbody.h>

#include <limits>
#include <vector>

#include "sinew/model/Perturbation.h"

namespace sinew::dynamics {

// A Force or Moment with the mobilized bodies it acts on and is expressed in.
struct AppliedLoad {
    const model::Perturbation* perturbation = nullptr;  // in the Simulation's Model
    SimTK::MobilizedBodyIndex body;                     // acted on
    SimTK::MobilizedBodyIndex frame;                    // of direction and EqWrench
};

class PerturbationForces : public SimTK::Force::Custom::Implementation {
public:
    PerturbationForces(const SimTK::SimbodyMatterSubsystem& matter, std::vector<AppliedLoad> loads)
        : matter_(matter), loads_(std::move(loads)) {}

    // Off: each load is its EqWrench alone, what equilibration balances. The caller
    // invalidates the State's Dynamics stage after a change.
    void setShapesActive(bool on) { shapesActive_ = on; }
    bool shapesActive() const { return shapesActive_; }
    // At exactly time t (NaN: never) the shapes' limits from below (model::evaluate's
    // fromLeft), for a step that ends on a jump there; a step that starts on a jump reads
    // the values after it.
    void setLeftLimitAt(double t) { leftLimitAt_ = t; }

    const std::vector<AppliedLoad>& loads() const { return loads_; }
    // The load in Ground at s (Stage::Position): a force (N) or a moment (N m).
    SimTK::Vec3 load(const SimTK::State& s, const AppliedLoad& l) const;

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    const SimTK::SimbodyMatterSubsystem& matter_;
    std::vector<AppliedLoad> loads_;
    bool shapesActive_ = true;
    double leftLimitAt_ = std::numeric_limits<double>::quiet_NaN();
};

// q(t) = held + the shape's value, on a one-coordinate mobilizer (Pin or Slider).
class PrescribedDof : public SimTK::Motion::Custom::Implementation {
public:
    PrescribedDof(const model::Perturbation& p, double held) : p_(p), held_(held) {}
    SimTK::Motion::Level getLevel(const SimTK::State&) const override {
        return SimTK::Motion::Position;
    }
    void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override;
    void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qdot) const override;
    void calcPrescribedPositionDotDot(const SimTK::State& s, int nq,
                                      SimTK::Real* qdotdot) const override;

private:
    model::Perturbation p_;  // a copy: Simbody clones and owns this
    double held_;
};

}  // namespace sinew::dynamics
