#pragma once
// Simbody's state vector Y = (q, u, z) as the state of an ordinary differential equation for
// Boost.Odeint's steppers: each evaluation sets Y and the time in a working State and
// realises it through accelerations (Simbody's YDot).
#include <Simbody.h>

#include <vector>

namespace sinew::dynamics {

class SimbodyOde {
public:
    explicit SimbodyOde(const SimTK::System& system) : system_(system) {}

    // Starts from s (copied, realised through accelerations): its Y and time.
    void start(const SimTK::State& s, std::vector<double>& y, double& t) {
        work_ = s;
        system_.realize(work_, SimTK::Stage::Acceleration);
        const SimTK::Vector& Y = work_.getY();
        y.resize(static_cast<size_t>(Y.size()));  // none when every DOF is locked
        for (int i = 0; i < Y.size(); ++i) y[static_cast<size_t>(i)] = Y[i];
        t = work_.getTime();
    }
    void evaluate(const std::vector<double>& y, std::vector<double>& dydt, double t) {
        dydt.resize(y.size());
        evaluate(y.data(), dydt.data(), t);
    }
    // The same on arrays as long as the State's Y.
    void evaluate(const double* y, double* dydt, double t) {
        load(y, t);
        system_.realize(work_, SimTK::Stage::Acceleration);
        const SimTK::Vector& yd = work_.getYDot();
        for (int i = 0; i < yd.size(); ++i) dydt[i] = yd[i];
    }
    // The working State at (y, t), realised through velocities (what a sample reads).
    const SimTK::State& stateAt(const std::vector<double>& y, double t) {
        return stateAt(y.data(), t);
    }
    const SimTK::State& stateAt(const double* y, double t) {
        load(y, t);
        system_.realize(work_, SimTK::Stage::Velocity);
        return work_;
    }
    // The working State as last loaded (by stateAt, or by an evaluation elsewhere).
    const SimTK::State& state() const { return work_; }

private:
    void load(const double* y, double t) {
        work_.setTime(t);
        SimTK::Vector& Y = work_.updY();
        for (int i = 0; i < Y.size(); ++i) Y[i] = y[i];
        system_.prescribe(work_);  // prescribed motions: their q and u at t, exactly
    }

    const SimTK::System& system_;
    SimTK::State work_;
};

}  // namespace sinew::dynamics
