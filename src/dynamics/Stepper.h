#pragma once
// The integrators a Simulator runs, behind one interface: Simbody's own (Runge-Kutta-Merson,
// ..., CPodes), and from Boost.Odeint driving the same Simbody system Fehlberg 7(8) (fewer
// evaluations of the equations of motion per simulated second on smooth, non-stiff models
// at tight accuracies: 13 per step, but steps of 8th order) and Dormand-Prince 5(4) with
// dense output (6 per step, samples interpolated between steps: DormandPrince54.h).
#include <Simbody.h>

#include <functional>
#include <memory>
#include <string>

namespace sinew::dynamics {

class Stepper {
public:
    enum class Status { Reached, StepLimit, End };
    virtual ~Stepper() = default;
    virtual void initialize(const SimTK::State& s) = 0;
    // From now on onStep sees the state at the end of every accepted step, and no step is
    // longer than maximumStep (delayed feedback keeps its history from those states).
    virtual void everyStep(double maximumStep, std::function<void(const SimTK::State&)> onStep) = 0;
    // Advances exactly to t (a step ends there), or stops after the internal step limit.
    virtual Status stepTo(double t) = 0;
    // Advances to t, or stops after the internal step limit; state() is then at t. A
    // stepper with dense output may step beyond t and interpolate, but never beyond
    // horizon (>= t: where the equations jump, or the run ends), where a step ends exactly.
    // The others step to t.
    virtual Status advanceTo(double t, double horizon) {
        (void)horizon;
        return stepTo(t);
    }
    virtual double time() const = 0;
    virtual const SimTK::State& state() const = 0;          // at time()
    virtual const SimTK::State& advancedState() const = 0;  // the furthest point reached
    virtual double advancedTime() const = 0;
    virtual long steps() const = 0;  // accepted steps
    virtual double previousStepSize() const = 0;
};

// Null when name (canonical, of model::integratorNames()) is none of them.
std::unique_ptr<Stepper> makeStepper(const std::string& name, const SimTK::System& system,
                                     double accuracy, int internalStepLimit, double minimumStep);

}  // namespace sinew::dynamics
