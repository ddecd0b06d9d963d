#include "Stepper.h"

#include "DormandPrince54.h"
#include "OdeStepper.h"
#include "Radau5.h"

#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace sinew::dynamics {

namespace {

// One of Simbody's integrators.
class SimbodyStepper : public Stepper {
public:
    SimbodyStepper(std::unique_ptr<SimTK::Integrator> integ, int stepLimit)
        : integ_(std::move(integ)), stepLimit_(stepLimit) {}
    void initialize(const SimTK::State& s) override { integ_->initialize(s); }
    void everyStep(double maximumStep, std::function<void(const SimTK::State&)> onStep) override {
        integ_->setReturnEveryInternalStep(true);
        if (maximumStep > 0) integ_->setMaximumStepSize(maximumStep);
        onStep_ = std::move(onStep);
    }
    Status stepTo(double t) override {
        int taken = 0;  // returning after every step, Simbody's own step limit never fires
        while (integ_->getTime() < t) {
            const auto status = integ_->stepTo(t);
            if (onStep_) onStep_(integ_->getState());
            if (status == SimTK::Integrator::EndOfSimulation) return Status::End;
            if (status == SimTK::Integrator::ReachedStepLimit) return Status::StepLimit;
            if (onStep_ && ++taken >= stepLimit_ && integ_->getTime() < t) return Status::StepLimit;
        }
        return Status::Reached;
    }
    double time() const override { return integ_->getTime(); }
    const SimTK::State& state() const override { return integ_->getState(); }
    const SimTK::State& advancedState() const override { return integ_->getAdvancedState(); }
    double advancedTime() const override { return integ_->getAdvancedTime(); }
    long steps() const override { return integ_->getNumStepsTaken(); }
    double previousStepSize() const override { return integ_->getPreviousStepSizeTaken(); }

private:
    std::unique_ptr<SimTK::Integrator> integ_;
    int stepLimit_;
    std::function<void(const SimTK::State&)> onStep_;
};

// Fehlberg 7(8) with error control (Boost.Odeint) on Simbody's state vector Y = (q, u, z):
// each evaluation sets Y and the time in a working State and realises it through
// accelerations (Simbody's YDot). The error of a step, per entry, is measured against
// accuracy * (1 + |y_i| + h |y'_i|), the same relative-and-absolute sense as Simbody's.
// Steps end exactly on every time asked (no interpolation), so samples carry the accuracy.
class Fehlberg78Stepper : public OdeStepper {
public:
    Fehlberg78Stepper(const SimTK::System& system, double accuracy, int stepLimit,
                      double minimumStep)
        : OdeStepper(system),
          accuracy_(accuracy),
          stepLimit_(stepLimit),
          minimumStep_(minimumStep) {}

    void initialize(const SimTK::State& s) override {
        ode_.start(s, y_, t_);
        // A first step the error control shrinks or grows within a few tries.
        h_ = 1e-3;
        steps_ = 0;
    }

    Status stepTo(double target) override {
        namespace odeint = boost::numeric::odeint;
        auto controlled = odeint::make_controlled(accuracy_, accuracy_, Rk78());
        auto rhs = [this](const std::vector<double>& y, std::vector<double>& dydt, double t) {
            ode_.evaluate(y, dydt, t);
        };
        int taken = 0;
        while (t_ < target) {
            if (taken >= stepLimit_) return sync(Status::StepLimit);
            if (maximumStep_ > 0) h_ = std::min(h_, maximumStep_);
            const double wanted = h_;
            const bool last = t_ + h_ >= target;
            double h = last ? target - t_ : h_;
            double t = t_;
            if (controlled.try_step(rhs, y_, t, h) == odeint::success) {
                previous_ = last ? target - t_ : wanted;
                t_ = last ? target : t;
                h_ = last ? std::max(h, wanted) : h;  // the clipped step does not shrink it
                ++steps_;
                ++taken;
                if (onStep_) {
                    sync(Status::Reached);
                    onStep_(ode_.state());
                }
            } else {
                h_ = h;  // the smaller step the controller suggests
                if (!(h_ >= minimumStep_)) throwStepTooSmall("Fehlberg 7(8)", minimumStep_);
            }
        }
        return sync(Status::Reached);
    }

private:
    using Rk78 = boost::numeric::odeint::runge_kutta_fehlberg78<std::vector<double>>;

    // The working State at the current point (the last evaluation may be elsewhere).
    Status sync(Status s) {
        ode_.stateAt(y_, t_);
        return s;
    }

    double accuracy_;
    int stepLimit_;
    double minimumStep_;
    std::vector<double> y_;
    double h_ = 1e-3;
};

}  // namespace

std::unique_ptr<Stepper> makeStepper(const std::string& name, const SimTK::System& system,
                                     double accuracy, int internalStepLimit, double minimumStep) {
    auto is = [&](const char* n) { return name == n; };
    if (is("DormandPrince54"))
        return makeDormandPrince54(system, accuracy, internalStepLimit, minimumStep);
    if (is("Radau5")) return makeRadau5(system, accuracy, internalStepLimit, minimumStep);
    if (is("RungeKuttaFehlberg78"))
        return std::make_unique<Fehlberg78Stepper>(system, accuracy, internalStepLimit,
                                                   minimumStep);
    std::unique_ptr<SimTK::Integrator> integ;
    if (is("RungeKuttaMerson")) integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    else if (is("RungeKutta3")) integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
    else if (is("RungeKuttaFeldberg"))
        integ = std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
    // CPodes cannot start on a system without a continuous state (every DOF locked, nothing
    // prescribed: Simbody's CPodes asserts, aborting the process); with nothing to
    // integrate every integrator takes the same samples, so an explicit one takes them.
    else if (is("CPodes") && system.getDefaultState().getNY() == 0)
        integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    else if (is("CPodes")) integ = std::make_unique<SimTK::CPodesIntegrator>(system);
    if (!integ) return nullptr;
    // CPodes is given a tenth of the accuracy asked: at the accuracy itself its final state
    // on the tutorial's model was 3.5x the accuracy off the reference, and 2 000x on the
    // pendulum without muscles at 1e-9 (IntegratorAccuracyTest); at a tenth, 0.4x and 0.03x,
    // for 26 % and 38 % more steps. Radau5 does the same with RADAU5's transformation.
    integ->setAccuracy(is("CPodes") ? 0.1 * accuracy : accuracy);
    // Samples exactly on the trajectory (not interpolated) so they carry the requested
    // accuracy; costs a few extra steps at each output time.
    integ->setAllowInterpolation(false);
    integ->setInternalStepLimit(internalStepLimit);
    // No body model needs steps this small; an integrator that wants them is failing (it
    // then throws, which ends the run as Failed) instead of creeping on for ever.
    integ->setMinimumStepSize(minimumStep);
    return std::make_unique<SimbodyStepper>(std::move(integ), internalStepLimit);
}

}  // namespace sinew::dynamics
