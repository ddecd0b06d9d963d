#include "DormandPrince54.h"

#include "OdeStepper.h"

#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sinew::dynamics {

namespace {

namespace odeint = boost::numeric::odeint;
using Vec = std::vector<double>;
using Dopri5 = odeint::runge_kutta_dopri5<Vec>;

// What make_dense_output(accuracy, accuracy, Dopri5()) builds, driven by hand: Odeint's
// dense_output_runge_kutta retries a rejected step without limit and knows no largest
// step, no smallest step and no step ending exactly on a given time, and every one of
// those is part of the Stepper's contract. The error control is Odeint's default, as for
// Fehlberg 7(8): per entry against accuracy * (1 + |y_i| + h |y'_i|), Simbody's sense of a
// relative-and-absolute accuracy.
class DormandPrince54Stepper : public OdeStepper {
public:
    DormandPrince54Stepper(const SimTK::System& system, double accuracy, int stepLimit,
                           double minimumStep)
        : OdeStepper(system),
          controlled_(odeint::make_controlled(accuracy, accuracy, Dopri5())),
          stepLimit_(stepLimit),
          minimumStep_(minimumStep) {}

    void initialize(const SimTK::State& s) override {
        ode_.start(s, y_, t_);
        ode_.evaluate(y_, dydt_, t_);  // FSAL: the first stage of the first step
        yOld_ = yNew_ = yOut_ = y_;    // Odeint writes into them and does not resize them
        dydtOld_ = dydtNew_ = dydt_;
        tOld_ = tOut_ = t_;
        pending_ = false;
        h_ = std::min(1e-3, maximumStep_ > 0 ? maximumStep_ : 1e-3);
        steps_ = 0;
        previous_ = 0;
        ode_.stateAt(y_, t_);
        // A fresh start inside a step taken before (a push, a jump): that step's end is
        // dropped, and the delayed feedback's past goes on from here.
        if (onStep_) onStep_(ode_.state());
    }

    Status stepTo(double t) override { return advanceTo(t, t); }

    Status advanceTo(double target, double horizon) override {
        horizon = std::max(horizon, target);
        int taken = 0;
        while (t_ < target) {
            if (taken >= stepLimit_) {
                tOut_ = t_;  // stop on the step's end: an exact state, not interpolated
                flush();
                ode_.stateAt(y_, t_);
                return Status::StepLimit;
            }
            if (tryStep(horizon)) ++taken;
        }
        tOut_ = target;
        if (target == t_) {
            flush();  // no step beyond the sample to drop: the delays may record it now
            ode_.stateAt(y_, t_);
        } else {
            // tOld_ <= target < t_: the last try_step succeeded (a rejected step leaves
            // t_ where it was), so the stepper's stages are this step's.
            controlled_.stepper().calc_state(target, yOut_, yOld_, dydtOld_, tOld_, y_, dydt_, t_);
            ode_.stateAt(yOut_, target);
        }
        return Status::Reached;
    }

    // The sample's time, inside the last step when it was interpolated (the State too).
    double time() const override { return tOut_; }

private:
    // One try from t_, no longer than the largest step and ending on horizon if it would
    // reach it. True when accepted.
    bool tryStep(double horizon) {
        flush();  // the step's start, before any stage reads the past through it
        if (maximumStep_ > 0) h_ = std::min(h_, maximumStep_);
        const double wanted = h_;
        const bool last = t_ + h_ >= horizon;
        double h = last ? horizon - t_ : h_;
        double t = t_;
        auto rhs = [this](const Vec& y, Vec& dydt, double at) { ode_.evaluate(y, dydt, at); };
        if (controlled_.try_step(rhs, y_, dydt_, t, yNew_, dydtNew_, h) != odeint::success) {
            h_ = h;  // the smaller step the controller suggests
            if (!(h_ >= minimumStep_)) throwStepTooSmall("Dormand-Prince 5(4)", minimumStep_);
            return false;
        }
        tOld_ = t_;
        std::swap(yOld_, y_);
        std::swap(dydtOld_, dydt_);
        std::swap(y_, yNew_);
        std::swap(dydt_, dydtNew_);
        t_ = last ? horizon : t;
        previous_ = t_ - tOld_;
        h_ = last ? std::max(h, wanted) : h;  // the clipped step does not shrink it
        ++steps_;
        pending_ = onStep_ != nullptr;
        return true;
    }
    // Hands the last step's end to onStep, once. Deferred until the next step starts (or a
    // sample falls on it) so that a fresh start at a sample inside the step leaves no
    // state of the abandoned trajectory in the delays' past.
    void flush() {
        if (!pending_) return;
        pending_ = false;
        onStep_(ode_.stateAt(y_, t_));
    }

    odeint::result_of::make_controlled<Dopri5>::type controlled_;
    int stepLimit_;
    double minimumStep_;
    Vec y_, dydt_, yOld_, dydtOld_, yNew_, dydtNew_, yOut_;
    double tOld_ = 0, tOut_ = 0, h_ = 1e-3;
    bool pending_ = false;
};

}  // namespace

std::unique_ptr<Stepper> makeDormandPrince54(const SimTK::System& system, double accuracy,
                                             int internalStepLimit, double minimumStep) {
    return std::make_unique<DormandPrince54Stepper>(system, accuracy, internalStepLimit,
                                                    minimumStep);
}

}  // namespace sinew::dynamics
