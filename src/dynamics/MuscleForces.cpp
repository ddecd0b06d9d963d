#include "MuscleForces.h"

#include "sinew/physiology/MotorNeuron.h"

namespace sinew::dynamics {

using SimTK::SpatialVec;
using SimTK::State;
using SimTK::Vec3;

namespace {

// A station's offset from its body origin, location and velocity, all in Ground.
struct StationMotion {
    Vec3 offset, location, velocity;
};

StationMotion stationMotion(const BodyMotion& b, const Vec3& point) {
    const Vec3 r = b.X_GB.R() * point;
    return {r, b.X_GB.p() + r, b.V_GB[1] + b.V_GB[0] % r};
}

}  // namespace

MuscleForces::MuscleForces(const SimTK::SimbodyMatterSubsystem& matter,
                           const SimTK::GeneralForceSubsystem& forces,
                           std::vector<SimTK::MobilizedBodyIndex> bodies,
                           std::vector<MuscleModel> muscles, std::vector<double> synapses)
    : matter_(matter),
      forces_(forces),
      bodies_(std::move(bodies)),
      muscles_(std::move(muscles)),
      initialSynapses_(std::move(synapses)) {}

void MuscleForces::realizeTopology(State& s) const {
    SimTK::Vector v(static_cast<int>(initialSynapses_.size()));
    for (int i = 0; i < v.size(); ++i) v[i] = initialSynapses_[i];
    // Stage::Dynamics: changing a synapse invalidates exactly the forces and accelerations.
    synapses_ = forces_.allocateDiscreteVariable(s, SimTK::Stage::Dynamics,
                                                 new SimTK::Value<SimTK::Vector>(v));
}

const SimTK::Vector& MuscleForces::synapseValues(const State& s) const {
    return SimTK::Value<SimTK::Vector>::downcast(forces_.getDiscreteVariable(s, synapses_)).get();
}

double MuscleForces::synapse(const State& s, int neuron) const { return synapseValues(s)[neuron]; }

void MuscleForces::setSynapse(State& s, int neuron, double value) const {
    SimTK::Value<SimTK::Vector>::updDowncast(forces_.updDiscreteVariable(s, synapses_)).upd()[neuron] =
        value;
}

double MuscleForces::activation(const MuscleModel& m, const SimTK::Vector& synapses) {
    if (m.neuron < 0) return 0;
    return physiology::motorNeuronOutput(synapses[m.neuron], m.outputLower, m.outputUpper);
}

double MuscleForces::activation(const State& s, int muscle) const {
    return activation(muscles_[muscle], synapseValues(s));
}

void MuscleForces::readMotions(const State& s, std::vector<BodyMotion>& out) const {
    out.resize(bodies_.size());
    for (size_t i = 0; i < bodies_.size(); ++i) {
        const SimTK::MobilizedBody& b = matter_.getMobilizedBody(bodies_[i]);
        out[i] = {b.getBodyTransform(s), b.getBodyVelocity(s)};
    }
}

PathKinematics MuscleForces::kinematics(int muscle, const std::vector<BodyMotion>& motions,
                                        std::vector<Vec3>* points) const {
    const auto& path = muscles_[muscle].path;
    PathKinematics k;
    if (points) points->clear();
    StationMotion prev{};
    for (size_t i = 0; i < path.size(); ++i) {
        const StationMotion p = stationMotion(motions[path[i].slot], path[i].point);
        if (points) points->push_back(p.location);
        if (i > 0) {
            const Vec3 d = p.location - prev.location;
            const double len = d.norm();
            k.length += len;
            if (len > 0) k.velocity += ~d * (p.velocity - prev.velocity) / len;
        }
        prev = p;
    }
    return k;
}

void MuscleForces::applyTension(int muscle, const std::vector<BodyMotion>& motions,
                                double tension, SimTK::Vector_<SpatialVec>& bodyForces) const {
    const auto& path = muscles_[muscle].path;
    StationMotion prev{};
    for (size_t i = 0; i < path.size(); ++i) {
        const StationMotion p = stationMotion(motions[path[i].slot], path[i].point);
        if (i > 0) {
            const Vec3 d = p.location - prev.location;
            const double len = d.norm();
            if (len > 0) {
                // Pulls the earlier point toward this one, and this one back.
                const Vec3 f = (tension / len) * d;
                bodyForces[bodies_[path[i - 1].slot]] += SpatialVec(prev.offset % f, f);
                bodyForces[bodies_[path[i].slot]] -= SpatialVec(p.offset % f, f);
            }
        }
        prev = p;
    }
}

void MuscleForces::calcForce(const State& s, SimTK::Vector_<SpatialVec>& bodyForces,
                             SimTK::Vector_<Vec3>&, SimTK::Vector&) const {
    // Per thread, so States of one system may be realised on several threads at once.
    thread_local std::vector<BodyMotion> motions;
    readMotions(s, motions);
    const SimTK::Vector& synapses = synapseValues(s);  // read once for every muscle
    for (int m = 0; m < muscleCount(); ++m) {
        const MuscleModel& mm = muscles_[m];
        const double a = activation(mm, synapses);
        const PathKinematics k = kinematics(m, motions);
        applyTension(m, motions, mm.law.force(k.length, k.velocity, a), bodyForces);
    }
}

}  // namespace sinew::dynamics
