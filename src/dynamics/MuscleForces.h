#pragma once
// Every Zajac muscle of a model as one Simbody force element, with the neurons that drive
// them: the constant synapses are one discrete State variable, the activation states (of
// neurons with an ActivationTimeConstant) continuous ones, and feedback synapses read the
// sensors at the present state or, with a delay, the Past the Simulation keeps. One element
// for all muscles so each evaluation reads every body's motion once and allocates nothing:
// the muscles are evaluated several times per integrator step.
#include <Simbody.h>

#include <vector>

#include "sinew/dynamics/DelayLine.h"
#include "sinew/physiology/NeuronNetwork.h"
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
};

// Where a DOF's position and velocity are read: its mobilizer, or the lock's position.
struct DofSensor {
    bool locked = false;
    double lockedPosition = 0;
    SimTK::MobilizedBodyIndex mobod;  // unlocked only
};

// The recent past of the delayed signals during a run. Outside a run (not active, or
// empty) the past is the present held constant.
struct Past {
    DelayLine line;
    bool active = false;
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
                 std::vector<DofSensor> dofs, physiology::NeuronNetwork network,
                 std::vector<double> synapses, std::vector<double> activationStates, Past* past);

    int muscleCount() const { return static_cast<int>(muscles_.size()); }
    int neuronCount() const { return network_.neuronCount(); }
    const MuscleModel& muscle(int i) const { return muscles_[i]; }
    const std::vector<SimTK::MobilizedBodyIndex>& bodies() const { return bodies_; }
    const physiology::NeuronNetwork& network() const { return network_; }

    double synapse(const SimTK::State& s, int neuron) const;
    void setSynapse(SimTK::State& s, int neuron, double value) const;
    double activationState(const SimTK::State& s, int state) const;
    void setActivationState(SimTK::State& s, int state, double value) const;
    double activationRate(const SimTK::State& s, int state) const;  // Stage::Acceleration

    // The sensors and every neuron at state s (Stage::Velocity): delayed inputs from the
    // override (linearisation), else the Past, else the present.
    void evaluate(const SimTK::State& s, physiology::SensorReadings& now,
                  physiology::NetworkState& out) const;
    // Every muscle's activation at s.
    void activations(const SimTK::State& s, std::vector<double>& out) const;
    // The values the delayed inputs take at s.
    std::vector<double> delayedInputValues(const SimTK::State& s) const;
    // Replaces the delayed inputs by fixed values (one per NeuronNetwork::delayedInputs());
    // null: back to the Past.
    void setDelayedOverride(SimTK::State& s, const std::vector<double>* values) const;
    // Appends state s (an accepted step, realised to Stage::Acceleration) to the Past.
    void recordPast(const SimTK::State& s) const;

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
    const SimTK::Vector& overrideValues(const SimTK::State& s) const;
    // The sensors at s; motions (read once per evaluation) are filled too.
    void readSensors(const SimTK::State& s, std::vector<BodyMotion>& motions,
                     physiology::SensorReadings& now) const;
    void evaluate(const SimTK::State& s, std::vector<BodyMotion>& motions,
                  physiology::SensorReadings& now, physiology::NetworkState& out) const;

    const SimTK::SimbodyMatterSubsystem& matter_;
    const SimTK::GeneralForceSubsystem& forces_;
    std::vector<SimTK::MobilizedBodyIndex> bodies_;
    std::vector<MuscleModel> muscles_;
    std::vector<DofSensor> dofs_;
    physiology::NeuronNetwork network_;
    std::vector<double> initialSynapses_, initialStates_;
    Past* past_;
    mutable SimTK::DiscreteVariableIndex synapses_, override_;
    mutable SimTK::ZIndex states_;
};

}  // namespace sinew::dynamics
