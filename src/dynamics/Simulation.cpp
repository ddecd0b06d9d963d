#include "sinew/dynamics/Simulation.h"

#include <Simbody.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ExceptionText.h"
#include "MuscleForces.h"
#include "Perturbations.h"
#include "PushSpring.h"
#include "sinew/io/Document.h"

namespace sinew::dynamics {

namespace {

using SimTK::MobilizedBody;
using SimTK::MobilizedBodyIndex;
using SimTK::Real;
using SimTK::State;
using SimTK::Transform;
using SimTK::Vec3;

Vec3 toVec3(const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); }
Eigen::Vector3d toEigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

SimTK::Inertia inertiaAboutOrigin(const model::RigidBody& b) {
    const auto& I = b.inertia;  // Ixx Iyy Izz Ixy Iyz Ixz about the COM
    // SimTK::Inertia takes xx yy zz xy xz yz.
    const SimTK::Inertia central(I[0], I[1], I[2], I[3], I[5], I[4]);
    return central.shiftFromMassCenter(-toVec3(b.centerOfMass), b.mass);
}

SimTK::UnitVec3 unitAxis(const model::DegreeOfFreedom& d) {
    const double norm = d.axis.norm();
    if (!(norm > 0) || !std::isfinite(norm))
        throw ModelError(d.line, "degree of freedom '" + d.name +
                                     "': the axis must be a finite, "
                                     "non-zero direction");
    return SimTK::UnitVec3(toVec3(d.axis / norm));
}

// The motion of one DOF at coordinate q: a turn about its axis or a slide along it.
Transform dofTransform(const model::DegreeOfFreedom& d, double q) {
    const SimTK::UnitVec3 axis = unitAxis(d);
    if (d.type == model::DofType::Rotation) return Transform(SimTK::Rotation(q, axis));
    return Transform(Vec3(axis * q));
}

// The DOFs a muscle spans: those of the bodies between the bodies of consecutive path
// points in the tree. Its tension has exactly no moment about any other DOF (such a DOF
// moves both ends of a segment alike, and the force lies along the segment), so those
// moment arms are exact zeros instead of rounding noise, which keeps the equilibration's
// constraint matrix sparse.
std::vector<bool> spannedDofs(const model::Model& m, const model::Muscle& mu,
                              const std::vector<int>& dofBody) {
    auto chain = [&](int b) {  // b and its ancestors, up to ground
        std::vector<int> out;
        for (; b != model::kGround; b = m.bodies[b].parent) out.push_back(b);
        return out;
    };
    std::vector<bool> bodySpanned(m.bodies.size(), false);
    for (size_t k = 1; k < mu.path.size(); ++k) {
        const std::vector<int> a = chain(mu.path[k - 1].body), b = chain(mu.path[k].body);
        for (const auto* side : {&a, &b})
            for (int body : *side) {
                const auto& other = side == &a ? b : a;
                if (std::find(other.begin(), other.end(), body) != other.end()) break;  // common
                bodySpanned[body] = true;
            }
    }
    std::vector<bool> out;
    for (int body : dofBody) out.push_back(bodySpanned[body]);
    return out;
}

}  // namespace

struct Simulation::Setup {
    std::vector<double> positions, velocities;  // DOFs, state order
    std::vector<bool> locked;
    std::vector<double> synapses;  // neurons, Model order
    std::vector<double> activationStates;
    double time = 0;
};

struct Simulation::Impl {
    struct Dof {
        int body = 0;
        std::string name;
        bool rotation = true;
        bool locked = false;
        double lockedPosition = 0;  // a locked DOF is part of a fixed frame, not the State
        // A locked DOF a Motion perturbation moves: a mobilizer whose q, u follow the
        // lock's position plus the perturbation's shape (Simbody prescribed motion).
        const model::Perturbation* motion = nullptr;
        bool mobilized() const { return !locked || motion; }
        MobilizedBodyIndex mobod;  // mobilized DOFs only
        SimTK::UIndex u;
        SimTK::QIndex q;
    };

    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    SimTK::Force::Gravity gravity;
    MuscleForces* muscles = nullptr;  // owned by its Force::Custom
    PerturbationForces* loads = nullptr;  // owned by its Force::Custom
    PushSpring* push = nullptr;           // owned by its Force::Custom
    std::vector<double> jumps;            // of the loads' values, sorted
    Past past;                        // what delayed feedback reads during a run
    std::vector<std::vector<bool>> spans;  // per muscle, per DOF: see spannedDofs
    // Per muscle, each unlocked DOF it spans and which of its path points that DOF moves
    // (those on its mobilizer's body or outboard of it): where its moment arms are not 0.
    struct SpannedDof {
        int dof = 0;
        std::vector<bool> moves;  // per path point
    };
    std::vector<std::vector<SpannedDof>> spannedBy;
    std::vector<int> freeIndex;       // per DOF, its place among the unlocked ones (-1: locked)
    std::vector<Dof> dofs;            // state order
    std::vector<MobilizedBodyIndex> bodyMobod;        // the mobod carrying the body's mass
    std::vector<MobilizedBodyIndex> bodyParentMobod;  // where its chain starts
    State state;

    Impl(const model::Model& m, const Setup& setup);

    const MobilizedBody& mobod(MobilizedBodyIndex i) const { return matter.getMobilizedBody(i); }
    void realize(SimTK::Stage g) const { system.realize(state, g); }
    std::vector<int> unlocked() const {
        std::vector<int> out;
        for (int i = 0; i < static_cast<int>(dofs.size()); ++i)
            if (!dofs[i].locked) out.push_back(i);
        return out;
    }
    // Generalised forces (one per u) of the given body forces.
    SimTK::Vector generalized(const SimTK::Vector_<SimTK::SpatialVec>& F) const {
        SimTK::Vector f;
        matter.multiplyBySystemJacobianTranspose(state, F, f);
        return f;
    }
    // The entries of a per-mobility vector (one per u) for the unlocked DOFs, state order.
    Eigen::VectorXd unlockedEntries(const SimTK::Vector& perU) const {
        const auto free = unlocked();
        Eigen::VectorXd out(static_cast<Eigen::Index>(free.size()));
        for (size_t i = 0; i < free.size(); ++i)
            out[static_cast<Eigen::Index>(i)] = perU[dofs[free[i]].u];
        return out;
    }
    // Every muscle body's motion; realises Stage::Velocity.
    std::vector<BodyMotion> motions() const {
        realize(SimTK::Stage::Velocity);
        std::vector<BodyMotion> out;
        muscles->readMotions(state, out);
        return out;
    }
    // Per DOF, its mobilizer's hinge column H (about its body's origin, in Ground) and that
    // origin; unlocked DOFs only. Realises Stage::Position.
    struct Hinge {
        SimTK::SpatialVec H;
        Vec3 origin;
    };
    std::vector<Hinge> hinges() const;
    Eigen::VectorXd momentArms(int muscle, const std::vector<BodyMotion>& motions,
                               const std::vector<Hinge>& hinges) const;
    MuscleState muscleState(int muscle, const std::vector<BodyMotion>& motions,
                            const std::vector<Hinge>& hinges, double activation) const;
    void findSpannedDofs();
};

Simulation::Impl::Impl(const model::Model& m, const Setup& setup) {
    const int nb = static_cast<int>(m.bodies.size());
    bodyMobod.assign(nb, MobilizedBodyIndex());
    bodyParentMobod.assign(nb, MobilizedBodyIndex());

    // (body, dof) -> state index
    const auto order = m.dofOrder();
    std::vector<std::vector<int>> stateIndex(nb);
    for (int b = 0; b < nb; ++b) stateIndex[b].assign(m.bodies[b].dofs.size(), -1);
    for (int i = 0; i < static_cast<int>(order.size()); ++i)
        stateIndex[order[i].body][order[i].dof] = i;
    dofs.resize(order.size());

    for (int b : m.topologicalOrder()) {
        const model::RigidBody& body = m.bodies[b];
        if (!(body.mass > 0))
            throw ModelError(body.line, "body '" + body.name + "': the mass must be positive");
        MobilizedBody parent = body.parent == model::kGround
                                   ? static_cast<MobilizedBody&>(matter.Ground())
                                   : matter.updMobilizedBody(bodyMobod[body.parent]);
        bodyParentMobod[b] = parent.getMobilizedBodyIndex();
        auto invalid = [&](const std::exception& e) {
            return ModelError(body.line, "body '" + body.name +
                                             "': invalid mass properties: " + oneLine(e.what()));
        };
        SimTK::Inertia aboutOrigin;
        try {
            aboutOrigin = inertiaAboutOrigin(body);
        } catch (const std::exception& e) {
            throw invalid(e);
        }
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                if (!std::isfinite(aboutOrigin.toMat33()(r, c)))
                    throw ModelError(body.line,
                                     "body '" + body.name +
                                         "': its inertia about the body "
                                         "frame's origin overflows (Mass times the square of the "
                                         "CenterOfMass distance is beyond double precision)");
        SimTK::Body::Rigid massive;
        try {
            massive = SimTK::Body::Rigid(
                SimTK::MassProperties(body.mass, toVec3(body.centerOfMass), aboutOrigin));
        } catch (const std::exception& e) {
            throw invalid(e);
        }
        const int n = static_cast<int>(body.dofs.size());
        int lastFree = -1;
        for (int k = 0; k < n; ++k) {
            Dof& dof = dofs[stateIndex[b][k]];
            dof.body = b;
            dof.name = body.dofs[k].name;
            dof.rotation = body.dofs[k].type == model::DofType::Rotation;
            dof.locked = setup.locked[stateIndex[b][k]];
            dof.lockedPosition = setup.positions[stateIndex[b][k]];
            unitAxis(body.dofs[k]);  // every axis is checked, locked or not
            for (const auto& p : m.perturbations)  // moves it while it is locked
                if (dof.locked && p.type == model::PerturbationType::Motion &&
                    p.dof == stateIndex[b][k])
                    dof.motion = &p;
            if (dof.mobilized()) lastFree = k;
        }
        // X_PB = T(FrameLocation) J_1(q_1) ... J_n(q_n). Each unlocked DOF is a mobilizer;
        // the J of locked ones are constant and go into the frames beside them.
        Transform fixed(toVec3(body.frameLocation));  // since the last mobilizer
        for (int k = 0; k < n; ++k) {
            const model::DegreeOfFreedom& d = body.dofs[k];
            Dof& dof = dofs[stateIndex[b][k]];
            if (!dof.mobilized()) {
                fixed = fixed * dofTransform(d, dof.lockedPosition);
                continue;
            }
            // Pin turns about its frames' Z axis, Slider moves along X: rotate both frames
            // so that axis is the DOF axis.
            const Transform R(SimTK::Rotation(unitAxis(d), dof.rotation
                                                               ? SimTK::CoordinateAxis(SimTK::ZAxis)
                                                               : SimTK::CoordinateAxis(SimTK::XAxis)));
            const bool last = k == lastFree;
            Transform tail;  // the locked DOFs after the last mobilizer
            if (last)
                for (int j = k + 1; j < n; ++j)
                    tail = tail * dofTransform(body.dofs[j], dofs[stateIndex[b][j]].lockedPosition);
            // X_PB = X_PF X_FM(q) X_MB with X_PF = fixed R and X_MB = ~R tail.
            const Transform inboard = fixed * R;
            const Transform outboard = ~tail * R;  // X_BM
            const SimTK::Body child = last ? SimTK::Body(massive) : SimTK::Body::Massless();
            MobilizedBody next;
            if (dof.rotation)
                next = MobilizedBody::Pin(parent, inboard, child, outboard);
            else
                next = MobilizedBody::Slider(parent, inboard, child, outboard);
            dof.mobod = next.getMobilizedBodyIndex();
            if (dof.motion)
                SimTK::Motion::Custom(next, new PrescribedDof(*dof.motion, dof.lockedPosition));
            parent = next;
            fixed = Transform();
        }
        if (lastFree < 0) {
            MobilizedBody::Weld weld(parent, fixed, massive, Transform());
            parent = weld;
        }
        bodyMobod[b] = parent.getMobilizedBodyIndex();
    }

    gravity = SimTK::Force::Gravity(forces, matter, toVec3(m.gravity));

    std::vector<MobilizedBodyIndex> muscleBodies;  // distinct, so each is read once
    auto slotOf = [&](MobilizedBodyIndex i) {
        const auto it = std::find(muscleBodies.begin(), muscleBodies.end(), i);
        if (it != muscleBodies.end()) return static_cast<int>(it - muscleBodies.begin());
        muscleBodies.push_back(i);
        return static_cast<int>(muscleBodies.size()) - 1;
    };
    std::vector<MuscleModel> models;
    for (const auto& mu : m.muscles) {
        auto spline = [&](int i) -> const model::NaturalCubicSpline& {
            if (i < 0 || i >= static_cast<int>(m.splines.size()))
                throw ModelError(mu.line, "muscle '" + mu.name + "': missing curve");
            return m.splines[i].curve;
        };
        MuscleModel mm{
            {},
            physiology::ZajacMuscle(mu.params, spline(mu.activeForceLength),
                                    spline(mu.passiveForceLength), spline(mu.forceVelocity))};
        if (mu.path.size() < 2)
            throw ModelError(mu.line, "muscle '" + mu.name + "': a path needs two points");
        for (const auto& p : mu.path)
            mm.path.push_back(
                {slotOf(p.body == model::kGround ? SimTK::GroundIndex : bodyMobod[p.body]),
                 toVec3(p.location)});
        models.push_back(std::move(mm));
    }
    std::vector<DofSensor> sensors;
    for (const auto& d : dofs) sensors.push_back({!d.mobilized(), d.lockedPosition, d.mobod});
    physiology::NeuronNetwork network(m);
    past.line.reset(static_cast<int>(network.channels().size()), network.longestDelay());
    muscles = new MuscleForces(matter, forces, std::move(muscleBodies), std::move(models),
                               std::move(sensors), std::move(network), setup.synapses,
                               setup.activationStates, &past);
    std::vector<int> dofBody;
    for (const auto& d : dofs) dofBody.push_back(d.body);
    for (const auto& mu : m.muscles) spans.push_back(spannedDofs(m, mu, dofBody));
    SimTK::Force::Custom(forces, muscles);
    std::vector<AppliedLoad> applied;
    auto mobodOf = [&](int body) {
        return body == model::kGround ? SimTK::GroundIndex : bodyMobod[body];
    };
    for (const auto& p : m.perturbations)
        if (p.type != model::PerturbationType::Motion)
            applied.push_back({&p, mobodOf(p.body), mobodOf(p.frame)});
    for (const auto& p : m.perturbations)
        if (p.type != model::PerturbationType::Motion)
            for (double t : model::jumpTimes(p)) jumps.push_back(t);
    std::sort(jumps.begin(), jumps.end());
    jumps.erase(std::unique(jumps.begin(), jumps.end()), jumps.end());
    loads = new PerturbationForces(matter, std::move(applied));
    SimTK::Force::Custom(forces, loads);
    push = new PushSpring(matter);
    SimTK::Force::Custom(forces, push);

    state = system.realizeTopology();
    system.realizeModel(state);
    for (auto& d : dofs) {
        if (!d.mobilized()) continue;
        d.u = mobod(d.mobod).getFirstUIndex(state);
        d.q = mobod(d.mobod).getFirstQIndex(state);
    }
    for (size_t i = 0; i < dofs.size(); ++i) {
        if (dofs[i].locked) continue;
        state.updQ()[dofs[i].q] = setup.positions[i];
        state.updU()[dofs[i].u] = setup.velocities[i];
    }
    state.setTime(setup.time);
    system.prescribe(state);  // the moved DOFs' q and u at this time
    findSpannedDofs();
}

void Simulation::Impl::findSpannedDofs() {
    freeIndex.assign(dofs.size(), -1);
    int k = 0;
    for (size_t d = 0; d < dofs.size(); ++d)
        if (!dofs[d].locked) freeIndex[d] = k++;
    auto carries = [&](MobilizedBodyIndex joint, MobilizedBodyIndex b) {
        for (; b != SimTK::GroundIndex;
             b = mobod(b).getParentMobilizedBody().getMobilizedBodyIndex())
            if (b == joint) return true;
        return false;
    };
    spannedBy.assign(static_cast<size_t>(muscles->muscleCount()), {});
    for (int m = 0; m < muscles->muscleCount(); ++m)
        for (size_t d = 0; d < dofs.size(); ++d) {
            if (dofs[d].locked || !spans[m][d]) continue;
            SpannedDof sd{static_cast<int>(d), {}};
            for (const auto& p : muscles->muscle(m).path)
                sd.moves.push_back(carries(dofs[d].mobod, muscles->bodies()[p.slot]));
            spannedBy[m].push_back(std::move(sd));
        }
}

Simulation::Setup Simulation::setup() const {
    Setup s;
    for (int i = 0; i < dofCount(); ++i) {
        // A locked DOF's held position (a moved one's position is that plus its motion).
        s.positions.push_back(isLocked(i) ? impl_->dofs[i].lockedPosition : position(i));
        s.velocities.push_back(velocity(i));
        s.locked.push_back(isLocked(i));
    }
    for (int n = 0; n < impl_->muscles->neuronCount(); ++n) s.synapses.push_back(neuronSynapse(n));
    for (int k = 0; k < activationStateCount(); ++k)
        s.activationStates.push_back(activationState(k));
    s.time = time();
    return s;
}

void Simulation::rebuild(const Setup& s) {
    impl_ = std::make_unique<Impl>(model_, s);
    settleActivations();
}

void Simulation::forgetPast() {
    impl_->past.active = false;
    shownPush_.reset();  // the state shown is no longer the recorded sample's
}

Simulation::Simulation(model::Model model) : model_(std::move(model)) {
    Setup s;
    for (const auto& ref : model_.dofOrder()) {
        const auto& d = model_.dof(ref);
        s.positions.push_back(d.position);
        s.velocities.push_back(d.locked ? 0.0 : d.velocity);
        s.locked.push_back(d.locked);
    }
    for (const auto& n : model_.neurons) s.synapses.push_back(n.synapse);
    rebuild(s);
    initial_ = std::make_unique<Setup>(std::move(s));
}

Simulation::~Simulation() = default;

int Simulation::dofCount() const { return static_cast<int>(impl_->dofs.size()); }
const std::string& Simulation::dofName(int dof) const { return impl_->dofs.at(dof).name; }
int Simulation::findDof(const std::string& name) const {
    for (int i = 0; i < dofCount(); ++i)
        if (io::equalsIgnoreCase(impl_->dofs[i].name, name)) return i;
    return -1;
}
bool Simulation::isRotation(int dof) const { return impl_->dofs.at(dof).rotation; }
double Simulation::position(int dof) const {
    const auto& d = impl_->dofs.at(dof);
    return d.mobilized() ? impl_->state.getQ()[d.q] : d.lockedPosition;
}
double Simulation::velocity(int dof) const {
    const auto& d = impl_->dofs.at(dof);
    return d.mobilized() ? impl_->state.getU()[d.u] : 0.0;
}
void Simulation::setPosition(int dof, double q) {
    forgetPast();
    const auto& d = impl_->dofs.at(dof);
    if (d.motion) return;  // its position is its motion's at the current time
    if (!d.locked) {
        impl_->state.updQ()[d.q] = q;
    } else if (q != d.lockedPosition) {  // the lock holds the new position
        Setup s = setup();
        s.positions[dof] = q;
        rebuild(s);
    }
}
void Simulation::setVelocity(int dof, double u) {
    forgetPast();
    const auto& d = impl_->dofs.at(dof);
    if (!d.locked) impl_->state.updU()[d.u] = u;
}
bool Simulation::isLocked(int dof) const { return impl_->dofs.at(dof).locked; }
void Simulation::setLocked(int dof, bool locked) {
    if (locked == isLocked(dof)) return;
    Setup s = setup();
    s.locked[dof] = locked;
    s.velocities[dof] = 0;  // locked: held still; unlocked: starts from rest
    rebuild(s);
}
std::vector<int> Simulation::unlockedDofs() const { return impl_->unlocked(); }

int Simulation::muscleCount() const { return impl_->muscles->muscleCount(); }
double Simulation::activation(int muscle) const {
    if (muscle < 0 || muscle >= muscleCount())
        throw std::out_of_range("activation: no muscle " + std::to_string(muscle));
    impl_->realize(SimTK::Stage::Velocity);
    std::vector<double> a;
    impl_->muscles->activations(impl_->state, a);
    return a[muscle];
}
void Simulation::setNeuronSynapse(int neuron, double value) {
    if (neuron < 0 || neuron >= impl_->muscles->neuronCount())
        throw std::out_of_range("setNeuronSynapse: no neuron " + std::to_string(neuron));
    forgetPast();
    impl_->muscles->setSynapse(impl_->state, neuron, value);
    settleActivations();
}
double Simulation::neuronSynapse(int neuron) const {
    if (neuron < 0 || neuron >= impl_->muscles->neuronCount())
        throw std::out_of_range("neuronSynapse: no neuron " + std::to_string(neuron));
    return impl_->muscles->synapse(impl_->state, neuron);
}

// One muscle's state from the bodies' motions and its activation, which the callers
// compute once for all muscles.
MuscleState Simulation::Impl::muscleState(int muscle, const std::vector<BodyMotion>& motions,
                                          const std::vector<Hinge>& hinges,
                                          double activation) const {
    const MuscleModel& mm = muscles->muscle(muscle);
    const auto k = muscles->kinematics(muscle, motions);
    const auto z = mm.law.evaluate(k.length, k.velocity);
    MuscleState out;
    out.length = k.length;
    out.velocity = k.velocity;
    out.normalizedFiberLength = z.normalizedFiberLength;
    out.afl = z.afl;
    out.pfl = z.pfl;
    out.fv = z.fv;
    out.activation = activation;
    out.force = z.force(out.activation);
    out.momentArms = momentArms(muscle, motions, hinges);
    return out;
}

std::vector<Simulation::Impl::Hinge> Simulation::Impl::hinges() const {
    realize(SimTK::Stage::Position);
    std::vector<Hinge> out(dofs.size());
    for (size_t d = 0; d < dofs.size(); ++d)
        if (!dofs[d].locked) {
            const MobilizedBody& b = mobod(dofs[d].mobod);
            out[d] = {b.getHCol(state, SimTK::MobilizerUIndex(0)), b.getBodyOriginLocation(state)};
        }
    return out;
}

// Per unlocked DOF, the generalised force of a unit tension = -dL/dq (one u per DOF,
// qdot = u); exactly 0 about the DOFs the muscle does not span. Each spanned DOF's is
// H' times the wrench of the path forces it moves, about its body's origin: as J' F, but
// in the muscle's path points times the DOFs it spans rather than in the whole tree.
Eigen::VectorXd Simulation::Impl::momentArms(int muscle, const std::vector<BodyMotion>& motions,
                                             const std::vector<Hinge>& hinges) const {
    const auto& path = muscles->muscle(muscle).path;
    thread_local std::vector<Vec3> at, pull;  // each path point in Ground, the force on it
    at.resize(path.size());
    pull.assign(path.size(), Vec3(0));
    for (size_t i = 0; i < path.size(); ++i) {
        const BodyMotion& b = motions[static_cast<size_t>(path[i].slot)];
        at[i] = b.X_GB.p() + b.X_GB.R() * path[i].point;
        if (i == 0) continue;
        const Vec3 d = at[i] - at[i - 1];
        const double len = d.norm();
        if (len > 0) {  // pulls the earlier point toward this one, and this one back
            pull[i - 1] += d / len;
            pull[i] -= d / len;
        }
    }
    Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(unlocked().size()));
    for (const SpannedDof& sd : spannedBy[muscle]) {
        const Hinge& h = hinges[static_cast<size_t>(sd.dof)];
        double f = 0;
        for (size_t i = 0; i < path.size(); ++i)
            if (sd.moves[i]) f += ~h.H[0] * ((at[i] - h.origin) % pull[i]) + ~h.H[1] * pull[i];
        out[freeIndex[static_cast<size_t>(sd.dof)]] = f;
    }
    return out;
}

MuscleState Simulation::muscleState(int muscle) const {
    if (muscle < 0 || muscle >= muscleCount())
        throw std::out_of_range("muscleState: no muscle " + std::to_string(muscle));
    return impl_->muscleState(muscle, impl_->motions(), impl_->hinges(), activation(muscle));
}

std::vector<MuscleState> Simulation::muscleStates() const {
    const int n = muscleCount();
    std::vector<MuscleState> out;
    out.reserve(static_cast<std::size_t>(n));
    if (n == 0) return out;
    const auto motions = impl_->motions();  // realises Stage::Velocity, which the network reads
    std::vector<double> a;
    impl_->muscles->activations(impl_->state, a);
    const auto hinges = impl_->hinges();
    for (int m = 0; m < n; ++m) out.push_back(impl_->muscleState(m, motions, hinges, a[m]));
    return out;
}

void Simulation::muscleForces(Eigen::VectorXd& forces, Eigen::VectorXd& activations) const {
    const int n = muscleCount();
    forces.resize(n);
    activations.resize(n);
    if (n == 0) return;
    const auto motions = impl_->motions();
    std::vector<double> a;
    impl_->muscles->activations(impl_->state, a);
    for (int m = 0; m < n; ++m) {
        const auto k = impl_->muscles->kinematics(m, motions);
        activations[m] = a[m];
        forces[m] = impl_->muscles->muscle(m).law.force(k.length, k.velocity, activations[m]);
    }
}

Eigen::VectorXd Simulation::accelerations() const {
    impl_->realize(SimTK::Stage::Acceleration);
    const SimTK::Vector& udot = impl_->state.getUDot();
    Eigen::VectorXd a(dofCount());
    for (int i = 0; i < dofCount(); ++i)
        a[i] = impl_->dofs[i].mobilized() ? udot[impl_->dofs[i].u] : 0.0;
    return a;
}

std::vector<Simulation::InertiaFelt> Simulation::inertiaFelt() const {
    impl_->realize(SimTK::Stage::Position);
    const auto& state = impl_->state;
    impl_->matter.realizeCompositeBodyInertias(state);
    impl_->matter.realizeArticulatedBodyInertias(state);
    std::vector<InertiaFelt> out;
    for (int d : impl_->unlocked()) {
        const MobilizedBodyIndex i = impl_->dofs[d].mobod;
        // H: the spatial velocity per unit speed; the composite and articulated inertias
        // of the body and all it carries, about its origin, in Ground like H.
        const SimTK::SpatialVec H = impl_->mobod(i).getHCol(state, SimTK::MobilizerUIndex(0));
        const SimTK::SpatialInertia& carried = impl_->matter.getCompositeBodyInertia(state, i);
        const SimTK::SpatialVec held = carried * H;
        const SimTK::SpatialVec free = impl_->matter.getArticulatedBodyInertia(state, i) * H;
        const double most = impl_->dofs[d].rotation ? 0.5 * carried.calcInertia().getMoments().sum()
                                                    : carried.getMass();
        out.push_back({~H[0] * held[0] + ~H[1] * held[1], ~H[0] * free[0] + ~H[1] * free[1], most});
    }
    return out;
}

Eigen::MatrixXd Simulation::massMatrix() const {
    impl_->realize(SimTK::Stage::Position);
    SimTK::Matrix M;
    impl_->matter.calcM(impl_->state, M);
    const auto free = impl_->unlocked();
    const auto n = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd out(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j)
            out(i, j) = M(impl_->dofs[free[i]].u, impl_->dofs[free[j]].u);
    return out;
}

Eigen::VectorXd Simulation::gravityForces() const {
    impl_->realize(SimTK::Stage::Position);
    return impl_->unlockedEntries(impl_->generalized(impl_->gravity.getBodyForces(impl_->state)));
}

Eigen::MatrixXd Simulation::accelerationPerUnitForce() const {
    const auto free = impl_->unlocked();
    const auto n = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd R(n, muscleCount());
    if (muscleCount() > 0) {
        const auto motions = impl_->motions();
        const auto hinges = impl_->hinges();
        for (int m = 0; m < muscleCount(); ++m) R.col(m) = impl_->momentArms(m, motions, hinges);
    }
    if (n == 0) return R;
    return massMatrix().ldlt().solve(R);
}

double Simulation::muscleTension(int muscle, double length, double velocity,
                                 double activation) const {
    if (muscle < 0 || muscle >= muscleCount())
        throw std::out_of_range("muscleTension: no muscle " + std::to_string(muscle));
    return impl_->muscles->muscle(muscle).law.force(length, velocity, activation);
}

std::vector<int> Simulation::musclesSpanning(int dof) const {
    std::vector<int> out;
    for (int m = 0; m < muscleCount(); ++m)
        if (impl_->spans[m].at(dof)) out.push_back(m);
    return out;
}

Eigen::VectorXd Simulation::forceImbalance(const Eigen::VectorXd& udot,
                                           const std::vector<int>& muscles,
                                           const Eigen::VectorXd& activations) const {
    const Impl& I = *impl_;
    const auto motions = I.motions();  // realises Stage::Velocity
    const State& s = I.state;
    SimTK::Vector_<SimTK::SpatialVec> F = I.gravity.getBodyForces(s);
    SimTK::Vector_<Vec3> particles;
    SimTK::Vector mobility(s.getNU(), 0.0);
    I.loads->calcForce(s, F, particles, mobility);
    I.push->calcForce(s, F, particles, mobility);
    for (int m : muscles) {
        const auto k = I.muscles->kinematics(m, motions);
        const double tension = I.muscles->muscle(m).law.force(k.length, k.velocity, activations[m]);
        I.muscles->applyTension(m, motions, tension, F);
    }
    SimTK::Vector known(s.getNU(), 0.0);
    for (int i = 0; i < dofCount(); ++i)
        if (I.dofs[i].mobilized()) known[I.dofs[i].u] = udot[i];
    SimTK::Vector residual;
    I.matter.calcResidualForceIgnoringConstraints(s, mobility, F, known, residual);
    return I.unlockedEntries(residual);
}

double Simulation::kineticEnergy() const {
    impl_->realize(SimTK::Stage::Velocity);
    return impl_->matter.calcKineticEnergy(impl_->state);
}

double Simulation::potentialEnergy() const {
    impl_->realize(SimTK::Stage::Position);
    return impl_->gravity.getPotentialEnergy(impl_->state);
}

double Simulation::time() const { return impl_->state.getTime(); }
void Simulation::setTime(double t) {
    forgetPast();
    impl_->state.setTime(t);
    impl_->system.prescribe(impl_->state);  // a moved DOF is where its motion is at t
}

int Simulation::perturbationCount() const { return static_cast<int>(model_.perturbations.size()); }

Eigen::VectorXd Simulation::perturbationValues() const {
    Eigen::VectorXd v(perturbationCount());
    for (int k = 0; k < perturbationCount(); ++k)
        v[k] = model::evaluate(model_.perturbations[k], time()).value;
    return v;
}

void Simulation::setPerturbationShapesActive(bool on) {
    if (on == impl_->loads->shapesActive()) return;
    impl_->loads->setShapesActive(on);
    impl_->state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

bool Simulation::perturbationShapesActive() const { return impl_->loads->shapesActive(); }

const std::vector<double>& Simulation::perturbationJumps() const { return impl_->jumps; }

void Simulation::setPerturbationsLeftLimitAt(double t) { impl_->loads->setLeftLimitAt(t); }

Snapshot Simulation::snapshot() const {
    impl_->realize(SimTK::Stage::Velocity);
    const State& s = impl_->state;
    Snapshot snap;
    snap.time = s.getTime();
    snap.gravity = model_.gravity;
    snap.muscleSpecificTension = model_.parameters.muscleSpecificTension;
    const int nb = static_cast<int>(model_.bodies.size());
    std::vector<Eigen::Vector3d> joints(nb);
    for (int b = 0; b < nb; ++b) {
        const auto& body = model_.bodies[b];
        const SimTK::Transform& X = impl_->mobod(impl_->bodyMobod[b]).getBodyTransform(s);
        const SimTK::Transform& XP = impl_->mobod(impl_->bodyParentMobod[b]).getBodyTransform(s);
        BodySnapshot bs;
        bs.name = body.name;
        bs.parent = body.parent == model::kGround ? "ground" : model_.bodies[body.parent].name;
        bs.origin = toEigen(X.p());
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) bs.rotation(r, c) = X.R().asMat33()(r, c);
        bs.centerOfMass = toEigen(X * toVec3(body.centerOfMass));
        bs.mass = body.mass;
        bs.inertia = body.inertiaMatrix();
        joints[b] = toEigen(XP * toVec3(body.frameLocation));
        bs.jointLocation = joints[b];
        snap.bodies.push_back(std::move(bs));
    }
    for (int b = 0; b < nb; ++b) {
        const int p = model_.bodies[b].parent;
        if (p != model::kGround) snap.bodies[p].childJointLocations.push_back(joints[b]);
    }
    const auto motions = impl_->motions();
    std::vector<Vec3> points;
    std::vector<double> activations;
    impl_->muscles->activations(s, activations);
    for (int m = 0; m < muscleCount(); ++m) {
        const auto k = impl_->muscles->kinematics(m, motions, &points);
        MuscleSnapshot ms;
        ms.name = model_.muscles[m].name;
        for (const auto& p : points) ms.path.push_back(toEigen(p));
        ms.maxForce = model_.muscles[m].params.maxForce;
        ms.activation = activations[m];
        ms.force = impl_->muscles->muscle(m).law.force(k.length, k.velocity, ms.activation);
        snap.muscles.push_back(std::move(ms));
    }
    for (const AppliedLoad& l : impl_->loads->loads()) {
        const Eigen::Vector3d v = toEigen(impl_->loads->load(s, l));
        if (!(v.squaredNorm() > 0)) continue;  // not acting now
        LoadSnapshot ls;
        ls.name = l.perturbation->name;
        ls.moment = l.perturbation->type == model::PerturbationType::Moment;
        const MobilizedBody& body = impl_->mobod(l.body);
        if (ls.moment) {
            ls.point = l.perturbation->body == model::kGround
                           ? Eigen::Vector3d::Zero()
                           : toEigen(body.getBodyTransform(s) *
                                     toVec3(model_.bodies[l.perturbation->body].centerOfMass));
        } else {
            ls.point = toEigen(body.getBodyTransform(s) * toVec3(l.perturbation->point));
        }
        ls.vector = v;
        snap.loads.push_back(std::move(ls));
    }
    Eigen::Vector3d force, point;
    if (pushLoad(force, point) || shownPush_) {
        if (!impl_->push->get()) force = shownPush_->first, point = shownPush_->second;
        LoadSnapshot ls;
        ls.name = "mouse push";
        ls.interactive = true;
        ls.point = point;
        ls.vector = force;
        snap.loads.push_back(std::move(ls));
    }
    for (const auto& d : impl_->dofs) {  // a moving platform: a prescribed slide
        if (!d.motion || d.rotation) continue;
        const MobilizedBody& slider = impl_->mobod(d.mobod);
        // The Slider moves along its inboard frame's x axis (see Impl's constructor).
        const Vec3 axis = slider.getParentMobilizedBody().getBodyRotation(s) *
                          (slider.getInboardFrame(s).R() * Vec3(1, 0, 0));
        snap.floorOffset += model::evaluate(*d.motion, s.getTime()).value * toEigen(axis);
    }
    return snap;
}

void Simulation::requestPush(const std::optional<Push>& push) {
    std::lock_guard lock(pushMutex_);
    if (push && (push->body < 0 || push->body >= static_cast<int>(model_.bodies.size()) ||
                 !push->station.allFinite() || !push->target.allFinite()))
        return;
    pushRequest_ = push;
}

bool Simulation::latchPush(bool on) {
    std::optional<Push> request;
    if (on) {
        std::lock_guard lock(pushMutex_);
        request = pushRequest_;
    }
    std::optional<ActivePush> next;
    if (request) {
        const double m = model_.bodies[request->body].mass;
        const double w = 2 * 3.14159265358979323846 * kPushFrequency;
        next = ActivePush{impl_->bodyMobod[request->body], toVec3(request->station),
                          toVec3(request->target), m * w * w, 2 * m * w};
    }
    if (next == impl_->push->get()) return false;
    impl_->push->set(next);
    shownPush_.reset();
    impl_->state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    return true;
}

bool Simulation::pushLoad(Eigen::Vector3d& force, Eigen::Vector3d& point) const {
    force.setZero();
    point.setZero();
    if (!impl_->push->get()) return false;
    impl_->realize(SimTK::Stage::Velocity);
    Vec3 f, p;
    impl_->push->load(impl_->state, f, p);
    force = toEigen(f);
    point = toEigen(p);
    return true;
}

void Simulation::showRecordedPush(const Eigen::Vector3d& force, const Eigen::Vector3d& point) {
    if (force.squaredNorm() > 0 && force.allFinite() && point.allFinite())
        shownPush_.emplace(force, point);
    else shownPush_.reset();
}

void Simulation::saveInitialState() { *initial_ = setup(); }

void Simulation::resetToInitialState() {
    const Setup& s = *initial_;
    bool sameBuild = true;  // the same locks at the same positions: no rebuild needed
    for (int i = 0; i < dofCount() && sameBuild; ++i)
        sameBuild = s.locked[i] == isLocked(i) &&
                    (!s.locked[i] || s.positions[i] == impl_->dofs[i].lockedPosition);
    if (!sameBuild) {
        rebuild(s);
        return;
    }
    for (int i = 0; i < dofCount(); ++i) {
        setPosition(i, s.positions[i]);
        setVelocity(i, s.velocities[i]);
    }
    for (size_t n = 0; n < s.synapses.size(); ++n)
        impl_->muscles->setSynapse(impl_->state, static_cast<int>(n), s.synapses[n]);
    impl_->state.setTime(s.time);
    impl_->system.prescribe(impl_->state);
    forgetPast();
    settleActivations();
}

int Simulation::neuronCount() const { return impl_->muscles->neuronCount(); }

Eigen::VectorXd Simulation::neuronOutputs() const {
    impl_->realize(SimTK::Stage::Velocity);
    physiology::SensorReadings now;
    physiology::NetworkState net;
    impl_->muscles->evaluate(impl_->state, now, net);
    return Eigen::Map<const Eigen::VectorXd>(net.output.data(),
                                             static_cast<Eigen::Index>(net.output.size()));
}

double Simulation::neuronOutput(int neuron) const {
    if (neuron < 0 || neuron >= neuronCount())
        throw std::out_of_range("neuronOutput: no neuron " + std::to_string(neuron));
    return neuronOutputs()[neuron];
}

Eigen::VectorXd Simulation::neuronFeedback() const {
    const int n = neuronCount();
    Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
    if (!network().hasFeedback()) return f;
    impl_->realize(SimTK::Stage::Velocity);
    physiology::SensorReadings now;
    physiology::NetworkState net;
    impl_->muscles->evaluate(impl_->state, now, net);
    for (int k = 0; k < n; ++k) f[k] = net.input[k] - neuronSynapse(k);
    return f;
}

const physiology::NeuronNetwork& Simulation::network() const { return impl_->muscles->network(); }

int Simulation::activationStateCount() const { return network().activationStateCount(); }

double Simulation::activationState(int k) const {
    if (k < 0 || k >= activationStateCount())
        throw std::out_of_range("activationState: no state " + std::to_string(k));
    return impl_->muscles->activationState(impl_->state, k);
}

void Simulation::setActivationState(int k, double value) {
    if (k < 0 || k >= activationStateCount())
        throw std::out_of_range("setActivationState: no state " + std::to_string(k));
    forgetPast();
    impl_->muscles->setActivationState(impl_->state, k, value);
}

Eigen::VectorXd Simulation::activationRates() const {
    const int nz = activationStateCount();
    Eigen::VectorXd r(nz);
    if (nz == 0) return r;
    impl_->realize(SimTK::Stage::Acceleration);
    for (int k = 0; k < nz; ++k) r[k] = impl_->muscles->activationRate(impl_->state, k);
    return r;
}

void Simulation::settleActivations() {
    const int nz = activationStateCount();
    if (nz == 0) return;
    const physiology::NeuronNetwork& net = network();
    physiology::SensorReadings now;
    physiology::NetworkState out;
    // An activation may feed back on itself with no delay: iterate to the fixed point.
    for (int pass = 0; pass < 200; ++pass) {
        impl_->realize(SimTK::Stage::Velocity);
        impl_->muscles->evaluate(impl_->state, now, out);
        double change = 0;
        for (int k = 0; k < nz; ++k) {
            const double a = out.output[net.activationStateNeuron(k)];
            change = std::max(change, std::abs(a - activationState(k)));
            impl_->muscles->setActivationState(impl_->state, k, a);
        }
        if (!(change > 1e-15)) break;
    }
}

void Simulation::beginRun() {
    Past& p = impl_->past;
    if (p.line.channels() == 0) return;
    if (p.active && !p.line.empty() && p.line.lastTime() == time()) return;  // a continued run
    p.line.clear();
    p.active = true;
    impl_->realize(SimTK::Stage::Acceleration);
    impl_->muscles->recordPast(impl_->state);  // evaluated with the present held constant
}

void Simulation::recordStep(const SimTK::State& s) {
    Past& p = impl_->past;
    if (!p.active || p.line.channels() == 0) return;
    if (!p.line.empty() && !(s.getTime() > p.line.lastTime())) return;
    impl_->system.realize(s, SimTK::Stage::Acceleration);
    impl_->muscles->recordPast(s);
}

Eigen::VectorXd Simulation::delayedInputValues() const {
    impl_->realize(SimTK::Stage::Velocity);
    const std::vector<double> w = impl_->muscles->delayedInputValues(impl_->state);
    return Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
}

void Simulation::setDelayedInputs(const Eigen::VectorXd* values) {
    if (!values) {
        impl_->muscles->setDelayedOverride(impl_->state, nullptr);
        return;
    }
    if (values->size() != static_cast<Eigen::Index>(network().delayedInputs().size()))
        throw std::invalid_argument("setDelayedInputs: one value per delayed input");
    const std::vector<double> w(values->data(), values->data() + values->size());
    impl_->muscles->setDelayedOverride(impl_->state, &w);
}

Eigen::VectorXd Simulation::delayedSourceValues() const {
    impl_->realize(SimTK::Stage::Velocity);
    physiology::SensorReadings now;
    physiology::NetworkState out;
    impl_->muscles->evaluate(impl_->state, now, out);
    const auto& inputs = network().delayedInputs();
    Eigen::VectorXd v(static_cast<Eigen::Index>(inputs.size()));
    for (size_t k = 0; k < inputs.size(); ++k)
        v[static_cast<Eigen::Index>(k)] = network().signal(inputs[k].source, now, out);
    return v;
}

SimTK::MultibodySystem& Simulation::system() { return impl_->system; }
const SimTK::MultibodySystem& Simulation::system() const { return impl_->system; }
const SimTK::SimbodyMatterSubsystem& Simulation::matter() const { return impl_->matter; }
SimTK::State& Simulation::state() { return impl_->state; }
const SimTK::State& Simulation::state() const { return impl_->state; }
void Simulation::setState(const SimTK::State& s) {
    forgetPast();
    impl_->state = s;
}

}  // namespace sinew::dynamics
