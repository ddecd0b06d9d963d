#pragma once
// Every Zajac muscle of a model as one Simbody force element, with the constant synapses
// of their motor neurons as one discrete State variable. One element for all muscles so
// each evaluation reads every body's motion once and allocates nothing: the muscles are
// evaluated several times per integrator step.
#include <Simbody.h>

#include <vector>

#include "sinew/physiology/ZajacMuscle.h"

namespace sinew::dynamics {

// A path point: a station fixed on one of the element's bodies.
struct PathStation {
    int slot = 0;       // index into MuscleForces::bodies()
    SimTK::Vec3 point;  // in that body's frame
};

struct MuscleModel {
    std::vector<PathStation> path;
    physiology::ZajacMuscle law;
    int neuron = -1;  // -1: no neuron, activation 0
    double outputLower = 0, outputUpper = 1;
};

// Where a body is and how it moves, in Ground.
struct BodyMotion {
    SimTK::Transform X_GB;
    SimTK::SpatialVec V_GB;
};

struct PathKinematics {
    double length = 0;    // L_M, sum of segment lengths
    double velocity = 0;  // dL_M/dt
};

class MuscleForces : public SimTK::Force::Custom::Implementation {
public:
    // bodies: every mobilized body a path point is on (Ground included when used).
    MuscleForces(const SimTK::SimbodyMatterSubsystem& matter,
                 const SimTK::GeneralForceSubsystem& forces,
                 std::vector<SimTK::MobilizedBodyIndex> bodies, std::vector<MuscleModel> muscles,
                 std::vector<double> synapses);

    int muscleCount() const { return static_cast<int>(muscles_.size()); }
    int neuronCount() const { return static_cast<int>(initialSynapses_.size()); }
    const MuscleModel& muscle(int i) const { return muscles_[i]; }
    const std::vector<SimTK::MobilizedBodyIndex>& bodies() const { return bodies_; }

    double synapse(const SimTK::State& s, int neuron) const;
    void setSynapse(SimTK::State& s, int neuron, double value) const;
    double activation(const SimTK::State& s, int muscle) const;

    // The motion of every body in bodies(); needs Stage::Velocity.
    void readMotions(const SimTK::State& s, std::vector<BodyMotion>& out) const;
    // Length and lengthening rate of a muscle's path; points (optional) gets the path
    // points in Ground.
    PathKinematics kinematics(int muscle, const std::vector<BodyMotion>& motions,
                              std::vector<SimTK::Vec3>* points = nullptr) const;
    // Equal and opposite point forces of the given tension along every segment (a
    // segment of zero length has no direction and carries none).
    void applyTension(int muscle, const std::vector<BodyMotion>& motions, double tension,
                      SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const;

    void realizeTopology(SimTK::State& s) const override;
    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    const SimTK::Vector& synapseValues(const SimTK::State& s) const;  // every neuron's
    static double activation(const MuscleModel& m, const SimTK::Vector& synapses);

    const SimTK::SimbodyMatterSubsystem& matter_;
    const SimTK::GeneralForceSubsystem& forces_;
    std::vector<SimTK::MobilizedBodyIndex> bodies_;
    std::vector<MuscleModel> muscles_;
    std::vector<double> initialSynapses_;
    mutable SimTK::DiscreteVariableIndex synapses_;
};

}  // namespace sinew::dynamics
