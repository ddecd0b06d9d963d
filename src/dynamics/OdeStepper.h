#pragma once
// What the steppers that drive a SimbodyOde share (Fehlberg 7(8), Dormand-Prince 5(4),
// Radau IIA 5): the working State they report, at the time t_ they reached, the largest
// step and the every-step callback of Stepper::everyStep, and the step counts.
#include <functional>
#include <utility>

#include "SimbodyOde.h"
#include "Stepper.h"

namespace sinew::dynamics {

class OdeStepper : public Stepper {
public:
    explicit OdeStepper(const SimTK::System& system) : ode_(system) {}

    void everyStep(double maximumStep, std::function<void(const SimTK::State&)> onStep) override {
        maximumStep_ = maximumStep;
        onStep_ = std::move(onStep);
    }
    double time() const override { return t_; }
    const SimTK::State& state() const override { return ode_.state(); }
    // After a step limit the state is at the step's end: the same as state().
    const SimTK::State& advancedState() const override { return ode_.state(); }
    double advancedTime() const override { return t_; }
    long steps() const override { return steps_; }
    double previousStepSize() const override { return previous_; }

protected:
    SimbodyOde ode_;
    double t_ = 0, previous_ = 0, maximumStep_ = 0;
    long steps_ = 0;  // accepted since initialize()
    std::function<void(const SimTK::State&)> onStep_;
};

}  // namespace sinew::dynamics
