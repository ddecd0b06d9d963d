#include "MuscleForces.h"

#include <cmath>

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
                           std::vector<MuscleModel> muscles, std::vector<DofSensor> dofs,
                           physiology::NeuronNetwork network, std::vector<double> synapses,
                           std::vector<double> activationStates, Past* past)
    : matter_(matter),
      forces_(forces),
      bodies_(std::move(bodies)),
      muscles_(std::move(muscles)),
      dofs_(std::move(dofs)),
      network_(std::move(network)),
      initialSynapses_(std::move(synapses)),
      initialStates_(std::move(activationStates)),
      past_(past) {}

void MuscleForces::realizeTopology(State& s) const {
    SimTK::Vector v(static_cast<int>(initialSynapses_.size()));
    for (int i = 0; i < v.size(); ++i) v[i] = initialSynapses_[i];
    // Stage::Dynamics: changing a synapse invalidates exactly the forces and accelerations.
    synapses_ = forces_.allocateDiscreteVariable(s, SimTK::Stage::Dynamics,
                                                 new SimTK::Value<SimTK::Vector>(v));
    override_ = forces_.allocateDiscreteVariable(s, SimTK::Stage::Dynamics,
                                                 new SimTK::Value<SimTK::Vector>(SimTK::Vector()));
    const int nz = network_.activationStateCount();
    SimTK::Vector z(nz);
    for (int k = 0; k < nz; ++k)
        z[k] = k < static_cast<int>(initialStates_.size()) ? initialStates_[k] : 0.0;
    if (nz > 0) states_ = forces_.allocateZ(s, z);
}

const SimTK::Vector& MuscleForces::synapseValues(const State& s) const {
    return SimTK::Value<SimTK::Vector>::downcast(forces_.getDiscreteVariable(s, synapses_)).get();
}

const SimTK::Vector& MuscleForces::overrideValues(const State& s) const {
    return SimTK::Value<SimTK::Vector>::downcast(forces_.getDiscreteVariable(s, override_)).get();
}

double MuscleForces::synapse(const State& s, int neuron) const { return synapseValues(s)[neuron]; }

void MuscleForces::setSynapse(State& s, int neuron, double value) const {
    SimTK::Value<SimTK::Vector>::updDowncast(forces_.updDiscreteVariable(s, synapses_)).upd()[neuron] =
        value;
}

double MuscleForces::activationState(const State& s, int state) const {
    return forces_.getZ(s)[states_ + state];
}

void MuscleForces::setActivationState(State& s, int state, double value) const {
    forces_.updZ(s)[states_ + state] = value;
}

double MuscleForces::activationRate(const State& s, int state) const {
    return forces_.getZDot(s)[states_ + state];
}

void MuscleForces::setDelayedOverride(State& s, const std::vector<double>* values) const {
    SimTK::Vector v;
    if (values) {
        v.resize(static_cast<int>(values->size()));
        for (int i = 0; i < v.size(); ++i) v[i] = (*values)[i];
    }
    SimTK::Value<SimTK::Vector>::updDowncast(forces_.updDiscreteVariable(s, override_)).upd() = v;
}

void MuscleForces::readSensors(const State& s, std::vector<BodyMotion>& motions,
                               physiology::SensorReadings& now) const {
    readMotions(s, motions);
    if (!network_.hasFeedback()) {
        now.activeForce.resize(muscles_.size());
        now.passiveForce.resize(muscles_.size());
        for (int m = 0; m < muscleCount(); ++m) {
            const PathKinematics k = kinematics(m, motions);
            const physiology::ZajacState z = muscles_[m].law.evaluate(k.length, k.velocity);
            now.activeForce[m] = z.activeForcePerActivation;
            now.passiveForce[m] = z.passiveForce;
        }
        return;
    }
    now.dofPosition.resize(dofs_.size());
    now.dofVelocity.resize(dofs_.size());
    for (size_t i = 0; i < dofs_.size(); ++i) {
        const DofSensor& d = dofs_[i];
        now.dofPosition[i] =
            d.locked ? d.lockedPosition : matter_.getMobilizedBody(d.mobod).getOneQ(s, 0);
        now.dofVelocity[i] = d.locked ? 0.0 : matter_.getMobilizedBody(d.mobod).getOneU(s, 0);
    }
    const size_t nm = muscles_.size();
    for (auto* v : {&now.muscleLength, &now.muscleVelocity, &now.fiberLength, &now.activeForce,
                    &now.passiveForce})
        v->resize(nm);
    for (int m = 0; m < muscleCount(); ++m) {
        const PathKinematics k = kinematics(m, motions);
        const physiology::ZajacState z = muscles_[m].law.evaluate(k.length, k.velocity);
        now.muscleLength[m] = k.length;
        now.muscleVelocity[m] = k.velocity;
        now.fiberLength[m] = z.normalizedFiberLength;
        now.activeForce[m] = z.activeForcePerActivation;
        now.passiveForce[m] = z.passiveForce;
    }
}

void MuscleForces::evaluate(const State& s, std::vector<BodyMotion>& motions,
                            physiology::SensorReadings& now, physiology::NetworkState& out) const {
    readSensors(s, motions, now);
    const SimTK::Vector& constants = synapseValues(s);
    thread_local std::vector<double> states, delayed;
    states.resize(network_.activationStateCount());
    for (size_t k = 0; k < states.size(); ++k) states[k] = activationState(s, static_cast<int>(k));
    const auto& inputs = network_.delayedInputs();
    const double* w = nullptr;
    const SimTK::Vector& fixed = overrideValues(s);
    if (!inputs.empty() && fixed.size() == static_cast<int>(inputs.size())) {
        delayed.resize(inputs.size());
        for (size_t k = 0; k < inputs.size(); ++k) delayed[k] = fixed[static_cast<int>(k)];
        w = delayed.data();
    } else if (!inputs.empty() && past_ && past_->active && !past_->line.empty()) {
        delayed.resize(inputs.size());
        const double t = s.getTime();
        for (size_t k = 0; k < inputs.size(); ++k)
            delayed[k] = past_->line.value(inputs[k].channel, t - inputs[k].delay);
        w = delayed.data();
    }
    network_.evaluate(now, constants.size() ? &constants[0] : nullptr, states.data(), w, out);
}

void MuscleForces::evaluate(const State& s, physiology::SensorReadings& now,
                            physiology::NetworkState& out) const {
    thread_local std::vector<BodyMotion> motions;
    evaluate(s, motions, now, out);
}

void MuscleForces::activations(const State& s, std::vector<double>& out) const {
    thread_local physiology::SensorReadings now;
    thread_local physiology::NetworkState net;
    evaluate(s, now, net);
    out.resize(muscles_.size());
    for (int m = 0; m < muscleCount(); ++m) out[m] = network_.muscleActivation(m, net);
}

std::vector<double> MuscleForces::delayedInputValues(const State& s) const {
    physiology::SensorReadings now;
    physiology::NetworkState net;
    evaluate(s, now, net);
    const auto& inputs = network_.delayedInputs();
    std::vector<double> w(inputs.size());
    const SimTK::Vector& fixed = overrideValues(s);
    for (size_t k = 0; k < inputs.size(); ++k) {
        if (fixed.size() == static_cast<int>(inputs.size())) w[k] = fixed[static_cast<int>(k)];
        else if (past_ && past_->active && !past_->line.empty())
            w[k] = past_->line.value(inputs[k].channel, s.getTime() - inputs[k].delay);
        else w[k] = network_.signal(inputs[k].source, now, net);
    }
    return w;
}

void MuscleForces::recordPast(const State& s) const {
    if (!past_ || network_.channels().empty()) return;
    thread_local physiology::SensorReadings now;
    thread_local physiology::NetworkState net;
    thread_local std::vector<double> values, rates;
    evaluate(s, now, net);
    const auto& channels = network_.channels();
    values.resize(channels.size());
    rates.resize(channels.size());
    const double unknown = std::nan("");
    for (size_t c = 0; c < channels.size(); ++c) {
        const model::Signal& sig = channels[c];
        values[c] = network_.signal(sig, now, net);
        const auto i = static_cast<size_t>(sig.index);
        switch (sig.kind) {
            case model::SignalKind::DofPosition: rates[c] = now.dofVelocity[i]; break;
            case model::SignalKind::DofVelocity:
                rates[c] = dofs_[i].locked
                               ? 0.0
                               : matter_.getMobilizedBody(dofs_[i].mobod).getOneUDot(s, 0);
                break;
            case model::SignalKind::MuscleLength: rates[c] = now.muscleVelocity[i]; break;
            case model::SignalKind::MuscleFiberLength: {
                const auto& p = muscles_[i].law.parameters();
                rates[c] =
                    now.muscleVelocity[i] / (std::cos(p.pennationAngle) * p.optimalFiberLength);
                break;
            }
            case model::SignalKind::MuscleActivation: {
                const int n = network_.neuronOf(sig.index);
                const int z = n >= 0 ? network_.activationStateOf(n) : -1;
                rates[c] = n < 0    ? 0.0
                           : z >= 0 ? (net.output[n] - net.activation[n]) /
                                          network_.activationTimeConstant(n)
                                    : unknown;
                break;
            }
            default: rates[c] = unknown;  // estimated by the line
        }
    }
    past_->line.append(s.getTime(), values.data(), rates.data());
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
    thread_local physiology::SensorReadings now;
    thread_local physiology::NetworkState net;
    evaluate(s, motions, now, net);
    for (int m = 0; m < muscleCount(); ++m)
        applyTension(m, motions, network_.muscleForce(m, now, net), bodyForces);
    // The activation states follow their neurons' outputs (ZDot may be set from Velocity on).
    const int nz = network_.activationStateCount();
    if (nz > 0) {
        SimTK::Vector& zdot = forces_.updZDot(s);
        for (int k = 0; k < nz; ++k) {
            const int n = network_.activationStateNeuron(k);
            zdot[states_ + k] =
                (net.output[n] - net.activation[n]) / network_.activationTimeConstant(n);
        }
    }
}

}  // namespace sinew::dynamics
