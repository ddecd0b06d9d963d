#pragma once
// What the steppers that drive a SimbodyOde share (Fehlberg 7(8), Dormand-Prince 5(4),
// Radau IIA 5): the working State they report, at the time t_ they reached, the largest
// step and the every-step callback of Stepper::everyStep, and the step counts.
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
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
    // What ends a run whose steps would shrink below the smallest allowed (the message names
    // it as "1e-12 s", not std::to_string's "0.000000 s").
    [[noreturn]] static void throwStepTooSmall(const char* method, double minimumStep) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", minimumStep);
        throw std::runtime_error(std::string(method) + " would need a step below " + text + " s");
    }

    SimbodyOde ode_;
    double t_ = 0, previous_ = 0, maximumStep_ = 0;
    long steps_ = 0;  // accepted since initialize()
    std::function<void(const SimTK::State&)> onStep_;
};

}  // namespace sinew::dynamics
